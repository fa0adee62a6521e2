"""``motorider simulate``, ``motorider tune`` and ``motorider reproduce-seed``: time runs of
the manoeuvres, the PID gain search and the seed paper's analyses.

Registered by :mod:`motorider_pin.cli.main` (:func:`register_cli`). The simulation (SciPy's
integrators, the rider's muscles and controllers), the gain search (SciPy's optimisers and
quasi-Monte Carlo), the EMG reader (SciPy's signal processing), the plots and the paper's
study are imported only by the command that uses them: building the parser loads none.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from motorider_pin.cli.args import (
    DEFAULT_TUNE_LOOPS,
    MAX_DURATION,
    MAX_TUNE_GENERATIONS,
    MAX_TUNE_SPEEDS,
    NPZ,
    TUNE_LOOPS,
    YAML,
    LazyChoices,
    Output,
    build_from_args,
    check_output_folder,
    check_outputs,
    model_arguments,
    model_inputs,
    plot_output,
    road_argument,
    road_from_args,
    tyre_speeds,
)
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.errors import UsageError
from motorider_pin.formats import parse_sets, parse_speeds, plain
from motorider_pin.io import atomic_write
from motorider_pin.params import available_sets

if TYPE_CHECKING:
    from motorider_pin.control.gains import ControlGains

__all__ = ["register_cli"]

#: Options of ``simulate`` and the manoeuvres that take them.
_MANEUVER_OPTIONS = {"target_roll": ("corner", "lane_change", "brake"), "decel": ("brake",),
                     "accel": ("accelerate",)}


def _maneuver_names() -> tuple[str, ...]:
    from motorider_pin.simulation.maneuvers import MANEUVERS

    return tuple(MANEUVERS)


def _maneuver(args: argparse.Namespace):
    """The manoeuvre of ``simulate``'s options (usage errors for options it does not take
    and bad values)."""
    from motorider_pin.simulation.maneuvers import MANEUVERS

    for opt, takers in _MANEUVER_OPTIONS.items():
        value = getattr(args, opt)
        flag = "--" + opt.replace("_", "-")
        if value is not None and args.maneuver not in takers:
            raise UsageError(f"{flag}: only for {', '.join(takers)}, not {args.maneuver}")
        if value is not None and opt != "target_roll" and not (math.isfinite(value)
                                                                and value > 0):
            raise UsageError(f"{flag} {value}: must be a finite number > 0 [m/s^2]")
    if args.target_roll is not None and not abs(args.target_roll) < 80:
        raise UsageError(f"--target-roll {args.target_roll}: must lie within +-80 deg")
    kwargs = {}
    if args.target_roll is not None:
        kwargs["target"] = math.radians(args.target_roll)
    if args.decel is not None:
        kwargs["decel"] = args.decel
    if args.accel is not None:
        kwargs["accel"] = args.accel
    return MANEUVERS[args.maneuver](**kwargs)


def _check_run_options(args: argparse.Namespace) -> None:
    """``simulate``'s numbers, ``--set``, ``--jit`` and outputs, checked before any work."""
    if not args.duration > 0 or not math.isfinite(args.duration):
        raise UsageError(f"--duration {args.duration}: must be a positive number of seconds")
    if args.duration > MAX_DURATION:
        raise UsageError(
            f"--duration {plain(args.duration)}: at most {plain(MAX_DURATION)} s "
            f"({round(MAX_DURATION / 0.01) + 1} output samples at the 10 ms step)"
        )
    if not math.isfinite(args.speed):
        raise UsageError(f"--speed {args.speed}: must be finite")
    parse_sets(args.set)
    if args.jit == "on":
        from motorider_pin.simulation.closed_loop import compiler_available

        if not compiler_available():
            raise UsageError(f"--jit on: no C compiler ('{os.environ.get('CC') or 'gcc'}', "
                             "from $CC or gcc) on the path; use --jit auto or off")
    check_outputs(
        Output("--out", args.out, NPZ, "a run file (NPZ)"),
        plot_output("--plot", args.plot),
        inputs=[*model_inputs(args), args.gains, args.emg],
    )


def _read_gains(flag: str, path: str) -> ControlGains:
    """A gains file (``--gains``, ``--warm``); a bad one is a one-line usage error."""
    from motorider_pin.control.gains import ControlGains

    try:
        return ControlGains.from_file(path)
    except (OSError, ValueError, yaml.YAMLError) as exc:
        raise UsageError(f"{flag} {path}: {exc}".splitlines()[0]) from None


