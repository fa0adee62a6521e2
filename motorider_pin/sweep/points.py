"""Results of grid points: the exact and parametric methods (see :mod:`motorider_pin.sweep`)."""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.parametric import ParametricModel
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params.parse import load_parameter_set
from motorider_pin.params.schema import ParameterError
from motorider_pin.params.sets import ParameterSet
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.stability.modes import ModalRates
from motorider_pin.sweep.grid import CRITICAL, MAX_STABLE_RANGES, METHODS, _strip_set


@dataclass(frozen=True)
class PointResults(ModalRates):
    """Eigen-sweep results of a batch of points.

    Attributes
    ----------
    names : tuple of str
        Swept parameters.
    values : numpy.ndarray, shape (k, n_names)
        Their values at each point [SI].
    speeds : numpy.ndarray, shape (n_speeds,)
        Forward speeds [m/s].
    status : numpy.ndarray of str, shape (k,)
        ``ok``, ``invalid`` (a parameter rule is broken) or ``failed`` (the computation raised).
    reason : numpy.ndarray of str, shape (k,)
        The rule or error message ('' when ok).
    eigenvalues : numpy.ndarray, complex, shape (k, n_speeds, n_modes)
        Tracked eigenvalues [1/s] (NaN unless ok); column ``j`` is one mode.
    labels : numpy.ndarray of str, shape (k, n_modes)
        Mode labels ('' unless ok).
    critical_speeds : numpy.ndarray, shape (k, len(CRITICAL))
        Critical speeds [m/s], NaN where absent.
    stable_ranges : numpy.ndarray, shape (k, MAX_STABLE_RANGES, 2)
        Self-stable speed ranges ``(start, stop)`` [m/s], NaN-padded.
    n_stable_ranges : numpy.ndarray of int, shape (k,)
        Number of self-stable ranges (-1 unless ok).
    seconds : float
        Wall time of the computation [s].
    cpu_seconds : float
        Processor time of the computation in its process [s].
    """

    names: tuple[str, ...]
    values: np.ndarray
    speeds: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    eigenvalues: np.ndarray
    labels: np.ndarray
    critical_speeds: np.ndarray
    stable_ranges: np.ndarray
    n_stable_ranges: np.ndarray
    seconds: float
    cpu_seconds: float = float("nan")

    def critical(self, label: str) -> np.ndarray:
        """Critical speed of one label (``weave``, ``capsize``, ``wobble``), shape (k,) [m/s]."""
        return self.critical_speeds[:, CRITICAL.index(label)]


#: Per process: the parametric reduced dynamics by base-set fingerprint (built once).
_PARAMETRIC_CACHE: dict[str, ReducedDynamics] = {}


