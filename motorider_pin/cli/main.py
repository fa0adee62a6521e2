"""The ``motorider`` command.

Exit status: 0 on success; 2 on bad input (one line on stderr naming the problem, no
traceback, no output file written; every input and output is checked before any work, see
:mod:`motorider_pin.cli.args`); 1 on a run that fails (one line saying what was kept), an
environment failure (one line with the path) or an internal failure (one line, plus the
traceback with ``MOTORIDER_DEBUG=1``). Every command prints what it wrote.
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np
import pinocchio as pin
import yaml

import motorider_pin.cli.viz as _viz_cli
import motorider_pin.tyres.magic_formula as _mf
from motorider_pin import __version__
from motorider_pin import sweep as _sweep
from motorider_pin.cli.args import (
    JSON,
    NPZ,
    YAML,
    Output,
    build_from_args,
    check_output_folder,
    check_outputs,
    model_arguments,
    model_inputs,
    road_argument,
    road_from_args,
)
from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.errors import ModelError, UsageError
from motorider_pin.formats import MAX_SPEEDS, parse_sets, parse_speeds, plain
from motorider_pin.io import atomic_write, write_json
from motorider_pin.params.parse import available_sets
from motorider_pin.params.schema import ParameterError
from motorider_pin.rider.emg import read_emg_csv
from motorider_pin.simulation.closed_loop import compiler_available
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.stability.quasi_steady import quasi_steady
from motorider_pin.studies.tune import LOOP_BOUNDS, tune, tune_schedule
from motorider_pin.tyres.laws import check_tyre_speeds

__all__ = ["UsageError", "main"]

#: The subcommands defined outside this module, registered statically: each module has a
#: ``register_cli(subparsers)`` and imports nothing of this one.
_REGISTER = (_viz_cli.register_cli, _sweep.register_cli, _mf.register_cli)
#: Kept for code that patched it when commands were imported by name; no longer read.
_COMMAND_MODULES: tuple[str, ...] = ()

#: ``simulate``: the longest run [s]; at the 10 ms output step that is 60,001 samples.
MAX_DURATION = 600.0
#: ``eigen --decel``: the largest ``|deceleration|`` [m/s^2] (beyond 2 g no tyre holds).
MAX_DECEL = 20.0
#: ``tune``: most speeds in ``--speeds`` (each costs a linearisation per evaluation) and
#: most generations.
MAX_TUNE_SPEEDS = 50
MAX_TUNE_GENERATIONS = 1000
#: ``tune``: loops, and the ones tuned when ``--loops`` is not given (those the model has).
TUNE_LOOPS = ("steer", "lean", "lateral", "leg")
DEFAULT_TUNE_LOOPS = ("steer", "lean")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, not usage + message
        raise UsageError(f"{self.prog}: {message}")


def _plot(flag: str, path: str | None) -> Output:
    return Output(flag, path, None, "a plot")


def _complex_pairs(row: np.ndarray) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in row]


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _tyre_speeds(vehicle, option: str, text: Any, speeds: Any) -> None:
    """A usage error for speeds the vehicle's tyre model cannot run at."""
    try:
        check_tyre_speeds(vehicle.tyre, speeds)
    except ValueError as exc:
        raise UsageError(f"{option} {text}: {exc}") from None


