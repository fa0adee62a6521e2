"""The run file: one type, :class:`SimulationResult`, written by the simulation
(:meth:`SimulationResult.save`) and read back by :meth:`SimulationResult.load` (the 3-D
animation, analyses)."""

from __future__ import annotations

import math
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motorider_pin.io import atomic_write

__all__ = ["RUN_KEYS", "RunFileError", "SimulationResult"]

#: Keys every run file has (the rest is optional on reading).
RUN_KEYS = ("t", "q", "q_names", "urdf")


class RunFileError(ValueError):
    """A run file that cannot be read: one line naming the file and the problem."""


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


@dataclass(frozen=True)
class SimulationResult:
    """A simulated run (SI units; see :meth:`save` for the file layout).

    Attributes
    ----------
    t : ndarray, shape (n,)
        Output times [s].
    q, v : ndarray, shape (n, nv)
        Coordinates [m, rad] and speeds [m/s, rad/s].
    tau : ndarray, shape (n, nv)
        Applied joint forces (controllers, disturbances, throttle) [N m, N].
    energy : ndarray, shape (n,)
        Kinetic + gravitational + spring energy [J].
    constraint_residual : ndarray, shape (n,)
        Largest holonomic residual before projection [m, -].
    signals : dict of str to ndarray
        Controller and muscle signals, normal loads, tyre forces, speed.
    completed : bool
        Whether the run reached its end time.
    status : str
        ``completed``, or what ended the run and when, one line (``capsize at t = ...``,
        ``contact loss ...``, ``diverged at t = ...``, ``failed at t = ...``).
    outcome : str
        The kind: ``completed``, ``capsize``, ``contact_loss``, ``diverged`` or
        ``integrator_failure``.
    end_time : float
        Time the run ended [s] (its last sample).
    road : str
        The road the run was simulated on, as a road file (YAML, :mod:`motorider_pin.model.road`;
        ``motorider animate`` draws it); empty on flat ground.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    q_names: tuple[str, ...]
    tau: np.ndarray
    energy: np.ndarray
    constraint_residual: np.ndarray
    signals: Mapping[str, np.ndarray]
    urdf: str
    completed: bool
    status: str
    outcome: str = "completed"
    end_time: float = math.nan
    road: str = ""

    @property
    def signal_names(self) -> tuple[str, ...]:
        """Names of the recorded signals."""
        return tuple(self.signals)

    def plot(self, ax=None, path: str | Path | None = None, title: str = ""):
        """Time histories as the seed paper's Fig. 8-10 (steer torque [N m], steer and roll
        [deg], rider motion, speed, contact forces [N]), one panel each.

        Hands off to :func:`motorider_pin.viz.plots.plot_run` (Matplotlib is imported only
        here). ``ax``: at least as many Axes as panels (a new figure by default); ``path``:
        written atomically, format from the suffix. Returns the figure.
        """
        from motorider_pin.viz.plots import plot_run  # hand-off: see tests/test_layout.py

        return plot_run(self, path=path, title=title, ax=ax)

    def save(self, path: str | Path) -> None:
        """Write the run as NPZ, atomically: ``t, q, v, q_names, v_names, tau, energy,
        constraint_residual, urdf, status, outcome, end_time, completed``, ``road`` (on a road)
        and ``signal_<name>`` arrays."""
        arrays = {
            "t": self.t,
            "q": self.q,
            "v": self.v,
            "q_names": np.array(self.q_names),
            "v_names": np.array(self.q_names),
            "tau": self.tau,
            "energy": self.energy,
            "constraint_residual": self.constraint_residual,
            "urdf": np.array(self.urdf),
            "status": np.array(self.status),
            "outcome": np.array(self.outcome),
            "end_time": np.array(self.end_time),
            "completed": np.array(self.completed),
        }
        if self.road:
            arrays["road"] = np.array(self.road)
        arrays.update({f"signal_{k}": np.asarray(v) for k, v in self.signals.items()})
        atomic_write(path, lambda fh: np.savez_compressed(fh, **arrays))

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a run file written by :meth:`save` (or a minimal one: ``t, q, q_names,
        urdf``; absent arrays read as NaN, an absent status as ``completed``).

        Checks what needs no model: the file is an NPZ archive (read with
        ``allow_pickle=False``) with the keys :data:`RUN_KEYS`; ``t`` finite and strictly
        increasing, shape (n,), n >= 2; ``q_names`` distinct strings; ``q`` finite, shape
        (n, len(q_names)); ``urdf`` a 0-d string array.

        Raises
        ------
        RunFileError
            (a ``ValueError``) with one line naming the file and the problem.
        """
        path = Path(path)
        where = f"run file '{path}'"
        arrays = _read_arrays(path, where)
        t, q, names, urdf = (arrays[k] for k in RUN_KEYS)
        t = _checked_times(t, where)
        q_names = _checked_names(names, where)
        shape = (t.size, len(q_names))
        q = _checked_coordinates(q, shape, where)
        if urdf.ndim != 0 or urdf.dtype.kind not in "US":
            raise RunFileError(f"{where}: 'urdf' must be the URDF text (a 0-d string array)")

        def optional(key: str, shape: tuple[int, ...]) -> np.ndarray:
            return _optional(arrays, key, shape, where)

        status = str(arrays.get("status", "completed"))
        completed = bool(arrays.get("completed", status == "completed"))
        outcome = str(arrays.get("outcome", "completed" if completed else "unknown"))
        return cls(
            t=t,
            q=q,
            v=optional("v", shape),
            q_names=q_names,
            tau=optional("tau", shape),
            energy=optional("energy", (t.size,)),
            constraint_residual=optional("constraint_residual", (t.size,)),
            signals={k.removeprefix("signal_"): optional(k, (t.size,))
                     for k in arrays if k.startswith("signal_")},
            urdf=str(urdf),
            completed=completed,
            status=status,
            outcome=outcome,
            end_time=float(arrays.get("end_time", t[-1])),
            road=str(arrays.get("road", "")),
        )


