"""Grid files: parsing and validation of a parameter study (see :mod:`motorider_pin.sweep`)."""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from motorider_pin.errors import UsageError
from motorider_pin.formats import did_you_mean, finite_number, parse_speeds, yaml_syntax_error
from motorider_pin.params.parse import available_sets, load_parameter_set
from motorider_pin.params.schema import OPTIONS, ParameterError
from motorider_pin.params.sets import ParameterSet

#: Critical speeds stored per point (dimension ``critical``), as eigen_sweep reports them.
CRITICAL: tuple[str, ...] = ("weave", "capsize", "wobble")
#: Self-stable speed ranges stored per point (dimension ``interval``); more are counted only.
MAX_STABLE_RANGES = 4
#: Methods of computing a point (see the module docstring).
METHODS: tuple[str, ...] = ("exact", "parametric")
MODES: tuple[str, ...] = ("grid", "list", "random")
DEFAULT_CHUNK_SIZE = 32
#: Largest number of points of one sweep (one store).
MAX_POINTS = 100_000_000
_FORMAT = 1
_TOP_KEYS = (
    "model",
    "speeds",
    "mode",
    "method",
    "chunk_size",
    "parameters",
    "sample",
    "name",
    "description",
    *OPTIONS,
)


class GridError(UsageError):
    """A grid file or sweep request is unusable; the message is one line (exit status 2)."""


# =============================================================================== grid files


@dataclass(frozen=True)
class _Node:
    """A YAML node with its 1-based line: mapping (dict), sequence (list), scalar text, None."""

    value: Any
    line: int


def _read_nodes(text: str, origin: str) -> _Node:
    """Parse YAML text into :class:`_Node` trees, keeping scalars as written (YAML 1.1 would
    read ``1:10:21`` as a base-60 integer and ``1e-3`` as a string)."""
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as exc:
        raise GridError(yaml_syntax_error(origin, exc)) from None
    if root is None:
        raise GridError(f"{origin}: the grid file is empty")

    def convert(node: yaml.Node, depth: int = 0) -> _Node:
        line = node.start_mark.line + 1
        if depth > 50:
            raise GridError(f"{origin}:{line}: nested too deeply")
        if isinstance(node, yaml.MappingNode):
            out: dict[str, _Node] = {}
            for k, v in node.value:
                if not isinstance(k, yaml.ScalarNode):
                    raise GridError(f"{origin}:{k.start_mark.line + 1}: keys must be plain names")
                key = str(k.value)
                if key in out:
                    raise GridError(f"{origin}:{k.start_mark.line + 1}: duplicate key '{key}'")
                out[key] = convert(v, depth + 1)
            keyed = {str(k.value): k.start_mark.line + 1 for k, _ in node.value}
            return _Node(_KeyedDict(out, keyed), line)
        if isinstance(node, yaml.SequenceNode):
            return _Node([convert(v, depth + 1) for v in node.value], line)
        if node.tag.endswith(":null"):
            return _Node(None, line)
        return _Node(str(node.value), line)

    return convert(root)


class _KeyedDict(dict):
    """A dict of nodes that also knows the line of each key."""

    def __init__(self, items: Mapping[str, _Node], key_lines: Mapping[str, int]) -> None:
        super().__init__(items)
        self.key_lines = dict(key_lines)


def _key_line(node: _Node, key: str) -> int:
    lines = getattr(node.value, "key_lines", {})
    return int(lines.get(key, node.line))


def _number(node: _Node, where: str, what: str) -> float:
    text = node.value
    if not isinstance(text, str):
        raise GridError(f"{where}:{node.line}: {what} must be a number, got {_show(node)}")
    try:
        return finite_number(text.replace("_", ""))
    except ValueError as exc:
        got = text if str(exc) == "must be finite" else repr(text)
        raise GridError(f"{where}:{node.line}: {what} {exc}, got {got}") from None


def _choice(node: _Node, allowed, origin: str, what: str) -> str:
    """The node's value if it is one of ``allowed``, else a one-line :class:`GridError`."""
    if node.value not in allowed:
        raise GridError(
            f"{origin}:{node.line}: {what} must be one of {', '.join(allowed)}, "
            f"got {_show(node)}"
        )
    return node.value