def _read_emg(args: argparse.Namespace):
    """``--emg`` with ``--emg-mvc`` and ``--emg-normalise``: the recorded EMG (None without
    it), with the warning lines to print once the run has accepted it (a normalisation by
    the recording's own maxima)."""
    if not args.emg:
        if args.emg_mvc or args.emg_normalise != "mvc":
            flag = "--emg-mvc" if args.emg_mvc else "--emg-normalise"
            raise UsageError(f"{flag}: applies to a recorded EMG; give --emg EMG.csv")
        return None, []
    import warnings

    from motorider_pin.rider.emg import read_emg_csv

    mvc = parse_sets(args.emg_mvc, "--emg-mvc")
    try:
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            emg = read_emg_csv(args.emg, mvc=mvc, normalise=args.emg_normalise.replace("-", "_"))
    except (OSError, ValueError) as exc:
        raise UsageError(f"--emg: {exc}".splitlines()[0]) from None
    # Said once the recording is known to fit the model (an unfit one is the only line).
    return emg, [f"warning: --emg: {w.message}".splitlines()[0] for w in seen]


def _run_gains(args: argparse.Namespace, vehicle, maneuver,
               gains: ControlGains) -> ControlGains:
    """The gains of the run: ``gains`` (``--gains``), else the shipped ones of a controlled
    manoeuvre, checked against the vehicle (usage errors)."""
    from motorider_pin.control.gains import ControlGains, default_gains_path

    if not args.gains and maneuver.controlled:
        path = default_gains_path(vehicle)
        if not path.is_file():
            raise UsageError(
                f"--gains: no shipped gains for {path.stem}; make some with "
                f"'motorider tune {args.model} ... --out gains.yaml'"
            )
        gains = ControlGains.from_file(path)
    if maneuver.controlled:
        try:
            gains.check_vehicle(vehicle)
        except ValueError as exc:
            where = args.gains or default_gains_path(vehicle)
            raise UsageError(f"--gains {where}: {exc}") from None
    return gains


def _cmd_simulate(args: argparse.Namespace) -> int:
    from motorider_pin.control.gains import ControlGains
    from motorider_pin.simulation.reference import simulate

    _check_run_options(args)
    maneuver = _maneuver(args)
    try:
        maneuver.check_speed(args.speed)
    except ValueError as exc:
        raise UsageError(f"--speed: {exc}") from None
    gains = _read_gains("--gains", args.gains) if args.gains else ControlGains()
    emg, emg_warnings = _read_emg(args)
    vehicle = build_from_args(args, road_from_args(args))
    tyre_speeds(vehicle, "--speed", args.speed, args.speed)
    if maneuver.seat_force is not None and vehicle.vp.rider is None:
        raise UsageError(f"--maneuver {maneuver.name}: model '{vehicle.name}' has no rider "
                         "(the force acts between the rider's pelvis and the seat)")
    gains = _run_gains(args, vehicle, maneuver, gains)
    rd = ReducedDynamics(vehicle)
    # A gain schedule: the gains of the set speed (the speed controller holds it).
    _, note = maneuver.stop(args.speed, args.duration)
    from motorider_pin.rider.emg import EMGCoverageError

    try:
        run = simulate(
            rd, maneuver, args.speed, args.duration, gains=gains.at(args.speed),
            neural=not args.ideal_torque, emg=emg, jit=args.jit,
        )
    except EMGCoverageError as exc:  # found before the run starts
        raise UsageError(f"--emg: {exc}") from None
    for line in emg_warnings:
        print(line, file=sys.stderr)
    run.save(args.out)
    written = [args.out]
    if args.plot:
        from motorider_pin.viz.plots import plot_run

        plot_run(
            run,
            args.plot,
            title=f"{vehicle.name} ({vehicle.fidelity} rider, "
            f"{vehicle.tyre} tyres): {maneuver.name} at {args.speed:g} m/s",
        )
        written.append(args.plot)
    i = vehicle.index("roll")
    print(
        f"{run.status}: {len(run.t)} samples to t = {run.t[-1]:.3f} s; max |roll| "
        f"{math.degrees(abs(run.q[:, i]).max()):.1f} deg; max |steer| "
        f"{math.degrees(abs(run.q[:, vehicle.index('steer')]).max()):.2f} deg; "
        f"max constraint residual {run.constraint_residual.max():.1e}; wrote {', '.join(written)}"
    )
    if note and run.completed:
        print(f"note: {note}")
    if not run.completed:  # capsize, contact loss, divergence, integrator failure
        print(f"error: {run.status}; the run up to then is in {args.out}", file=sys.stderr)
        return 1
    return 0


