"""``motorider eigen`` and ``motorider info``: the eigen-sweep of straight running against
speed, and a model's description.

Registered by :mod:`motorider_pin.cli.main` (:func:`register_cli`). Matplotlib is imported
only for ``--plot``, the simulation's gains (for the brake balance) only for ``--decel`` and
its help.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np
import pinocchio as pin

from motorider_pin.cli.args import (
    JSON,
    MAX_DECEL,
    LazyText,
    Output,
    build_from_args,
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
from motorider_pin.formats import MAX_SPEEDS, parse_sets, parse_speeds
from motorider_pin.io import write_json
from motorider_pin.params import available_sets
from motorider_pin.stability.eigen_sweep import EigenSweep, eigen_sweep
from motorider_pin.stability.quasi_steady import quasi_steady

__all__ = ["register_cli"]

#: The units of the ``eigen --json`` fields.
_UNITS = {
    "speeds": "m/s",
    "eigenvalues": "1/s as [real, imaginary]",
    "frequencies_hz": "Hz",
    "damping_ratios": "1",
    "critical_speeds": "m/s",
    "stability_crossings": "m/s",
    "mode_shares": "1 (energy fraction)",
    "deceleration": "m/s^2 (held, quasi-steady; negative: accelerating)",
    "normal_loads": "N",
}


def _complex_pairs(row: np.ndarray) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in row]


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _front_share() -> float:
    """The default gains' brake balance: the front share of the braking force [-]."""
    from motorider_pin.control.gains import ControlGains

    return ControlGains().speed_brake_front_share


def _checked_speeds(args: argparse.Namespace) -> np.ndarray:
    """``--speeds`` [m/s], ``--set``, the outputs and ``--decel``, checked before any work."""
    speeds = parse_speeds(args.speeds)
    parse_sets(args.set)
    check_outputs(
        Output("--json", args.json, JSON, "JSON"),
        plot_output("--plot", args.plot),
        inputs=model_inputs(args),
    )
    if speeds.min() < 0.0:
        raise UsageError(
            f"--speeds {args.speeds}: negative speeds (running backwards) are not modelled"
        )
    if args.decel is not None and not (math.isfinite(args.decel) and abs(args.decel) < MAX_DECEL):
        raise UsageError(f"--decel {args.decel}: a deceleration in m/s^2, finite, |A| < "
                         f"{MAX_DECEL:g} (negative: accelerating)")
    return speeds


def _linearised(args: argparse.Namespace, vehicle) -> ReducedDynamics:
    """The reduced dynamics of straight running, or of quasi-steady braking at ``--decel``."""
    if args.decel is None:
        return ReducedDynamics(vehicle)
    # the quasi-steady braking (accelerating) state, with its load transfer
    rd = quasi_steady(vehicle, args.decel, _front_share())
    lifted = [wc.name for wc, n in zip(vehicle.contacts, rd.normal_loads, strict=True)
              if not n > 0]
    if lifted:
        raise UsageError(f"--decel {args.decel}: the {lifted[0]} wheel lifts off "
                         "(quasi-steady normal load <= 0)")
    return rd


def _road_result(args, vehicle, road, rd, eq_speed: float) -> dict[str, Any] | None:
    """The ``road`` field of ``eigen --json``: the road and the straight run's inputs on it."""
    if road is None:
        return None
    return {
        "file": args.road, "source": road.source, "slope": road.slope, "bank": road.bank,
        "equilibrium_speed": eq_speed,
        "equilibrium_inputs": dict(zip(vehicle.inputs, rd.equilibrium_inputs(eq_speed).tolist(),
                                       strict=True)),
        "drive_torque": rd.drive_torque(eq_speed),
    }


