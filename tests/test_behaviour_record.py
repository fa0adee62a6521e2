"""Behaviour kept through restructuring: eigenvalues and runs equal a record made before it.

``tests/data/behaviour_record.npz`` was written by ``analysis/behaviour_record.py --write``
on main before the package was moved into stage folders (every shipped set x rider x tyre:
tracked eigenvalues and mode names at 1-60 m/s; every manoeuvre for 2 s with every rider x
tyre of the seed motorcycle). The rigid rider's runs on the Python reference loop
(``run/rigid/rigid/*/python``) were re-recorded once, when each rider law came to be written
once for floats and CasADi: the allocation and paths now round as the compiled graph does,
which moved those runs by at most 1.3e-11 in q and 5.8e-8 N m in tau (8e-9 of the corner's
torque; the straight run's tau is round-off, 4e-12 N m). The check recomputes entries
through the public API and compares them: eigenvalues to 1e-12 and runs to 1e-9, relative
to each entry's magnitude, names exactly. The whole record is checked by the script (about
200 CPU s); this test checks a cross-section of it.
"""

from __future__ import annotations

import importlib.util
import sys

import pytest
from conftest import DATA, REPO

pytestmark = pytest.mark.slow


def _script():
    path = REPO / "analysis" / "behaviour_record.py"
    spec = importlib.util.spec_from_file_location("behaviour_record", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    "only",
    ["eigen/seed-motorcycle/", "eigen/benchmark/", "eigen/sharp-limebeer2001/rigid/",
     "run/rigid/rigid/", "run/biomechanical/linear/corner"],
)
def test_equals_the_record(only, capsys):
    assert _script().main(["--check", str(DATA / "behaviour_record.npz"), "--only", only]) == 0, (
        capsys.readouterr().out
    )