def _pset_key(pset: ParameterSet) -> str:
    options = dict(getattr(pset, "options", None) or {})
    text = json.dumps([pset.name, pset.convention, pset.as_dict(), options], sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _parametric_for(pset: ParameterSet) -> ReducedDynamics:
    """:class:`ReducedDynamics` of the base set with its graphs' parameters as inputs."""
    key = _pset_key(pset)
    fast = _PARAMETRIC_CACHE.get(key)
    if fast is None:
        _PARAMETRIC_CACHE.clear()
        vehicle = build_vehicle(pset)
        fast = _PARAMETRIC_CACHE[key] = ReducedDynamics(vehicle, ParametricModel(vehicle))
    return fast


def compute_points(
    model: str | Path | ParameterSet,
    names: Sequence[str],
    values: np.ndarray,
    speeds: np.ndarray,
    *,
    method: str = "exact",
    n_modes: int | None = None,
) -> PointResults:
    """Eigen-sweeps at a batch of parameter points (the work of one chunk).

    Parameters
    ----------
    model : str, pathlib.Path or ParameterSet
        Base model, as :func:`~motorider_pin.build_vehicle` takes it.
    names : sequence of str
        Parameters set at each point (the set's own convention).
    values : numpy.ndarray, shape (k, len(names))
        Their values [SI].
    speeds : numpy.ndarray, shape (n_speeds,)
        Forward speeds [m/s].
    method : {'exact', 'parametric'}
        ``exact``: :func:`build_vehicle` + :class:`ReducedDynamics` per point, bit for bit
        ``motorider eigen``; ``parametric``: the base set's ``ReducedDynamics`` with a
        :class:`~motorider_pin.model.parametric.ParametricModel`, built once per process, at
        each point (:meth:`ReducedDynamics.at`).
    n_modes : int, optional
        Number of modes (states), used when no point is valid (else the base model is built
        to find it).

    Returns
    -------
    PointResults
        A point that breaks a parameter rule has status ``invalid`` and the rule as reason;
        one whose computation raised has status ``failed``.
    """
    t0, c0 = time.perf_counter(), time.process_time()
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    base = model if isinstance(model, ParameterSet) else load_parameter_set(model)
    names = tuple(names)
    values = np.atleast_2d(np.asarray(values, dtype=float))
    if values.shape[1] != len(names):
        raise ValueError(f"values must have shape (k, {len(names)}), got {values.shape}")
    speeds = np.asarray(speeds, dtype=float).ravel()
    k, ns = values.shape[0], speeds.size
    fast = _parametric_for(base) if method == "parametric" else None
    status, reason, sweeps = _sweep_points(base, names, values, speeds, fast)
    if sweeps:
        nm = next(iter(sweeps.values())).eigenvalues.shape[1]
    elif n_modes is not None:
        nm = n_modes
    elif fast is not None:
        nm = len(fast.states)
    else:  # no valid point: size the mode axis from the base model
        nm = len(ReducedDynamics(build_vehicle(base)).states)
    eig, labels, crit, ranges, n_ranges = _tabulate(sweeps, k, ns, nm)
    return PointResults(
        names=names,
        values=values,
        speeds=speeds,
        status=status,
        reason=reason,
        eigenvalues=eig,
        labels=labels,
        critical_speeds=crit,
        stable_ranges=ranges,
        n_stable_ranges=n_ranges,
        seconds=time.perf_counter() - t0,
        cpu_seconds=time.process_time() - c0,
    )


def _sweep_points(
    base: ParameterSet,
    names: tuple[str, ...],
    values: np.ndarray,
    speeds: np.ndarray,
    fast: ReducedDynamics | None,
) -> tuple[np.ndarray, np.ndarray, dict[int, Any]]:
    """Status and reason of each point, and the eigen-sweep of each valid one (``fast``: the
    parametric dynamics, else a model built per point)."""
    k = values.shape[0]
    status = np.full(k, "", dtype=object)
    reason = np.full(k, "", dtype=object)
    sweeps: dict[int, Any] = {}
    for i in range(k):
        overrides = {n: float(v) for n, v in zip(names, values[i], strict=True)}
        try:
            pset = base.with_overrides(overrides)
        except ParameterError as exc:
            status[i], reason[i] = "invalid", _strip_set(str(exc))
            continue
        try:
            if fast is None:
                sweeps[i] = eigen_sweep(ReducedDynamics(build_vehicle(pset)), speeds)
            else:
                sweeps[i] = eigen_sweep(fast.at(pset), speeds)
        except Exception as exc:  # a numerical failure at one point must not stop a sweep
            status[i] = "failed"
            reason[i] = f"{type(exc).__name__}: {exc}".splitlines()[0]
            continue
        status[i] = "ok"
    return status, reason, sweeps


def _tabulate(
    sweeps: dict[int, Any], k: int, ns: int, nm: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The sweeps as arrays over ``k`` points (fill values where none): eigenvalues [1/s],
    labels, critical speeds [m/s], self-stable ranges [m/s] and their number."""
    eig = np.full((k, ns, nm), complex(np.nan, np.nan))
    labels = np.full((k, nm), "", dtype=object)
    crit = np.full((k, len(CRITICAL)), np.nan)
    ranges = np.full((k, MAX_STABLE_RANGES, 2), np.nan)
    n_ranges = np.full(k, -1, dtype=np.int32)
    for i, sweep in sweeps.items():
        eig[i] = sweep.eigenvalues
        labels[i] = list(sweep.labels)
        for label, speed in sweep.critical_speeds.items():
            if label in CRITICAL:
                crit[i, CRITICAL.index(label)] = speed
        n_ranges[i] = len(sweep.stable_speed_ranges)
        for j, (lo, hi) in enumerate(sweep.stable_speed_ranges[:MAX_STABLE_RANGES]):
            ranges[i, j] = lo, hi
    return eig, labels, crit, ranges, n_ranges
