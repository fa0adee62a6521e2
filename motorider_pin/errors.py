"""Exceptions that the ``motorider`` command reports in one line: bad input (exit status 2)
and a model without the solution an analysis needs (exit status 1)."""

from __future__ import annotations

__all__ = ["EquilibriumError", "ModelError", "UsageError"]


class UsageError(Exception):
    """Bad input (a flag, a value, a file): reported in one line, exit status 2."""


class ModelError(RuntimeError):
    """The model has no solution that the analysis needs (valid input, a failed run):
    reported in one line naming the model, exit status 1."""


class EquilibriumError(ModelError):
    """No static (or steady) equilibrium: Newton's method did not converge, or left the
    configurations where the holonomic constraints have a solution."""