def _integer(node: _Node, where: str, what: str, minimum: int) -> int:
    text = node.value
    if not isinstance(text, str) or not re.fullmatch(r"[+-]?[0-9][0-9_]*", text.strip()):
        raise GridError(f"{where}:{node.line}: {what} must be an integer, got {_show(node)}")
    val = int(text.replace("_", ""))
    if val < minimum:
        raise GridError(f"{where}:{node.line}: {what} must be >= {minimum}, got {val}")
    return val


def _show(node: _Node) -> str:
    if isinstance(node.value, dict):
        return "a mapping"
    if isinstance(node.value, list):
        return "a list"
    return "nothing" if node.value is None else repr(node.value)


def _close_matches(name: str, names: Sequence[str]) -> str:
    same = [n for n in names if n.lower() == name.lower()]
    close = (
        same
        + [
            n
            for n in difflib.get_close_matches(name, list(names), n=3, cutoff=0.5)
            if n not in same
        ][: 3 - len(same)]
    )
    if close:
        return "close matches: " + ", ".join(close)
    return "parameters: " + ", ".join(names)


@dataclass(frozen=True)
class SweepGrid:
    """A validated parameter grid: model, speeds and the values of the swept parameters.

    Build with :func:`load_grid` or :func:`parse_grid`.

    Attributes
    ----------
    model : str
        The model as written in the grid file (shipped set name or parameter file path).
    parameters : ParameterSet
        The base parameter set, loaded and validated; points override some of its values.
    speeds : tuple of float
        Forward speeds [m/s], at least two, distinct, finite.
    mode : {'grid', 'list', 'random'}
        Cartesian product of the axes, zipped axes, or uniform random samples.
    names : tuple of str
        Swept parameters, in the set's own convention (SI units, see ``SCHEMAS``).
    axes : tuple of tuple of float
        Per name: its values (``grid``, ``list``) or its ``(low, high)`` range (``random``).
    samples : int
        Number of random points (``random``), else 0.
    seed : int
        Seed of ``numpy.random.default_rng`` (``random``), else 0.
    method : {'exact', 'parametric'}
        How each point is computed (module docstring).
    chunk_size : int or None
        Points per task if the grid file sets it.
    origin : str
        Where the grid came from, for messages.
    text : str
        The grid file's text, kept in the store for provenance.
    """

    model: str
    parameters: ParameterSet
    speeds: tuple[float, ...]
    mode: str
    names: tuple[str, ...]
    axes: tuple[tuple[float, ...], ...]
    samples: int = 0
    seed: int = 0
    method: str = "exact"
    chunk_size: int | None = None
    origin: str = "<grid>"
    text: str = field(default="", repr=False, compare=False)

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape: one length per parameter (``grid``), else ``(n_points,)``."""
        if self.mode == "grid":
            return tuple(len(a) for a in self.axes)
        if self.mode == "list":
            return (len(self.axes[0]),)
        return (self.samples,)

    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(np.prod(self.shape, dtype=np.int64))

    @property
    def speed_array(self) -> np.ndarray:
        """Speeds as an array, shape (n_speeds,) [m/s]."""
        return np.array(self.speeds, dtype=float)

    def values(self, start: int = 0, stop: int | None = None) -> np.ndarray:
        """Parameter values of points ``start:stop``, shape (n, len(names)) [SI].

        Grid points are in C order (the first parameter varies slowest); random points are
        ``low + (high - low) * U`` with ``U = default_rng(seed).random((samples, n_names))``.
        """
        stop = self.n_points if stop is None else min(stop, self.n_points)
        idx = np.arange(start, max(start, stop))
        if self.mode == "grid":
            sub = np.unravel_index(idx, self.shape)
            return np.column_stack([np.asarray(a)[s] for a, s in zip(self.axes, sub, strict=True)])
        if self.mode == "list":
            return np.column_stack([np.asarray(a)[idx] for a in self.axes])
        u = np.random.default_rng(self.seed).random((self.samples, len(self.names)))
        lo = np.array([a[0] for a in self.axes])
        hi = np.array([a[1] for a in self.axes])
        return (lo + (hi - lo) * u)[idx]

    def definition(self) -> dict[str, Any]:
        """Everything that determines the results, as plain JSON data (stored in the store)."""
        d: dict[str, Any] = {
            "format": _FORMAT,
            "model": {
                "name": self.parameters.name,
                "convention": self.parameters.convention,
                "source": self.parameters.source,
                "values": self.parameters.as_dict(),
                "options": dict(getattr(self.parameters, "options", None) or {}),
            },
            "speeds": list(self.speeds),
            "mode": self.mode,
            "method": self.method,
            "parameters": {n: list(a) for n, a in zip(self.names, self.axes, strict=True)},
        }
        if self.mode == "random":
            d["samples"] = self.samples
            d["seed"] = self.seed
        return d

    @property
    def fingerprint(self) -> str:
        """SHA-256 of :meth:`definition` (canonical JSON): equal grids, equal fingerprints."""
        text = json.dumps(self.definition(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def with_method(self, method: str) -> SweepGrid:
        """The same grid computed by another method."""
        if method not in METHODS:
            raise GridError(f"--method {method}: expected one of {', '.join(METHODS)}")
        return dataclasses.replace(self, method=method)


def load_grid(path: str | Path) -> SweepGrid:
    """Read and validate a grid file (YAML or JSON); see the module docstring for the format.

    Raises
    ------
    GridError
        If the file cannot be read or breaks a rule (message: one line with file and line).
    motorider_pin.params.schema.ParameterError
        If the model cannot be loaded.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise GridError(f"{path}: cannot read the grid file: {exc}") from None
    return parse_grid(text, str(path), base_dir=path.parent)


