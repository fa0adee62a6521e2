"""The motorider command: outputs, exit statuses, one-line errors, atomic writes."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml
from conftest import DATA, REPO

from motorider_pin.cli.main import main
from motorider_pin.params import load_parameter_set


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_eigen_json(tmp_path, capsys):
    out = tmp_path / "b.json"
    png = tmp_path / "b.png"
    code, _, err = run(
        ["eigen", "benchmark", "--speeds", "0:10:11", "--json", str(out), "--plot", str(png)],
        capsys,
    )
    assert code == 0, err
    res = json.loads(out.read_text())
    assert png.stat().st_size > 10_000
    for key in (
        "speeds",
        "eigenvalues",
        "modes",
        "frequencies_hz",
        "damping_ratios",
        "critical_speeds",
        "states",
        "parameters",
    ):
        assert key in res
    assert res["states"] == ["roll", "steer", "roll_rate", "steer_rate"]
    assert len(res["eigenvalues"]) == 11 and len(res["eigenvalues"][0]) == 4
    ref = json.loads((DATA / "meijaard2007_benchmark.json").read_text())
    assert res["critical_speeds"]["weave"] == pytest.approx(ref["critical_speeds"]["v_w"], abs=1e-8)
    assert res["critical_speeds"]["capsize"] == pytest.approx(
        ref["critical_speeds"]["v_c"], abs=1e-8
    )
    # v = 10 m/s: weave frequency = Im / 2 pi, castor damping ratio 1.
    modes = res["modes"][10]
    j = modes.index("weave")
    lam = complex(*res["eigenvalues"][10][j])
    assert res["frequencies_hz"][10][j] == pytest.approx(abs(lam.imag) / (2 * np.pi))
    assert res["damping_ratios"][10][modes.index("castor")] == pytest.approx(1.0)
    assert res["parameters"] == ref["parameters"]


def test_set_override_changes_result(tmp_path, capsys):
    out = tmp_path / "b.json"
    assert run(["eigen", "benchmark", "--set", "c=0.1", "--json", str(out)], capsys)[0] == 0
    res = json.loads(out.read_text())
    assert res["parameters"]["c"] == 0.1
    assert res["critical_speeds"]["weave"] != pytest.approx(4.2923825, abs=1e-3)


def test_info(capsys):
    code, out, _ = run(["info", "benchmark"], capsys)
    assert code == 0
    assert "nq = 9, nv = 9" in out and "total mass: 94 kg" in out
    assert "front wheel on flat ground" in out


def _bad_file(tmp_path, **change):
    values = {**load_parameter_set("benchmark").values, **change}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(values))
    return str(path)


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["eigen", "nope"], "unknown model 'nope'"),
        (["eigen", "benchmark", "--speeds", "0:10"], "--speeds"),
        (["eigen", "benchmark", "--speeds", "a:b:3"], "--speeds"),
        (["eigen", "benchmark", "--speeds", "0:1:1"], "N must be an integer >= 2"),
        (["eigen", "benchmark", "--set", "mB"], "NAME=VALUE"),
        (["eigen", "benchmark", "--set", "mB=heavy"], "VALUE must be a number"),
        (["eigen", "benchmark", "--set", "mQ=1"], "unknown parameter"),
        (["eigen", "benchmark", "--set", "IBxz=50"], "not positive definite"),
        (["eigen", "benchmark", "--json", "/no/such/dir/out.json"], "does not exist"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_exit_2_one_line(args, pattern, capsys):
    code, _out, err = run(args, capsys)
    assert code == 2
    assert pattern in err
    assert err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize(
    ("change", "pattern"),
    [
        ({"mF": 0.0}, "'mF' must be a positive mass"),
        ({"IHxz": 1.0}, "'IHxz'"),
        ({"w": 0.2}, "wheels overlap"),
        ({"rF": -1.0}, "'rF' must be a positive radius"),
    ],
)
def test_bad_file_writes_nothing(tmp_path, capsys, change, pattern):
    out = tmp_path / "out.json"
    code, _, err = run(["eigen", _bad_file(tmp_path, **change), "--json", str(out)], capsys)
    assert code == 2 and pattern in err and err.count("\n") == 1
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.yaml"]  # no temporary left behind


def test_console_script_runs():
    """The installed entry point: exit 2 and one line from a real process."""
    proc = subprocess.run(
        [sys.executable, "-m", "motorider_pin.cli", "eigen", "nope"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and proc.stdout == ""
    proc = subprocess.run(
        [sys.executable, "-m", "motorider_pin.cli", "--help"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0 and "eigen" in proc.stdout


#: What ``motorider eigen`` must not import: the sweep's, the viewers' and the plots' stacks,
#: the SciPy submodules only other commands use (``tune``'s quasi-Monte Carlo, ``simulate
#: --emg``'s filters), and the package's stages above the eigen-sweep.
NOT_FOR_EIGEN = (
    "xarray", "dask", "distributed", "zarr", "matplotlib", "meshcat", "biorbd",
    "scipy.stats", "scipy.signal", "motorider_pin.control", "motorider_pin.simulation",
    "motorider_pin.studies", "motorider_pin.sweep", "motorider_pin.viz",
)


def test_eigen_imports_none_of_the_sweep_or_viz_stack(tmp_path):
    """``motorider eigen`` as a user runs it (a fresh process, this checkout first on the
    path): every module it imports, from ``-X importtime``, is none of NOT_FOR_EIGEN."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])}
    out = tmp_path / "b.json"
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "motorider_pin.cli", "eigen", "benchmark",
         "--speeds", "0:10:1000", "--json", str(out)],
        capture_output=True, text=True, check=False, env=env, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads(out.read_text())["model"] == "benchmark"
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines()
                if line.startswith("import time:") and line.count("|") == 2}
    assert "motorider_pin.stability.eigen_sweep" in imported  # the output is what we think
    heavy = sorted(m for m in imported
                   if any(m == h or m.startswith(h + ".") for h in NOT_FOR_EIGEN))
    assert heavy == []
