"""Reader for the standard tyre property file ``.tir`` (TNO/Pacejka MF-Tyre 5.2 and 6.1).

A ``.tir`` file is a list of ``[SECTION]`` headers and ``KEY = value $comment`` lines;
``$`` starts a comment anywhere outside quotes, ``!`` starts a comment line, string values
are quoted (``'meter'``). Some sections (``[SHAPE]``, ``[LOADED_RADIUS]`` tables) hold a
``{header}`` line and rows of numbers: they are kept as tables and not interpreted.

The version comes from ``[MODEL] FITTYP`` (6, 21 or 52: MF 5.2; 61: MF 6.1) or, without a
FITTYP, from ``PROPERTY_FILE_FORMAT`` ('PAC2002', 'MF_05': MF 5.2; 'MF_61': MF 6.1). Other
versions (MF 6.2, PAC89, ...) are refused: their equations differ.

Units: the dimensional entries (radii and widths [m], loads [N], stiffnesses [N/m],
dampings [N s/m], speeds [m/s], pressures [Pa], masses [kg], inertias [kg m^2], slip and
camber ranges [rad]) are converted to SI once, here, with the ``[UNITS]`` section. The
Magic Formula coefficients are dimensionless (force and moment coefficients are scaled by
FNOMIN and UNLOADED_RADIUS; angle coefficients act on angles in radians, as the MF-Tyre
equations define them) and are kept as they are.

Every error is a :class:`TirError` (a :class:`~motorider_pin.errors.UsageError`, so the
command line reports it in one line with exit status 2) that names the file, the line and
the key.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from motorider_pin.errors import UsageError

__all__ = ["TirError", "TirFile", "read_tir"]


class TirError(UsageError, ValueError):
    """A malformed or incomplete ``.tir`` file: one line naming file, line and key (a
    :class:`~motorider_pin.errors.UsageError`: the command line reports it, exit 2; a
    parameter set naming the file re-raises it as a ParameterError)."""


# Unit names (lower case) and their factor to SI.
_UNITS: dict[str, dict[str, float]] = {
    "LENGTH": {
        "meter": 1.0,
        "metre": 1.0,
        "m": 1.0,
        "millimeter": 1e-3,
        "millimetre": 1e-3,
        "mm": 1e-3,
        "centimeter": 1e-2,
        "centimetre": 1e-2,
        "cm": 1e-2,
        "kilometer": 1e3,
        "km": 1e3,
        "inch": 0.0254,
        "in": 0.0254,
        "foot": 0.3048,
        "ft": 0.3048,
    },
    "FORCE": {
        "newton": 1.0,
        "n": 1.0,
        "kilonewton": 1e3,
        "kn": 1e3,
        "pound_force": 4.4482216152605,
        "lbf": 4.4482216152605,
        "kilogram_force": 9.80665,
        "kgf": 9.80665,
    },
    "ANGLE": {
        "radian": 1.0,
        "radians": 1.0,
        "rad": 1.0,
        "degree": math.pi / 180.0,
        "degrees": math.pi / 180.0,
        "deg": math.pi / 180.0,
    },
    "MASS": {
        "kg": 1.0,
        "kilogram": 1.0,
        "gram": 1e-3,
        "g": 1e-3,
        "tonne": 1e3,
        "pound_mass": 0.45359237,
        "lbm": 0.45359237,
        "slug": 14.5939029,
    },
    "TIME": {
        "second": 1.0,
        "sec": 1.0,
        "s": 1.0,
        "millisecond": 1e-3,
        "ms": 1e-3,
        "minute": 60.0,
        "min": 60.0,
        "hour": 3600.0,
        "hr": 3600.0,
    },
}

# Dimensional keys: exponents of (length, force, angle, mass, time).
_DIMENSIONS: dict[str, tuple[int, int, int, int, int]] = {
    **dict.fromkeys(
        (
            "UNLOADED_RADIUS",
            "WIDTH",
            "RIM_RADIUS",
            "RIM_WIDTH",
            "BOTTOM_OFFST",
            "MC_CONTOUR_A",
            "MC_CONTOUR_B",
            "ROAD_INCREMENT",
        ),
        (1, 0, 0, 0, 0),
    ),
    **dict.fromkeys(("FNOMIN", "FZMIN", "FZMAX"), (0, 1, 0, 0, 0)),
    **dict.fromkeys(
        ("VERTICAL_STIFFNESS", "BOTTOM_STIFF", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS"),
        (-1, 1, 0, 0, 0),
    ),
    "VERTICAL_DAMPING": (-1, 1, 0, 0, 1),
    "YAW_STIFFNESS": (1, 1, -1, 0, 0),
    **dict.fromkeys(("LONGVL", "VXLOW"), (1, 0, 0, 0, -1)),
    **dict.fromkeys(("INFLPRES", "NOMPRES", "PRESMIN", "PRESMAX"), (-2, 1, 0, 0, 0)),
    **dict.fromkeys(("ALPMIN", "ALPMAX", "CAMMIN", "CAMMAX"), (0, 0, 1, 0, 0)),
    **dict.fromkeys(("MASS", "BELT_MASS"), (0, 0, 0, 1, 0)),
    **dict.fromkeys(("IXX", "IYY", "BELT_IXX", "BELT_IYY"), (2, 0, 0, 1, 0)),
    "GRAVITY": (1, 0, 0, 0, -2),
    "HMAX_LOCAL": (0, 0, 0, 0, 1),
    "TIME_SWITCH_INTEG": (0, 0, 0, 0, 1),
}
_BASE = ("LENGTH", "FORCE", "ANGLE", "MASS", "TIME")

_FITTYP = {6: "5.2", 21: "5.2", 52: "5.2", 61: "6.1"}
_FORMAT = {"PAC2002": "5.2", "MF_05": "5.2", "MF_52": "5.2", "MF_61": "6.1"}

_SECTION = re.compile(r"^\[([A-Za-z0-9_]+)\]$")
_ENTRY = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")


def _section_of(key: str) -> str:
    """The standard section of a Magic Formula key (for messages)."""
    fixed = {
        "FNOMIN": "VERTICAL",
        "UNLOADED_RADIUS": "DIMENSION",
        "NOMPRES": "OPERATING_CONDITIONS",
        "INFLPRES": "OPERATING_CONDITIONS",
        "LATERAL_STIFFNESS": "STRUCTURAL",
        "LONGITUDINAL_STIFFNESS": "STRUCTURAL",
    }
    if key in fixed:
        return fixed[key]
    if key.startswith("QSX") or key == "PPMX1":
        return "OVERTURNING_COEFFICIENTS"
    if key.startswith("L"):
        return "SCALING_COEFFICIENTS"
    if key.startswith(("Q", "SSZ", "PPZ")):
        return "ALIGNING_COEFFICIENTS"
    if key.endswith("Y") or key[:-1].endswith("Y") or key[:-2].endswith("Y"):
        return "LATERAL_COEFFICIENTS"
    return "LONGITUDINAL_COEFFICIENTS"


def _strip_comment(text: str) -> str:
    """The line without its ``$`` comment (a ``$`` inside quotes is kept)."""
    quoted = False
    for i, ch in enumerate(text):
        if ch == "'":
            quoted = not quoted
        elif ch == "$" and not quoted:
            return text[:i]
    return text


def _number(text: str) -> float:
    """A float from a ``.tir`` number (Fortran ``1.0D-3`` exponents too); ValueError if not."""
    value = float(text.replace("D", "E").replace("d", "e"))
    if not math.isfinite(value):
        raise ValueError(text)
    return value


@dataclass(frozen=True)
class TirFile:
    """A parsed ``.tir`` file.

    Attributes
    ----------
    path : Path
        The file.
    version : str
        ``"5.2"`` or ``"6.1"``: which Magic Formula equations the coefficients belong to.
    params : Mapping[str, float]
        Every numeric entry by key (upper case), dimensional ones in SI.
    strings : Mapping[str, str]
        Every quoted entry by key (upper case).
    lines : Mapping[str, int]
        Line number of each key (1-based).
    sections : Mapping[str, tuple[int, tuple[str, ...]]]
        Each section's header line and keys.
    tables : Mapping[str, list[tuple[float, ...]]]
        Table sections (rows of numbers), kept as read.
    units : Mapping[str, str]
        The ``[UNITS]`` entries as written (the values above are already SI).
    n_lines : int
        Number of lines of the file.
    """

    path: Path
    version: str
    params: Mapping[str, float]
    strings: Mapping[str, str]
    lines: Mapping[str, int]
    sections: Mapping[str, tuple[int, tuple[str, ...]]]
    tables: Mapping[str, list[tuple[float, ...]]] = field(default_factory=dict)
    units: Mapping[str, str] = field(default_factory=dict)
    n_lines: int = 0

    def where(self, key: str) -> str:
        """``file:line`` of a key (of the end of the file when it is absent)."""
        return f"{self.path}:{self.lines.get(key, self.n_lines)}"

    def require(self, keys: Iterable[str], purpose: str) -> None:
        """Raise :class:`TirError` naming the first of ``keys`` the file lacks (the line is
        the header of the section it belongs in, or the file's end without that section)."""
        for key in keys:
            if key not in self.params:
                home = _section_of(key)
                line = self.sections.get(home, (self.n_lines, ()))[0]
                raise TirError(
                    f"{self.path}:{line}: key {key} is missing from [{home}], "
                    f"needed for {purpose} (MF {self.version})"
                )

    def get(self, key: str, default: float = 0.0) -> float:
        """A coefficient, or ``default`` when the file does not give it."""
        return self.params.get(key, default)


def read_tir(path: str | Path) -> TirFile:
    """Parse a ``.tir`` file, convert its dimensional entries to SI and identify its version.

    Raises
    ------
    TirError
        Unreadable file, a line that is neither a section, an entry, a table row nor a
        comment, a non-numeric unquoted value, a key given twice, an entry before any
        section, an unknown unit, or an unknown or missing version.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except (OSError, UnicodeDecodeError) as exc:
        raise TirError(f"{path}: cannot read tyre property file: {exc}") from None
    raw_lines = text.splitlines()
    params, strings, lines, sections, tables, units = _parse_lines(path, raw_lines)
    _to_si(path, params, units)
    version = _version(path, params, strings, lines, sections, len(raw_lines))
    return TirFile(
        path=path,
        version=version,
        params=params,
        strings=strings,
        lines=lines,
        sections={s: (ln, tuple(keys)) for s, (ln, keys) in sections.items()},
        tables=tables,
        units={k: name for k, (name, _) in units.items()},
        n_lines=len(raw_lines),
    )


_Sections = dict[str, tuple[int, list[str]]]


def _parse_lines(
    path: Path, raw_lines: list[str]
) -> tuple[
    dict[str, float],
    dict[str, str],
    dict[str, int],
    _Sections,
    dict[str, list[tuple[float, ...]]],
    dict[str, tuple[str, int]],
]:
    """The file's entries as written: numbers and strings by key, each key's line, each
    section's header line and keys, the tables, and the units (name and line) by key."""
    params: dict[str, float] = {}
    strings: dict[str, str] = {}
    lines: dict[str, int] = {}
    sections: dict[str, tuple[int, list[str]]] = {}
    tables: dict[str, list[tuple[float, ...]]] = {}
    units: dict[str, tuple[str, int]] = {}
    section: str | None = None
    for n, raw in enumerate(raw_lines, start=1):
        if raw.lstrip().startswith("!"):
            continue
        line = _strip_comment(raw).strip()
        if not line:
            continue
        if m := _SECTION.match(line):
            section = m.group(1).upper()
            if section in sections:
                raise TirError(f"{path}:{n}: section [{section}] appears twice")
            sections[section] = (n, [])
            continue
        if section is None:
            raise TirError(f"{path}:{n}: '{line}' comes before any [SECTION]")
        if line.startswith("{"):
            tables[section] = []
            continue
        if section in tables:
            try:
                tables[section].append(tuple(_number(t) for t in line.split()))
            except ValueError:
                raise TirError(
                    f"{path}:{n}: [{section}] table row '{line}' is not numbers"
                ) from None
            continue
        m = _ENTRY.match(line)
        if m is None:
            raise TirError(f"{path}:{n}: [{section}] '{line}' is not 'KEY = value'")
        key, value = m.group(1).upper(), m.group(2).strip()
        quoted = len(value) >= 2 and value[0] == value[-1] == "'"
        if section == "UNITS":  # unit names live apart: [UNITS] MASS is not [INERTIA] MASS
            if key in units:
                raise TirError(
                    f"{path}:{n}: key {key} is given twice (first on line {units[key][1]})"
                )
            units[key] = (value[1:-1].strip() if quoted else value, n)
            continue
        if key in lines:
            raise TirError(f"{path}:{n}: key {key} is given twice (first on line {lines[key]})")
        lines[key] = n
        sections[section][1].append(key)
        if quoted:
            strings[key] = value[1:-1].strip()
            continue
        try:
            params[key] = _number(value)
        except ValueError:
            raise TirError(
                f"{path}:{n}: key {key}: value '{value}' is not a number "
                "(strings are quoted: 'text')"
            ) from None

    return params, strings, lines, sections, tables, units


def _to_si(path: Path, params: dict[str, float], units: Mapping[str, tuple[str, int]]) -> None:
    """Convert the dimensional entries of ``params`` to SI, in place, by the file's units."""
    factor = {}
    for base in _BASE:
        if base not in units:
            factor[base] = 1.0  # absent: the MF-Tyre default, SI
            continue
        name, n = units[base]
        try:
            factor[base] = _UNITS[base][name.lower()]
        except KeyError:
            raise TirError(
                f"{path}:{n}: key {base}: unknown unit '{name}' "
                f"(known: {', '.join(sorted(_UNITS[base]))})"
            ) from None
    for key, (_name, n) in units.items():
        if key not in _BASE and key != "PRESSURE":
            raise TirError(f"{path}:{n}: key {key}: not a unit of [UNITS] ({', '.join(_BASE)})")
    if "PRESSURE" in units:  # optional; MF-Tyre derives pressure from force and length
        name, n = units["PRESSURE"]
        known = {
            "pascal": 1.0,
            "pa": 1.0,
            "kpa": 1e3,
            "bar": 1e5,
            "psi": 6894.757293168,
            "mpa": 1e6,
        }
        if name.lower() not in known:
            raise TirError(
                f"{path}:{n}: key PRESSURE: unknown unit '{name}' "
                f"(known: {', '.join(sorted(known))})"
            )
        pressure = known[name.lower()]
    else:
        pressure = factor["FORCE"] / factor["LENGTH"] ** 2
    for key, dims in _DIMENSIONS.items():
        if key in params:
            if dims == (-2, 1, 0, 0, 0):
                params[key] *= pressure
                continue
            params[key] *= math.prod(factor[b] ** e for b, e in zip(_BASE, dims, strict=True))


def _version(
    path: Path,
    params: Mapping[str, float],
    strings: Mapping[str, str],
    lines: Mapping[str, int],
    sections: _Sections,
    n_lines: int,
) -> str:
    """The Magic Formula version ("5.2" or "6.1"): FITTYP, else PROPERTY_FILE_FORMAT."""

    def at(key: str) -> str:
        return f"{path}:{lines.get(key, n_lines)}"

    if "FITTYP" in params:
        fittyp = params["FITTYP"]
        version = _FITTYP.get(int(fittyp)) if fittyp == int(fittyp) else None
        if version is None:
            raise TirError(
                f"{at('FITTYP')}: key FITTYP: unknown Magic Formula version {fittyp:g} "
                "(supported: 6, 21, 52 = MF 5.2; 61 = MF 6.1)"
            )
    elif strings.get("PROPERTY_FILE_FORMAT", "").upper() in _FORMAT:
        version = _FORMAT[strings["PROPERTY_FILE_FORMAT"].upper()]
    else:
        fmt = strings.get("PROPERTY_FILE_FORMAT")
        why = f"PROPERTY_FILE_FORMAT '{fmt}' names no version" if fmt else "no PROPERTY_FILE_FORMAT"
        raise TirError(
            f"{path}:{sections.get('MODEL', (n_lines,))[0]}: key FITTYP is missing from "
            f"[MODEL] and {why} (FITTYP 6, 21, 52 = MF 5.2; 61 = MF 6.1; or "
            f"PROPERTY_FILE_FORMAT {', '.join(_FORMAT)})"
        )
    return version
