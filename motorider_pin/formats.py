"""The command line's text formats, parsed in one place.

* finite numbers (``--speed 20``, a grid file's values, ``--set`` values),
* speed lists ``START:STOP:N`` (or one number), with a stated size limit,
* ``NAME=VALUE`` overrides,
* numbers shown plainly in messages (``-0.5``, never ``np.float64(-0.5)``),
* "did you mean" suggestions, case-insensitive.

Each parser raises :class:`~motorider_pin.errors.UsageError` with one line naming the flag
and the problem (exit status 2). This module imports nothing else of the package but
:mod:`motorider_pin.errors`, so every layer may use it.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Sequence

import numpy as np
import yaml

from motorider_pin.errors import UsageError

__all__ = [
    "MAX_SPEEDS",
    "did_you_mean",
    "finite_number",
    "number",
    "parse_sets",
    "parse_speeds",
    "plain",
    "yaml_syntax_error",
]

#: Most speeds one ``START:STOP:N`` may ask for (eigen-sweeps, grid files). A sweep of the
#: biomechanical rider costs about 1 ms a speed, so this is minutes, not hours or a
#: MemoryError.
MAX_SPEEDS = 100_000

#: Spellings of infinity and NaN (Python's and YAML's) that are refused as "not finite"
#: rather than "not a number".
_NON_FINITE = {".inf", "+.inf", "-.inf", ".nan", "inf", "+inf", "-inf", "nan", "infinity"}


def plain(x: float) -> str:
    """A number as a message shows it: ``-0.5``, ``2``, ``1.234567891e-05`` (10 digits)."""
    try:
        return f"{float(x):.10g}"
    except (TypeError, ValueError, OverflowError):
        return str(x)


def finite_number(text: str) -> float:
    """``text`` as a finite float; ``ValueError('must be a number' | 'must be finite')``."""
    low = text.strip().lower()
    if low.lstrip("+-") in {s.lstrip("+-") for s in _NON_FINITE}:
        raise ValueError("must be finite")
    try:
        value = float(text)
    except ValueError:
        raise ValueError("must be a number") from None
    if not math.isfinite(value):
        raise ValueError("must be finite")
    return value


def number(flag: str, text: str, unit: str | None = None) -> float:
    """A flag's finite number, or a one-line :class:`UsageError` naming the flag."""
    try:
        return finite_number(text)
    except ValueError as exc:
        suffix = f" [{unit}]" if unit else ""
        raise UsageError(f"{flag} {text}: {exc}{suffix}") from None


def parse_speeds(text: str, flag: str = "--speeds", max_n: int = MAX_SPEEDS) -> np.ndarray:
    """``START:STOP:N`` → N evenly spaced speeds [m/s]; a single number → one speed.

    ``N`` is an integer in ``[2, max_n]`` (default :data:`MAX_SPEEDS`).
    """
    parts = text.split(":")
    if len(parts) == 1:
        values = np.array([_speed(flag, text, parts[0])])
    elif len(parts) == 3:
        start, stop, n = _speed(flag, text, parts[0]), _speed(flag, text, parts[1]), parts[2]
        n = n.strip()
        if not n.isdigit() or int(n) < 2:
            raise UsageError(f"{flag} {text}: N must be an integer >= 2")
        if int(n) > max_n:
            raise UsageError(f"{flag} {text}: N must be at most {max_n} speeds")
        values = np.linspace(start, stop, int(n))
    else:
        raise UsageError(f"{flag} {text}: expected START:STOP:N, e.g. 0:10:101")
    return values


def _speed(flag: str, text: str, part: str) -> float:
    try:
        return finite_number(part)
    except ValueError as exc:
        if str(exc) == "must be finite":
            raise UsageError(f"{flag} {text}: speeds must be finite") from None
        raise UsageError(f"{flag} {text}: START and STOP must be numbers [m/s]") from None


def parse_sets(items: Sequence[str], flag: str = "--set") -> dict[str, float]:
    """``NAME=VALUE`` pairs → mapping; the values are checked later against the schema."""
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"{flag} {item}: expected NAME=VALUE")
        try:
            out[name] = finite_number(value)
        except ValueError as exc:
            raise UsageError(f"{flag} {item}: VALUE {exc}") from None
    return out


def did_you_mean(name: str, names: Iterable[str], n: int = 1) -> list[str]:
    """Close matches of ``name`` among ``names``: same spelling in another case first
    (``ibxx`` → ``IBxx``), then :func:`difflib.get_close_matches` on lower case."""
    names = list(names)
    same = [k for k in names if k.lower() == name.lower() and k != name]
    lower = {k.lower(): k for k in names}
    close = [
        lower[k]
        for k in difflib.get_close_matches(name.lower(), list(lower), n=n + len(same), cutoff=0.6)
    ]
    return list(dict.fromkeys(same + [k for k in close if k != name]))[:n]


def yaml_syntax_error(origin: str, exc: yaml.YAMLError) -> str:
    """One line for a YAML syntax error: ``origin:line: not valid YAML: problem`` (the line
    where the parser stopped, when it says)."""
    mark = getattr(exc, "problem_mark", None)
    line = f":{mark.line + 1}" if mark is not None else ""
    problem = getattr(exc, "problem", None) or "syntax error"
    return f"{origin}{line}: not valid YAML: {problem}"
