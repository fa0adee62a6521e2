"""The few operations the rider's laws need, dispatched on floats/NumPy or CasADi symbols.

The muscle curves, paths, activation dynamics and the allocation of the neural command are
each written once, in their numeric home, and evaluated both by the Python reference loop (on
floats and NumPy arrays) and by the compiled closed loop (on CasADi SX/MX symbols, traced into
one graph). Arithmetic works on both as it is; what differs is collected here:

* :func:`ops` gives a namespace with NumPy's names (``exp``, ``where``, ``maximum``, ...):
  NumPy itself for numbers (or :mod:`math` for scalar laws, which NumPy's per-call overhead
  would slow), :data:`CASADI` for symbols;
* :func:`select` is an ``if`` whose branches are callables: on a Python/NumPy boolean only the
  branch taken runs (so the other may be undefined, e.g. a square root of a negative number),
  on a symbolic condition both are traced and joined by ``if_else``, leaf by leaf of nested
  tuples.

CasADi's ``if_else`` (not short-circuiting) yields the chosen branch's value even when the
other is NaN or infinite, and so does its derivative.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["CASADI", "as_real", "is_symbolic", "logic_or", "ops", "select"]

_SYMBOLS = (ca.SX, ca.MX)


def is_symbolic(*xs: Any) -> bool:
    """Whether any argument is a CasADi symbolic expression (SX or MX)."""
    if len(xs) == 1:  # the common case, without a generator: every law on floats asks
        return isinstance(xs[0], _SYMBOLS)
    return any(isinstance(x, _SYMBOLS) for x in xs)


def _where(c, a, b):
    """``if_else`` with NumPy's broadcasting of scalar branches to a matrix condition."""
    if isinstance(c, _SYMBOLS) and c.numel() > 1:
        ones = type(c).ones(c.shape)
        a, b = (x if isinstance(x, _SYMBOLS) and x.numel() > 1 else x * ones for x in (a, b))
    return ca.if_else(c, a, b)


def _concatenate(parts):
    return ca.vertcat(*(p if isinstance(p, _SYMBOLS) else ca.vertcat(*p) for p in parts))


#: NumPy's names of the operations, on CasADi symbols.
CASADI = SimpleNamespace(
    exp=ca.exp, expm1=ca.expm1, sqrt=ca.sqrt, sin=ca.sin, cos=ca.cos, acos=ca.acos,
    atan2=ca.atan2, abs=ca.fabs, maximum=ca.fmax, minimum=ca.fmin, max=ca.mmax, min=ca.mmin,
    dot=ca.dot, where=_where, concatenate=_concatenate,
    clip=lambda x, lo, hi: ca.fmin(ca.fmax(x, lo), hi),
    outer=lambda x, y: ca.mtimes(x, y.T),
    # sqrt(x^2 + y^2) rather than CasADi's hypot node: the same graph as before the laws
    # moved here (math.hypot on floats is the more accurate form of the same number)
    hypot=lambda x, y: ca.sqrt(x * x + y * y),
)


def ops(*xs: Any, numeric: Any = np) -> Any:
    """:data:`CASADI` if any of ``xs`` is symbolic, else ``numeric`` (NumPy, or :mod:`math`
    for laws on scalars)."""
    return CASADI if is_symbolic(*xs) else numeric


def as_real(x: Any) -> Any:
    """``float(x)`` for a number (a 0-d array, say), ``x`` itself for a symbol."""
    return x if isinstance(x, _SYMBOLS) else float(x)


def logic_or(a: Any, b: Any) -> Any:
    """``a or b``, symbolic (``logic_or``) only when a decided operand does not settle it."""
    if not isinstance(a, _SYMBOLS) and bool(a):
        return True
    if not isinstance(b, _SYMBOLS) and bool(b):
        return True
    if not isinstance(a, _SYMBOLS):
        return b
    if not isinstance(b, _SYMBOLS):
        return a
    return ca.logic_or(a, b)


def _join(c, a, b):
    if isinstance(a, tuple):
        return tuple(_join(c, x, y) for x, y in zip(a, b, strict=True))
    return ca.if_else(c, a, b)


def select(condition: Any, then, otherwise) -> Any:
    """``then()`` if ``condition`` else ``otherwise()``; for a symbolic condition both are
    traced and joined by ``if_else`` (leaf by leaf of nested tuples)."""
    if not isinstance(condition, _SYMBOLS):
        return then() if condition else otherwise()
    return _join(condition, then(), otherwise())

