"""Eigenvalues of straight running against speed: tracked, named by their energy, critical
speeds and stable ranges (Meijaard et al. 2007 definitions), from the exact linearisation of
:class:`motorider_pin.dynamics.reduced.ReducedDynamics`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment
from threadpoolctl import ThreadpoolController
from tqdm import tqdm

from motorider_pin.dynamics.reduced import CanonicalMatrices, ReducedDynamics
from motorider_pin.stability.modes import (
    TIE_TOL,
    ModalRates,
    _break_ties,
    energy_shares,
    mode_basis,
    mode_column,
    name_modes,
    neutral,
    track_modes,
)
from motorider_pin.stability.modes import _normalise as _normalise_vectors
from motorider_pin.tyres.laws import check_tyre_speeds

__all__ = ["EigenSweep", "eigen_sweep", "labelling_grid"]

#: Label a critical speed is reported under, and the sign change of the real part it marks
#: (Meijaard et al. 2007: the weave speed is where the weave becomes stable, the capsize
#: speed where the capsize becomes unstable).
_CRITICAL = {"weave": "stable", "capsize": "unstable", "wobble": "unstable"}


@dataclass(frozen=True)
class EigenSweep(ModalRates):
    """Eigenvalues against forward speed, tracked and named.

    Attributes
    ----------
    speeds : numpy.ndarray, shape (n_speeds,)
        Forward speeds [m/s], as requested.
    eigenvalues : numpy.ndarray, shape (n_speeds, n), complex
        Column ``j`` follows one mode across the speeds [1/s].
    eigenvectors : numpy.ndarray, shape (n_speeds, n, n), complex
        Unit right eigenvectors, column ``j`` for eigenvalue ``j``.
    labels : tuple of str
        Name of each tracked mode (column), from its content over the model's speed range
        (:func:`motorider_pin.stability.modes.name_modes`), the same whatever speeds were requested.
    states : tuple of str
        State names (rows of the eigenvectors).
    critical_speeds : dict of str to float
        First speed in the range where a named mode changes stability [m/s], benchmark
        definitions: ``weave`` (weave becomes stable), ``capsize`` (capsize becomes
        unstable), ``wobble`` (wobble becomes unstable).
    stable_speed_ranges : list of (float, float)
        Speed intervals [m/s] inside the range where every mode is stable (self-stability).
    groups : tuple of str
        Coordinate groups of :attr:`shares` (``roll``, ``steer``, ``yaw/lateral``, ...).
    shares : numpy.ndarray, shape (n_speeds, n_groups, n)
        Energy share of each group in each mode
        (:func:`motorider_pin.stability.modes.energy_shares`).
    stability_crossings : tuple of dict
        Every speed in the range where a mode's real part changes sign, in speed order:
        ``{"mode": name, "speed": V, "to": "unstable" | "stable"}``; ``|Re| <=
        NEUTRAL_RTOL max(1, |lambda|)`` is neutral, not a sign.
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    labels: tuple[str, ...]
    states: tuple[str, ...]
    critical_speeds: dict[str, float]
    stable_speed_ranges: list[tuple[float, float]]
    groups: tuple[str, ...] = ()
    shares: np.ndarray | None = None
    stability_crossings: tuple[dict, ...] = ()

    def column(self, label: str, speed: float | None = None) -> int:
        """Column of the mode named ``label`` (:func:`motorider_pin.stability.modes.mode_column`):
        of a
        pair, the member with positive imaginary part at the sweep's speed nearest ``speed``
        (over the whole sweep without it). Raises KeyError if no mode has the name."""
        row = None if speed is None else int(np.argmin(np.abs(self.speeds - speed)))
        return mode_column(self.labels, self.eigenvalues, label, row)

    def mode(self, label: str) -> np.ndarray:
        """Eigenvalues of the mode named ``label``, shape (n_speeds,) (:meth:`column`)."""
        return self.eigenvalues[:, self.column(label)]

    def plot(self, ax=None, path=None, title: str = ""):
        """Real part [1/s], frequency [Hz] and root locus against speed [m/s], by mode name.

        Hands off to :func:`motorider_pin.viz.plots.plot_eigen_sweep` (Matplotlib is imported
        only here, when a plot is asked for). ``ax``: three Axes to draw in (a new figure by
        default); ``path``: written atomically, format from the suffix. Returns the figure.
        """
        from motorider_pin.viz.plots import plot_eigen_sweep  # hand-off: see tests/test_layout.py

        return plot_eigen_sweep(self, path=path, title=title, ax=ax)

    def mode_shares(self, k: int) -> list[dict[str, float]]:
        """Energy shares by group of each mode at the ``k``-th speed."""
        if self.shares is None:
            return [{} for _ in self.labels]
        return [
            dict(zip(self.groups, self.shares[k, :, j].tolist(), strict=True))
            for j in range(len(self.labels))
        ]