def _cmd_eigen(args: argparse.Namespace) -> int:
    speeds = parse_speeds(args.speeds)
    parse_sets(args.set)
    check_outputs(
        Output("--json", args.json, JSON, "JSON"),
        _plot("--plot", args.plot),
        inputs=model_inputs(args),
    )
    if speeds.min() < 0.0:
        raise UsageError(
            f"--speeds {args.speeds}: negative speeds (running backwards) are not modelled"
        )
    if args.decel is not None and not (math.isfinite(args.decel) and abs(args.decel) < MAX_DECEL):
        raise UsageError(f"--decel {args.decel}: a deceleration in m/s^2, finite, |A| < "
                         f"{MAX_DECEL:g} (negative: accelerating)")
    road = road_from_args(args)
    if road is not None and road.has_surface:
        raise UsageError(
            f"--road {args.road}: eigen linearises straight running on the road's plane (slope,"
            " bank); a profile is not an equilibrium: drop 'profile' and 'random', or simulate"
        )
    vehicle = build_from_args(args, road)
    _tyre_speeds(vehicle, "--speeds", args.speeds, speeds)
    if args.decel is None:
        rd = ReducedDynamics(vehicle)
    else:  # the quasi-steady braking (accelerating) state, with its load transfer
        rd = quasi_steady(vehicle, args.decel, ControlGains().speed_brake_front_share)
        lifted = [wc.name for wc, n in zip(vehicle.contacts, rd.normal_loads, strict=True)
                  if not n > 0]
        if lifted:
            raise UsageError(f"--decel {args.decel}: the {lifted[0]} wheel lifts off "
                             "(quasi-steady normal load <= 0)")
    sweep = eigen_sweep(rd, speeds)
    # Straight running does not depend on speed but on a banked road with tyres (side slip).
    banked = vehicle.road is not None and vehicle.road.bank != 0.0
    eq_speed = float(speeds[0]) if banked else 0.0
    result: dict[str, Any] = {
        "model": vehicle.name,
        "rider": vehicle.fidelity,
        "tyre": vehicle.tyre,
        "tyre_load": vehicle.tyre_load,
        "tyre_slip": vehicle.tyre_slip,
        "source": vehicle.parameters.source,
        "units": {
            "speeds": "m/s",
            "eigenvalues": "1/s as [real, imaginary]",
            "frequencies_hz": "Hz",
            "damping_ratios": "1",
            "critical_speeds": "m/s",
            "stability_crossings": "m/s",
            "mode_shares": "1 (energy fraction)",
            "deceleration": "m/s^2 (held, quasi-steady; negative: accelerating)",
            "normal_loads": "N",
        },
        "speeds": speeds.tolist(),
        "states": list(sweep.states),
        "inputs": list(vehicle.inputs),
        "eigenvalues": [_complex_pairs(row) for row in sweep.eigenvalues],
        "modes": [list(sweep.labels) for _ in speeds],
        "frequencies_hz": sweep.frequencies_hz.tolist(),
        "damping_ratios": [[_finite_or_none(z) for z in row] for row in sweep.damping_ratios],
        "mode_shares": [
            [{g: round(x, 4) for g, x in m.items()} for m in sweep.mode_shares(k)]
            for k in range(len(speeds))
        ],
        "critical_speeds": sweep.critical_speeds,
        "stability_crossings": list(sweep.stability_crossings),
        "stable_speed_ranges": [list(r) for r in sweep.stable_speed_ranges],
        "equilibrium": dict(
            zip(rd.coordinates, rd.equilibrium(eq_speed)[: len(rd.coordinates)].tolist(),
                strict=True)
        ),
        "deceleration": args.decel or 0.0,
        "normal_loads": dict(zip((wc.name for wc in vehicle.contacts),
                                 rd.normal_loads.tolist(), strict=True)),
        "road": None if road is None else {
            "file": args.road, "source": road.source, "slope": road.slope, "bank": road.bank,
            "equilibrium_speed": eq_speed,
            "equilibrium_inputs": dict(zip(vehicle.inputs,
                                           rd.equilibrium_inputs(eq_speed).tolist(),
                                           strict=True)),
            "drive_torque": rd.drive_torque(eq_speed),
        },
        "parameter_convention": vehicle.parameters.convention,
        "options": dict(vehicle.parameters.options),
        "parameters": vehicle.parameters.as_dict(),
    }
    written = []
    if args.json:
        write_json(args.json, result)
        written.append(args.json)
    if args.plot:
        from motorider_pin.viz.plots import plot_eigen_sweep

        plot_eigen_sweep(
            sweep,
            args.plot,
            title=f"{vehicle.name} ({vehicle.fidelity} rider): eigenvalues against speed",
        )
        written.append(args.plot)
    if not args.json:
        crit = ", ".join(f"{k} {v:.6f} m/s" for k, v in sweep.critical_speeds.items()) or "none"
        stable = ", ".join(f"{a:.4f}-{b:.4f} m/s" for a, b in sweep.stable_speed_ranges) or "none"
        labels = ", ".join(dict.fromkeys(sweep.labels))
        rider = (
            "rider in the rear frame" if vehicle.fidelity == "none" else f"{vehicle.fidelity} rider"
        )
        if road is not None:
            steer = rd.equilibrium_inputs(eq_speed)[list(vehicle.inputs).index("steer_torque")]
            print(f"road {args.road}: {road.describe()}; straight run: drive torque"
                  f" {rd.drive_torque(eq_speed):.6g} N m, steer torque {steer:.6g} N m")
        print(
            f"{vehicle.name} ({rider}): {len(speeds)} speeds, "
            f"{len(sweep.states)} states; modes: {labels}; critical speeds: {crit}; "
            f"self-stable: {stable}"
        )
    if written:
        print(f"wrote {', '.join(written)} ({len(speeds)} speeds, {len(sweep.states)} states)")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    vehicle = build_from_args(args)
    m = vehicle.model
    print(
        f"model: {vehicle.name} ({vehicle.parameters.convention} parameters, "
        f"{vehicle.parameters.origin})"
    )
    if vehicle.parameters.source:
        print(f"source: {vehicle.parameters.source}")
    print(f"nq = {m.nq}, nv = {m.nv}")
    print("joints (coordinate, type, parent body):")
    for jid in range(1, m.njoints):
        parent = m.names[m.parents[jid]]
        print(f"  {m.names[jid]:<12} {m.joints[jid].shortname():<28} {parent}")
    print("bodies with mass (body, mass [kg], moved by joint):")
    bodies = {}  # first link frame of each joint: the link the joint moves
    for frame in m.frames:
        if frame.type == pin.FrameType.BODY:
            bodies.setdefault(frame.parentJoint, frame.name)
    for jid, name in bodies.items():
        if m.inertias[jid].mass > 0:
            print(f"  {name:<12} {m.inertias[jid].mass:<10.6g} {m.names[jid]}")
    print("constraints:")
    rolling = (
        "rolling without slip"
        if vehicle.tyre == "rigid"
        else f"longitudinal rolling; lateral {vehicle.tyre} tyre force with relaxation"
        if vehicle.tyre_slip == "lateral"
        else f"longitudinal and lateral {vehicle.tyre} tyre forces (combined slip) with "
        "relaxation"
    )
    for wc in vehicle.contacts:
        print(
            f"  {wc.name} wheel on flat ground: contact height (holonomic) + {rolling}; "
            f"r = {wc.radius:g} m, crown = {wc.crown_radius:g} m"
        )
    _print_compliance(vehicle)
    for cl in vehicle.closures:
        print(
            f"  {cl.name}: {cl.kind} loop closure {cl.joint_a} body to {cl.joint_b} body "
            f"({cl.rows} rows), solved for {', '.join(cl.dependent)}"
        )
    loads = f" ({vehicle.tyre_load} normal loads)" if vehicle.tyre != "rigid" else ""
    print(f"rider: {vehicle.fidelity}; tyres: {vehicle.tyre}{loads}")
    print(f"dependent coordinates: {', '.join(vehicle.dependent_coordinates)}")
    print(f"independent speeds: {', '.join(vehicle.independent_speeds)}")
    print(f"inputs: {', '.join(f'{k} (on {v})' for k, v in vehicle.inputs.items())}")
    print(f"total mass: {vehicle.total_mass():.6g} kg")
    return 0


