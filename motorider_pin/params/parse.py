"""Reading parameter sets: YAML/JSON documents (a key given twice is an error, an unknown
name gets a did-you-mean), the shipped sets and their folder.

A file is either a bare mapping holding exactly the 26 Meijaard names, or a document::

    name: benchmark
    convention: meijaard2007       # or: vehicle
    source: "Meijaard et al. (2007) ..."
    parameters: {...}
    tyre_files: {rear: r.tir}      # vehicle sets with tyres.*: .tir files (relative paths
                                   # from the set's folder), see motorider_pin.tyres.laws

The conventions and names: :mod:`motorider_pin.params.schema`; the rules every set read here
is checked against: :mod:`motorider_pin.params.validate`.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from motorider_pin.formats import yaml_syntax_error
from motorider_pin.params.schema import (
    SCHEMAS,
    ParameterError,
    Spec,
    _as_float,
    _check_option,
    _did_you_mean,
    group_of,
    schema_of,
)
from motorider_pin.params.sets import ParameterSet
from motorider_pin.params.validate import validate
from motorider_pin.rider.measured import PREFIX as BODIES
from motorider_pin.tyres.magic_formula import load_magic_formula
from motorider_pin.tyres.tir import TirError

__all__ = ["available_sets", "load_parameter_set", "parse_parameter_text"]

_META_KEYS = {
    "name",
    "convention",
    "source",
    "description",
    "units",
    "parameters",
    "notes",
    "options",
    "tyre_files",
}


def _yaml_key_lines(text: str, origin: str = "<text>") -> dict[str, int]:
    """Map dotted key paths of a YAML document to their 1-based line numbers.

    Raises
    ------
    ParameterError
        On a key given twice in one mapping (YAML loaders silently keep the last).
    """
    lines: dict[str, int] = {}

    def walk(node: yaml.Node, prefix: str) -> None:
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for k, v in node.value:
                line = k.start_mark.line + 1
                key = str(k.value)
                if key in seen:
                    raise ParameterError(
                        f"{origin}:{line}: duplicate key '{prefix}{key}' "
                        f"(first given on line {seen[key]})"
                    )
                seen[key] = line
                name = f"{prefix}{key}"
                lines[name] = line
                walk(v, name + ".")

    try:
        root = yaml.compose(text)
    except yaml.YAMLError:
        return lines
    if root is not None:
        walk(root, "")
    return lines


def _reject_duplicate_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``json.loads`` hook: a JSON object with a key given twice is an error."""
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKeyError(k)
        out[k] = v
    return out


class _DuplicateKeyError(ValueError):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _json_duplicate_line(text: str, key: str) -> int:
    """Line of the second occurrence of ``"key":`` in a JSON text (1 if not found)."""
    hits = [m.start() for m in re.finditer(rf'"{re.escape(key)}"\s*:', text)]
    return text.count("\n", 0, hits[1]) + 1 if len(hits) > 1 else 1


def _json_key_lines(text: str, origin: str) -> dict[str, int]:
    """Map dotted key paths of a JSON document to their 1-based lines.

    A JSON document is a YAML flow mapping, so YAML's composer gives every nested key its
    line (duplicates were refused by the JSON parser already); where it cannot read the text
    (JSON that YAML 1.1 rejects, e.g. tabs inside flow collections), the first line of each
    bare key name is the fallback.
    """
    lines = _yaml_key_lines(text, origin)
    if lines:
        return lines
    for n, line in enumerate(text.splitlines(), start=1):
        for m in re.finditer(r'"([^"\\]+)"\s*:', line):
            lines.setdefault(m.group(1), n)
    return lines


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for k, v in tree.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            flat.update(_flatten(v, name + "."))
        else:
            flat[name] = v
    return flat


