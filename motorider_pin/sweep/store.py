"""The Zarr store and the Dask runner: chunks, resume, reports (see :mod:`motorider_pin.sweep`)."""

from __future__ import annotations

import contextlib
import dataclasses
import errno
import functools
import hashlib
import json
import logging
import os
import shutil
import sys
import time
import uuid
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
from motorider_pin.params.schema import schema_of
from motorider_pin.params.sets import ParameterSet
from motorider_pin.sweep.grid import (
    _FORMAT,
    CRITICAL,
    DEFAULT_CHUNK_SIZE,
    MAX_STABLE_RANGES,
    GridError,
    SweepGrid,
    load_grid,
)
from motorider_pin.sweep.points import PointResults, _parametric_for, compute_points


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


# ================================================================================= store

_STRING = "string"  # a variable-length UTF-8 string variable

#: Variables along ``point``: dims after ``point``, dtype, fill, units, description.
_POINT_VARS: dict[str, tuple[tuple[str, ...], str, Any, str, str]] = {
    "eigenvalue_real": (("speed", "mode"), "f8", np.nan, "1/s", "real part of the eigenvalue"),
    "eigenvalue_imag": (
        ("speed", "mode"),
        "f8",
        np.nan,
        "1/s",
        "imaginary part of the eigenvalue",
    ),
    "frequency_hz": (("speed", "mode"), "f8", np.nan, "Hz", "damped natural frequency |Im|/2pi"),
    "damping_ratio": (
        ("speed", "mode"),
        "f8",
        np.nan,
        "1",
        "damping ratio -Re/|lambda| (NaN at 0)",
    ),
    "mode_label": (("mode",), _STRING, "", "", "label of the tracked mode"),
    "critical_speed": (
        ("critical",),
        "f8",
        np.nan,
        "m/s",
        "first speed where the labelled mode changes stability",
    ),
    "stable_speed_range": (
        ("interval", "bound"),
        "f8",
        np.nan,
        "m/s",
        "self-stable speed ranges (NaN-padded)",
    ),
    "n_stable_ranges": ((), "i4", -1, "1", "number of self-stable speed ranges (-1: none yet)"),
    "status": ((), _STRING, "", "", "ok, invalid (a parameter rule is broken) or failed"),
    "reason": ((), _STRING, "", "", "why the point is invalid or failed"),
}


def _schema(pset: ParameterSet) -> Mapping[str, Any]:
    """Unit and description of each parameter of a set (its convention's schema)."""
    return schema_of(pset.convention, pset.values)


def _string_dtype() -> Any:
    """numpy's variable-length string dtype (numpy >= 2), stored as Zarr ``string``."""
    return np.dtypes.StringDType()


def _import_stack() -> tuple[Any, Any, Any]:
    try:
        import dask.array as da
        import xarray as xr
        import zarr
    except ImportError as exc:
        raise UsageError(
            f"motorider sweep needs dask[distributed], xarray and zarr ({exc.name} is missing): "
            "pip install 'motorider_pin[sweep]'"
        ) from None
    return da, xr, zarr