class _EigenSource:
    """Eigen-decompositions at any speed: the exact speed polynomial of the state matrix when
    the model has one, else a linearisation per speed."""

    def __init__(self, rd: ReducedDynamics) -> None:
        self.rd = rd
        try:
            self.canonical: CanonicalMatrices | None = rd.canonical()
        except ValueError:
            self.canonical = None
        try:
            self.poly: tuple[np.ndarray, ...] | None = rd.speed_polynomial()
        except ValueError:
            self.poly = None

    def state_matrices(self, speeds: np.ndarray) -> np.ndarray:
        V = np.asarray(speeds, dtype=float).reshape(-1, 1, 1)
        if self.poly is not None:
            return sum(Ak * V**k for k, Ak in enumerate(self.poly))
        speeds = V.ravel()
        return np.array(
            [
                self.rd.linearise(float(v)).A
                for v in tqdm(speeds, desc="linearise", unit="speed", disable=None, leave=False)
            ]
        )

    def eig(self, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.linalg.eig(self.state_matrices(speeds))

    def eigvals(self, speed: float) -> np.ndarray:
        return np.linalg.eigvals(self.state_matrices(np.array([speed]))[0])


def _refine(f, a: float, b: float) -> float:
    return float(brentq(f, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200))


def eigen_sweep(rd: ReducedDynamics, speeds: np.ndarray) -> EigenSweep:
    """Track and name the eigenmodes of straight running over a range of speeds.

    Parameters
    ----------
    rd : ReducedDynamics
        The vehicle's reduced dynamics.
    speeds : numpy.ndarray, shape (n_speeds,)
        Forward speeds [m/s], finite and >= 0 (> 0 with tyres): running backwards is not
        modelled.

    Notes
    -----
    Names do not depend on the requested speeds: the modes are tracked and named once per
    model on a fixed internal grid (:func:`labelling_grid`: 0 m/s, 1 m/s with tyres, to
    80 m/s, steps 0.05 m/s below 10 m/s and 0.25 m/s above; extended to cover a request
    outside it), and the eigenpairs at each requested speed are assigned to those branches
    (distance to the branch's eigenvalue interpolated between the neighbouring grid speeds,
    plus eigenvector dissimilarity; an assignment problem). Eigenvalues are computed at
    the requested speeds themselves. Stability crossings are sign changes of a branch's
    real part on the internal grid (neutral values skipped), refined by Brent's method on
    the real part of the eigenvalue nearest the branch (tolerance 1e-14 m/s), reported when
    they lie in ``[min(speeds), max(speeds)]``.

    Raises
    ------
    ValueError
        On negative or non-finite speeds, or speeds <= 0 with a tyre model.
    """
    # Small dense matrices: one BLAS thread is fastest, and does not fight other processes.
    with _blas_controller().limit(limits=1, user_api="blas"):
        return _eigen_sweep(rd, speeds)


@functools.cache
def _blas_controller() -> ThreadpoolController:
    """The loaded BLAS libraries, inspected once (a fresh threadpool_limits re-scans every
    loaded library: ~0.8 ms a call, on the hot path of a parameter sweep's points)."""
    return ThreadpoolController()


def labelling_grid(tyres: bool, v_min: float = 0.0, v_max: float = 0.0) -> np.ndarray:
    """The fixed speed grid modes are tracked and named on [m/s].

    From 0 (1 m/s with tyres, or ``v_min`` if lower) to 80 m/s (or ``v_max`` rounded up to
    10 m/s if higher): steps of 0.05 m/s up to 10 m/s, 0.25 m/s above.
    """
    lo = min(1.0, v_min) if tyres else 0.0
    hi = max(80.0, 10.0 * math.ceil(v_max / 10.0))
    fine = np.linspace(lo, 10.0, max(2, round((10.0 - lo) / 0.05)) + 1) if lo < 10.0 else []
    coarse = np.linspace(10.0, hi, round((hi - 10.0) / 0.25) + 1)
    return np.unique(np.concatenate([fine, coarse]))


def _labelling(rd: ReducedDynamics, src: _EigenSource, grid: np.ndarray):
    """Tracked eigenpairs, names and energy basis on the labelling grid (cached per model)."""
    cache = rd.cache.mode_labelling
    key = (float(grid[0]), float(grid[-1]), grid.size)
    if key not in cache:
        lam, vec = track_modes(*src.eig(grid))
        basis = mode_basis(rd, src.canonical, src.poly)
        labels, _ = name_modes(lam, vec, basis, grid)
        cache[key] = (lam, vec, tuple(labels), basis)
    return cache[key]


def _assign(grid, lam_g, vec_g, speeds, lam_s, vec_s, block: int = 256):
    """Reorder the eigenpairs at each requested speed into the grid's branches (batched,
    ``block`` speeds at a time to bound the memory)."""
    if speeds.size > block:
        parts = [
            _assign(grid, lam_g, vec_g, speeds[k : k + block], lam_s[k : k + block],
                    vec_s[k : k + block], block)
            for k in range(0, speeds.size, block)
        ]
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    vec_s = _normalise_vectors(vec_s)
    b = np.clip(np.searchsorted(grid, speeds), 1, grid.size - 1)
    a = b - 1
    t = np.clip((speeds - grid[a]) / (grid[b] - grid[a]), 0.0, 1.0)[:, None]
    pred = (1 - t) * lam_g[a] + t * lam_g[b]  # (ns, n)
    ref = np.where((t < 0.5)[:, :, None], vec_g[a], vec_g[b])  # (ns, n, n)
    dist = np.abs(pred[:, :, None] - lam_s[:, None, :]) / (1.0 + np.abs(pred))[:, :, None]
    sim = np.abs(np.conj(np.swapaxes(ref, 1, 2)) @ vec_s)
    cost = dist + (1.0 - np.clip(sim, 0.0, 1.0))  # (ns, branch, eigenpair)
    perm = np.argmin(cost, axis=2)
    # Each branch's best match distinct: the optimal assignment; else the Hungarian method.
    clash = (np.diff(np.sort(perm, axis=1), axis=1) == 0).any(axis=1)
    for i in np.flatnonzero(clash):
        rows, cols = linear_sum_assignment(cost[i])
        perm[i] = cols[np.argsort(rows)]
    # Ties (a real root as close to a pair member as to its conjugate): broken by order.
    cp = np.take_along_axis(cost, perm[:, None, :], axis=2)
    d = np.diagonal(cp, axis1=1, axis2=2)
    delta = cp + np.swapaxes(cp, 1, 2) - d[:, :, None] - d[:, None, :]
    off = ~np.eye(perm.shape[1], dtype=bool)
    for i in np.flatnonzero((np.abs(delta) <= TIE_TOL)[:, off].any(axis=1)):
        perm[i] = _break_ties(cost[i], perm[i], pred[i], lam_s[i])
    lam_out = np.take_along_axis(lam_s, perm, axis=1)
    vec_out = np.take_along_axis(vec_s, perm[:, None, :], axis=2)
    return lam_out, vec_out


def _crossings(src, grid, lam, labels, v_lo, v_hi) -> list[dict]:
    """Sign changes of each branch's real part on the grid, refined, inside [v_lo, v_hi]."""
    out: list[dict] = []
    neut = neutral(lam)
    sign = np.where(neut, 0.0, np.sign(lam.real))
    seen: set[tuple[str, float]] = set()
    for j, label in enumerate(labels):
        last = None
        for k in range(grid.size):
            if sign[k, j] == 0:
                continue
            if last is not None and sign[k, j] != sign[last, j]:
                a, b = last, k
                if grid[b] >= v_lo and grid[a] <= v_hi:
                    speed = _branch_root(src, grid, lam, j, a, b)
                    key = (label, round(speed, 9))
                    if v_lo <= speed <= v_hi and key not in seen:
                        seen.add(key)
                        to = "unstable" if sign[k, j] > 0 else "stable"
                        out.append({"mode": label, "speed": speed, "to": to})
            last = k
    out.sort(key=lambda c: (c["speed"], c["mode"]))
    return out


def _branch_root(src, grid, lam, j: int, k0: int, k1: int) -> float:
    v0, v1 = grid[k0], grid[k1]

    def re_near(V: float) -> float:
        t = (V - v0) / (v1 - v0) if v1 > v0 else 0.0
        guess = (1 - t) * lam[k0, j] + t * lam[k1, j]
        ev = src.eigvals(V)
        return float(ev[np.argmin(np.abs(ev - guess))].real)

    try:
        return _refine(re_near, v0, v1)
    except ValueError:  # the nearest eigenvalue jumped branch: linear interpolation
        r0, r1 = lam[k0, j].real, lam[k1, j].real
        return float(v0 + (v1 - v0) * r0 / (r0 - r1))


def _eigen_sweep(rd: ReducedDynamics, speeds: np.ndarray) -> EigenSweep:
    speeds = np.asarray(speeds, dtype=float).ravel()
    if speeds.size == 0 or not np.all(np.isfinite(speeds)):
        raise ValueError("speeds must be finite (at least one)")
    if speeds.min() < 0.0:
        raise ValueError(
            f"negative speed {speeds.min():g} m/s: running backwards is not modelled "
            "(give forward speeds >= 0 m/s)"
        )
    check_tyre_speeds(rd.vehicle.tyre, speeds)
    src = _EigenSource(rd)
    grid = labelling_grid(bool(rd.tyres), float(speeds.min()), float(speeds.max()))
    lam_g, vec_g, labels, basis = _labelling(rd, src, grid)
    lam_r, vec_r = _assign(grid, lam_g, vec_g, speeds, *src.eig(speeds))
    shares = energy_shares(vec_r, basis)
    v_lo, v_hi = float(speeds.min()), float(speeds.max())
    crossings = _crossings(src, grid, lam_g, labels, v_lo, v_hi)
    critical: dict[str, float] = {}
    for c in crossings:
        want = _CRITICAL.get(c["mode"])
        if want == c["to"] and c["mode"] not in critical:
            critical[c["mode"]] = c["speed"]

    # Self-stable ranges: max real part < 0 (neutral counts as stable), on the requested
    # speeds and the grid inside their range, boundaries refined on that continuous function.
    def max_re(V: float) -> float:
        ev = src.eigvals(V)
        re = np.where(neutral(ev), 0.0, ev.real)
        return float(re.max())

    inside = grid[(grid >= v_lo) & (grid <= v_hi)]
    sub = np.unique(np.concatenate([speeds, inside]))
    ev = np.linalg.eigvals(src.state_matrices(sub))
    stable = np.where(neutral(ev), 0.0, ev.real).max(axis=1) <= 0.0
    ranges: list[tuple[float, float]] = []
    start = sub[0] if stable[0] else None
    for k in range(len(sub) - 1):
        if stable[k] != stable[k + 1]:
            try:
                edge = _refine(max_re, sub[k], sub[k + 1])
            except ValueError:
                edge = float(sub[k + 1] if stable[k + 1] else sub[k])
            if stable[k + 1]:
                start = edge
            else:
                ranges.append((float(start), edge))
                start = None
    if start is not None:
        ranges.append((float(start), float(sub[-1])))
    return EigenSweep(
        speeds,
        lam_r,
        vec_r,
        labels,
        rd.states,
        critical,
        ranges,
        basis.groups,
        shares,
        tuple(crossings),
    )