def parse_parameter_text(
    text: str, origin: str, name: str, check: bool = True, base: Path | None = None
) -> ParameterSet:
    """Parse a YAML or JSON parameter document (see module docstring) and validate it.

    ``check=False`` skips :func:`~motorider_pin.params.validate.validate` (the rules on
    values), for a caller that validates the set it finally builds; names, units and options
    are always checked.
    ``base``: the folder relative ``tyre_files`` paths start from (default: the folder
    of ``origin``).

    Raises
    ------
    ParameterError
        On syntax errors, unknown or missing keys, or any validation rule.
    """
    doc, key_lines = _read_document(text, origin)
    if "parameters" in doc or "convention" in doc:
        convention, raw, name, source, prefix, options, tyre_files = _document_header(
            doc, origin, key_lines, name, base
        )
    else:
        convention, raw, source, prefix, options = "meijaard2007", doc, "", "", {}
        tyre_files = {}
    flat = _flatten(raw) if convention == "vehicle" else dict(raw)
    lines = {k: key_lines.get(prefix + k, key_lines.get(k.rsplit(".", 1)[-1], 1)) for k in flat}
    schema = _checked_names(flat, lines, convention, origin)
    values = {k: _as_float(flat[k], k, f"{origin}:{lines.get(k, 1)}") for k in schema}
    pset = ParameterSet(
        name,
        convention,
        values,
        source,
        origin,
        lines,
        frozenset(),
        {str(k): str(v) for k, v in options.items()},
        tyre_files,
    )
    _check_set_options(pset, origin, key_lines)
    if check:
        validate(pset)
    return pset


def _read_document(text: str, origin: str) -> tuple[Mapping[str, Any], dict[str, int]]:
    """The document's top-level mapping and the line of every dotted key path in it."""
    is_json = origin.endswith(".json")
    try:
        doc = (
            json.loads(text, object_pairs_hook=_reject_duplicate_pairs)
            if is_json
            else yaml.safe_load(text)
        )
    except _DuplicateKeyError as exc:
        line = _json_duplicate_line(text, exc.key)
        raise ParameterError(f"{origin}:{line}: duplicate key '{exc.key}'") from None
    except json.JSONDecodeError as exc:
        raise ParameterError(f"{origin}:{exc.lineno}: not valid JSON: {exc.msg}") from None
    except yaml.YAMLError as exc:
        raise ParameterError(yaml_syntax_error(origin, exc)) from None
    if not isinstance(doc, Mapping):
        raise ParameterError(f"{origin}: a parameter file must hold a mapping at its top level")
    return doc, _json_key_lines(text, origin) if is_json else _yaml_key_lines(text, origin)


def _document_header(
    doc: Mapping[str, Any],
    origin: str,
    key_lines: Mapping[str, int],
    name: str,
    base: Path | None,
) -> tuple[str, Mapping[str, Any], str, str, str, Mapping[str, Any], dict[str, str]]:
    """A document's meta keys, checked: convention, raw parameters, name, source, the key
    prefix of the parameters, options and tyre files."""
    unknown_meta = sorted(set(doc) - _META_KEYS)
    if unknown_meta:
        k = unknown_meta[0]
        raise ParameterError(
            f"{origin}:{key_lines.get(k, 1)}: unknown top-level key '{k}' "
            f"(allowed: {', '.join(sorted(_META_KEYS))})"
        )
    convention = doc.get("convention", "vehicle")
    if convention not in SCHEMAS:
        raise ParameterError(
            f"{origin}:{key_lines.get('convention', 1)}: unknown convention '{convention}' "
            f"(known: {', '.join(SCHEMAS)})"
        )
    raw = doc.get("parameters")
    if not isinstance(raw, Mapping):
        raise ParameterError(f"{origin}: 'parameters' must be a mapping of name to value")
    name = str(doc.get("name", name))
    source = str(doc.get("source", ""))
    options = doc.get("options") or {}
    if not isinstance(options, Mapping):
        raise ParameterError(
            f"{origin}:{key_lines.get('options', 1)}: 'options' must be a mapping of name to value"
        )
    for k, v in options.items():
        _check_option(str(k), v, f"{origin}:{key_lines.get('options.' + str(k), 1)}: option")
    tyre_files = _tyre_files(doc.get("tyre_files"), origin, key_lines, base)
    return convention, raw, name, source, "parameters.", options, tyre_files


def _checked_names(
    flat: Mapping[str, Any], lines: Mapping[str, int], convention: str, origin: str
) -> dict[str, Spec]:
    """The set's schema, every name in ``flat`` known to it and every name of it given."""
    schema = schema_of(convention, flat)

    def where(k: str) -> str:
        return f"{origin}:{lines.get(k, 1)}"

    for k in flat:
        if k not in schema:
            raise ParameterError(
                f"{where(k)}: unknown parameter '{k}' for the {convention} convention"
                f"{_did_you_mean(k, schema)}"
            )
    if "rider.mass" in schema and BODIES + "upper_body.mass" in schema:
        k = next(k for k in flat if group_of(k) == "rider")
        raise ParameterError(
            f"{where(k)}: a rider is given either by its anthropometry (rider.mass, ...) or "
            "by its measured bodies (rider.bodies.*), not both"
        )
    missing = [k for k in schema if k not in flat]
    if missing:
        raise ParameterError(
            f"{origin}: missing parameter '{missing[0]}' ({schema[missing[0]].description}, "
            f"{schema[missing[0]].unit})"
            + (f" and {len(missing) - 1} more" if len(missing) > 1 else "")
        )
    return schema