def _tune_loops(text: str | None) -> tuple[str, ...] | None:
    """``--loops``: the named loops, or ``None`` for the default."""
    if text is None:
        return None
    loops = tuple(dict.fromkeys(x.strip() for x in text.split(",") if x.strip()))
    bad = [x for x in loops if x not in TUNE_LOOPS]
    if bad or not loops:
        raise UsageError(f"--loops {text}: loops are {', '.join(TUNE_LOOPS)}")
    return loops




def _tune_schedule(args, rd, vehicle, loops, rolls) -> int:
    """``tune --schedule``: one search per scheduled speed; a gain schedule with its
    closed-loop spectrum."""
    from motorider_pin.studies.tune import tune_schedule

    speeds = parse_speeds(args.schedule, max_n=MAX_TUNE_SPEEDS)
    if speeds.min() <= 0 or np.any(np.diff(speeds) <= 0):
        raise UsageError(f"--schedule {args.schedule}: speeds must be > 0 m/s and increase")
    warm = [_read_gains("--warm", args.warm)] if args.warm else []
    res = tune_schedule(rd, speeds, loops=loops, seed=args.seed, maxiter=args.maxiter,
                        popsize=args.popsize, rolls=rolls,
                        base=warm[0] if warm else None, warm=warm,
                        progress=lambda line: print(line, file=sys.stderr, flush=True))
    worst = res.max_real_part
    text = (
        f"# motorider tune {vehicle.name} --rider {vehicle.fidelity} --tyre {vehicle.tyre} "
        f"--schedule {args.schedule} --loops {','.join(loops)} --seed {args.seed} "
        f"--maxiter {args.maxiter} --popsize {args.popsize}"
        + (f" --roll {args.roll:g}" if args.roll else "") + "\n"
        f"# closed loop stable at every scheduled speed and midpoint: {res.stable}; worst "
        "real part "
        f"{worst.max():.4g} 1/s\n" + res.gains.to_yaml(res.notes())
    ).encode("utf-8")
    atomic_write(args.out, lambda fh: fh.write(text))
    per_speed = ", ".join(f"{V:g} m/s: {w:.3f}" for V, w in zip(res.speeds, worst, strict=True))
    print(f"tuned {', '.join(loops)} per scheduled speed ({res.evaluations} evaluations); "
          f"closed-loop max real part [1/s]: {per_speed}; wrote {args.out}")
    if not res.stable:
        points = [(w, f"{V:g} m/s") for V, w in zip(res.speeds, worst, strict=True)]
        if res.midpoint_max_real_part is not None:
            points += [(w, f"{0.5 * (a + b):g} m/s (interpolated gains)") for (a, b), w in
                       zip(itertools.pairwise(res.speeds), res.midpoint_max_real_part,
                           strict=True)]
        w, where = max(points)
        print(f"error: the tuned gains leave the closed loop unstable (max real part "
              f"{w:.3g} 1/s at {where}); {args.out} holds them; try more --maxiter or "
              "another --seed", file=sys.stderr)
        return 1
    return 0


def _check_tune_options(args: argparse.Namespace) -> tuple[np.ndarray, tuple[str, ...] | None]:
    """``tune``'s speeds [m/s], numbers, loops, ``--set`` and output, checked before any
    work: the speeds and the requested loops (None: the default)."""
    speeds = parse_speeds(args.speeds, max_n=MAX_TUNE_SPEEDS)
    if speeds.min() <= 0:
        raise UsageError(f"--speeds {args.speeds}: tune speeds must be > 0 m/s")
    if np.any(np.diff(speeds) <= 0):
        raise UsageError(f"--speeds {args.speeds}: speeds must increase (START < STOP)")
    if not 0 <= args.seed < 2**32:
        raise UsageError(f"--seed {args.seed}: must be an integer in [0, 2^32)")
    if not 1 <= args.maxiter <= MAX_TUNE_GENERATIONS:
        raise UsageError(f"--maxiter {args.maxiter}: must be in [1, {MAX_TUNE_GENERATIONS}]")
    if not 1 <= args.popsize <= 100:
        raise UsageError(f"--popsize {args.popsize}: must be in [1, 100]")
    if not (math.isfinite(args.roll) and abs(args.roll) < 80):
        raise UsageError(f"--roll {args.roll}: a roll angle in degrees, |roll| < 80")
    requested = _tune_loops(args.loops)
    parse_sets(args.set)
    check_outputs(Output("--out", args.out, YAML, "a gains file (YAML)"), inputs=model_inputs(args))
    return speeds, requested