def _resolve_model(model: str, base_dir: Path | None) -> str:
    if model in available_sets() or base_dir is None or Path(model).is_absolute():
        return model
    beside = base_dir / model
    return str(beside) if beside.is_file() else model


def parse_grid(text: str, origin: str = "<grid>", base_dir: Path | None = None) -> SweepGrid:
    """Parse and validate a grid document.

    Parameters
    ----------
    text : str
        YAML (or JSON) text.
    origin : str
        Name used in messages (the file path).
    base_dir : pathlib.Path, optional
        Folder that a relative ``model:`` path is looked up in first (then the working
        folder).

    Raises
    ------
    GridError, motorider_pin.params.schema.ParameterError
        One line naming the file, line and problem.
    """
    root = _read_nodes(text, origin)
    model, pset = _read_model(root, origin, base_dir)
    doc: dict[str, _Node] = root.value
    speeds = _parse_speeds(doc.get("speeds"), origin)
    method = "exact"
    if "method" in doc:
        method = _choice(doc["method"], METHODS, origin, "method")
    chunk_size = None
    if "chunk_size" in doc:
        chunk_size = _integer(doc["chunk_size"], origin, "chunk_size", 1)

    if "mode" in doc:
        mode = _choice(doc["mode"], MODES, origin, "mode")
    else:
        mode = "random" if "sample" in doc else "grid"
    samples, seed = 0, 0
    if mode == "random":
        samples, seed, names, axes = _random_axes(root, pset, origin)
    else:
        names, axes = _listed_axes(root, pset, origin, mode)
    shape = (
        [len(a) for a in axes] if mode == "grid" else [len(axes[0]) if mode == "list" else samples]
    )
    if math.prod(shape) > MAX_POINTS:
        raise GridError(
            f"{origin}: the grid has {math.prod(shape):,} points, more than {MAX_POINTS:,}; "
            "split it into several sweeps"
        )
    return SweepGrid(
        model=model,
        parameters=pset,
        speeds=tuple(float(v) for v in speeds),
        mode=mode,
        names=tuple(names),
        axes=tuple(axes),
        samples=samples,
        seed=seed,
        method=method,
        chunk_size=chunk_size,
        origin=origin,
        text=text,
    )


