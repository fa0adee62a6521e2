"""Regenerate the committed default URDFs in urdf/ from the xacro description.

Usage: python analysis/render_urdfs.py [--out DIR] [--check]   (default: the repository's urdf/)
With ``--check`` nothing is written: each committed URDF is compared with the rendering as a
document (structure exact, numbers to ``URDF_RTOL``/``URDF_ATOL``, so round-off of the last bit
on another platform is no drift), and the exit status is 1 if any differs.
tests/test_description.py runs the same comparison.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from motorider_pin.description.urdf import render_urdf, urdf_differences
from motorider_pin.io import atomic_write
from motorider_pin.params import available_sets, load_parameter_set, vehicle_parameters


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "urdf")
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    args = parser.parse_args(argv)
    if args.check:
        drift = 0
        for stem, pset in default_descriptions():
            path = args.out / f"{stem}.urdf"
            found = urdf_differences(render_urdf(vehicle_parameters(pset)), path.read_text())
            drift += bool(found)
            print(f"{path}: " + ("; ".join(found) if found else "same model"))
        return 1 if drift else 0
    args.out.mkdir(parents=True, exist_ok=True)
    for stem, pset in default_descriptions():
        text = render_urdf(vehicle_parameters(pset)).encode("utf-8")
        atomic_write(args.out / f"{stem}.urdf", lambda fh, t=text: fh.write(t))
        print(f"wrote {args.out / f'{stem}.urdf'}")
    return 0


def default_descriptions():
    """(file stem, parameter set) of every committed URDF: each shipped set, and each rider
    fidelity of the sets with a rider (``<name>-<fidelity>``; a rider given by its measured
    bodies has no ``biomechanical`` one)."""
    for name in available_sets():
        pset = load_parameter_set(name)
        if pset.has_rider:
            for fidelity in pset.rider_fidelities:
                yield f"{name}-{fidelity}", pset.with_options(rider=fidelity)
        else:
            yield name, pset


if __name__ == "__main__":
    sys.exit(main())
