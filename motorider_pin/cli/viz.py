"""``motorider snapshot`` and ``motorider animate``: self-contained MeshCat HTML files.

Registered by :mod:`motorider_pin.cli.main` (:func:`register_cli` adds the subcommands); this
module imports the shared arguments from :mod:`motorider_pin.cli.args`, never the CLI.
MeshCat is not imported until a subcommand runs.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from motorider_pin.cli.args import (
    HTML,
    Output,
    build_from_args,
    check_outputs,
    model_arguments,
    model_inputs,
    road_argument,
    road_from_args,
)
from motorider_pin.errors import UsageError
from motorider_pin.formats import number, parse_sets
from motorider_pin.params.parse import available_sets

__all__ = ["register_cli"]


def _output(path: str, inputs: list[str]) -> Path:
    check_outputs(Output("--out", path, HTML, "HTML"), inputs=inputs)
    return Path(path)


def _summary(out: Path, what: str) -> None:
    print(f"wrote {out}: {what} ({out.stat().st_size / 1e6:.2f} MB, self-contained HTML)")


def _cmd_snapshot(args: argparse.Namespace) -> int:
    parse_sets(args.set)  # bad --set items fail before anything else
    if (args.mode is None) != (args.speed is None):
        raise UsageError("--mode LABEL and --speed V go together")
    speed = number("--speed", args.speed, "m/s") if args.speed is not None else None
    if args.amplitude is not None and args.mode is None:
        raise UsageError("--amplitude needs --mode LABEL --speed V")
    amplitude = 5.0
    if args.amplitude is not None:
        amplitude = number("--amplitude", args.amplitude, "deg")
        if not 0.0 < amplitude <= 45.0:
            raise UsageError(f"--amplitude {args.amplitude}: must be in (0, 45] degrees")
    out = _output(args.out, model_inputs(args))

    vehicle = build_from_args(args, road_from_args(args))
    if args.mode is None:
        from motorider_pin.viz.snapshot import write_snapshot

        write_snapshot(vehicle, out)
        _summary(out, f"snapshot of {vehicle.name}")
        return 0

    from motorider_pin.dynamics.reduced import ReducedDynamics
    from motorider_pin.viz.animation import VizInputError, animate_mode

    try:
        animate_mode(ReducedDynamics(vehicle), args.mode, speed, out, math.radians(amplitude))
    except VizInputError as exc:
        raise UsageError(str(exc)) from None
    _summary(out, f"{args.mode} mode of {vehicle.name} at {speed:g} m/s")
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    out = _output(args.out, [args.run_file, *([args.road] if args.road else [])])
    road = road_from_args(args)
    from motorider_pin.viz.animation import VizInputError, animate_run

    try:
        animate_run(args.run_file, out, road=road)
    except VizInputError as exc:
        raise UsageError(str(exc)) from None
    _summary(out, f"animation of {args.run_file}")
    return 0


def register_cli(subparsers: Any) -> None:
    """Add the ``snapshot`` and ``animate`` subcommands to ``motorider``'s subparsers."""
    sets = ", ".join(available_sets())
    snap = subparsers.add_parser(
        "snapshot",
        help="3-D view of a model (or one of its eigenmodes) as self-contained HTML",
        description="Write a MeshCat scene of a model as one HTML file that opens offline "
        "in any browser; with --mode and --speed, an animation of that eigenmode.",
    )
    model_arguments(snap, sets)
    snap.add_argument(
        "--mode", metavar="LABEL", help="animate this eigenmode (weave, capsize, castor, ...)"
    )
    snap.add_argument("--speed", metavar="V", help="forward speed for --mode [m/s]")
    snap.add_argument(
        "--amplitude",
        metavar="DEG",
        help="largest angle of the mode shape [deg] (default 5)",
    )
    road_argument(snap)
    snap.add_argument("--out", metavar="FILE.html", required=True, help="output HTML file")
    snap.set_defaults(run=_cmd_snapshot)

    anim = subparsers.add_parser(
        "animate",
        help="animation of a simulation run (NPZ) as self-contained HTML",
        description="Write a MeshCat animation of a run file (NPZ with t, q, q_names, urdf) "
        "as one HTML file that opens offline; the model is rebuilt from the URDF in the file.",
    )
    anim.add_argument("run_file", metavar="RUN.npz", help="run file: t [s], q, q_names, urdf")
    road_argument(anim)
    anim.add_argument("--out", metavar="FILE.html", required=True, help="output HTML file")
    anim.set_defaults(run=_cmd_animate)