def _read_model(root: _Node, origin: str, base_dir: Path | None) -> tuple[str, ParameterSet]:
    """The grid document's top-level keys checked, and its model with the options it sets."""
    if not isinstance(root.value, dict):
        raise GridError(f"{origin}:{root.line}: a grid file must hold a mapping at its top level")
    doc: dict[str, _Node] = root.value
    for key in doc:
        if key not in _TOP_KEYS:
            hint = did_you_mean(key, _TOP_KEYS)  # any case: 'Speeds', 'SPEEDS' -> 'speeds'
            also = f"did you mean '{hint[0]}'?" if hint else f"allowed: {', '.join(_TOP_KEYS)}"
            raise GridError(f"{origin}:{_key_line(root, key)}: unknown key '{key}' ({also})")
    if "model" not in doc:
        raise GridError(f"{origin}: missing 'model:' (a shipped set or a parameter file)")
    mnode = doc["model"]
    if not isinstance(mnode.value, str) or not mnode.value.strip():
        raise GridError(f"{origin}:{mnode.line}: 'model' must be a set name or a file path")
    model = mnode.value.strip()
    try:
        pset = load_parameter_set(_resolve_model(model, base_dir))
    except ParameterError as exc:
        raise ParameterError(f"{origin}:{mnode.line}: model: {exc}") from None

    for key in OPTIONS:  # rider, tyre, hand_closure: as the command line's options
        if key in doc:
            node = doc[key]
            _choice(node, OPTIONS[key], origin, key)
            try:
                pset = pset.with_options(**{key: node.value})
            except ParameterError as exc:
                msg = str(exc).split(": ", 1)[-1]
                raise GridError(f"{origin}:{node.line}: {key}: {msg}") from None
    return model, pset


def _check_name(pset: ParameterSet, name: str, line: int, origin: str) -> None:
    """A swept name is a parameter of the set (else the set's own explanation, and the
    names close to it)."""
    if name in pset.values:
        return
    try:  # the set's own rule for names, for its explanation
        pset.with_overrides({name: 0.0})
    except ParameterError as exc:
        detail = _strip_set(str(exc))
    else:
        return
    extra = "" if "unknown parameter" in detail else f" ({detail})"
    what = f"the {pset.convention} set '{pset.name}'"
    raise GridError(
        f"{origin}:{line}: unknown parameter '{name}' for {what}{extra}; "
        f"{_close_matches(name, list(pset.values))}"
    )


def _random_axes(
    root: _Node, pset: ParameterSet, origin: str
) -> tuple[int, int, list[str], list[tuple[float, ...]]]:
    """Mode random: the number of samples, the seed, and each parameter's [low, high]."""
    doc: dict[str, _Node] = root.value
    seed = 0
    names: list[str] = []
    axes: list[tuple[float, ...]] = []
    if "parameters" in doc:
        raise GridError(
            f"{origin}:{_key_line(root, 'parameters')}: mode random takes its ranges from "
            "'sample: {n, seed, parameters: {name: [low, high]}}', not 'parameters:'"
        )
    if "sample" not in doc:
        raise GridError(f"{origin}: mode random needs a 'sample:' block (n, seed, parameters)")
    snode = doc["sample"]
    if not isinstance(snode.value, dict):
        raise GridError(f"{origin}:{snode.line}: 'sample' must be a mapping (n, seed, parameters)")
    for key in snode.value:
        if key not in ("n", "seed", "parameters"):
            raise GridError(
                f"{origin}:{_key_line(snode, key)}: unknown key 'sample.{key}' "
                "(allowed: n, seed, parameters)"
            )
    if "n" not in snode.value:
        raise GridError(f"{origin}:{snode.line}: 'sample' needs 'n', the number of points")
    samples = _integer(snode.value["n"], origin, "sample.n", 1)
    if "seed" in snode.value:
        seed = _integer(snode.value["seed"], origin, "sample.seed", 0)
    pnode = snode.value.get("parameters")
    if pnode is None or not isinstance(pnode.value, dict) or not pnode.value:
        line = pnode.line if pnode is not None else snode.line
        raise GridError(
            f"{origin}:{line}: 'sample.parameters' must map parameter names to [low, high]"
        )
    for name, node in pnode.value.items():
        _check_name(pset, name, _key_line(pnode, name), origin)
        if not isinstance(node.value, list) or len(node.value) != 2:
            raise GridError(
                f"{origin}:{node.line}: parameter '{name}': a random range is [low, high], "
                f"got {_show(node)}"
            )
        lo = _number(node.value[0], origin, f"parameter '{name}' low")
        hi = _number(node.value[1], origin, f"parameter '{name}' high")
        if not lo < hi:
            raise GridError(
                f"{origin}:{node.line}: parameter '{name}': bad range, low {lo!r} must be "
                f"below high {hi!r}"
            )
        names.append(name)
        axes.append((lo, hi))
    return samples, seed, names, axes