def _result(args, vehicle, road, rd, sweep: EigenSweep, eq_speed: float) -> dict[str, Any]:
    """What ``eigen --json`` writes (SI units, see ``_UNITS``)."""
    speeds = sweep.speeds
    return {
        "model": vehicle.name,
        "rider": vehicle.fidelity,
        "tyre": vehicle.tyre,
        "tyre_load": vehicle.tyre_load,
        "tyre_slip": vehicle.tyre_slip,
        "source": vehicle.parameters.source,
        "units": dict(_UNITS),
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
        "road": _road_result(args, vehicle, road, rd, eq_speed),
        "parameter_convention": vehicle.parameters.convention,
        "options": dict(vehicle.parameters.options),
        "parameters": vehicle.parameters.as_dict(),
    }


def _print_summary(args, vehicle, road, rd, sweep: EigenSweep, eq_speed: float) -> None:
    """The one-line summary of ``eigen`` without ``--json`` (and the road's, with one)."""
    crit = ", ".join(f"{k} {v:.6f} m/s" for k, v in sweep.critical_speeds.items()) or "none"
    stable = ", ".join(f"{a:.4f}-{b:.4f} m/s" for a, b in sweep.stable_speed_ranges) or "none"
    labels = ", ".join(dict.fromkeys(sweep.labels))
    rider = "rider in the rear frame" if vehicle.fidelity == "none" else f"{vehicle.fidelity} rider"
    if road is not None:
        steer = rd.equilibrium_inputs(eq_speed)[list(vehicle.inputs).index("steer_torque")]
        print(f"road {args.road}: {road.describe()}; straight run: drive torque"
              f" {rd.drive_torque(eq_speed):.6g} N m, steer torque {steer:.6g} N m")
    print(
        f"{vehicle.name} ({rider}): {len(sweep.speeds)} speeds, "
        f"{len(sweep.states)} states; modes: {labels}; critical speeds: {crit}; "
        f"self-stable: {stable}"
    )


def _cmd_eigen(args: argparse.Namespace) -> int:
    speeds = _checked_speeds(args)
    road = road_from_args(args)
    if road is not None and road.has_surface:
        raise UsageError(
            f"--road {args.road}: eigen linearises straight running on the road's plane (slope,"
            " bank); a profile is not an equilibrium: drop 'profile' and 'random', or simulate"
        )
    vehicle = build_from_args(args, road)
    tyre_speeds(vehicle, "--speeds", args.speeds, speeds)
    rd = _linearised(args, vehicle)
    sweep = eigen_sweep(rd, speeds)
    # Straight running does not depend on speed but on a banked road with tyres (side slip).
    banked = vehicle.road is not None and vehicle.road.bank != 0.0
    eq_speed = float(speeds[0]) if banked else 0.0
    written = []
    if args.json:
        write_json(args.json, _result(args, vehicle, road, rd, sweep, eq_speed))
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
        _print_summary(args, vehicle, road, rd, sweep, eq_speed)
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



def register_cli(subparsers: Any) -> None:
    """Add ``eigen`` and ``info`` to ``motorider``'s subparsers."""
    sets = ", ".join(available_sets())
    eig = subparsers.add_parser(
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
    decel = eig.add_argument(
        "--decel",
        type=float,
        metavar="A",
        help="linearise quasi-steady braking at A m/s^2 held (negative: accelerating), with "
        "the load transfer; brake balance: front share %(front_share)s of the braking force",
    )
    decel.front_share = LazyText(lambda: f"{_front_share():g}")
    road_argument(eig)
    eig.add_argument("--json", metavar="OUT.json", help="write the results as JSON (*.json)")
    eig.add_argument("--plot", metavar="OUT.png", help="write a plot (*.png, .svg, .pdf, ...)")
    eig.set_defaults(run=_cmd_eigen)

    info = subparsers.add_parser(
        "info",
        help="bodies, joints, constraints, total mass",
        description="Describe a model: bodies, joints, nq/nv, constraints, mass.",
    )
    model_arguments(info, sets)
    info.set_defaults(run=_cmd_info)