def _model_loops(args, vehicle, rd, requested: tuple[str, ...] | None) -> tuple[str, ...]:
    """The loops to tune: those requested (each must act on a coordinate of the model: a
    usage error if not), else the default loops the model has."""
    from motorider_pin.studies.tune import LOOP_BOUNDS

    coords = set(rd.coordinates)

    def present(loop: str) -> bool:
        return any(c in coords for c in LOOP_BOUNDS[loop][0])

    if requested is None:
        return tuple(x for x in DEFAULT_TUNE_LOOPS if present(x))
    missing = [x for x in requested if not present(x)]
    if missing:
        need = " or ".join(LOOP_BOUNDS[missing[0]][0])
        rider = (
            "its rider in the rear frame"
            if vehicle.fidelity == "none"
            else f"the {vehicle.fidelity} rider"
        )
        raise UsageError(
            f"--loops {args.loops}: loop '{missing[0]}' needs the coordinate {need}, which "
            f"model '{vehicle.name}' with {rider} does not have"
        )
    return requested


def _cmd_tune(args: argparse.Namespace) -> int:
    from motorider_pin.studies.tune import tune

    speeds, requested = _check_tune_options(args)
    vehicle = build_from_args(args)
    rd = ReducedDynamics(vehicle)
    loops = _model_loops(args, vehicle, rd, requested)
    rolls = (0.0,) if not args.roll else (0.0, math.radians(args.roll))
    if args.schedule is not None:
        return _tune_schedule(args, rd, vehicle, loops, rolls)
    extra = {"rolls": rolls} if args.roll else {}
    res = tune(rd, speeds, loops=loops, seed=args.seed, maxiter=args.maxiter, **extra)
    worst = [float(e.real.max()) for e in res.eigenvalues]
    text = (
        f"# motorider tune {vehicle.name} --rider {vehicle.fidelity} --tyre {vehicle.tyre} "
        f"--speeds {args.speeds} --loops {','.join(loops)} --seed {args.seed}\n"
        f"# cost {res.cost:.6g}; closed loop stable at every speed: {res.stable}; "
        f"worst real part {max(worst):.4g} 1/s\n" + res.gains.to_yaml()
    ).encode("utf-8")
    atomic_write(args.out, lambda fh: fh.write(text))
    per_speed = ", ".join(f"{V:g} m/s: {w:.3f}" for V, w in zip(res.speeds, worst, strict=True))
    print(
        f"tuned {', '.join(loops)} ({res.evaluations} evaluations), cost {res.cost:.4g}; "
        f"closed-loop max real part [1/s]: {per_speed}; wrote {args.out}"
    )
    if not res.stable:
        k = int(np.argmax(worst))
        print(
            f"error: the tuned gains leave the closed loop unstable (max real part "
            f"{worst[k]:.3g} 1/s at {res.speeds[k]:g} m/s); {args.out} holds them, marked "
            "unstable; try more --maxiter or another --seed",
            file=sys.stderr,
        )
        return 1
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from motorider_pin.studies.reproduce import reproduce_seed

    out = check_output_folder("--out", args.out)
    index = reproduce_seed(out, quick=args.quick, progress=lambda msg: print(msg, file=sys.stderr))
    print(f"wrote {index}")
    return 0