def _print_compliance(vehicle) -> None:
    """The compliance joints, tyre springs and aerodynamics of ``info`` (nothing without)."""
    vp, K, C = vehicle.vp, vehicle.passive_stiffness, vehicle.passive_damping
    what = {
        "frame_twist": "frame twist, rear frame to steering head (revolute)",
        "fork_bending": "fork lateral bending below the steer head (revolute)",
        "rear_tyre": "rear tyre spring, radial (prismatic; the contact acts on its tread)",
        "front_tyre": "front tyre spring, radial (prismatic; the contact acts on its tread)",
    }
    rows = [c for c in what if c in vehicle.q_names]
    if rows:
        print("compliance joints and tyre springs (coordinate, stiffness, damping):")
    for c in rows:
        i = vehicle.index(c)
        unit = ("N/m", "N s/m") if c.endswith("_tyre") else ("N m/rad", "N m s/rad")
        print(f"  {c:<12} {what[c]}: K = {K[i, i]:g} {unit[0]}, C = {C[i, i]:g} {unit[1]}")
    if vp.aero:
        a = vp.aero
        print(
            f"aerodynamics on the rear frame at ({a['centre_of_pressure_x']:g}, "
            f"{a['centre_of_pressure_z']:g}) m: rho = {a['air_density']:g} kg/m^3, "
            f"C_D A = {a['drag_area']:g} m^2, C_L A = {a['lift_area']:g} m^2, "
            f"C_M A l = {a['pitch_moment_volume']:g} m^3"
        )