def _check_set_options(pset: ParameterSet, origin: str, key_lines: Mapping[str, int]) -> None:
    """The options and tyre files a set names have the data they need."""
    if pset.tyre_files and not pset.has_tyres:
        raise ParameterError(
            f"{origin}:{key_lines.get('tyre_files', 1)}: tyre_files needs the tyre data "
            "(tyres.*: relaxation lengths and the linear law's stiffnesses)"
        )
    if pset.option("tyre") != "rigid" and not pset.has_tyres:
        raise ParameterError(
            f"{origin}: option tyre: {pset.option('tyre')} needs the tyre data (tyres.*)"
        )
    if pset.option("rider") != "rigid" and not pset.has_rider:
        raise ParameterError(
            f"{origin}: option rider: {pset.option('rider')} needs the rider parameters (rider.*)"
        )
    if pset.has_rider and pset.option("rider") not in pset.rider_fidelities:
        raise ParameterError(
            f"{origin}:{key_lines.get('options.rider', 1)}: option rider: "
            f"{pset.option('rider')} needs the anthropometric rider (rider.mass, ...); a rider "
            f"given by its measured bodies is {' or '.join(pset.rider_fidelities)}"
        )


def _tyre_files(
    raw: Any, origin: str, key_lines: Mapping[str, int], base: Path | None
) -> dict[str, str]:
    """``tyre_files: {rear: PATH, front: PATH}``: each a ``.tir`` file (MF 5.2/6.1), read
    and checked here (a malformed file is a ParameterError naming its file, line and key)."""
    if not raw:
        return {}
    at = f"{origin}:{key_lines.get('tyre_files', 1)}"
    if not isinstance(raw, Mapping):
        raise ParameterError(f"{at}: 'tyre_files' must map 'rear'/'front' to .tir paths")
    folder = Path(origin).parent if base is None else base
    out = {}
    for end, value in raw.items():
        where = f"{origin}:{key_lines.get(f'tyre_files.{end}', 1)}: tyre_files.{end}"
        if end not in ("rear", "front"):
            raise ParameterError(f"{where}: unknown wheel (known: rear, front)")
        if not isinstance(value, str) or not value:
            raise ParameterError(f"{where}: must be the path of a .tir file, got {value!r}")
        path = Path(value) if Path(value).is_absolute() else folder / value
        if not path.is_file():
            raise ParameterError(f"{where}: no such .tir file: {path}")
        try:
            load_magic_formula(path)
        except TirError as exc:  # the same one line (file:line: key ...), as a set error
            raise ParameterError(str(exc)) from None
        out[str(end)] = str(path.resolve())
    return out


def _data_dir() -> Path:
    return Path(str(resources.files("motorider_pin") / "data"))


def available_sets() -> list[str]:
    """Names of the shipped parameter sets."""
    return sorted(p.stem for p in _data_dir().glob("*.yaml"))


def load_parameter_set(name_or_path: str | Path, check: bool = True) -> ParameterSet:
    """Load a shipped set by name, or a YAML/JSON parameter file by path, validated.

    ``check=False``: see :func:`parse_parameter_text`.

    Raises
    ------
    ParameterError
        If the name is neither a shipped set nor a readable file (the message lists the
        shipped names), or the file breaks a rule.
    """
    text_name = str(name_or_path)
    path = Path(text_name)
    if text_name in available_sets():
        path = _data_dir() / f"{text_name}.yaml"
    elif not path.is_file():
        raise ParameterError(
            f"unknown model '{text_name}': not a shipped set ({', '.join(available_sets())}) "
            "and not a parameter file"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{path}: cannot read parameter file: {exc}") from None
    origin = path.name if path.parent == _data_dir() else str(path)
    return parse_parameter_text(text, origin, path.stem, check, base=path.parent)
