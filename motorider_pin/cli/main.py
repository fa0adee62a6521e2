"""The ``motorider`` command: its parser, the dispatch to a subcommand and the exit status.

Each family of subcommands lives in its own module, which adds them to the parser
(``register_cli(subparsers)``): :mod:`~motorider_pin.cli.eigen` (``eigen``, ``info``),
:mod:`~motorider_pin.cli.simulate` (``simulate``, ``tune``, ``reproduce-seed``),
:mod:`~motorider_pin.cli.sweep` (``sweep``), :mod:`~motorider_pin.cli.tir` (``tir``) and
:mod:`~motorider_pin.cli.viz` (``snapshot``, ``animate``). They import what only a command
needs (Matplotlib, MeshCat, Dask, Zarr, xarray, the optimisers) inside that command.

Exit status: 0 on success; 2 on bad input (one line on stderr naming the problem, no
traceback, no output file written; every input and output is checked before any work, see
:mod:`motorider_pin.cli.args`); 1 on a run that fails (one line saying what was kept), an
environment failure (one line with the path) or an internal failure (one line, plus the
traceback with ``MOTORIDER_DEBUG=1``); 130 on Ctrl-C (``sweep``: 130 on SIGINT, 143 on
SIGTERM). Every command prints what it wrote.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from collections.abc import Sequence
from typing import NoReturn

import motorider_pin.cli.eigen as _eigen_cli
import motorider_pin.cli.simulate as _simulate_cli
import motorider_pin.cli.sweep as _sweep_cli
import motorider_pin.cli.tir as _tir_cli
import motorider_pin.cli.viz as _viz_cli
from motorider_pin import __version__
from motorider_pin.errors import ModelError, UsageError
from motorider_pin.params import ParameterError

__all__ = ["UsageError", "build_parser", "main"]

#: The command modules, registered statically in this order (that of ``motorider --help``):
#: each has a ``register_cli(subparsers)`` and imports nothing of this module.
_REGISTER = (
    _eigen_cli.register_cli,
    _simulate_cli.register_cli,
    _viz_cli.register_cli,
    _sweep_cli.register_cli,
    _tir_cli.register_cli,
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, not usage + message
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``motorider``."""
    parser = _Parser(
        prog="motorider",
        description="Dynamics and stability of two-wheelers with a rider, built on Pinocchio.",
    )
    parser.add_argument("--version", action="version", version=f"motorider {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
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
