"""``motorider sweep``: eigen-sweeps over a parameter grid into a Zarr store
(:mod:`motorider_pin.sweep`), and ``motorider sweep --verify STORE``.

Registered by :mod:`motorider_pin.cli.main` (:func:`register_cli`). SIGINT and SIGTERM stop a
sweep with one line, exit status 128 + the signal's number, the complete chunks kept. Dask,
Zarr, xarray and tqdm are imported by the sweep's run itself; the sweep's modules are
imported when ``sweep`` runs (or its help is shown), not when the parser is built.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
from collections.abc import Iterator
from typing import Any

from motorider_pin.cli.args import LazyChoices

__all__ = ["EXIT_SIGINT", "EXIT_SIGTERM", "register_cli"]

#: Exit status of ``motorider sweep`` stopped by SIGINT (Ctrl-C) or SIGTERM: 128 + signal.
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread like Ctrl-C's KeyboardInterrupt."""


@contextlib.contextmanager
def _stop_signals() -> Iterator[None]:
    """SIGINT and SIGTERM stop the sweep (once: a second signal during clean-up is ignored)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        raise _Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    for s in saved:
        signal.signal(s, stop)
    try:
        yield
    finally:
        for s, handler in saved.items():
            signal.signal(s, handler)


def _methods() -> tuple[str, ...]:
    from motorider_pin.sweep.grid import METHODS

    return tuple(METHODS)


def _cmd_verify(args: argparse.Namespace) -> int:
    from motorider_pin.sweep import GridError, StoreAccessError, StoreDamagedError, verify_sweep

    given = [f for f, v in (("GRID.yaml", args.grid), ("--out", args.out)) if v]
    if given:
        raise GridError(f"--verify STORE checks a store alone: drop {' and '.join(given)}")
    try:
        check = verify_sweep(args.verify)
    except StoreAccessError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except StoreDamagedError as exc:
        print(f"damaged: {exc}", file=sys.stderr)
        return 1
    for damage in check.problems:
        print(f"damaged: {damage}", file=sys.stderr)
    print(check.summary() + ("" if check.sound else "; a rerun of the sweep repairs it"))
    return 0 if check.sound else 1


def _cmd_sweep(args: argparse.Namespace) -> int:
    from motorider_pin.sweep import (
        GridError,
        StoreAccessError,
        StoreDamagedError,
        SweepFailedError,
        load_grid,
        run_sweep,
    )

    if args.verify:
        return _cmd_verify(args)
    if not args.grid or not args.out:
        raise GridError("sweep: give GRID.yaml and --out STORE (or --verify STORE)")
    grid = load_grid(args.grid)
    if args.method:
        grid = grid.with_method(args.method)
    if args.scheduler and args.workers is not None:
        raise GridError("--scheduler and --workers: give one (--workers is for a local cluster)")
    kept = f"the complete chunks are kept in {args.out}: rerun to resume"
    try:
        with _stop_signals():
            report = run_sweep(
                grid,
                args.out,
                workers=args.workers,
                scheduler=args.scheduler,
                chunk_size=args.chunk_size,
                progress=False if args.quiet else None,
            )
    except _Terminated:
        print(f"error: terminated (SIGTERM); {kept}", file=sys.stderr)
        return EXIT_SIGTERM
    except KeyboardInterrupt:
        print(f"error: interrupted (SIGINT); {kept}", file=sys.stderr)
        return EXIT_SIGINT
    except (StoreAccessError, StoreDamagedError, SweepFailedError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(report.summary())
    return 0


def register_cli(subparsers: Any) -> None:
    """Add ``sweep`` to ``motorider``'s subparsers."""
    p = subparsers.add_parser(
        "sweep",
        help="eigen-sweeps over a parameter grid, in parallel, into a Zarr store",
        description="Eigen-sweeps over a parameter grid (GRID.yaml: model, speeds, parameters, "
        "mode grid|list|random) on a Dask cluster, into a resumable Zarr store whose chunks "
        "carry checksums. Exit status: 0 done; 2 bad input; 1 failed (a damaged store with "
        "--verify, a full or unwritable disk, a chunk that cannot be computed); 130 on "
        "SIGINT (Ctrl-C), 143 on SIGTERM, the complete chunks kept.",
    )
    p.add_argument(
        "grid", metavar="GRID.yaml", nargs="?", help="grid file (see motorider_pin.sweep)"
    )
    p.add_argument("--out", metavar="STORE", help="Zarr store folder (required with GRID.yaml)")
    p.add_argument(
        "--verify",
        metavar="STORE",
        help="check a store without computing: exit 0 when sound, 1 with one line per "
        "damaged chunk",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="local worker processes (default: one per core; 0: in this process)",
    )
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="use an existing Dask scheduler (tcp://host:port)"
    )
    p.add_argument(
        "--chunk-size", type=int, default=None, metavar="N", help="points per task (default 32)"
    )
    p.add_argument(
        "--method", choices=LazyChoices(_methods), default=None, metavar="METHOD",
        help="exact (default) or parametric (faster)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_cmd_sweep)
