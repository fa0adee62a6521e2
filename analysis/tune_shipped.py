"""Make the shipped gain schedules, motorider_pin/data/gains/<model>-<rider>-<tyre>.yaml.

    python analysis/tune_shipped.py RIDER [TYRE ...] [--speeds 10:80:8] [--maxiter N]
        [--popsize N] [--roll DEG] [--margin RATE]
        [--horizon S] [--settle S FRACTION] [--overshoot FRACTION] [--turn-up-to SPEED]
        [--loops LOOP[,LOOP...]] [--setpoint-weights-only] [--out DIR]

For each tyre model in order (rigid first: the tyre models are warm-started from its
schedule), :func:`motorider_pin.studies.tune.tune_schedule` tunes the rider's loops per
scheduled speed about straight running and the steady turn at ``--roll`` (every tyre model:
the turn's linearisation has the forward speed free, held by the speed controller), with
activation lags, tyre states and the muscle groups' torque limits, and writes the schedule
with its closed-loop spectrum. Each search is warm-started from the rigid-tyre schedule and
from the file it replaces. One line per finished speed on stderr.

With ``--setpoint-weights-only`` the files' feedback gains are kept and only the loops'
set-point weights are chosen again (:func:`motorider_pin.studies.tune.setpoint_weights`,
per scheduled speed, about the file's operating points, with this command's cost options;
where the file has a steady turn at that speed, refined on the simulated corner to its
roll): the closed-loop spectrum written in the file does not depend on them and stays as
it is.

``--loops`` re-tunes only those loops (e.g. ``leg``) about the file's own operating points,
keeping the file's other gains (its schedule) as they are; the header then names the
command that made those.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.control.loops import LOOPS as LOOP_TABLE
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.io import atomic_write
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.studies.tune import point_rolls, setpoint_weights, step_cost, tune_schedule

LOOPS = {"rigid": ("steer",), "upper_body": ("steer", "lean"),
         "biomechanical": ("steer", "lean", "lateral")}


def write(path: Path, text: str) -> None:
    """Write a gains file atomically (UTF-8)."""
    atomic_write(path, lambda f: f.write(text.encode("utf-8")))


def header(vehicle, res, command: str) -> str:
    worst = float(res.max_real_part.max())
    return (f"# {command}\n"
            f"# closed loop stable at every scheduled speed and midpoint: {res.stable}; worst "
            "real part "
            f"{worst:.4g} 1/s (max over operating points and activation lags)\n"
            f"# tuned in {res.seconds.sum():.0f} s ({res.evaluations} evaluations)\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rider")
    ap.add_argument("tyres", nargs="*", default=["rigid", "linear", "magic_formula"])
    ap.add_argument("--speeds", default="10:80:8")
    ap.add_argument("--maxiter", type=int, default=30)
    ap.add_argument("--popsize", type=int, default=10)
    ap.add_argument("--roll", type=float, default=41.0,
                    help="steady turn's roll [deg] (0: straight running only)")
    ap.add_argument("--margin", type=float, default=0.05,
                    help="required decay rate [1/s]: every closed-loop real part below -MARGIN")
    ap.add_argument("--horizon", type=float, default=4.0,
                    help="length of the scored roll step response [s]")
    ap.add_argument("--settle", type=float, nargs=2, metavar=("S", "FRACTION"), default=None,
                    help="roll error after S [s] of the step within FRACTION of it")
    ap.add_argument("--overshoot", type=float, default=None,
                    help="largest roll overshoot, a fraction of the target")
    ap.add_argument("--turn-up-to", type=float, default=math.inf,
                    help="the turn is an operating point up to this speed [m/s]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=None, help="folder (default: the shipped one)")
    ap.add_argument("--note", default=None, help="a note written into the files (tyres)")
    ap.add_argument("--setpoint-weights-only", action="store_true",
                    help="keep the files' feedback gains; choose only the set-point weights")
    ap.add_argument("--loops", default=None,
                    help="re-tune only these loops (comma-separated), the file's other gains "
                         "kept")
    args = ap.parse_args(argv)
    if args.setpoint_weights_only:
        return add_setpoint_weights(args)
    a, b, n = args.speeds.split(":")
    speeds = np.linspace(float(a), float(b), int(n))
    loops = tuple(args.loops.split(",")) if args.loops else LOOPS[args.rider]
    if unknown := set(loops) - set(LOOPS[args.rider]) - {"leg"}:
        ap.error(f"--loops: unknown loop(s) {', '.join(sorted(unknown))}")
    warm: list[ControlGains] = []
    for tyre in args.tyres:
        veh = build_vehicle("seed-motorcycle", rider=args.rider, tyre=tyre)
        rd = ReducedDynamics(veh)
        path = default_gains_path(veh)
        if args.loops:  # the file's other gains kept: its schedule is the base
            if not path.is_file():
                ap.error(f"--loops: no shipped file {path} to re-tune")
            retune(args, rd, path, loops, speeds)
            continue
        rigid_path = default_gains_path(build_vehicle("seed-motorcycle", rider=args.rider))
        base = ControlGains.from_file(rigid_path) if rigid_path.is_file() else ControlGains()
        base = ControlGains(**{g: getattr(base.at(speeds[0]), g)
                               for g in ControlGains.gain_names()})
        if not warm and rigid_path.is_file():
            warm = [ControlGains.from_file(rigid_path)]
        rolls = (0.0, math.radians(args.roll)) if args.roll else (0.0,)
        old = [ControlGains.from_file(path)] if path.is_file() and tyre != "rigid" else []
        t0 = time.perf_counter()
        res = tune_schedule(rd, speeds, loops=loops, seed=args.seed, maxiter=args.maxiter,
                            popsize=args.popsize, rolls=rolls, base=base, warm=warm + old,
                            margin=args.margin, horizon=args.horizon,
                            settle=tuple(args.settle) if args.settle else None,
                            overshoot=args.overshoot, turn_up_to=args.turn_up_to,
                            progress=lambda s, t=tyre: print(f"{args.rider}/{t}: {s}",
                                                             file=sys.stderr, flush=True))
        command = (f"python analysis/tune_shipped.py {args.rider} {tyre} --speeds "
                   f"{args.speeds} --maxiter {args.maxiter} --popsize {args.popsize} "
                   f"--roll {args.roll:g} --margin {args.margin:g} --horizon {args.horizon:g} "
                   + (f"--settle {args.settle[0]:g} {args.settle[1]:g} " if args.settle else "")
                   + (f"--overshoot {args.overshoot:g} " if args.overshoot else "")
                   + (f"--turn-up-to {args.turn_up_to:g} " if args.turn_up_to < math.inf else "")
                   + f"--seed {args.seed}")
        out = Path(args.out) / path.name if args.out else path
        notes = res.notes()
        if args.note and tyre != "rigid":
            notes = {"note": args.note, **notes}
        write(out, header(veh, res, command) + res.gains.to_yaml(notes))
        print(f"{args.rider}/{tyre}: wrote {out} ({time.perf_counter() - t0:.0f} s), worst "
              f"{res.max_real_part.max():.4g} 1/s", file=sys.stderr, flush=True)
        if tyre == "rigid":
            warm = [res.gains]
    return 0


def add_setpoint_weights(args) -> int:
    """Re-choose the set-point weights of the shipped files of ``args.rider``, per scheduled
    speed, keeping everything else (the spectrum, set by the feedback gains alone)."""
    opts = {"horizon": args.horizon, "settle": tuple(args.settle) if args.settle else None,
            "overshoot": args.overshoot}
    for tyre in args.tyres:
        veh = build_vehicle("seed-motorcycle", rider=args.rider, tyre=tyre)
        rd = ReducedDynamics(veh)
        path = default_gains_path(veh)
        text = path.read_text(encoding="utf-8")
        doc = yaml.safe_load(text)
        gains = ControlGains.from_file(path)
        ops = doc["operating_points"]
        loops = tuple(ops.get("loops", LOOPS[args.rider]))
        turns_to = ops.get("turns_up_to_speed", math.inf)
        speeds = gains.schedule_speeds
        weights = [w for lp in loops if (w := LOOP_TABLE[lp].setpoint_weight_name)]
        per_speed, costs = [], []
        for V in speeds:
            at = point_rolls(ops["rolls_rad"], V, turns_to)
            g = setpoint_weights(rd, gains, V, loops, at, corner=max(at) or None, **opts)
            per_speed.append(g)
            costs.append(step_cost(rd, g, V, loops, at, **opts))
            print(f"{args.rider}/{tyre} {V:g} m/s: "
                  + ", ".join(f"{w} {getattr(g, w):.3f}" for w in weights)
                  + f"; step cost {costs[-1]:.4g}", file=sys.stderr, flush=True)
        scheduled = tuple(dict(gains.schedule[1]))
        names = scheduled + tuple(w for w in weights if w not in scheduled)
        new = ControlGains.scheduled_from(speeds, per_speed, names=names, source=gains.source,
                                          model=gains.model, rider=gains.rider,
                                          tyre=gains.tyre)
        notes = {k: v for k, v in doc.items()
                 if k not in ("source", "tuned_for", "units", "gains", "schedule")}
        notes["spectrum"]["cost"] = [float(f"{c:.6g}") for c in costs]
        head = [ln for ln in text.splitlines() if ln.startswith("# ")
                and "--setpoint-weights-only" not in ln]
        head.append(f"# set-point weights: python analysis/tune_shipped.py {args.rider} {tyre} "
                    f"--setpoint-weights-only --horizon {args.horizon:g}"
                    + (f" --settle {args.settle[0]:g} {args.settle[1]:g}" if args.settle else "")
                    + (f" --overshoot {args.overshoot:g}" if args.overshoot else "")
                    + " (spectrum unchanged; cost: the step cost with them)")
        out = Path(args.out) / path.name if args.out else path
        write(out, "\n".join(head) + "\n" + new.to_yaml(notes))
        print(f"{args.rider}/{tyre}: wrote {out}", file=sys.stderr, flush=True)
    return 0
def retune(args, rd, path: Path, loops: tuple[str, ...], speeds: np.ndarray) -> None:
    """Re-tune ``loops`` of the shipped file ``path`` about its own operating points, its
    other gains kept, and write it back with the new spectrum."""
    old = ControlGains.from_file(path)
    text = path.read_text(encoding="utf-8")
    doc = yaml.safe_load(text)
    kept = "# the other loops' gains kept from: "
    made = next((line for line in text.splitlines() if line.startswith(kept)),
                kept + text.splitlines()[0].lstrip("# "))  # the first re-tune: its maker
    points = doc.get("operating_points", {})
    t0 = time.perf_counter()
    res = tune_schedule(rd, speeds, loops=loops, seed=args.seed, maxiter=args.maxiter,
                        popsize=args.popsize, rolls=tuple(points.get("rolls_rad", (0.0,))),
                        base=old, warm=[old], margin=args.margin, horizon=args.horizon,
                        turn_up_to=points.get("turns_up_to_speed", math.inf),
                        progress=lambda s: print(f"{path.name}: {s}", file=sys.stderr,
                                                 flush=True))
    command = (f"python analysis/tune_shipped.py {args.rider} {rd.vehicle.tyre} --loops "
               f"{','.join(loops)} --speeds {args.speeds} --maxiter {args.maxiter} --popsize "
               f"{args.popsize} --margin {args.margin:g} --horizon {args.horizon:g} "
               f"--seed {args.seed}")
    notes = res.notes()
    if "note" in doc:
        notes = {"note": doc["note"], **notes}
    out = Path(args.out) / path.name if args.out else path
    write(out, header(rd.vehicle, res, command) + made + "\n" + res.gains.to_yaml(notes))
    print(f"{path.name}: wrote {out} ({time.perf_counter() - t0:.0f} s), worst "
          f"{res.max_real_part.max():.4g} 1/s", file=sys.stderr, flush=True)


if __name__ == "__main__":
    raise SystemExit(main())