#: Options of ``simulate`` and the manoeuvres that take them.
_MANEUVER_OPTIONS = {"target_roll": ("corner", "lane_change", "brake"), "decel": ("brake",),
                     "accel": ("accelerate",)}


def _maneuver(args: argparse.Namespace):
    """The manoeuvre of ``simulate``'s options (usage errors for options it does not take
    and bad values)."""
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


def _cmd_simulate(args: argparse.Namespace) -> int:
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
    if args.jit == "on" and not compiler_available():
        raise UsageError(f"--jit on: no C compiler ('{os.environ.get('CC') or 'gcc'}', from "
                         "$CC or gcc) on the path; use --jit auto or off")
    check_outputs(
        Output("--out", args.out, NPZ, "a run file (NPZ)"),
        _plot("--plot", args.plot),
        inputs=[*model_inputs(args), args.gains, args.emg],
    )
    maneuver = _maneuver(args)
    try:
        maneuver.check_speed(args.speed)
    except ValueError as exc:
        raise UsageError(f"--speed: {exc}") from None
    gains = ControlGains()
    if args.gains:
        try:
            gains = ControlGains.from_file(args.gains)
        except (OSError, ValueError, yaml.YAMLError) as exc:
            raise UsageError(f"--gains {args.gains}: {exc}".splitlines()[0]) from None
    emg = None
    if args.emg:
        try:
            emg = read_emg_csv(args.emg)
        except (OSError, ValueError) as exc:
            raise UsageError(f"--emg: {exc}".splitlines()[0]) from None
    vehicle = build_from_args(args, road_from_args(args))
    _tyre_speeds(vehicle, "--speed", args.speed, args.speed)
    if maneuver.seat_force is not None and vehicle.vp.rider is None:
        raise UsageError(f"--maneuver {maneuver.name}: model '{vehicle.name}' has no rider "
                         "(the force acts between the rider's pelvis and the seat)")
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
    rd = ReducedDynamics(vehicle)
    # A gain schedule: the gains of the set speed (the speed controller holds it).
    _, note = maneuver.stop(args.speed, args.duration)
    run = simulate(
        rd, maneuver, args.speed, args.duration, gains=gains.at(args.speed),
        neural=not args.ideal_torque, emg=emg, jit=args.jit,
    )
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
    speeds = parse_speeds(args.schedule, max_n=MAX_TUNE_SPEEDS)
    if speeds.min() <= 0 or np.any(np.diff(speeds) <= 0):
        raise UsageError(f"--schedule {args.schedule}: speeds must be > 0 m/s and increase")
    warm = []
    if args.warm:
        try:
            warm = [ControlGains.from_file(args.warm)]
        except (OSError, ValueError, yaml.YAMLError) as exc:
            raise UsageError(f"--warm {args.warm}: {exc}".splitlines()[0]) from None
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