def _listed_axes(
    root: _Node, pset: ParameterSet, origin: str, mode: str
) -> tuple[list[str], list[tuple[float, ...]]]:
    """Modes grid and list: each parameter's values (list: zipped, equal numbers)."""
    doc: dict[str, _Node] = root.value
    names: list[str] = []
    axes: list[tuple[float, ...]] = []
    if "sample" in doc:
        raise GridError(
            f"{origin}:{_key_line(root, 'sample')}: 'sample:' needs mode random "
            f"(this grid has mode {mode})"
        )
    pnode = doc.get("parameters")
    if pnode is None or pnode.value is None or (isinstance(pnode.value, dict) and not pnode.value):
        raise GridError(
            f"{origin}:{pnode.line if pnode else root.line}: empty grid: 'parameters:' "
            "must name at least one parameter to sweep"
        )
    if not isinstance(pnode.value, dict):
        raise GridError(f"{origin}:{pnode.line}: 'parameters' must map names to values")
    for name, node in pnode.value.items():
        _check_name(pset, name, _key_line(pnode, name), origin)
        names.append(name)
        axes.append(_parse_axis(name, node, origin, mode))
    if mode == "list":
        lengths = {len(a) for a in axes}
        if len(lengths) > 1:
            desc = ", ".join(f"{n}: {len(a)}" for n, a in zip(names, axes, strict=True))
            raise GridError(
                f"{origin}:{_key_line(root, 'parameters')}: mode list zips the parameters, "
                "which need equal "
                f"numbers of values ({desc})"
            )
    return names, axes


def _parse_speeds(node: _Node | None, origin: str) -> np.ndarray:
    if node is None:
        raise GridError(f"{origin}: missing 'speeds:' (START:STOP:N or a list, m/s)")
    if isinstance(node.value, str):
        try:
            speeds = parse_speeds(node.value.strip())
        except UsageError as exc:
            msg = str(exc).split(": ", 1)[-1]
            raise GridError(f"{origin}:{node.line}: speeds {node.value}: {msg}") from None
    elif isinstance(node.value, list):
        speeds = np.array([_number(v, origin, "a speed") for v in node.value])
    else:
        raise GridError(f"{origin}:{node.line}: speeds must be START:STOP:N or a list [m/s]")
    if speeds.size < 2:
        raise GridError(f"{origin}:{node.line}: speeds: at least two speeds are needed")
    if np.unique(speeds).size != speeds.size:
        raise GridError(f"{origin}:{node.line}: speeds must be distinct")
    if speeds.min() < 0.0:
        raise GridError(
            f"{origin}:{node.line}: negative speeds (running backwards) are not modelled"
        )
    return speeds


def _parse_axis(name: str, node: _Node, origin: str, mode: str) -> tuple[float, ...]:
    what = f"parameter '{name}'"
    if isinstance(node.value, list):
        if not node.value:
            raise GridError(f"{origin}:{node.line}: {what}: empty grid: no values")
        values = [_number(v, origin, f"{what} value") for v in node.value]
    elif isinstance(node.value, dict):
        keys = set(node.value)
        if keys != {"start", "stop", "num"}:
            raise GridError(
                f"{origin}:{node.line}: {what}: a range is {{start, stop, num}} "
                f"(got keys: {', '.join(sorted(keys)) or 'none'})"
            )
        start = _number(node.value["start"], origin, f"{what} start")
        stop = _number(node.value["stop"], origin, f"{what} stop")
        num = _integer(node.value["num"], origin, f"{what} num", 1)
        if num > MAX_POINTS:  # before linspace allocates it
            raise GridError(
                f"{origin}:{node.line}: {what}: num {num:,} is more than {MAX_POINTS:,}"
            )
        if num > 1 and start == stop:
            raise GridError(f"{origin}:{node.line}: {what}: bad range, start equals stop")
        values = np.linspace(start, stop, num).tolist()
    elif isinstance(node.value, str):
        values = [_number(node, origin, f"{what} value")]
    else:
        raise GridError(
            f"{origin}:{node.line}: {what}: expected a list of values or {{start, stop, num}}"
        )
    if mode == "grid" and len(set(values)) != len(values):
        raise GridError(f"{origin}:{node.line}: {what}: duplicate values on a grid axis")
    return tuple(float(v) for v in values)


# ========================================================================== point results


def _strip_set(msg: str) -> str:
    """Drop the ``--set NAME:`` prefix that ParameterSet.with_overrides puts on messages."""
    return re.sub(r"^--set [^:]+: ", "", msg).splitlines()[0] if msg else msg
