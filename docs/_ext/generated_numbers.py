"""The generators behind ``numbers_at_build``: each a cheap function of the package."""

from __future__ import annotations

GENERATORS: dict = {}
