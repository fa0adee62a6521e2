"""Arguments shared by the ``motorider`` subcommands, below :mod:`motorider_pin.cli.main`.

* :func:`model_arguments` / :func:`build_from_args`: the model argument with ``--set``,
  ``--rider``, ``--hand-closure`` and ``--tyre``, and the vehicle they describe;
* :func:`check_outputs`: every output path checked before any work: its suffix names a
  supported format, it is not an input file, no two outputs are the same file, and its
  folder takes a new file;
* :func:`check_output_folder`: the same for an output folder;
* :func:`plot_output`, :func:`tyre_speeds`: a plot output, speeds the tyre model can run at;
* :class:`LazyChoices`, :class:`LazyText`: choices and help text that need a module only a
  command uses (the simulation's manoeuvres), imported when the argument is parsed or its
  help shown, not when the parser is built (``motorider eigen`` does not load them);
* the commands' limits (``MAX_DURATION``, ``MAX_DECEL``, ``MAX_TUNE_*``, ``TUNE_LOOPS``).

Every failure is a one-line :class:`~motorider_pin.errors.UsageError` (exit status 2). The
command modules (:mod:`motorider_pin.cli.eigen`, :mod:`~motorider_pin.cli.simulate`,
:mod:`~motorider_pin.cli.sweep`, :mod:`~motorider_pin.cli.tir`, :mod:`~motorider_pin.cli.viz`)
import this module; it imports none of them.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from motorider_pin.errors import UsageError
from motorider_pin.formats import parse_sets
from motorider_pin.io import check_folder_writable, check_writable
from motorider_pin.model.road import Road, load_road
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import available_sets
from motorider_pin.params.schema import OPTIONS
from motorider_pin.tyres.laws import check_tyre_speeds

__all__ = [
    "DEFAULT_TUNE_LOOPS",
    "HTML",
    "JSON",
    "MAX_DECEL",
    "MAX_DURATION",
    "MAX_TUNE_GENERATIONS",
    "MAX_TUNE_SPEEDS",
    "NPZ",
    "TUNE_LOOPS",
    "YAML",
    "LazyChoices",
    "LazyText",
    "Output",
    "build_from_args",
    "check_output_folder",
    "check_outputs",
    "model_arguments",
    "model_inputs",
    "plot_output",
    "plot_suffixes",
    "tyre_speeds",
]

JSON = (".json",)
NPZ = (".npz",)
YAML = (".yaml", ".yml")
HTML = (".html", ".htm")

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


def plot_suffixes() -> tuple[str, ...]:
    """The plot formats Matplotlib writes (``.png``, ``.svg``, ``.pdf`` first), as suffixes."""
    from matplotlib.backend_bases import FigureCanvasBase

    first = (".png", ".svg", ".pdf")
    kinds = (f".{k}" for k in sorted(FigureCanvasBase.get_supported_filetypes()))
    return (*first, *(k for k in kinds if k not in first))


@dataclass(frozen=True)
class Output:
    """An output file a command will write: its flag, path and allowed suffixes.

    ``kind`` names the format in the message (``the output is JSON; name it *.json``);
    ``suffixes`` ``None`` means :func:`plot_suffixes`; empty means any.
    """

    flag: str
    path: str | os.PathLike | None
    suffixes: tuple[str, ...] | None = ()
    kind: str = "a file"


class LazyChoices(Sequence[str]):
    """An argument's ``choices`` listed by ``names()`` on first use (parsing the argument,
    its help, its error message), not when the parser is built.

    Give the argument a ``metavar``: argparse lists the choices of an argument without one
    while adding it. ``%(choices)s`` in its help lists them when the help is shown.
    """

    def __init__(self, names: Callable[[], Iterable[str]]) -> None:
        self._names = names
        self._cache: tuple[str, ...] | None = None

    def _all(self) -> tuple[str, ...]:
        if self._cache is None:
            self._cache = tuple(self._names())
        return self._cache

    def __getitem__(self, index):  # type: ignore[override]
        return self._all()[index]

    def __len__(self) -> int:
        return len(self._all())


class LazyText:
    """Help text made by ``make()`` when the help is shown: set it as an attribute of the
    argument's action and write ``%(name)s`` in its help (argparse formats the help with the
    action's attributes)."""

    def __init__(self, make: Callable[[], str]) -> None:
        self._make = make

    def __str__(self) -> str:
        return self._make()


def plot_output(flag: str, path: str | None) -> Output:
    """A plot output (any suffix Matplotlib writes), for :func:`check_outputs`."""
    return Output(flag, path, None, "a plot")