def _read_arrays(path: Path, where: str) -> dict[str, np.ndarray]:
    """All arrays of the NPZ archive at ``path`` (read with ``allow_pickle=False``), which
    must hold the keys :data:`RUN_KEYS`; :class:`RunFileError` (one line) otherwise."""
    if not path.is_file():
        raise RunFileError(f"{where} does not exist")
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise RunFileError(f"{where}: not a readable NPZ file ({_one_line(exc)})") from None
    if not isinstance(npz, np.lib.npyio.NpzFile):
        raise RunFileError(f"{where}: not an NPZ archive (it holds a single array)")
    try:
        with npz:
            missing = [k for k in RUN_KEYS if k not in npz.files]
            if missing:
                raise RunFileError(
                    f"{where}: missing key(s) {', '.join(missing)} (a run needs "
                    f"{', '.join(RUN_KEYS)}; found {', '.join(npz.files) or 'none'})"
                )
            return {k: npz[k] for k in npz.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        if isinstance(exc, RunFileError):
            raise
        raise RunFileError(f"{where}: not a readable NPZ file ({_one_line(exc)})") from None


def _checked_times(t: np.ndarray, where: str) -> np.ndarray:
    """The output times [s] as floats: finite, strictly increasing, shape (n,), n >= 2."""
    if t.ndim != 1 or t.size < 2 or not np.issubdtype(t.dtype, np.number):
        raise RunFileError(
            f"{where}: 't' must be numbers with shape (n,), n >= 2; got {t.shape}")
    t = t.astype(float)
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise RunFileError(f"{where}: 't' must be finite and strictly increasing")
    return t


def _checked_names(names: np.ndarray, where: str) -> tuple[str, ...]:
    """The coordinate names: a 1-D array of distinct strings."""
    if names.ndim != 1 or names.dtype.kind not in "US":
        raise RunFileError(f"{where}: 'q_names' must be a 1-D array of strings")
    q_names = tuple(str(n) for n in names.astype(str))
    if len(set(q_names)) != len(q_names):
        dup = sorted({n for n in q_names if q_names.count(n) > 1})
        raise RunFileError(
            f"{where}: repeated coordinate name(s) {', '.join(dup)} in 'q_names'")
    return q_names


def _checked_coordinates(q: np.ndarray, shape: tuple[int, int], where: str) -> np.ndarray:
    """The coordinates [m, rad] as floats: finite, of shape (len(t), len(q_names))."""
    if q.ndim != 2 or q.shape != shape or not np.issubdtype(q.dtype, np.number):
        raise RunFileError(
            f"{where}: 'q' must have shape (len(t), len(q_names)) = "
            f"({shape[0]}, {shape[1]}); got {q.shape}"
        )
    q = q.astype(float)
    if not np.all(np.isfinite(q)):
        raise RunFileError(f"{where}: 'q' has non-finite values")
    return q


def _optional(arrays: dict, key: str, shape: tuple[int, ...], where: str) -> np.ndarray:
    """An optional array as floats of ``shape`` (SI units as saved), NaN where absent."""
    value = arrays.get(key)
    if value is None:
        return np.full(shape, np.nan)
    if value.shape != shape or not np.issubdtype(value.dtype, np.number):
        raise RunFileError(f"{where}: '{key}' must be numbers of shape {shape}")
    return value.astype(float)
