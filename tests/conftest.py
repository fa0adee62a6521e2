"""Shared fixtures: a seeded random generator and one finite-difference helper."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
# The tests test the checkout they sit in, also in pytest-xdist's workers and in a second git
# worktree (an editable install elsewhere would otherwise win).
if sys.path[0] != str(REPO):
    sys.path.insert(0, str(REPO))
SHARED_REFERENCE = REPO.parent / "shared" / "reference"
#: Reference data with its source inside each file (copies of ../shared/reference where
#: that exists; tests/test_reference_data.py checks that they agree).
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def reference_data() -> Path:
    """The folder of published reference data used by the tests."""
    return DATA


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, so every random test is reproducible."""
    return np.random.default_rng(20070808)


def central_difference(
    f: Callable[[np.ndarray], np.ndarray], x: np.ndarray, h: float = 1e-6
) -> np.ndarray:
    """Jacobian of ``f`` at ``x`` by central differences, shape ``(len(f(x)), len(x))``.

    Notes
    -----
    The truncation error is O(h^2 |f'''|) and the rounding error O(eps |f| / h); with
    h = 1e-6 and functions of order one both are about 1e-10, so comparisons against
    an exact Jacobian use an absolute-plus-relative tolerance of 1e-7.
    """
    x = np.asarray(x, dtype=float)
    f0 = np.atleast_1d(np.asarray(f(x), dtype=float))
    J = np.empty((f0.size, x.size))
    for k in range(x.size):
        dx = np.zeros_like(x)
        dx[k] = h
        J[:, k] = (np.ravel(f(x + dx)) - np.ravel(f(x - dx))) / (2 * h)
    return J


FD_RTOL = 1e-7
FD_ATOL = 1e-7


@pytest.fixture(scope="session")
def benchmark_vehicle():
    """The Meijaard (2007) benchmark bicycle, built once per session."""
    from motorider_pin.model.vehicle import build_vehicle

    return build_vehicle("benchmark")


@pytest.fixture(scope="session")
def benchmark_reduced(benchmark_vehicle):
    """Reduced dynamics of the benchmark bicycle, built once per session."""
    from motorider_pin.dynamics.reduced import ReducedDynamics

    return ReducedDynamics(benchmark_vehicle)
