"""Writing a sweep store and running the sweep: the Dask runner, chunks written with their
completion records, resume and repair of damaged chunks, reports (see
:mod:`motorider_pin.sweep`).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from motorider_pin import __version__
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.errors import UsageError
from motorider_pin.io import check_folder_writable
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params.sets import ParameterSet
from motorider_pin.sweep.grid import DEFAULT_CHUNK_SIZE, GridError, SweepGrid, load_grid
from motorider_pin.sweep.points import PointResults, _parametric_for, compute_points
from motorider_pin.sweep.schema import (
    _CHUNK_VARS,
    _FLAG,
    _POINT_VARS,
    _RECORD,
    StoreAccessError,
    _create_store,
    _digest,
    _first_line,
    _gather,
    _import_stack,
    _Layout,
    _layout,
    _os_problem,
    _read,
    _store_attrs,
    _string_dtype,
    _template,
)
from motorider_pin.sweep.verify import (
    StoreDamagedError,
    _check_coordinates,
    _inspect,
    _open_checked,
)

__all__ = ["SweepFailedError", "SweepReport", "local_cluster", "run_sweep"]


@dataclass(frozen=True)
class _Job:
    """What a worker needs for every chunk (scattered once): no file access on workers."""

    parameters: ParameterSet
    names: tuple[str, ...]
    speeds: tuple[float, ...]
    method: str
    n_modes: int
    code: str


def _code_version() -> str:
    """The package version and a hash of this package's modules: client and workers agree."""
    digest = hashlib.sha256()
    for module in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(module.read_bytes())
    return f"{__version__}+{digest.hexdigest()[:12]}"


_CODE = _code_version()


def _run_chunk(job: _Job, index: int, values: np.ndarray) -> tuple[int, PointResults]:
    """Task: compute one chunk (runs on a worker)."""
    here = _CODE
    if job.code != here:
        raise RuntimeError(
            f"the worker runs motorider_pin.sweep {here}, the client {job.code}: "
            "install the same version on both"
        )
    speeds = np.array(job.speeds)
    res = compute_points(
        job.parameters, job.names, values, speeds, method=job.method, n_modes=job.n_modes
    )
    return index, res


class SweepFailedError(RuntimeError):
    """A chunk could not be computed (say, it killed its worker again and again): exit 1."""


def _record_of(lay: _Layout, index: int, digests: Mapping[str, str]) -> str:
    """The completion record of a chunk just written: key, size on disk and digest per array."""
    files = {}
    for name, digest in digests.items():
        key = lay.key(name, index)
        files[name] = [key, (lay.path / key).stat().st_size, digest]
    span = lay.span(index)
    return json.dumps(
        {"chunk": index, "points": [span.start, span.stop], "files": files}, sort_keys=True
    )


def _clear_chunk(lay: _Layout, index: int) -> None:
    """Remove a damaged chunk's files: its flag first, so it is pending from then on."""
    for name in (_FLAG, _RECORD, *_POINT_VARS, *_CHUNK_VARS):
        file = lay.file(name, index)
        try:
            file.unlink(missing_ok=True)
        except OSError as exc:
            raise StoreAccessError(_os_problem("cannot repair", file, exc)) from None


def _describe_difference(old: Mapping[str, Any], new: Mapping[str, Any]) -> str:
    """Which part of two grid definitions differs, in a few words."""
    if old.get("model") != new.get("model"):
        a, b = old.get("model", {}), new.get("model", {})
        if a.get("name") != b.get("name") or a.get("convention") != b.get("convention"):
            return f"model {a.get('name')} vs {b.get('name')}"
        for k, v in b.get("values", {}).items():
            if a.get("values", {}).get(k) != v:
                return f"base parameter '{k}' {a.get('values', {}).get(k)!r} vs {v!r}"
        return "base parameter set"
    for key in ("speeds", "mode", "method", "samples", "seed"):
        if old.get(key) != new.get(key):
            if key == "speeds":
                return f"speeds ({len(old.get(key) or [])} vs {len(new.get(key) or [])} values)"
            return f"{key} {old.get(key)!r} vs {new.get(key)!r}"
    po, pn = old.get("parameters", {}), new.get("parameters", {})
    if list(po) != list(pn):
        return f"swept parameters {', '.join(po)} vs {', '.join(pn)}"
    for k in pn:
        if po[k] != pn[k]:
            return f"values of '{k}'"
    return "definition"


