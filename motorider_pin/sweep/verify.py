"""Damage detection and reading of a sweep store: every completed chunk checked against its
completion record (sizes, and content against its SHA-256 and the codecs' checksums), the
coordinates against their digests (:func:`verify_sweep`); the store opened as an xarray Dataset
with damaged and pending chunks as fill values (:func:`open_sweep`), reshaped to the grid
(:func:`as_grid`), its base parameter set. See :mod:`motorider_pin.sweep`.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from motorider_pin.params.sets import ParameterSet
from motorider_pin.sweep.grid import GridError
from motorider_pin.sweep.schema import (
    _CHUNK_VARS,
    _FLAG,
    _INTEGRITY,
    _POINT_VARS,
    _RECORD,
    StoreAccessError,
    _decode_problem,
    _digest,
    _gather,
    _import_stack,
    _Layout,
    _layout,
    _os_problem,
    _read,
    _store_attrs,
    _string_dtype,
)

__all__ = [
    "ChunkDamage",
    "StoreCheck",
    "StoreDamagedError",
    "as_grid",
    "base_parameter_set",
    "open_sweep",
    "verify_sweep",
]


class StoreDamagedError(Exception):
    """Damage no resume can repair (an array's metadata): exit 1, one line naming the file."""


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
