"""MeshCat animations baked into self-contained HTML: simulation runs and eigenmode shapes.

Both write one HTML file (:mod:`motorider_pin.viz.scene`) whose clip plays on opening: the
pose of every visual is a keyframe track at up to 30 frames/s, interpolated by the viewer,
and the scene shifts so the camera follows the model. The viewer's *Open Controls* panel has
play, pause, reset, a time scrubber and the playback speed (``timeScale``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from motorider_pin.io import native_stderr_silenced
from motorider_pin.model.road import Road, parse_road_text
from motorider_pin.params.schema import ParameterError
from motorider_pin.simulation.result import RUN_KEYS, RunFileError, SimulationResult
from motorider_pin.viz.scene import FPS, SceneAnimation, scene_html, visual_model
from motorider_pin.viz.snapshot import write_html

__all__ = [
    "RUN_KEYS",
    "ModeMotion",
    "Run",
    "VizInputError",
    "animate_mode",
    "animate_run",
    "load_run",
    "mode_motion",
    "resample",
]

#: Keys a run file must have.
#: Most keyframes baked into one clip (two minutes at 30 frames/s).
MAX_FRAMES = 3600
#: Shortest playback period of an oscillating mode [s]: at least 20 keyframes per period.
MIN_PLAYBACK_PERIOD = 20.0 / FPS
#: Playback duration of one rise and fall of a non-oscillating mode [s].
REAL_MODE_CYCLE = 2.0


class VizInputError(ValueError):
    """Bad input to a visualisation (run file, mode label, speed): a one-line message."""


# ---------------------------------------------------------------------------- runs
@dataclass(frozen=True)
class Run:
    """A simulation run read from an NPZ file, checked against the model in it.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Times [s], strictly increasing.
    q : numpy.ndarray, shape (n, nq)
        Configurations in the model's own coordinate order [m, rad].
    q_names : tuple of str
        Coordinate names as stored in the file (columns of the file's q).
    urdf : str
        The URDF text stored in the file.
    model : pinocchio.Model
        The model rebuilt from that URDF.
    path : pathlib.Path
        The file.
    result : SimulationResult or None
        The whole run as read (:meth:`SimulationResult.load`: signals, status, ...), its
        ``q`` in the file's column order.
    """

    t: np.ndarray
    q: np.ndarray
    q_names: tuple[str, ...]
    urdf: str
    model: pin.Model
    path: Path
    result: SimulationResult | None = None


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def load_run(path: str | Path) -> Run:
    """Read and check a run file.

    Parameters
    ----------
    path : str or pathlib.Path
        NPZ with ``t`` [s], shape (n,); ``q``, shape (n, nq); ``q_names``, nq strings (joint
        names of the model); ``urdf``, the URDF text (a 0-d string array). Read by
        :meth:`motorider_pin.simulation.result.SimulationResult.load` (``allow_pickle=False``): the
        rest
        of a simulated run (speeds, signals, status) comes along as :attr:`Run.result`.

    Raises
    ------
    VizInputError
        (a ``ValueError``) with a one-line message naming the file and the problem: missing
        file or key, unreadable file, wrong shapes, non-finite values, times not increasing,
        unknown or repeated coordinate names, a URDF that does not parse, or a model whose
        coordinates do not match ``q_names``.
    """
    path = Path(path)
    where = f"run file '{path}'"
    try:
        result = SimulationResult.load(path)
    except RunFileError as exc:
        raise VizInputError(str(exc)) from None
    t, q, q_names, urdf_text = result.t, result.q, result.q_names, result.urdf
    try:
        with native_stderr_silenced():  # urdfdom prints its parse errors on fd 2
            model = pin.buildModelFromXML(urdf_text)
    except (RuntimeError, ValueError) as exc:
        raise VizInputError(f"{where}: 'urdf' does not parse ({_one_line(exc)})") from None
    joints = list(model.names[1:])
    unknown = [n for n in q_names if n not in joints]
    if unknown:
        raise VizInputError(
            f"{where}: unknown coordinate name(s) {', '.join(unknown)} in 'q_names' "
            f"(joints of its URDF: {', '.join(joints) or 'none'})"
        )
    order = np.zeros(model.nq, dtype=int)
    for jid in range(1, model.njoints):
        joint, name = model.joints[jid], model.names[jid]
        if joint.nq != 1:
            raise VizInputError(
                f"{where}: the model does not match: joint '{name}' has {joint.nq} "
                "coordinates; run files name one coordinate per 1-DOF joint"
            )
        if name not in q_names:
            lacking = [n for n in joints if n not in q_names]
            raise VizInputError(
                f"{where}: the model does not match: its URDF has coordinate(s) "
                f"{', '.join(lacking)} that 'q_names' lacks"
            )
        order[joint.idx_q] = q_names.index(name)
    return Run(t, q[:, order], q_names, urdf_text, model, path, result)


def resample(
    t: np.ndarray, q: np.ndarray, fps: float = FPS, max_frames: int = MAX_FRAMES
) -> tuple[np.ndarray, np.ndarray]:
    """Keyframes of a run: at most ``fps`` per second and ``max_frames`` in all.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Strictly increasing times [s].
    q : numpy.ndarray, shape (n, nq)
        Configurations.
    fps, max_frames : float, int
        Frame-rate and count limits.

    Returns
    -------
    times : numpy.ndarray, shape (m,)
        Playback times from 0 [s]: the run's own when they are sparse enough, else a uniform
        grid (plus the last time) with q interpolated linearly per coordinate.
    q : numpy.ndarray, shape (m, nq)
    """
    t = np.asarray(t, dtype=float)
    duration = float(t[-1] - t[0])
    rate = min(fps, (max_frames - 1) / duration)
    if (t.size - 1) <= rate * duration * (1 + 1e-9) and t.size <= max_frames:
        return t - t[0], np.asarray(q, dtype=float)
    grid = t[0] + np.arange(int(np.floor(duration * rate)) + 1) / rate
    if t[-1] - grid[-1] > 0.25 / rate:
        grid = np.append(grid, t[-1])
    grid = grid[:max_frames]
    qg = np.column_stack([np.interp(grid, t, q[:, j]) for j in range(q.shape[1])])
    return grid - t[0], qg


def animate_run(
    npz_path: str | Path,
    out_html: str | Path,
    *,
    package_dirs: Sequence[str | Path] | None = None,
    road: Road | None = None,
) -> Path:
    """Write a self-contained HTML animation of a simulation run.

    Parameters
    ----------
    npz_path : str or pathlib.Path
        Run file (see :func:`load_run`); the model is rebuilt from the URDF inside it, so
        no parameter set is needed.
    out_html : str or pathlib.Path
        Output file, written atomically.
    package_dirs : sequence of path, optional
        Folders searched for mesh files named by the URDF.
    road : motorider_pin.model.road.Road, optional
        The road to draw as the ground (default: the road the run file keeps, if any).

    Returns
    -------
    pathlib.Path
        ``out_html``. The clip plays once at real time (keyframes subsampled to at most
        30 per second, :func:`resample`) and holds its last frame.

    Raises
    ------
    VizInputError
        On a bad run file (:func:`load_run`).
    """
    run = load_run(npz_path)
    if road is None and run.result is not None and run.result.road:  # kept by the run file
        try:
            road = parse_road_text(run.result.road, f"run file '{run.path}': road")
        except ParameterError as exc:
            raise VizInputError(str(exc)) from None
    times, q = resample(run.t, run.q)
    geometry = visual_model(run.model, run.urdf, package_dirs)
    html = scene_html(
        run.model,
        geometry,
        title=f"motorider run: {run.path.name}",
        manifest={
            "kind": "run",
            "run_file": run.path.name,
            "run_samples": int(run.t.size),
            "t0_s": float(run.t[0]),
            "q_names": list(run.model.names[1:]),
        },
        animation=SceneAnimation(times, q, repetitions=1),
        road=road,
    )
    return write_html(out_html, html)


# ---------------------------------------------------------------------------- modes
@dataclass(frozen=True)
class ModeMotion:
    """Motion of the vehicle in one eigenmode, ready to animate.

    Attributes
    ----------
    label : str
        Mode label (e.g. ``weave``, ``capsize``, ``castor``).
    speed : float
        Forward speed [m/s].
    eigenvalue : complex
        The mode's eigenvalue at that speed [1/s].
    shape : numpy.ndarray, shape (k,), complex
        Normalised shape on the linearised coordinates ``coordinates`` [rad or m]: the
        largest angle amplitude equals ``amplitude``, that entry real and positive.
    coordinates : tuple of str
        Names of the linearised coordinates.
    amplitude : float
        Largest angle amplitude [rad].
    times : numpy.ndarray, shape (n,)
        Playback times [s], from 0.
    time_scale : float
        Physical time per playback time (``<= 1``; below 1 for fast modes, slowed down so
        each period gets at least 20 keyframes).
    q : numpy.ndarray, shape (n, nq)
        Configurations (contact constraints solved) at ``times``.
    """

    label: str
    speed: float
    eigenvalue: complex
    shape: np.ndarray
    coordinates: tuple[str, ...]
    amplitude: float
    times: np.ndarray
    time_scale: float
    q: np.ndarray

    @property
    def oscillates(self) -> bool:
        """Whether the eigenvalue is complex."""
        return _oscillates(self.eigenvalue)


def _oscillates(lam: complex) -> bool:
    return abs(lam.imag) > 1e-9 * (1.0 + abs(lam))


def _pick_mode(rd, label: str, speed: float) -> tuple[complex, np.ndarray]:
    from motorider_pin.stability.eigen_sweep import eigen_sweep

    sweep = eigen_sweep(rd, np.array([speed, speed + 1.0]))
    try:
        # The one rule (motorider_pin.stability.modes.mode_column): of a pair the root with Im > 0
        # (its conjugate gives the same motion); of real roots the least stable.
        j = sweep.column(label, speed)
    except KeyError:
        known = ", ".join(dict.fromkeys(sweep.labels))
        raise VizInputError(
            f"no mode labelled '{label}' at {speed:g} m/s (modes: {known})"
        ) from None
    return complex(sweep.eigenvalues[0, j]), sweep.eigenvectors[0][:, j]


def mode_motion(
    rd,
    label: str,
    speed: float,
    *,
    amplitude: float = np.deg2rad(5.0),
    periods: int = 3,
) -> ModeMotion:
    """The motion of a labelled eigenmode of straight running, envelope removed.

    Parameters
    ----------
    rd : motorider_pin.ReducedDynamics
        The vehicle's reduced dynamics.
    label : str
        Mode label from :func:`motorider_pin.eigen_sweep` (``weave``, ``capsize``, ...).
    speed : float
        Forward speed [m/s].
    amplitude : float
        Largest angle amplitude among the linearised coordinates [rad], default 5 degrees.
    periods : int
        Number of periods (oscillating mode) or rise-and-fall cycles (real mode).

    Returns
    -------
    ModeMotion

    Notes
    -----
    With eigenvalue ``lambda = sigma + i omega`` and eigenvector ``x`` (linearised
    coordinates ``rd.lin_q``, named by ``rd.states``), the linearised coordinates are

    * oscillating mode: ``q0 + Re(x exp(i omega t))`` -- the exponential envelope
      ``exp(sigma t)`` of a growing or decaying mode is scaled out, so the shape keeps its
      amplitude and loops seamlessly; ``sigma`` is only reported;
    * real mode (``omega = 0``): with the envelope scaled out nothing would move, so the shape
      ``x`` is shown rising and falling, ``q0 + x (1 - cos(2 pi t / T)) / 2`` with
      ``T = 2`` s of playback per cycle.

    The dependent coordinates (height, pitch) solve the contact constraints exactly at every
    frame (``rd.dependent``), so the wheels stay on the ground; the cyclic coordinates
    (ground position, yaw, wheel spins) advance at their straight-running rates, so the
    vehicle rolls forward at ``speed``. Fast modes are slowed down (``time_scale``) so each
    period lasts at least 2/3 s of playback; the forward motion is slowed with them.
    """
    if not np.isfinite(speed):
        raise VizInputError(f"speed {speed} m/s is not finite")
    if not (np.isfinite(amplitude) and 0.0 < amplitude <= np.deg2rad(45.0)):
        raise VizInputError(f"amplitude {np.rad2deg(amplitude):g} deg must be in (0, 45]")
    if int(periods) < 1:
        raise VizInputError(f"periods {periods} must be at least 1")
    lam, vec = _pick_mode(rd, label, float(speed))
    shape = _scaled_shape(rd, vec, amplitude, f"mode '{label}' at {speed:g} m/s")
    shape, times, tau, time_scale, lin = _mode_timeline(lam, shape, periods)
    q = _rolling_frames(rd, speed, tau, lin)
    if not np.all(np.isfinite(q)):
        raise VizInputError(
            f"mode '{label}': the contact constraints have no solution at this amplitude"
        )
    return ModeMotion(
        label=label,
        speed=float(speed),
        eigenvalue=lam,
        shape=shape,
        coordinates=tuple(rd.vehicle.q_names[i] for i in rd.lin_q),
        amplitude=float(amplitude),
        times=times,
        time_scale=float(time_scale),
        q=q,
    )


def _scaled_shape(rd, vec: np.ndarray, amplitude: float, what: str) -> np.ndarray:
    """The linearised part of ``vec`` [rad, m], its largest angle real and ``amplitude`` [rad]."""
    # With no revolute coordinate among them, the largest of all is the pivot.
    veh = rd.vehicle
    nl = len(rd.lin_q)
    shape = np.asarray(vec[:nl], dtype=complex)
    model = veh.model
    angles = [
        k
        for k, i in enumerate(rd.lin_q)
        if model.joints[model.getJointId(veh.q_names[i])].shortname().startswith("JointModelR")
    ] or list(range(nl))
    k_max = angles[int(np.argmax(np.abs(shape[angles])))]
    pivot = shape[k_max]
    if abs(pivot) == 0.0:
        raise VizInputError(f"{what} has no coordinate motion")
    return shape * (amplitude / abs(pivot)) * (abs(pivot) / pivot)


def _mode_timeline(lam: complex, shape: np.ndarray, periods: int):
    """``(shape, playback times [s], physical times [s], time scale, coordinates [rad, m])``."""
    # The envelope is scaled out (see mode_motion); fast modes are slowed by time_scale.
    if _oscillates(lam):
        omega = abs(lam.imag)
        period = 2 * np.pi / omega
        time_scale = min(1.0, period / MIN_PLAYBACK_PERIOD)
        play = periods * period / time_scale
        n = round(play * FPS) + 1
        times = np.linspace(0.0, play, n)
        tau = times * time_scale
        if lam.imag < 0:
            shape = shape.conj()
        lin = np.real(shape[None, :] * np.exp(1j * omega * tau)[:, None])
    else:
        time_scale = 1.0
        play = periods * REAL_MODE_CYCLE
        n = round(play * FPS) + 1
        times = np.linspace(0.0, play, n)
        tau = times
        envelope = 0.5 * (1.0 - np.cos(2 * np.pi * times / REAL_MODE_CYCLE))
        lin = np.real(shape)[None, :] * envelope[:, None]
    return shape, times, tau, time_scale, lin


def _rolling_frames(rd, speed: float, tau: np.ndarray, lin: np.ndarray) -> np.ndarray:
    """Configurations [m, rad]: straight running at ``speed`` [m/s] plus ``lin``, contacts met."""
    veh = rd.vehicle
    # Straight-running rates of every coordinate at the reference configuration.
    q_ref, u_ref = rd.configuration(np.zeros(len(rd.states)), speed)
    v_ref = np.asarray(rd.udot(q=q_ref, u=u_ref, tau=np.zeros(veh.nv))["v"]).ravel()
    cyclic = veh.indices(veh.cyclic_coordinates)

    n = len(tau)
    q = np.tile(q_ref, (n, 1))
    q[:, cyclic] += tau[:, None] * v_ref[cyclic][None, :]
    q[:, rd.lin_q] += lin
    guess = q_ref[rd.dep_q]
    for k in range(n):
        guess = np.asarray(rd.dependent(guess, q[k])).ravel()
        q[k, rd.dep_q] = guess
    return q


def animate_mode(
    reduced_dynamics,
    label: str,
    speed: float,
    out_html: str | Path,
    amplitude: float = np.deg2rad(5.0),
    *,
    periods: int = 3,
    repetitions: int = 1000,
) -> Path:
    """Write a self-contained HTML animation of an eigenmode's shape.

    Parameters
    ----------
    reduced_dynamics : motorider_pin.ReducedDynamics
        The vehicle's reduced dynamics.
    label : str
        Mode label (``weave``, ``capsize``, ``castor``, ``wobble``, ...).
    speed : float
        Forward speed [m/s].
    out_html : str or pathlib.Path
        Output file, written atomically.
    amplitude : float
        Largest angle amplitude [rad], default 5 degrees.
    periods : int
        Periods per loop of the clip.
    repetitions : int
        Loops of the clip before it stops.

    Returns
    -------
    pathlib.Path
        ``out_html``.

    Raises
    ------
    VizInputError
        On an unknown label, a non-finite speed or an amplitude outside (0, 45] degrees.

    Notes
    -----
    The motion is :func:`mode_motion`'s: a growing or decaying mode's exponential envelope
    is scaled out (constant amplitude, ``Re(x exp(i omega t))``); a real mode rises and falls.
    The clip holds a whole number of periods, so the shape loops seamlessly; the forward
    travel starts again at each loop.
    """
    rd = reduced_dynamics
    motion = mode_motion(rd, label, speed, amplitude=amplitude, periods=periods)
    veh = rd.vehicle
    geometry = visual_model(veh.model, veh.urdf)
    lam = motion.eigenvalue
    html = scene_html(
        veh.model,
        geometry,
        title=f"motorider: {veh.name} {label} mode at {speed:g} m/s",
        manifest={
            "kind": "mode",
            "model": veh.name,
            "mode": label,
            "speed_m_s": motion.speed,
            "eigenvalue": [lam.real, lam.imag],
            "frequency_hz": abs(lam.imag) / (2 * np.pi),
            "envelope": "scaled out" if motion.oscillates else "rise and fall",
            "amplitude_rad": motion.amplitude,
            "time_scale": motion.time_scale,
            "shape": {
                name: [float(abs(z)), float(np.angle(z))]
                for name, z in zip(motion.coordinates, motion.shape, strict=True)
            },
            "q_names": list(veh.q_names),
        },
        animation=SceneAnimation(motion.times, motion.q, repetitions=repetitions),
    )
    return write_html(out_html, html)
