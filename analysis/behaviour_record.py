"""Record, or check against a record, what the toolkit computes: the proof that a restructuring
changed no behaviour.

The record holds, through the public API only (``motorider_pin`` top level, so the same script
runs before and after a move of modules):

* eigenvalues [1/s] of straight running, tracked and named, for every shipped set x rider
  fidelity x tyre model that builds, at a few speeds [m/s];
* a 2 s run of every manoeuvre (shipped gains, compiled loop and, for the rigid rider, the
  Python reference loop) for every rider x tyre of the seed motorcycle: coordinates q [m, rad]
  and applied forces tau [N m, N] at the output times.

Usage::

    python analysis/behaviour_record.py --write tests/data/behaviour_record.npz
    python analysis/behaviour_record.py --check tests/data/behaviour_record.npz [--only eigen]

``--check`` exits 1 naming every entry that differs beyond the tolerances (eigenvalues 1e-12
relative to the spectrum's magnitude, runs 1e-9 relative to the signal's magnitude), and prints
the largest differences found.
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

import numpy as np

import motorider_pin as mr

#: Speeds [m/s] of the eigenvalue record (> 0: tyre models need a rolling speed).
SPEEDS = np.array([1.0, 4.0, 10.0, 25.0, 60.0])
TYRES = ("rigid", "linear", "magic_formula")
#: Tolerances of --check: eigenvalues and runs, relative to the largest magnitude of the entry.
EIGEN_RTOL = 1e-12
RUN_RTOL = 1e-9
RUN_SECONDS = 2.0
RUN_SPEEDS = {"pelvis_disturbance": 60.0}  # m/s; the rest run at 20 m/s


def _combinations():
    """(key, build_vehicle keyword arguments) of every shipped set x rider x tyre."""
    for name in mr.available_sets():
        pset = mr.load_parameter_set(name)
        riders = pset.rider_fidelities if pset.has_rider else (None,)
        for rider in riders:
            for tyre in TYRES:
                yield f"eigen/{name}/{rider}/{tyre}", {"model": name, "rider": rider,
                                                        "tyre": tyre}


def _eigen(record: dict, only: str | None) -> None:
    for key, kwargs in _combinations():
        if only and only not in key:
            continue
        try:
            vehicle = mr.build_vehicle(**kwargs)
        except mr.ParameterError:
            continue  # this set has no such tyre model
        sweep = mr.eigen_sweep(mr.ReducedDynamics(vehicle), SPEEDS)
        record[key] = sweep.eigenvalues
        record[key + "/labels"] = np.array(sweep.labels)


def _runs(record: dict, only: str | None) -> None:
    from motorider_pin.control.gains import default_gains_path

    pset = mr.load_parameter_set("seed-motorcycle")
    for rider in pset.rider_fidelities:
        for tyre in TYRES:
            paths = ("compiled", "python")
            keys = [f"run/{rider}/{tyre}/{m}/{p}" for m in mr.MANEUVERS for p in paths]
            if only and not any(only in k for k in keys):
                continue
            vehicle = mr.build_vehicle("seed-motorcycle", rider=rider, tyre=tyre)
            path = default_gains_path(vehicle)
            gains = mr.ControlGains.from_file(path) if path.is_file() else None
            for maneuver, factory in mr.MANEUVERS.items():
                paths = (True, False) if rider == "rigid" and tyre == "rigid" else (True,)
                for compiled in paths:
                    key = f"run/{rider}/{tyre}/{maneuver}/{'compiled' if compiled else 'python'}"
                    if only and only not in key:
                        continue
                    # A fresh model per run: a model's caches (equilibria, graphs) carry over
                    # from one run to the next, and the record must not depend on run order.
                    rd = mr.ReducedDynamics(vehicle)
                    speed = RUN_SPEEDS.get(maneuver, 20.0)
                    run = mr.simulate(rd, factory(), speed, RUN_SECONDS, gains=gains,
                                      compiled=compiled, jit="off")
                    record[key + "/t"] = run.t
                    record[key + "/q"] = run.q
                    record[key + "/tau"] = run.tau
                    record[key + "/status"] = np.array(run.status)


def _compare(key: str, got: np.ndarray, ref: np.ndarray) -> float | str:
    """Largest difference relative to the entry's magnitude, or why they cannot be compared."""
    if got.shape != ref.shape:
        return f"shape {got.shape} != {ref.shape}"
    if got.dtype.kind in "USO" or ref.dtype.kind in "USO":
        return 0.0 if got.tolist() == ref.tolist() else f"{got.tolist()} != {ref.tolist()}"
    scale = max(float(np.max(np.abs(ref), initial=0.0)), 1e-300)
    both_nan = np.isnan(got) & np.isnan(ref)
    diff = np.where(both_nan, 0.0, np.abs(got - ref))
    return float(np.max(diff, initial=0.0)) / scale


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--write", type=Path, metavar="NPZ")
    action.add_argument("--check", type=Path, metavar="NPZ")
    parser.add_argument("--only", help="only the entries whose key contains this text")
    args = parser.parse_args(argv)
    start = time.process_time()
    record: dict[str, np.ndarray] = {}
    _eigen(record, args.only)
    _runs(record, args.only)
    print(f"{len(record)} entries in {time.process_time() - start:.1f} CPU s")
    if args.write:
        buf = io.BytesIO()
        np.savez_compressed(buf, **record)
        args.write.write_bytes(buf.getvalue())
        print(f"wrote {args.write}")
        return 0
    with np.load(args.check) as ref:
        keys = [k for k in ref.files if not args.only or args.only in k]
        missing = sorted(set(keys) - set(record))
        bad = [f"{k}: missing" for k in missing]
        worst = {"eigen": 0.0, "run": 0.0}
        for k in keys:
            if k in missing:
                continue
            d = _compare(k, record[k], ref[k])
            kind = k.split("/")[0]
            if isinstance(d, str):
                bad.append(f"{k}: {d}")
                continue
            worst[kind] = max(worst[kind], d)
            if d > (EIGEN_RTOL if kind == "eigen" else RUN_RTOL):
                bad.append(f"{k}: differs by {d:.3g} (relative)")
    print(f"largest relative difference: eigenvalues {worst['eigen']:.3g}, runs {worst['run']:.3g}")
    for line in bad:
        print(line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