@dataclass(frozen=True)
class SweepReport:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    store : pathlib.Path
        The store.
    n_points, n_speeds, n_chunks, chunk_size : int
        Sizes of the sweep.
    computed : tuple of int
        Chunks computed by this run.
    skipped : int
        Chunks already complete in the store.
    counts : dict of str to int
        Points by status in the whole store after the run (``ok``, ``invalid``, ``failed``).
    workers : int
        Workers used (0: in this process).
    method : str
        The method.
    seconds : float
        Wall time of the run, including starting the cluster [s].
    compute_seconds : float
        Wall time from submitting the first chunk to writing the last [s].
    repaired : tuple of int
        Chunks found damaged (flag, record or an array chunk that does not match its
        completion record) and computed again; also in ``computed``.
    """

    store: Path
    n_points: int
    n_speeds: int
    n_chunks: int
    chunk_size: int
    computed: tuple[int, ...]
    skipped: int
    counts: dict[str, int]
    workers: int
    method: str
    seconds: float
    compute_seconds: float
    repaired: tuple[int, ...] = ()

    @property
    def linearisations(self) -> int:
        """Points computed by this run times speeds."""
        n = sum(min(self.chunk_size, self.n_points - i * self.chunk_size) for i in self.computed)
        return n * self.n_speeds

    def summary(self) -> str:
        """One line for the terminal."""
        counts = ", ".join(f"{self.counts.get(k, 0)} {k}" for k in ("ok", "invalid", "failed"))
        return (
            f"sweep: {self.n_points} points x {self.n_speeds} speeds ({self.method}); "
            f"{len(self.computed)} chunks computed"
            f"{f' ({len(self.repaired)} repaired)' if self.repaired else ''}, "
            f"{self.skipped} already in the store; "
            f"{counts} -> {self.store} ({self.seconds:.1f} s)"
        )


def _store_arrays(res: PointResults) -> dict[str, np.ndarray]:
    sd = _string_dtype()
    return {
        "eigenvalue_real": res.eigenvalues.real,
        "eigenvalue_imag": res.eigenvalues.imag,
        "frequency_hz": res.frequencies_hz,
        "damping_ratio": res.damping_ratios,
        "mode_label": res.labels.astype(sd),
        "critical_speed": res.critical_speeds,
        "stable_speed_range": res.stable_ranges,
        "n_stable_ranges": res.n_stable_ranges,
        "status": res.status.astype(sd),
        "reason": res.reason.astype(sd),
    }


def _probe(grid: SweepGrid) -> tuple[tuple[str, ...], int]:
    """Build the base model once on the client: states, mode count, method checks."""
    vehicle = build_vehicle(grid.parameters)
    rd = ReducedDynamics(vehicle)
    if grid.method == "parametric":
        try:
            _parametric_for(grid.parameters)
        except ValueError as exc:  # a model the parametric graphs cannot describe
            raise GridError(
                f"{grid.origin}: method parametric does not reproduce model "
                f"'{grid.parameters.name}' ({exc}); use method: exact"
            ) from None
    return rd.states, len(rd.states)


def _start_client(workers: int | None, scheduler: str | None) -> tuple[Any, Any, int]:
    """A Dask client: connected to ``scheduler``, or on a new loopback LocalCluster."""
    try:
        from distributed import Client
    except ImportError:
        _import_stack()
        raise UsageError(
            "motorider sweep needs dask[distributed]: pip install 'motorider_pin[sweep]'"
        ) from None
    if scheduler:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise UsageError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        return client, None, len(client.scheduler_info().get("workers", {}))
    n = workers if workers is not None else os.cpu_count() or 1
    cluster = local_cluster(n)
    try:
        return Client(cluster), cluster, n
    except BaseException:
        cluster.close()
        raise


def local_cluster(n_workers: int) -> Any:
    """A Dask ``LocalCluster`` for sweeps: ``n_workers`` processes of one thread each, bound
    to the loopback interface (127.0.0.1, random ports), dashboard disabled.

    Close it (or use it as a context manager) when done.
    """
    try:
        from distributed import LocalCluster
    except ImportError:
        raise UsageError(
            "motorider sweep needs dask[distributed]: pip install 'motorider_pin[sweep]'"
        ) from None
    return LocalCluster(
        n_workers=n_workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        scheduler_port=0,
        dashboard_address=None,
        # The scheduler always serves /health; keep it on loopback, on a free port.
        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
        # Workers log nothing the user needs (a heartbeat racing the shutdown is an ERROR
        # with a traceback): the sweep reports deaths and failed chunks itself.
        silence_logs=logging.CRITICAL,
    )


def run_sweep(
    grid: SweepGrid | str | Path,
    store: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: Any = None,
    chunk_size: int | None = None,
    progress: bool | None = None,
    on_chunk: Callable[[int], None] | None = None,
    warn: Callable[[str], None] | None = None,
) -> SweepReport:
    """Run (or resume) a sweep into a Zarr store.

    Parameters
    ----------
    grid : SweepGrid, str or pathlib.Path
        A grid, or a grid file (:func:`load_grid`).
    store : str or pathlib.Path
        The store folder; created if absent, resumed if it holds the same grid.
    workers : int, optional
        Local worker processes (default: one per core); 0 computes in this process.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:port``) instead of a local cluster.
    client : distributed.Client, optional
        An existing client to use (left open).
    chunk_size : int, optional
        Points per task (default: the grid file's ``chunk_size``, else 32); on resume it must
        equal the store's.
    progress : bool, optional
        tqdm bar on stderr; default: when stderr is a terminal.
    on_chunk : callable, optional
        Called with the chunk index after each chunk is written (e.g. to stop early).
    warn : callable, optional
        Called with each warning line (a damaged chunk found and recomputed, a worker that
        died or restarted); default: ``warning: ...`` on stderr.

    Returns
    -------
    SweepReport

    Raises
    ------
    GridError
        On a bad grid, an unusable store, or a store holding a different grid.
    StoreAccessError
        If the store cannot be written or read (full disk, permissions): the chunks already
        complete are kept.
    SweepFailedError
        If a chunk cannot be computed (its task failed, e.g. it killed its worker repeatedly).
    """
    t_start = time.perf_counter()
    if not isinstance(grid, SweepGrid):
        grid = load_grid(grid)
    path = Path(store)
    requested = _checked_request(grid, path, workers, scheduler, client, chunk_size)
    say = warn if warn is not None else _warn_stderr
    run = _resume(grid, path, requested, say) if path.exists() else _new(grid, path, requested)
    n_workers, t_compute = _compute(run, client, workers, scheduler, progress, on_chunk, say)
    t_end = time.perf_counter()
    n, size = grid.n_points, run.size
    n_chunks = -(-n // size)
    return SweepReport(
        store=path,
        n_points=n,
        n_speeds=len(grid.speeds),
        n_chunks=n_chunks,
        chunk_size=size,
        computed=tuple(sorted(run.computed)),
        skipped=n_chunks - len(run.pending),
        counts=_counts(run.lay, size, n),
        workers=n_workers,
        method=grid.method,
        seconds=t_end - t_start,
        compute_seconds=(t_end - t_compute) if run.pending else 0.0,
        repaired=tuple(sorted(run.repaired)),
    )


@dataclass
class _Run:
    """One run of a sweep: its grid and store, the chunks to compute and those computed."""

    grid: SweepGrid
    path: Path
    size: int  # points per chunk
    pending: list[int]
    n_modes: int
    states: Sequence[str] | None  # for a new store (None: the store exists)
    lay: _Layout | None = None  # None until the store is created
    repaired: list[int] = field(default_factory=list)
    computed: list[int] = field(default_factory=list)


def _counts(lay: _Layout, size: int, n: int) -> dict[str, int]:
    """Points by status in the complete chunks of the store."""
    status = np.asarray(_read(lay, "status", slice(None)))
    final = np.asarray(_read(lay, _FLAG, slice(None))) == 1
    mask = np.repeat(final, size)[:n]
    return {k: int(np.sum((status == k) & mask)) for k in ("ok", "invalid", "failed")}


def _checked_request(
    grid: SweepGrid,
    path: Path,
    workers: int | None,
    scheduler: str | None,
    client: Any,
    chunk_size: int | None,
) -> int | None:
    """The chunk size asked for (None: the store's or the default), the arguments checked
    and the store's folder writable."""
    if workers is not None and workers < 0:
        raise GridError(f"--workers {workers}: must be >= 0")
    if scheduler and (workers is not None or client is not None):
        raise GridError("--scheduler uses the workers of that cluster; drop --workers")
    requested = chunk_size if chunk_size is not None else grid.chunk_size
    if requested is not None and requested < 1:
        raise GridError(f"--chunk-size {requested}: must be >= 1")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise GridError(f"--out {path}: folder '{folder}' does not exist")
    try:  # a probe file: permission bits do not tell (/proc, read-only mounts, root)
        check_folder_writable(folder)
    except ValueError as exc:
        raise GridError(f"--out {path}: {exc}") from None
    _import_stack()
    return requested


def _new(grid: SweepGrid, path: Path, requested: int | None) -> _Run:
    """A run into a new store: every chunk pending (the store is created once connected)."""
    size = requested or DEFAULT_CHUNK_SIZE
    states, n_modes = _probe(grid)
    return _Run(grid, path, size, list(range(-(-grid.n_points // size))), n_modes, states)


def _resume(grid: SweepGrid, path: Path, requested: int | None, say: Callable[[str], None]) -> _Run:
    """A run into an existing store of the same grid: damaged chunks cleared and pending."""
    attrs = _store_attrs(path)
    if attrs["fingerprint"] != grid.fingerprint:
        diff = _describe_difference(json.loads(attrs["grid"]), grid.definition())
        raise GridError(
            f"--out {path}: the store holds a different sweep ({diff} differ); "
            "use a new --out or the grid it was made with"
        )
    size = int(attrs["chunk_size"])
    if requested is not None and requested != size:
        raise GridError(
            f"--chunk-size {requested}: the store {path} was made with chunk size {size}"
        )
    group, attrs = _open_checked(path, "r+")
    lay = _layout(path, group, attrs, write=True)
    _repair_coordinates(lay, attrs, grid, say)
    check = _inspect(lay, checksums=True)
    repaired: list[int] = []
    for damage in check.damaged:  # one line per chunk, then its files go
        say(f"{damage}; recomputing the chunk")
        _clear_chunk(lay, damage.chunk)
        repaired.append(damage.chunk)
    pending = sorted([*check.pending, *repaired])
    n_modes = int(group["mode"].shape[0])
    if pending and grid.method == "parametric":
        _probe(grid)  # refuse a model the parametric method does not reproduce, before work
    return _Run(grid, path, size, pending, n_modes, None, lay, repaired)


def _compute(
    run: _Run,
    client: Any,
    workers: int | None,
    scheduler: str | None,
    progress: bool | None,
    on_chunk: Callable[[int], None] | None,
    say: Callable[[str], None],
) -> tuple[int, float]:
    """Compute the pending chunks into the store (created first if new): the workers used
    and when computing began (``time.perf_counter``)."""
    grid, path, size, pending = run.grid, run.path, run.size, run.pending
    n = grid.n_points
    n_chunks = -(-n // size)
    job = _Job(grid.parameters, grid.names, grid.speeds, grid.method, run.n_modes, _CODE)
    values = grid.values()
    distributed_run = bool(pending) and not (client is None and workers == 0)
    n_workers = 0
    own_client = own_cluster = None
    quiet = _quiet_dask() if distributed_run else contextlib.nullcontext()
    bar = None
    with quiet:
        try:
            if distributed_run and client is None:
                # Connect (or start the cluster) before creating the store: a failure
                # leaves nothing behind.
                own_client, own_cluster, n_workers = _start_client(workers, scheduler)
                client = own_client
            elif distributed_run:
                n_workers = len(client.scheduler_info().get("workers", {}))
            if run.lay is None:
                _create_store(path, _template(grid, run.states or (), run.n_modes, size))
                group, attrs = _open_checked(path, "r+")
                run.lay = _layout(path, group, attrs, write=True)
            lay = run.lay

            def write(index: int, res: PointResults) -> None:
                _write_chunk(lay, index, res)
                run.computed.append(index)

            from tqdm import tqdm

            n_done = sum(_chunk_len(i, size, n) for i in set(range(n_chunks)) - set(pending))
            bar = tqdm(
                total=n,
                initial=int(n_done),
                unit="pt",
                desc=f"sweep {path.name}",
                file=sys.stderr,
                disable=(not sys.stderr.isatty()) if progress is None else not progress,
                dynamic_ncols=True,
            )
            t_compute = time.perf_counter()
            if pending and not distributed_run:
                for i in pending:
                    _, res = _run_chunk(job, i, values[i * size : (i + 1) * size])
                    write(i, res)
                    bar.update(_chunk_len(i, size, n))
                    if on_chunk is not None:
                        on_chunk(i)
            elif pending:
                if own_cluster is not None:
                    _quiet_worker_signals(client)
                t_compute = time.perf_counter()
                _run_distributed(client, job, pending, values, size, say, write, bar, on_chunk)
        finally:
            if bar is not None:
                bar.close()
            if own_client is not None:
                own_client.close()
            if own_cluster is not None:
                own_cluster.close()
    return n_workers, t_compute


def _repair_coordinates(
    lay: _Layout, attrs: Mapping[str, Any], grid: SweepGrid, say: Callable[[str], None]
) -> None:
    """Rewrite damaged coordinates from the grid (the same values, so the same bytes)."""
    damaged = _check_coordinates(lay.path, lay.group, attrs)
    if not damaged:
        return
    template = _template(grid, attrs["states"], int(lay.group["mode"].shape[0]), lay.size)
    for damage in damaged:
        name = damage.path.name
        say(f"{damage}; rewriting it from the grid")
        arr = lay.group[name].with_config({"write_empty_chunks": True})
        try:
            arr[...] = template[name].values
        except OSError as exc:
            raise StoreAccessError(_os_problem("cannot repair", damage.path, exc)) from None
    for damage in _check_coordinates(lay.path, lay.group, attrs):
        raise StoreDamagedError(f"{damage}; the grid does not restore it")


def _warn_stderr(message: str) -> None:
    """One warning line on stderr (above a progress bar, if any)."""
    from tqdm import tqdm

    tqdm.write(f"warning: {message}", file=sys.stderr)


def _write_chunk(lay: _Layout, index: int, res: PointResults) -> None:
    """Write a computed chunk: its arrays, then its completion record, then its flag.

    Each array chunk is read back and compared with what was meant (a storage fault is an
    error here, not damage found later); the record holds its key, size and digest.
    """
    arrays = _store_arrays(res)
    arrays["chunk_seconds"] = np.array([res.seconds])
    arrays["chunk_cpu_seconds"] = np.array([res.cpu_seconds])
    for name, data in arrays.items():
        if lay.arrays[name].dtype.kind not in "TUSO":
            arrays[name] = np.asarray(data, dtype=lay.arrays[name].dtype)
    digests = {name: _digest(data) for name, data in arrays.items()}

    def run(op: str, items: Mapping[str, Any]) -> list[Any]:
        calls = [(lay.arrays[k], op, lay.where(k, index), v) for k, v in items.items()]
        results = _gather(calls)
        for name, result in zip(items, results, strict=True):
            if isinstance(result, OSError):  # name the chunk's file, not a temporary one
                result.filename = None
                raise StoreAccessError(
                    _os_problem(f"cannot write chunk {index} to", lay.file(name, index), result)
                    + "; the complete chunks are kept: rerun to resume"
                ) from None
            if isinstance(result, Exception):
                raise result
        return results

    run("set", arrays)
    for name, data in zip(arrays, run("get", dict.fromkeys(arrays)), strict=True):
        if _digest(data) != digests[name]:
            raise StoreAccessError(
                f"{lay.file(name, index)}: reads back differently from what was written "
                "(a storage fault)"
            )
    try:
        record = _record_of(lay, index, digests)
    except OSError as exc:
        raise StoreAccessError(_os_problem("cannot read", lay.path, exc)) from None
    run("set", {_RECORD: np.array([record], dtype=_string_dtype())})
    run("set", {_FLAG: np.ones(1, dtype="i1")})  # last: the chunk is complete


def _run_distributed(
    client: Any,
    job: _Job,
    pending: Sequence[int],
    values: np.ndarray,
    size: int,
    say: Callable[[str], None],
    write: Callable[[int, PointResults], None],
    bar: Any,
    on_chunk: Callable[[int], None] | None,
) -> None:
    """Submit the pending chunks, write each as it arrives, report worker deaths."""
    from distributed import as_completed

    n = len(values)
    watch = _WorkerWatch(client, say)
    # The job (a few kB) goes with every task, not scattered: tasks then depend on
    # no data held by a worker, and any worker's death costs only its running chunk.
    futures = {
        client.submit(_run_chunk, job, i, values[i * size : (i + 1) * size], pure=False): i
        for i in pending
    }
    try:
        done = as_completed(list(futures))
        next_poll = time.monotonic() + _WATCH_SECONDS
        while not done.is_empty():
            batch = done.next_batch(block=False) if done.has_ready() else []
            if not batch:
                time.sleep(0.05)
            if time.monotonic() >= next_poll:
                watch.poll()
                next_poll = time.monotonic() + _WATCH_SECONDS
            for fut in batch:
                try:
                    i, res = fut.result()
                except Exception as exc:
                    raise SweepFailedError(
                        f"chunk {futures[fut]} failed: {_first_line(exc)}"
                        + (
                            " (its worker died each time it ran)"
                            if type(exc).__name__ == "KilledWorker"
                            else ""
                        )
                    ) from exc
                write(i, res)
                fut.release()
                bar.update(_chunk_len(i, size, n))
                if on_chunk is not None:
                    on_chunk(i)
        watch.poll()
    finally:
        client.cancel(list(futures))


_WATCH_SECONDS = 1.0  # how often the scheduler is asked for its workers


class _WorkerWatch:
    """Reports workers that leave the cluster and their restarts, one line each."""

    def __init__(self, client: Any, say: Callable[[str], None]) -> None:
        self.client, self.say = client, say
        self.known = self._workers() or {}
        self.lost: dict[str, str] = {}  # nanny (or host) -> address of the dead worker

    def _workers(self) -> dict[str, str] | None:
        try:
            info = self.client.scheduler_info()
        except Exception:  # the scheduler is busy or going: ask again later
            return None
        return {
            addr: str(w.get("nanny") or w.get("host") or addr)
            for addr, w in info.get("workers", {}).items()
        }

    def poll(self) -> None:
        now = self._workers()
        if now is None:
            return
        for addr in sorted(self.known.keys() - now.keys()):
            self.say(
                f"worker {addr} died or left the cluster; its chunks in flight are computed again"
            )
            self.lost[self.known[addr]] = addr
        for addr in sorted(now.keys() - self.known.keys()):
            old = self.lost.pop(now[addr], None)
            if old is not None:
                self.say(f"worker {old} restarted as {addr}")
        self.known = now


@contextlib.contextmanager
def _quiet_dask() -> Iterator[None]:
    """Dask's own log lines (heartbeats, closed comms at shutdown) never reach the user:
    the sweep reports what matters itself (worker deaths, failed chunks)."""
    logger = logging.getLogger("distributed")
    saved = [(h, h.level) for h in logger.handlers]
    propagate = logger.propagate
    for handler, _ in saved:
        handler.setLevel(logging.CRITICAL + 1)
    logger.propagate = False
    try:
        yield
    finally:
        for handler, level in saved:
            handler.setLevel(level)
        logger.propagate = propagate


@functools.cache
def _signals_plugin_type() -> type:
    from distributed.diagnostics.plugin import WorkerPlugin

    class _QuietSignals(WorkerPlugin):
        """On a worker of our own cluster: Ctrl-C goes to the client, not the workers."""

        name = "motorider-sweep-signals"

        def setup(self, worker: Any) -> None:
            import signal as _signal
            import threading as _threading

            if _threading.current_thread() is _threading.main_thread():
                _signal.signal(_signal.SIGINT, _signal.SIG_IGN)

    return _QuietSignals


def _quiet_worker_signals(client: Any) -> None:
    """The local workers ignore SIGINT: a Ctrl-C to the process group stops the client,
    which closes the cluster, instead of printing a traceback from every worker."""
    with contextlib.suppress(Exception):
        client.register_plugin(_signals_plugin_type()())


def _chunk_len(index: int, size: int, n: int) -> int:
    """Number of points in chunk ``index``."""
    return max(0, min(size, n - index * size))