def _template(grid: SweepGrid, states: Sequence[str], n_modes: int, chunk_size: int) -> Any:
    """The empty store as a lazy xarray Dataset (dask arrays, never computed)."""
    da, xr, _ = _import_stack()
    n, ns = grid.n_points, len(grid.speeds)
    n_chunks = -(-n // chunk_size)
    sizes = {
        "speed": ns,
        "mode": n_modes,
        "critical": len(CRITICAL),
        "interval": MAX_STABLE_RANGES,
        "bound": 2,
    }
    data_vars = {}
    for name, (dims, dtype, fill, units, desc) in _POINT_VARS.items():
        shape = (n, *(sizes[d] for d in dims))
        dt = _string_dtype() if dtype == _STRING else np.dtype(dtype)
        arr = da.full(shape, fill, dtype=dt, chunks=(chunk_size, *shape[1:]))
        attrs = {"long_name": desc, **({"units": units} if units else {})}
        data_vars[name] = (("point", *dims), arr, attrs)
    data_vars[_RECORD] = (
        ("chunk",),
        da.full(n_chunks, "", dtype=_string_dtype(), chunks=1),
        {
            "long_name": "completion record of the chunk (JSON): path, size in bytes and "
            "SHA-256 of the content of every array chunk it wrote"
        },
    )
    data_vars[_FLAG] = (
        ("chunk",),
        da.zeros(n_chunks, dtype="i1", chunks=1),
        {"long_name": "1 once every array of the chunk and its record are written (last)"},
    )
    data_vars["chunk_seconds"] = (
        ("chunk",),
        da.full(n_chunks, np.nan, chunks=1),
        {"long_name": "compute (wall) time of the chunk on its worker", "units": "s"},
    )
    data_vars["chunk_cpu_seconds"] = (
        ("chunk",),
        da.full(n_chunks, np.nan, chunks=1),
        {"long_name": "processor time of the chunk on its worker", "units": "s"},
    )
    schema = _schema(grid.parameters)
    values = grid.values()
    coords: dict[str, Any] = {
        "point": ("point", np.arange(n), {"long_name": "grid point (C order for mode grid)"}),
        "speed": ("speed", grid.speed_array, {"units": "m/s", "long_name": "forward speed"}),
        "mode": ("mode", np.arange(n_modes), {"long_name": "tracked mode (eigen-sweep column)"}),
        "critical": ("critical", np.array(CRITICAL, dtype=_string_dtype())),
        "bound": ("bound", np.array(["start", "stop"], dtype=_string_dtype())),
    }
    for j, name in enumerate(grid.names):
        spec = schema.get(name)
        coords[name] = (
            "point",
            values[:, j],
            {"units": spec.unit, "long_name": spec.description} if spec else {},
        )
    definition = grid.definition()
    attrs = {
        "title": f"motorider eigen-sweep of {grid.parameters.name} over {', '.join(grid.names)}",
        "motorider_sweep_format": _FORMAT,
        "integrity": _INTEGRITY,
        "motorider_pin_version": __version__,
        "fingerprint": grid.fingerprint,
        "grid": json.dumps(definition, sort_keys=True),
        "grid_text": grid.text,
        "grid_origin": grid.origin,
        "grid_mode": grid.mode,
        "grid_shape": list(grid.shape),
        "parameter_names": list(grid.names),
        "method": grid.method,
        "model": grid.parameters.name,
        "model_source": grid.parameters.source,
        "parameter_convention": grid.parameters.convention,
        "states": list(states),
        "chunk_size": chunk_size,
        "n_points": n,
        "n_chunks": n_chunks,
        "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "layout": "points along 'point' (parameters are coordinates on it); chunk i holds "
        "points [i*chunk_size, (i+1)*chunk_size) and is complete iff chunk_complete[i] == 1 "
        "and every file named in chunk_record[i] has its recorded size and checksum; "
        "see motorider_pin.sweep",
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _create_store(path: Path, template: Any) -> None:
    """Write the empty store into a temporary folder beside ``path``, then rename it."""
    tmp = path.parent / f".{path.name}.creating-{uuid.uuid4().hex[:8]}"
    encoding = {name: {"compressors": _compressors()} for name in template.variables}
    try:
        template.to_zarr(
            str(tmp),
            mode="w-",
            compute=False,
            zarr_format=3,
            consolidated=False,
            encoding=encoding,
        )
        _, _, zarr = _import_stack()
        group = zarr.open_group(str(tmp), mode="r+")
        group.attrs["coordinates"] = {name: _digest(group[name][...]) for name in template.coords}
        os.rename(tmp, path)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise StoreAccessError(_os_problem("cannot create the store", path, exc)) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _store_attrs(path: Path, flag: str = "--out") -> dict[str, Any]:
    _, _, zarr = _import_stack()
    if not path.exists():
        raise GridError(f"{flag} {path}: no such store")
    try:
        group = zarr.open_group(str(path), mode="r")
    except Exception:
        raise GridError(f"{flag} {path}: exists and is not a motorider sweep store") from None
    attrs = dict(group.attrs)
    if "motorider_sweep_format" not in attrs or "fingerprint" not in attrs:
        raise GridError(f"{flag} {path}: exists and is not a motorider sweep store")
    return attrs


# ============================================================================= integrity

_RECORD = "chunk_record"  # per chunk: JSON {chunk, points, files: {array: [key, bytes, sha256]}}
_FLAG = "chunk_complete"  # per chunk: 1, written last
#: Per-chunk arrays a chunk writes besides its record and flag (one element per chunk).
_CHUNK_VARS = ("chunk_seconds", "chunk_cpu_seconds")
#: ``integrity`` attribute of stores whose chunks carry completion records with checksums.
_INTEGRITY = 1


class StoreAccessError(Exception):
    """The store cannot be read or written (full disk, read-only or missing permission).

    An environment error, not bad input: the command reports it in one line naming the path
    and exits with status 1; the chunks already complete stay in the store.
    """


class StoreDamagedError(Exception):
    """Damage no resume can repair (an array's metadata): exit 1, one line naming the file."""


class SweepFailedError(RuntimeError):
    """A chunk could not be computed (say, it killed its worker again and again): exit 1."""


def _compressors() -> tuple[Any, ...]:
    """Checksummed compression: zstd with its content checksum, then a CRC-32C of the bytes."""
    from zarr.codecs import Crc32cCodec, ZstdCodec

    return (ZstdCodec(level=3, checksum=True), Crc32cCodec())


def _os_problem(what: str, path: Path | str, exc: OSError) -> str:
    """One line for an operating-system error: what failed, on which file, and why."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    code = f" [{errno.errorcode.get(exc.errno, exc.errno)}]" if exc.errno else ""
    return f"{what} {exc.filename or path}: {reason}{code}"


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def _decode_problem(exc: BaseException) -> str:
    """Why a chunk does not decode, in a few words."""
    text = _first_line(exc)
    if "checksum" in text.lower():
        return "checksum mismatch"
    return text if len(text) <= 100 else text[:97] + "..."


def _digest(data: Any) -> str:
    """SHA-256 of an array's content: shape, then the values (strings length-prefixed)."""
    a = np.asarray(data)
    h = hashlib.sha256(repr(a.shape).encode())
    if a.dtype.kind in "TUSO":
        for item in a.ravel().tolist():
            b = str(item).encode("utf-8", "surrogatepass")
            h.update(len(b).to_bytes(8, "little"))
            h.update(b)
    else:
        h.update(a.dtype.str.encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


@dataclass(frozen=True)
class ChunkDamage:
    """A completed chunk that does not hold what its completion record says.

    Attributes
    ----------
    chunk : int or None
        The chunk; None for a coordinate (parameter values, speeds, ...: not per chunk).
    path : pathlib.Path
        The first damaged file of the chunk (flag, record or array chunk), or the
        coordinate's folder.
    problem : str
        What is wrong with it (missing, truncated, checksum, cannot be decoded).
    others : int
        Further damaged files of the same chunk.
    """

    chunk: int | None
    path: Path
    problem: str
    others: int = 0

    def __str__(self) -> str:
        more = f" (and {self.others} more damaged file{'s' * (self.others > 1)})"
        what = "coordinate" if self.chunk is None else f"chunk {self.chunk}"
        return f"{what}: {self.path}: {self.problem}{more if self.others else ''}"


@dataclass(frozen=True)
class StoreCheck:
    """What :func:`verify_sweep` found.

    Attributes
    ----------
    store : pathlib.Path
        The store.
    n_chunks : int
        Chunks of the sweep.
    complete : tuple of int
        Chunks whose flag, record and files agree (sizes, and checksums when ``checksums``).
    pending : tuple of int
        Chunks not yet computed (no completion flag): a resume computes them.
    damaged : tuple of ChunkDamage
        Completed chunks that fail the check: a resume recomputes them.
    checksums : bool
        Whether the content was read and compared with its checksums (else sizes only).
    coordinates : tuple of ChunkDamage
        Coordinates (parameter values, speeds, ...) that differ from their checksums
        recorded at creation: a resume rewrites them from the grid.
    """

    store: Path
    n_chunks: int
    complete: tuple[int, ...]
    pending: tuple[int, ...]
    damaged: tuple[ChunkDamage, ...]
    checksums: bool = True
    coordinates: tuple[ChunkDamage, ...] = ()

    @property
    def sound(self) -> bool:
        """No damaged chunk or coordinate (pending chunks are not damage)."""
        return not (self.damaged or self.coordinates)

    @property
    def problems(self) -> tuple[ChunkDamage, ...]:
        """Damaged coordinates, then damaged chunks: one line each."""
        return (*self.coordinates, *self.damaged)

    def summary(self) -> str:
        """One line for the terminal."""
        what = "sizes and checksums" if self.checksums else "sizes"
        state = "sound" if self.sound else f"{len(self.problems)} damaged"
        pending = f", {len(self.pending)} pending" if self.pending else ""
        return (
            f"verify: {self.store}: {state} ({len(self.complete)} of {self.n_chunks} chunks "
            f"complete{pending}; {what} checked)"
        )


@dataclass
class _Layout:
    """The arrays of an open store and where each chunk's files are."""

    path: Path
    group: Any
    n: int
    size: int
    arrays: dict[str, Any] = field(default_factory=dict)  # point and per-chunk arrays

    @property
    def n_chunks(self) -> int:
        return -(-self.n // self.size)

    def span(self, index: int) -> slice:
        return slice(index * self.size, min(self.n, (index + 1) * self.size))

    def where(self, name: str, index: int) -> slice:
        """The selection of chunk ``index`` in array ``name`` (its first dimension)."""
        return self.span(index) if name in _POINT_VARS else slice(index, index + 1)

    def key(self, name: str, index: int) -> str:
        """Store key of chunk ``index`` of array ``name``, e.g. ``critical_speed/c/3/0``."""
        arr = self.arrays[name]
        coords = (index, *(0,) * (len(arr.shape) - 1))
        return f"{name}/{arr.metadata.encode_chunk_key(coords)}"

    def file(self, name: str, index: int) -> Path:
        return self.path / self.key(name, index)


def _layout(path: Path, group: Any, attrs: Mapping[str, Any], *, write: bool) -> _Layout:
    """The store's arrays; for writing, every chunk is written (even when all fill value)."""
    lay = _Layout(path, group, int(attrs["n_points"]), int(attrs["chunk_size"]))
    for name in (*_POINT_VARS, *_CHUNK_VARS, _RECORD, _FLAG):
        arr = group[name]
        if write:
            arr = arr.with_config({"write_empty_chunks": True})
        lay.arrays[name] = arr
    return lay


def _read(lay: _Layout, name: str, sel: slice) -> Any:
    """Read a selection; an operating-system error is the environment's, not damage."""
    try:
        return lay.arrays[name][sel]
    except OSError as exc:
        raise StoreAccessError(_os_problem("cannot read the store", lay.path, exc)) from None


def _read_each(lay: _Layout, name: str) -> list[Any]:
    """One value (or the exception reading it) per chunk of a per-chunk array."""
    try:
        return list(_read(lay, name, slice(None)))
    except StoreAccessError:
        raise
    except Exception:  # some chunk does not decode: find which, one by one
        values: list[Any] = []
        for i in range(lay.n_chunks):
            try:
                values.append(_read(lay, name, slice(i, i + 1))[0])
            except StoreAccessError:
                raise
            except Exception as exc:
                values.append(exc)
        return values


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


def _check_record(lay: _Layout, index: int, text: Any) -> tuple[dict[str, Any], str]:
    """The parsed record, or ({}, the problem)."""
    if isinstance(text, Exception):
        return {}, f"completion record cannot be decoded ({_decode_problem(text)})"
    if not str(text):
        return {}, "completion record missing (the flag says complete)"
    try:
        rec = json.loads(str(text))
        files = rec["files"]
        ok = rec["chunk"] == index and isinstance(files, dict)
    except (ValueError, KeyError, TypeError):
        ok = False
    if not ok:
        return {}, "completion record is not valid"
    return rec, ""


def _gather(calls: Sequence[tuple[Any, str, Any, Any]]) -> list[Any]:
    """Run Zarr reads ``(array, "get", selection, None)`` and writes ``(array, "set",
    selection, value)`` concurrently in Zarr's event loop: each result, or its exception."""
    import asyncio

    from zarr.core.sync import sync

    async def run() -> list[Any]:
        coros = [
            arr.async_array.getitem(sel) if op == "get" else arr.async_array.setitem(sel, value)
            for arr, op, sel, value in calls
        ]
        return await asyncio.gather(*coros, return_exceptions=True)

    return sync(run())


#: Chunks whose content is read at once by a check (bounded memory, concurrent reads).
_CHECK_BATCH = 32


def _inspect(lay: _Layout, *, checksums: bool) -> StoreCheck:
    """Check every completed chunk against its completion record (no computation)."""
    flags = _read_each(lay, _FLAG)
    records: list[Any] | None = None
    pending: list[int] = []
    problems: dict[int, dict[str, tuple[Path, str]]] = {}  # chunk -> array -> problem
    to_read: list[tuple[int, str, str]] = []  # (chunk, array, recorded digest)
    expected = (*_POINT_VARS, *_CHUNK_VARS)
    for i, flag in enumerate(flags):
        if isinstance(flag, Exception):
            problem = f"completion flag cannot be decoded ({_decode_problem(flag)})"
            problems[i] = {_FLAG: (lay.file(_FLAG, i), problem)}
            continue
        if int(flag) == 0:
            pending.append(i)
            continue
        if int(flag) != 1:
            problems[i] = {_FLAG: (lay.file(_FLAG, i), f"completion flag holds {flag}")}
            continue
        if records is None:
            records = _read_each(lay, _RECORD)
        rec, problem = _check_record(lay, i, records[i])
        if problem:
            problems[i] = {_RECORD: (lay.file(_RECORD, i), problem)}
            continue
        found = problems.setdefault(i, {})
        for name in expected:
            entry = rec["files"].get(name)
            file = lay.file(name, i)
            if not (isinstance(entry, list) and len(entry) == 3 and entry[0] == lay.key(name, i)):
                found[name] = (file, "not in the completion record")
                continue
            try:
                size = file.stat().st_size
            except FileNotFoundError:
                found[name] = (file, "missing")
                continue
            except OSError as exc:
                raise StoreAccessError(_os_problem("cannot read", file, exc)) from None
            if size != entry[1]:
                kind = "truncated" if size < entry[1] else "longer than written"
                found[name] = (file, f"{size} bytes, {entry[1]} recorded ({kind})")
            elif checksums:
                to_read.append((i, name, entry[2]))
    per_batch = _CHECK_BATCH * len(expected)
    for start in range(0, len(to_read), per_batch):
        batch = to_read[start : start + per_batch]
        calls = [(lay.arrays[name], "get", lay.where(name, i), None) for i, name, _ in batch]
        for (i, name, digest), data in zip(batch, _gather(calls), strict=True):
            file = lay.file(name, i)
            if isinstance(data, OSError):
                raise StoreAccessError(_os_problem("cannot read", file, data))
            if isinstance(data, Exception):  # the codecs' own checksums (CRC-32C, zstd)
                problems[i][name] = (file, f"cannot be decoded ({_decode_problem(data)})")
            elif _digest(data) != digest:
                problems[i][name] = (file, "content differs from its checksum in the record")
    order = (_FLAG, _RECORD, *expected)
    complete: list[int] = []
    damaged: list[ChunkDamage] = []
    for i in range(lay.n_chunks):
        found = problems.get(i)
        if found:
            first, *others = (found[name] for name in order if name in found)
            damaged.append(ChunkDamage(i, *first, others=len(others)))
        elif found is not None:
            complete.append(i)
    return StoreCheck(
        lay.path, lay.n_chunks, tuple(complete), tuple(pending), tuple(damaged), checksums
    )


def _open_checked(path: Path, mode: str, flag: str = "--out") -> tuple[Any, dict[str, Any]]:
    """The store's group and attributes; refuses stores without completion records."""
    _, _, zarr = _import_stack()
    attrs = _store_attrs(path, flag)
    if attrs.get("integrity") != _INTEGRITY:
        raise GridError(
            f"{path}: made by an older motorider_pin, without chunk checksums; "
            "compute it again into a new store"
        )
    try:
        group = zarr.open_group(str(path), mode=mode)
    except OSError as exc:
        raise StoreAccessError(_os_problem("cannot open the store", path, exc)) from None
    for name in (*_POINT_VARS, *_CHUNK_VARS, _RECORD, _FLAG, *attrs.get("coordinates", {})):
        try:
            group[name]
        except OSError as exc:
            raise StoreAccessError(_os_problem("cannot open", path / name, exc)) from None
        except Exception as exc:
            raise StoreDamagedError(
                f"{path / name / 'zarr.json'}: the array's metadata is damaged "
                f"({_decode_problem(exc)}); no resume repairs that: compute the sweep again "
                "into a new store"
            ) from None
    return group, attrs


def _check_coordinates(path: Path, group: Any, attrs: Mapping[str, Any]) -> list[ChunkDamage]:
    """Coordinates (parameters, speeds, ...) against the digests recorded at creation."""
    damaged = []
    for name, digest in attrs.get("coordinates", {}).items():
        try:
            data = group[name][...]
        except OSError as exc:
            raise StoreAccessError(_os_problem("cannot read", path / name, exc)) from None
        except Exception as exc:
            damaged.append(
                ChunkDamage(None, path / name, f"cannot be decoded ({_decode_problem(exc)})")
            )
            continue
        if _digest(data) != digest:
            damaged.append(ChunkDamage(None, path / name, "content differs from its checksum"))
    return damaged


def verify_sweep(store: str | Path, *, checksums: bool = True) -> StoreCheck:
    """Check a sweep store without computing anything.

    Every chunk with a completion flag must have a readable completion record, and every
    array chunk named in it must exist with the recorded size and (with ``checksums``)
    decode, through the codecs' own checksums, to content with the recorded SHA-256.

    Parameters
    ----------
    store : str or pathlib.Path
        The store folder.
    checksums : bool, optional
        Also read the content and compare checksums (default); else sizes only (fast).

    Returns
    -------
    StoreCheck

    Raises
    ------
    GridError
        If ``store`` is not a sweep store (or one made without completion records).
    StoreAccessError
        If the store cannot be read (permissions, I/O errors).
    StoreDamagedError
        If an array's metadata is damaged (a store no resume repairs).
    """
    path = Path(store)
    group, attrs = _open_checked(path, "r", "--verify")
    check = _inspect(_layout(path, group, attrs, write=False), checksums=checksums)
    coordinates = tuple(_check_coordinates(path, group, attrs))
    return dataclasses.replace(check, coordinates=coordinates)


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


def open_sweep(store: str | Path, *, checksums: bool = False) -> Any:
    """Open a sweep store as an :class:`xarray.Dataset` (lazy, Dask-backed).

    Completed chunks are checked against their completion records first: file sizes (cheap,
    no data read) and, with ``checksums``, the content (as :func:`verify_sweep`). Points of
    chunks that are not complete have ``status`` ``pending``, those of damaged chunks
    ``damaged``; both read as fill values (NaN, ``''``, -1) and ``complete`` (point) is
    False for them. A resume (:func:`run_sweep`) recomputes both.

    Parameters
    ----------
    store : str or pathlib.Path
        The store folder.
    checksums : bool, optional
        Also compare the content of every chunk with its checksum (reads the whole store).

    Raises
    ------
    GridError
        If ``store`` is not a sweep store.
    StoreAccessError
        If the store cannot be read.
    StoreDamagedError
        If a coordinate or an array's metadata is damaged.
    """
    da, xr, _ = _import_stack()
    path = Path(store)
    group, attrs = _open_checked(path, "r", "store")
    for damage in _check_coordinates(path, group, attrs):
        raise StoreDamagedError(f"{damage}; run the sweep again to repair it")
    lay = _layout(path, group, attrs, write=False)
    check = _inspect(lay, checksums=checksums)
    size, n = lay.size, lay.n
    good = np.zeros(check.n_chunks, dtype=bool)
    good[list(check.complete)] = True
    try:
        status = np.asarray(_read(lay, "status", slice(None))).astype(object)
    except StoreAccessError:
        raise
    except Exception:  # some status chunk does not decode: read by chunk, name it damaged
        status = np.full(n, "", dtype=object)
        for i in np.flatnonzero(good):
            try:
                status[lay.span(i)] = np.asarray(_read(lay, "status", lay.span(i)))
            except StoreAccessError:
                raise
            except Exception:
                good[i] = False
    labels = np.where(good, "", "pending").astype(object)
    labels[[d.chunk for d in check.damaged]] = "damaged"
    labels[[i for i in check.complete if not good[i]]] = "damaged"  # status does not decode
    try:
        ds = xr.open_zarr(str(path), consolidated=False)
    except OSError as exc:
        raise StoreAccessError(_os_problem("cannot read the store", path, exc)) from None
    for name, (_, _, fill, _, _) in _POINT_VARS.items():  # chunks not complete: fill values
        ds[name] = _only_blocks(da, ds[name], good, fill)
    mask = np.repeat(good, size)[:n]
    status[~mask] = np.repeat(labels, size)[:n][~mask]
    ds["status"] = ("point", status.astype(_string_dtype()), ds["status"].attrs)
    ds["complete"] = ("point", mask, {"long_name": "the point's chunk is complete"})
    ds[_FLAG] = ("chunk", good.astype("i1"), ds[_FLAG].attrs)
    order = [*_POINT_VARS, "complete", _FLAG, "chunk_seconds", "chunk_cpu_seconds"]
    return ds[[name for name in order if name in ds.data_vars]]


def _only_blocks(da: Any, var: Any, good: np.ndarray, fill: Any) -> Any:
    """``var`` (dask, one block per chunk along ``point``) with bad blocks as fill values."""
    if good.all():
        return var
    data = var.data
    if data.numblocks[0] != good.size:
        size = -(-data.shape[0] // good.size)
        data = data.rechunk({0: size})
    blocks = [
        data.blocks[i]
        if ok
        else da.full(data.blocks[i].shape, fill, dtype=data.dtype, chunks=data.blocks[i].shape)
        for i, ok in enumerate(good)
    ]
    return var.copy(data=da.concatenate(blocks, axis=0))


def base_parameter_set(ds: Any) -> ParameterSet:
    """The base parameter set a sweep store was made from (from its ``grid`` attribute).

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`open_sweep`.

    Raises
    ------
    motorider_pin.params.schema.ParameterError
        If the stored values break a rule of this version's parameter checks.
    """
    model = json.loads(ds.attrs["grid"])["model"]
    pset = ParameterSet(
        model["name"], model["convention"], dict(model["values"]), model.get("source", "")
    )
    if model.get("options") and hasattr(pset, "with_options"):
        pset = pset.with_options(**model["options"])
    return pset.with_overrides({})


def as_grid(ds: Any) -> Any:
    """Reshape a ``mode: grid`` sweep to one dimension per swept parameter.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`open_sweep`.

    Returns
    -------
    xarray.Dataset
        Point variables with dimensions ``(*parameter_names, ...)`` instead of ``point``.

    Raises
    ------
    ValueError
        If the sweep's mode is not ``grid``.
    """
    if ds.attrs.get("grid_mode") != "grid":
        raise ValueError("as_grid needs a sweep of mode grid; use the 'point' dimension")
    names = list(ds.attrs["parameter_names"])
    per_chunk = ["chunk_complete", "chunk_seconds", "chunk_cpu_seconds", "point"]
    point_only = ds.drop_vars(per_chunk, errors="ignore")
    if len(names) == 1:
        return point_only.swap_dims(point=names[0])
    return point_only.set_index(point=names).unstack("point").transpose(*names, ...)


# ================================================================================ running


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

    say = warn if warn is not None else _warn_stderr
    n = grid.n_points
    repaired: list[int] = []
    lay: _Layout | None = None
    if path.exists():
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
        for damage in check.damaged:  # one line per chunk, then its files go
            say(f"{damage}; recomputing the chunk")
            _clear_chunk(lay, damage.chunk)
            repaired.append(damage.chunk)
        pending = sorted([*check.pending, *repaired])
        n_modes = int(group["mode"].shape[0])
        if pending and grid.method == "parametric":
            _probe(grid)  # refuse a model the parametric method does not reproduce, before work
        states = None
    else:
        size = requested or DEFAULT_CHUNK_SIZE
        states, n_modes = _probe(grid)
        pending = list(range(-(-n // size)))
    n_chunks = -(-n // size)
    computed: list[int] = []
    job = _Job(grid.parameters, grid.names, grid.speeds, grid.method, n_modes, _CODE)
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
            if lay is None:
                _create_store(path, _template(grid, states or (), n_modes, size))
                group, attrs = _open_checked(path, "r+")
                lay = _layout(path, group, attrs, write=True)

            def write(index: int, res: PointResults) -> None:
                _write_chunk(lay, index, res)
                computed.append(index)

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
    t_end = time.perf_counter()
    status = np.asarray(_read(lay, "status", slice(None)))
    final = np.asarray(_read(lay, _FLAG, slice(None))) == 1
    mask = np.repeat(final, size)[:n]
    counts = {k: int(np.sum((status == k) & mask)) for k in ("ok", "invalid", "failed")}
    return SweepReport(
        store=path,
        n_points=n,
        n_speeds=len(grid.speeds),
        n_chunks=n_chunks,
        chunk_size=size,
        computed=tuple(sorted(computed)),
        skipped=n_chunks - len(pending),
        counts=counts,
        workers=n_workers,
        method=grid.method,
        seconds=t_end - t_start,
        compute_seconds=(t_end - t_compute) if pending else 0.0,
        repaired=tuple(sorted(repaired)),
    )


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


# ==================================================================================== CLI