def _cmd_tune(args: argparse.Namespace) -> int:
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
    vehicle = build_from_args(args)
    rd = ReducedDynamics(vehicle)
    coords = set(rd.coordinates)

    def present(loop: str) -> bool:
        return any(c in coords for c in LOOP_BOUNDS[loop][0])

    if requested is None:
        loops = tuple(x for x in DEFAULT_TUNE_LOOPS if present(x))
    else:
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
        loops = requested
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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``motorider``."""
    sets = ", ".join(available_sets())
    parser = _Parser(
        prog="motorider",
        description="Dynamics and stability of two-wheelers with a rider, built on Pinocchio.",
    )
    parser.add_argument("--version", action="version", version=f"motorider {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    eig = sub.add_parser(
        "eigen",
        help="eigenvalues of straight running against speed",
        description="Eigenvalues of straight upright running against forward "
        "speed, with tracked, labelled modes and critical speeds.",
    )
    model_arguments(eig, sets)
    eig.add_argument(
        "--speeds",
        default="0:10:101",
        help=f"START:STOP:N in m/s, N <= {MAX_SPEEDS} (default 0:10:101)",
    )
    eig.add_argument(
        "--decel",
        type=float,
        metavar="A",
        help="linearise quasi-steady braking at A m/s^2 held (negative: accelerating), with "
        "the load transfer; brake balance: front share "
        f"{ControlGains().speed_brake_front_share:g} of the braking force",
    )
    road_argument(eig)
    eig.add_argument("--json", metavar="OUT.json", help="write the results as JSON (*.json)")
    eig.add_argument("--plot", metavar="OUT.png", help="write a plot (*.png, .svg, .pdf, ...)")
    eig.set_defaults(run=_cmd_eigen)

    info = sub.add_parser(
        "info",
        help="bodies, joints, constraints, total mass",
        description="Describe a model: bodies, joints, nq/nv, constraints, mass.",
    )
    model_arguments(info, sets)
    info.set_defaults(run=_cmd_info)

    sim = sub.add_parser(
        "simulate",
        help="nonlinear time simulation of a manoeuvre",
        description="Simulate a manoeuvre (the rider's PID loops acting "
        "through the neural command) and write the run as NPZ.",
    )
    model_arguments(sim, sets)
    sim.add_argument(
        "--maneuver",
        required=True,
        choices=tuple(MANEUVERS),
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
        help="recorded EMG (time + one column per muscle) driving the groups it covers open-loop",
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

    tun = sub.add_parser(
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

    rep = sub.add_parser(
        "reproduce-seed",
        help="regenerate the seed paper's analyses",
        description="Eigen-sweeps of each rider fidelity, the manoeuvres "
        "(Fig. 8-10 analogues) and the comparison table, into a folder "
        "with an index.html.",
    )
    rep.add_argument("--out", required=True, metavar="DIR")
    rep.add_argument("--quick", action="store_true", help="fewer speeds, shorter runs")
    rep.set_defaults(run=_cmd_reproduce)
    for register in _REGISTER:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return int(args.run(args))
    except (UsageError, ParameterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except ModelError as exc:  # valid input, no solution (an equilibrium): one line, exit 1
        print(f"error: {exc}".splitlines()[0], file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except MemoryError:
        print("error: out of memory", file=sys.stderr)
        return 1
    except OSError as exc:  # the environment (disk full, permissions): one line with the path
        if os.environ.get("MOTORIDER_DEBUG"):
            traceback.print_exc()
        where = f": {exc.filename}" if exc.filename else ""
        print(f"error: {exc.strerror or exc}{where}".splitlines()[0], file=sys.stderr)
        return 1
    except Exception as exc:  # an internal failure: one line, traceback on request
        if os.environ.get("MOTORIDER_DEBUG"):
            traceback.print_exc()
        print(f"internal error: {type(exc).__name__}: {exc}".splitlines()[0], file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