def _simulate_arguments(subparsers: Any, sets: str) -> None:
    sim = subparsers.add_parser(
        "simulate",
        help="nonlinear time simulation of a manoeuvre",
        description="Simulate a manoeuvre (the rider's PID loops acting "
        "through the neural command) and write the run as NPZ.",
    )
    model_arguments(sim, sets)
    sim.add_argument(
        "--maneuver",
        required=True,
        choices=LazyChoices(_maneuver_names),
        metavar="NAME",
        help="what the rider does: %(choices)s",
    )
    sim.add_argument("--speed", type=float, default=20.0, help="forward speed [m/s]")
    sim.add_argument(
        "--duration",
        type=float,
        default=6.0,
        help=f"duration [s], at most {MAX_DURATION:g} (output every 10 ms)",
    )
    sim.add_argument("--target-roll", type=float,
                     help="roll target of corner, lane_change and brake (in a turn) [deg]")
    sim.add_argument("--decel", type=float, metavar="A",
                     help="brake: deceleration [m/s^2], > 0 (default 5), reached 0.5 s after "
                     "braking starts at t = 1 s; the run ends at half the set speed")
    sim.add_argument("--accel", type=float, metavar="A",
                     help="accelerate: acceleration [m/s^2], > 0 (default 2), from t = 1 s")
    sim.add_argument("--gains", help="gains file (motorider tune); default: the shipped one")
    sim.add_argument(
        "--emg",
        metavar="EMG.csv",
        help="recorded EMG (time + one column per muscle) driving the groups it covers "
        "open-loop; each group recorded whole, each channel with its MVC (--emg-mvc)",
    )
    sim.add_argument(
        "--emg-mvc",
        action="append",
        default=[],
        metavar="MUSCLE=VALUE",
        help="a channel's envelope at maximum voluntary contraction, in the file's EMG units "
        "(repeatable; every channel needs one unless --emg-normalise recording-max)",
    )
    sim.add_argument(
        "--emg-normalise",
        choices=("mvc", "recording-max"),
        default="mvc",
        help="mvc (default): divide each channel by its --emg-mvc value; recording-max: "
        "channels without one by their own maximum in the recording (a resting channel "
        "then reaches 1; said in a warning)",
    )
    sim.add_argument(
        "--ideal-torque",
        action="store_true",
        help="rider torques as ideal torques at each loop's coordinate (the steer joint for "
        "steering) instead of muscles acting through the body",
    )
    sim.add_argument(
        "--jit",
        choices=("auto", "on", "off"),
        default="auto",
        help="compiled C for the closed loop (gcc or $CC): auto (default) when a compiler is "
        "present and the library is cached or the run pays for compiling it; on: always "
        "(exit 2 without a compiler); off: CasADi's virtual machine",
    )
    road_argument(sim)
    sim.add_argument("--out", required=True, metavar="RUN.npz", help="run file to write (*.npz)")
    sim.add_argument("--plot", metavar="RUN.png", help="also plot the run (*.png, .svg, ...)")
    sim.set_defaults(run=_cmd_simulate)


def _tune_arguments(subparsers: Any, sets: str) -> None:
    tun = subparsers.add_parser(
        "tune",
        help="heuristic PID gain search (differential evolution)",
        description="Search the rider's PID gains for tracking and effort, "
        "constrained to closed-loop stability over a speed range.",
    )
    model_arguments(tun, sets)
    tun.add_argument(
        "--speeds",
        default="10:40:4",
        help=f"START:STOP:N in m/s: increasing, > 0, N <= {MAX_TUNE_SPEEDS} (default 10:40:4)",
    )
    tun.add_argument(
        "--loops",
        default=None,
        help="comma list of steer, lean, lateral, leg; each must exist on the model "
        "(default: steer, and lean where the rider has a lean joint)",
    )
    tun.add_argument(
        "--schedule",
        default=None,
        metavar="START:STOP:N",
        help="gain scheduling: tune one set of gains per speed [m/s] (independent searches) "
        "and write them as a schedule interpolated linearly in speed, with the closed-loop "
        "spectrum per speed (replaces --speeds)",
    )
    tun.add_argument("--roll", type=float, default=0.0, metavar="DEG",
                     help="also tune about the steady turn at this roll [deg] (default: "
                     "straight running only)")
    tun.add_argument("--popsize", type=int, default=10,
                     help="population per tuned gain of each --schedule search (default 10)")
    tun.add_argument("--warm", default=None, metavar="GAINS.yaml",
                     help="warm start (and gains of the loops not tuned) from a gains file, "
                     "e.g. the rigid-tyre schedule when tuning for tyres")
    tun.add_argument("--seed", type=int, default=0, help="random seed in [0, 2^32) (reproducible)")
    tun.add_argument(
        "--maxiter",
        type=int,
        default=30,
        help=f"generations, 1 to {MAX_TUNE_GENERATIONS} (default 30)",
    )
    tun.add_argument(
        "--out",
        required=True,
        metavar="GAINS.yaml",
        help="gains file to write (*.yaml); written even when the result is unstable (exit 1)",
    )
    tun.set_defaults(run=_cmd_tune)


def register_cli(subparsers: Any) -> None:
    """Add ``simulate``, ``tune`` and ``reproduce-seed`` to ``motorider``'s subparsers."""
    sets = ", ".join(available_sets())
    _simulate_arguments(subparsers, sets)
    _tune_arguments(subparsers, sets)
    rep = subparsers.add_parser(
        "reproduce-seed",
        help="regenerate the seed paper's analyses",
        description="Eigen-sweeps of each rider fidelity, the manoeuvres "
        "(Fig. 8-10 analogues) and the comparison table, into a folder "
        "with an index.html.",
    )
    rep.add_argument("--out", required=True, metavar="DIR")
    rep.add_argument("--quick", action="store_true", help="fewer speeds, shorter runs")
    rep.set_defaults(run=_cmd_reproduce)
