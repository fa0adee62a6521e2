"""The sweep store's layout: its variables (along ``point`` and per chunk) with units and
descriptions, the empty store as a lazy xarray template and its creation (written beside the
target, then renamed), its attributes, the SHA-256 digests of array content, where each chunk's
files are (``_Layout``), and the Zarr reads and writes every part shares. See
:mod:`motorider_pin.sweep`.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import time
import uuid
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from motorider_pin import __version__
from motorider_pin.errors import UsageError
from motorider_pin.params.schema import schema_of
from motorider_pin.params.sets import ParameterSet
from motorider_pin.sweep.grid import _FORMAT, CRITICAL, MAX_STABLE_RANGES, GridError, SweepGrid

__all__ = ["StoreAccessError"]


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
    data_vars = _data_vars(da, grid.n_points, len(grid.speeds), n_modes, chunk_size)
    coords = _coordinates(grid, n_modes)
    return xr.Dataset(data_vars, coords=coords, attrs=_attributes(grid, states, chunk_size))


def _data_vars(da: Any, n: int, ns: int, n_modes: int, chunk_size: int) -> dict[str, Any]:
    """The store's variables, all fill values: along ``point`` (``n`` points, ``ns`` speeds,
    ``n_modes`` modes), chunked by ``chunk_size`` points, then one element per chunk."""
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
    return data_vars


def _coordinates(grid: SweepGrid, n_modes: int) -> dict[str, Any]:
    """Point index, speeds [m/s], modes, and each swept parameter's values along ``point``
    with its unit and description."""
    n = grid.n_points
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
    return coords


def _attributes(grid: SweepGrid, states: Sequence[str], chunk_size: int) -> dict[str, Any]:
    """The store's attributes: format, grid definition and fingerprint, sizes, layout."""
    n = grid.n_points
    n_chunks = -(-n // chunk_size)
    definition = grid.definition()
    return {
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