def tyre_speeds(vehicle, option: str, text: Any, speeds: Any) -> None:
    """A usage error naming ``option`` for speeds [m/s] the vehicle's tyre model cannot run at."""
    try:
        check_tyre_speeds(vehicle.tyre, speeds)
    except ValueError as exc:
        raise UsageError(f"{option} {text}: {exc}") from None


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def check_outputs(
    *outputs: Output | str | os.PathLike | None,
    inputs: Iterable[str | os.PathLike | None] = (),
) -> None:
    """Fail (:class:`UsageError`, one line) before any work if an output cannot be written.

    Parameters
    ----------
    outputs : Output, str or None
        The outputs (``None`` and empty paths are skipped; a plain path is checked for
        writability only).
    inputs : iterable of paths
        Files the command reads: no output may be one of them.
    """
    todo = [o if isinstance(o, Output) else Output("output", o) for o in outputs]
    for o in todo:  # given, but empty: never ignored
        if o.path is not None and not str(o.path).strip():
            raise UsageError(f"{o.flag}: empty file name")
    todo = [o for o in todo if o.path]
    read = [Path(p) for p in inputs if p]
    seen: list[tuple[Output, Path]] = []
    for out in todo:
        path = Path(out.path)  # type: ignore[arg-type]
        where = f"{out.flag} {out.path}"
        allowed = plot_suffixes() if out.suffixes is None else out.suffixes
        if allowed and path.suffix.lower() not in allowed:
            more = ", ".join(allowed[1:4]) + (", ..." if len(allowed) > 4 else "")
            more = f" (or {more})" if more else ""
            raise UsageError(f"{where}: the output is {out.kind}; name it *{allowed[0]}{more}")
        for src in read:
            if _same_file(path, src):
                raise UsageError(f"{where}: that is an input file ({src}); choose another name")
        for other, other_path in seen:
            if _same_file(path, other_path):
                raise UsageError(f"{where}: {other.flag} writes the same file; give each its own")
        try:
            check_writable(path)
        except ValueError as exc:
            raise UsageError(f"{out.flag}: {exc}") from None
        seen.append((out, path))


def check_output_folder(flag: str, folder: str | os.PathLike) -> Path:
    """An output folder: an existing, writable folder, or a new one in a writable folder."""
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{flag} {out}: exists and is not a folder")
    parent = out if out.is_dir() else (out.parent if str(out.parent) else Path("."))
    if not parent.is_dir():
        raise UsageError(f"{flag} {out}: folder '{parent}' does not exist")
    try:
        check_folder_writable(parent, f"folder '{parent}'")
    except ValueError as exc:
        raise UsageError(f"{flag} {out}: {exc}") from None
    return out


def model_arguments(parser: argparse.ArgumentParser, sets: str | None = None) -> None:
    """The model argument, ``--set``, ``--rider``, ``--hand-closure`` and ``--tyre``, shared
    by the commands that build a model."""
    sets = sets if sets is not None else ", ".join(available_sets())
    parser.add_argument("model", help=f"shipped parameter set ({sets}) or a parameter file")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a parameter (repeatable), in the set's own names and SI units",
    )
    parser.add_argument(
        "--rider",
        choices=OPTIONS["rider"],
        help="rider fidelity (models with rider parameters); default: the set's",
    )
    parser.add_argument(
        "--hand-closure",
        choices=OPTIONS["hand_closure"],
        help="biomechanical rider's hands on the grips; default: the set's",
    )
    parser.add_argument(
        "--tyre",
        choices=OPTIONS["tyre"],
        help="tyre model (models with tyre data): rigid rolling, linear, magic_formula",
    )
    parser.add_argument(
        "--tyre-load",
        choices=OPTIONS["tyre_load"],
        help="normal loads of the tyre laws: static (straight running at rest) or dynamic "
        "(the contact reactions of the current state); default: the set's",
    )
    parser.add_argument(
        "--tyre-slip",
        choices=OPTIONS["tyre_slip"],
        help="tangential contact: lateral (the wheels roll) or combined (longitudinal slip "
        "and force with the lateral ones: tyres_longitudinal.* or .tir files); default: the "
        "set's",
    )


def model_inputs(args: argparse.Namespace) -> list[str]:
    """The files the model arguments read: the parameter file (not a shipped set's), the
    road file."""
    road = [args.road] if getattr(args, "road", None) else []
    model = getattr(args, "model", None)
    if not model or model in available_sets():
        return road
    return ([model] if Path(model).is_file() else []) + road


def road_argument(parser: argparse.ArgumentParser) -> None:
    """``--road FILE`` (:mod:`motorider_pin.model.road`)."""
    parser.add_argument(
        "--road",
        metavar="ROAD.yaml",
        help="road file: slope, bank, profile (SI; see README 'Roads'); default flat ground",
    )


def road_from_args(args: argparse.Namespace) -> Road | None:
    """The road of ``--road`` (None without it), checked: a bad file is a one-line
    :class:`~motorider_pin.params.sets.ParameterError` naming the file and line."""
    path = getattr(args, "road", None)
    return None if not path else load_road(path)


def build_from_args(args: argparse.Namespace, road: Road | None = None):
    """The vehicle the model arguments of a command describe (see :func:`model_arguments`),
    on ``road`` (:func:`road_from_args`; flat ground by default)."""
    return build_vehicle(
        args.model,
        parse_sets(args.set),
        rider=args.rider,
        hand_closure=args.hand_closure,
        tyre=args.tyre,
        tyre_load=args.tyre_load,
        tyre_slip=args.tyre_slip,
        road=road,
    )
