"""Steady turning: equilibria of the reduced dynamics at a roll angle or turn radius, and the
eigenvalues about them.

In a steady turn the ground position and the yaw angle grow (they are cyclic), and every other
state of the reduced model stays constant: the turn is an *equilibrium* of
:meth:`ReducedDynamics.state_derivative
<motorider_pin.dynamics.reduced.ReducedDynamics.state_derivative>`
with the rider holding a constant steer torque, and the forward speed held by the drive torque
(as in the straight-running linear model). Unknowns and equations, with ``n_l`` linear
coordinates, ``n_r`` rate states and ``n_t`` tyre forces (:attr:`ReducedDynamics.states`):

* unknowns: the linear coordinates except roll (steer, suspension sag, rider posture); the rate
  states that are free in a steady turn (``lateral_velocity`` and ``yaw_rate`` with tyre
  forces: with rigid rolling the yaw rate is a dependent speed fixed by roll and steer); the
  tyre lateral forces; the steer torque. The coordinate rates are zero; the roll torque and the
  rider's joint torques are zero (the rider's posture is held by the passive elements).
* equations: the state derivative is zero, rows ``n_l`` onward (rate and tyre-lag rows; the
  first ``n_l`` rows are the coordinate rates, zero by construction). The lateral-velocity row
  is already written in the heading frame, so a constant lateral velocity is a steady state.

That is ``n_r + n_t`` equations in as many unknowns. With the radius imposed, roll joins the
unknowns and ``yaw_rate = V / R`` the equations. Newton's method with the exact Jacobian (the
``A`` and ``B`` outputs of the model's CasADi linear function) solves them, continued from
straight running in steps of roll (Euler predictor along the exact tangent, step halving on
failure).

Sign conventions (the model's, REP-103): roll is positive to the right, steer and yaw positive
to the left. A turn to the right has positive roll, negative yaw rate and negative radius.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.optimize import linear_sum_assignment

from motorider_pin.dynamics.reduced import LinearModel, ReducedDynamics, _selection
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.stability.modes import ModalRates, mode_column, track_modes

__all__ = [
    "SteadyTurn",
    "TurnEquations",
    "TurnSweep",
    "linearise_turn",
    "steady_turn",
    "turn_eigenvalues",
]

#: Largest roll step of the continuation [rad] (about 2.9 degrees).
MAX_ROLL_STEP = 0.05
_NEWTON_ITERATIONS = 30
_TOLERANCE = 1e-14  # scaled residual at which Newton stops
_ACCEPT = 1e-8  # scaled residual above which a solve has failed
_HALVINGS = 10


@dataclass(frozen=True)
class SteadyTurn:
    """A steady turn of the reduced model: an equilibrium with yaw and ground position cyclic.

    Attributes
    ----------
    speed : float
        Forward speed V [m/s] (rear wheel spin rate times its radius).
    roll : float
        Roll angle [rad], positive to the right.
    steer : float
        Steer angle [rad], positive to the left.
    steer_torque : float
        Steer torque the rider holds [N m], positive to the left.
    yaw_rate : float
        World-z angular velocity of the rear frame [rad/s], positive to the left.
    radius : float
        Turn radius ``V / yaw_rate`` [m], signed like the yaw rate (negative to the right,
        ``inf`` when running straight). For a knife-edge wheel rolling without side slip it is
        exactly the radius of the rear contact point's path; with tyre side slip that radius is
        larger by the factor ``sqrt(1 + (v_slip / V)^2)`` (1 + 1e-6 for Sharp's motorcycle at
        0.4 rad), with a crowned tyre the rolling radius changes with camber.
    x : numpy.ndarray, shape (n_states,)
        The linear-state vector (:attr:`states`): coordinates as deviations from the
        reference configuration, rates, tyre forces; ``rd.linearise(V, x, inputs)`` linearises
        the model about the turn (:func:`linearise_turn`).
    inputs : numpy.ndarray, shape (n_inputs,)
        The inputs held (:attr:`Vehicle.inputs` order): the steer torque, zero elsewhere [N m].
    q : numpy.ndarray, shape (nq,)
        Full configuration with the dependent coordinates (height, pitch, closures) solved and
        the cyclic ones at their reference values [m, rad].
    coordinates : dict of str to float
        The linear coordinates (roll, steer, suspension sag, rider posture), deviations from the
        reference configuration [rad, m].
    drive_torque : float
        Rear-wheel drive torque that holds the speed [N m].
    residual : float
        Infinity norm of the state derivative at the solution [SI].
    states : tuple of str
        Names of the entries of ``x``.
    """

    speed: float
    roll: float
    steer: float
    steer_torque: float
    yaw_rate: float
    radius: float
    x: np.ndarray
    inputs: np.ndarray
    q: np.ndarray
    coordinates: dict[str, float]
    drive_torque: float
    residual: float
    states: tuple[str, ...]

    def state(self, name: str) -> float:
        """Value of one named state (e.g. ``lateral_velocity`` [m/s], ``front_lateral_force``
        [N])."""
        try:
            return float(self.x[self.states.index(name)])
        except ValueError:
            raise KeyError(f"unknown state '{name}' (states: {', '.join(self.states)})") from None


class TurnEquations:
    """The steady-turn equations of a reduced model, with their exact Jacobian.

    Parameters
    ----------
    rd : ReducedDynamics
        The model.
    imposed : {"roll", "radius"}
        What is given: the roll angle (parameter ``p`` = roll [rad]) or the turn radius
        (parameter ``p`` = path curvature ``1 / R`` [1/m]; roll becomes an unknown).

    Attributes
    ----------
    unknowns : tuple of str
        Names of the unknowns ``z``: state names, then ``steer_torque``.
    equations : tuple of str
        Names of the residual rows: ``d(<state>)/dt``, then ``yaw_rate - V/R`` when the radius
        is imposed.
    """

    def __init__(self, rd: ReducedDynamics, imposed: str = "roll") -> None:
        if imposed not in ("roll", "radius"):
            raise ValueError(f"imposed must be 'roll' or 'radius', not {imposed!r}")
        if "roll" not in rd.coordinates or "steer_torque" not in rd.vehicle.inputs:
            raise ValueError("steady turning needs a roll coordinate and a steer_torque input")
        self.rd, self.imposed = rd, imposed
        veh = rd.vehicle
        nl, nr, nt = len(rd.lin_q), len(rd.lin_u), rd.n_forces
        self._nl, self._nr, self._nt = nl, nr, nt
        self._roll = rd.coordinates.index("roll")
        self._steer = rd.coordinates.index("steer")
        self._steer_input = list(veh.inputs).index("steer_torque")
        coords = [k for k in range(nl) if imposed == "radius" or k != self._roll]
        # lateral velocity, yaw rate (tyre models); forward velocity, front spin (with slip)
        free_rates = list(range(2 * nl, nl + nr))
        self._x_idx = coords + free_rates + list(range(nl + nr, nl + nr + nt))
        self.unknowns = (*(rd.states[k] for k in self._x_idx), "steer_torque")
        self.equations = tuple(f"d({s})/dt" for s in rd.states[nl:]) + (
            ("yaw_rate - V/R",) if imposed == "radius" else ()
        )
        self._loads = rd.tyre_loads()
        self._scale = self._row_scale()
        self._fn = self._build()

    # ------------------------------------------------------------------ casadi graph
    def _build(self) -> ca.Function:
        rd, veh = self.rd, self.rd.vehicle
        nl, nt = self._nl, self._nt
        nx = nl + self._nr + nt
        nz = len(self.unknowns)
        z, p, V = ca.MX.sym("z", nz), ca.MX.sym("p"), ca.MX.sym("V")
        Px = _selection(nx, self._x_idx)
        x = Px @ z[: nz - 1]
        if self.imposed == "roll":
            e_roll = np.zeros(nx)
            e_roll[self._roll] = 1.0
            x = x + e_roll * p
        e_T = np.zeros(len(veh.inputs))
        e_T[self._steer_input] = 1.0
        f = e_T * z[nz - 1]
        lin = rd.linear_function(x=x, V=V, f=f, fq=ca.DM.zeros(nl), Fz=self._loads)
        A, B, xdot, drive = lin["A"], lin["B"], lin["xdot"], lin["drive"]
        r = xdot[nl:]
        J = ca.horzcat(A[nl:, :] @ Px, B[nl:, self._steer_input])
        dr_dp = A[nl:, self._roll] if self.imposed == "roll" else ca.MX.zeros(r.shape[0])
        q, u = rd.configuration(x, V)
        yaw_rate = rd.velocity(q, u)[veh.index("yaw")]
        if self.imposed == "radius":
            r = ca.vertcat(r, yaw_rate - V * p)
            J = ca.vertcat(J, ca.jacobian(yaw_rate, z))
            dr_dp = ca.vertcat(dr_dp, -V)
        return ca.Function(
            "steady_turn",
            [z, p, V],
            [r, J, dr_dp, x, f, A, xdot, drive, yaw_rate, q],
            ["z", "p", "V"],
            ["r", "J", "dr_dp", "x", "f", "A", "xdot", "drive", "yaw_rate", "q"],
        )

    def _row_scale(self) -> np.ndarray:
        """Row weights of the convergence test: tyre-lag rows (N/s) become force errors per
        unit load, ``sigma / (V F_z)``; the speed factor is applied in :meth:`scaled`."""
        scale = np.ones(len(self.equations))
        n = len(self.rd.tyres)
        for k, tyre in enumerate(self.rd.tyres.values()):
            scale[self._nr + k] = tyre.relaxation_length / max(float(self._loads[k]), 1.0)
            if self.rd.slip:  # the longitudinal lag rows, weighted alike
                scale[self._nr + n + k] = scale[self._nr + k]
        return scale

    # ------------------------------------------------------------------ numeric interface
    def evaluate(self, z: np.ndarray, p: float, speed: float) -> dict[str, np.ndarray]:
        """All outputs at unknowns ``z``, parameter ``p`` and speed [m/s], as numpy arrays."""
        out = self._fn(z, p, speed)
        return {k: np.asarray(v) for k, v in zip(self._fn.name_out(), out, strict=True)}

    def residual(self, z: np.ndarray, p: float, speed: float) -> np.ndarray:
        """Residual rows (:attr:`equations`) [SI], shape (n_unknowns,)."""
        return np.asarray(self._fn(z, p, speed)[0]).ravel()

    def jacobian(self, z: np.ndarray, p: float, speed: float) -> np.ndarray:
        """Exact Jacobian of :meth:`residual` with respect to ``z``, shape (n, n)."""
        return np.asarray(self._fn(z, p, speed)[1])

    def scaled(self, r: np.ndarray, speed: float) -> float:
        """Dimensionless size of a residual: accelerations as they are [1/s^2, m/s^2], tyre-lag
        rows as force errors per unit static load."""
        s = self._scale.copy()
        s[self._nr : self._nr + self._nt] /= speed
        return float(np.abs(r * s).max())

    def start(self, speed: float) -> np.ndarray:
        """Unknowns of straight running at ``speed`` [m/s] (the straight equilibrium)."""
        x0 = self.rd.equilibrium(speed)
        return np.append(x0[self._x_idx], self.rd.equilibrium_inputs(speed)[self._steer_input])

    def newton(self, z: np.ndarray, p: float, speed: float) -> tuple[np.ndarray, float, bool]:
        """Newton's method from ``z``: (solution, scaled residual, converged).

        Iterates to a scaled residual of 1e-14, or until the residual stops falling (the
        rounding floor of stiff models); converged means a residual below 1e-8.
        """
        z, res, ok, _ = self._newton(z, p, speed)
        return z, res, ok

    def _newton(self, z: np.ndarray, p: float, speed: float):
        """:meth:`newton`, also returning the tangent ``dz/dp`` at the last iterate."""
        z = np.array(z, dtype=float)
        prev = first = np.inf
        for k in range(_NEWTON_ITERATIONS + 1):
            r, J, dr_dp = (np.asarray(v) for v in self._fn(z, p, speed)[:3])
            r = r.ravel()
            res = self.scaled(r, speed)
            first = res if k == 0 else first
            if not np.isfinite(res) or (k >= 3 and res > 1e3 * first):
                return z, res, False, None  # diverging
            floor = k >= 2 and res > 0.5 * prev and res < _ACCEPT
            if res <= _TOLERANCE or floor or k == _NEWTON_ITERATIONS:
                break
            prev = res
            try:
                z = z - np.linalg.solve(J, r)
            except np.linalg.LinAlgError:
                return z, res, False, None
        try:
            tangent = -np.linalg.solve(J, dr_dp.ravel())
        except np.linalg.LinAlgError:
            tangent = None
        return z, res, res < _ACCEPT and tangent is not None, tangent

    def tangent(self, z: np.ndarray, p: float, speed: float) -> np.ndarray:
        """``dz/dp`` along the solution branch (implicit function theorem)."""
        out = self._fn(z, p, speed)
        return -np.linalg.solve(np.asarray(out[1]), np.asarray(out[2]).ravel())

    def roll_of(self, z: np.ndarray, p: float) -> float:
        """Roll angle [rad] at unknowns ``z`` and parameter ``p``."""
        return float(p) if self.imposed == "roll" else float(z[self._roll])

    def continuation(
        self,
        z: np.ndarray,
        p_from: float,
        p_to: float,
        speed: float,
        max_roll_step: float = MAX_ROLL_STEP,
    ) -> tuple[np.ndarray, float]:
        """Follow the branch of solutions from ``(z, p_from)`` to ``p_to``.

        Steps are at most ``max_roll_step`` [rad] of roll (predicted along the tangent), halved
        up to ten times when Newton's method fails.

        Returns
        -------
        (z, scaled residual) at ``p_to``.

        Raises
        ------
        ValueError
            If Newton's method fails even with the smallest step (one line, naming the roll
            angle reached and the one attempted).
        """
        p = float(p_from)
        z, res, ok, t = self._newton(z, p, speed)
        if not ok:
            self._fail(z, p, speed, res)
        while p != p_to:
            droll = 1.0 if self.imposed == "roll" else abs(float(t[self._roll]))
            h = max_roll_step / max(droll, 1e-300)
            h = min(h, abs(p_to - p)) * np.sign(p_to - p)
            for _ in range(_HALVINGS + 1):
                p_try = p_to if abs(p + h - p_to) <= 1e-15 * (1 + abs(p_to)) else p + h
                z_try, res, ok, t_try = self._newton(z + (p_try - p) * t, p_try, speed)
                if ok:
                    break
                h /= 2
            else:
                self._fail(z_try, p_try, speed, res, reached=self.roll_of(z, p))
            z, p, t = z_try, p_try, t_try
        return z, res

    def _fail(self, z, p, speed, res, reached: float | None = None) -> None:
        roll = self.roll_of(z, p)
        what = (
            f"roll {roll:.6g} rad ({math.degrees(roll):.4g} deg)"
            if self.imposed == "roll"
            else f"radius {1 / p if p else math.inf:.6g} m (roll about {roll:.6g} rad)"
        )
        since = "" if reached is None else f", continued from roll {reached:.6g} rad"
        raise ValueError(
            f"steady turn not found at {what}, speed {speed:g} m/s: Newton's method did not"
            f" converge (scaled residual {res:.3g}){since}; no steady turn there, or the branch"
            " folds"
        )

    def turn(self, z: np.ndarray, p: float, speed: float) -> SteadyTurn:
        """The :class:`SteadyTurn` at a solution ``z``."""
        out = self.evaluate(z, p, speed)
        rd = self.rd
        x, f = out["x"].ravel(), out["f"].ravel()
        yaw = out["yaw_rate"].item()
        return SteadyTurn(
            speed=float(speed),
            roll=float(x[self._roll]),
            steer=float(x[self._steer]),
            steer_torque=float(f[self._steer_input]),
            yaw_rate=yaw,
            # |1/R| below 1e-12 1/m (rounding of a straight run) counts as straight.
            radius=float(speed / yaw) if abs(yaw) > 1e-12 * speed else math.inf,
            x=x,
            inputs=f,
            q=out["q"].ravel(),
            coordinates={c: float(x[k]) for k, c in enumerate(rd.coordinates)},
            drive_torque=out["drive"].item(),
            residual=float(np.abs(out["xdot"]).max()),
            states=rd.states,
        )


def _equations(rd: ReducedDynamics, imposed: str) -> TurnEquations:
    """One :class:`TurnEquations` per model and kind, built on first use and kept in the
    model's :class:`~motorider_pin.dynamics.reduced.PointCache` (its graphs bind the point's
    numbers)."""
    per_model = rd.cache.turn_equations
    if imposed not in per_model:
        per_model[imposed] = TurnEquations(rd, imposed)
    return per_model[imposed]


def _check_speed(speed: float) -> float:
    speed = float(speed)
    if not np.isfinite(speed) or speed <= 0.0:
        raise ValueError(f"steady turning needs a finite forward speed > 0 m/s, not {speed:g}")
    return speed


def _check_roll(roll: float) -> float:
    roll = float(roll)
    if not np.isfinite(roll) or abs(roll) >= 0.5 * math.pi:
        raise ValueError(f"roll angle {roll:g} rad is not in (-pi/2, pi/2)")
    return roll


def steady_turn(
    rd: ReducedDynamics,
    speed: float,
    roll: float | None = None,
    radius: float | None = None,
    max_roll_step: float = MAX_ROLL_STEP,
) -> SteadyTurn:
    """Steady turn at a forward speed and a roll angle or a turn radius.

    Parameters
    ----------
    rd : ReducedDynamics
        The model (rigid rolling or tyre forces; with or without suspension and rider).
    speed : float
        Forward speed V [m/s], > 0.
    roll : float, optional
        Roll angle [rad] in (-pi/2, pi/2), positive to the right (a right turn).
    radius : float, optional
        Turn radius ``V / yaw_rate`` [m], signed: positive to the left, negative to the right;
        ``inf`` is straight running. Give exactly one of ``roll`` and ``radius``.
    max_roll_step : float
        Largest roll step of the continuation from straight running [rad].

    Returns
    -------
    SteadyTurn

    Raises
    ------
    ValueError
        If both or neither of ``roll`` and ``radius`` are given, on a bad value, or when
        Newton's method fails (the message names the roll angle).
    """
    speed = _check_speed(speed)
    if (roll is None) == (radius is None):
        raise ValueError("give exactly one of roll [rad] and radius [m]")
    if roll is not None:
        eq, target = _equations(rd, "roll"), _check_roll(roll)
    else:
        radius = float(radius)
        if np.isnan(radius) or radius == 0.0:
            raise ValueError(f"turn radius must be non-zero (inf for straight), not {radius:g}")
        eq, target = _equations(rd, "radius"), 1.0 / radius
    z, _ = eq.continuation(eq.start(speed), 0.0, target, speed, max_roll_step)
    turn = eq.turn(z, target, speed)
    if radius is not None:
        _check_roll(turn.roll)
    return turn


def linearise_turn(rd: ReducedDynamics, turn: SteadyTurn) -> LinearModel:
    """Exact linearisation about a steady turn, steer torque held (``dx/dt = A dx + B df``)."""
    return rd.linearise(turn.speed, turn.x, turn.inputs)


@dataclass(frozen=True)
class TurnSweep(ModalRates):
    """Eigenvalues about steady turns against roll angle at one speed, tracked and labelled.

    Attributes
    ----------
    speed : float
        Forward speed [m/s].
    rolls : numpy.ndarray, shape (n_rolls,)
        Roll angles [rad], as requested.
    turns : tuple of SteadyTurn
        The steady turn at each roll angle.
    eigenvalues : numpy.ndarray, shape (n_rolls, n), complex
        Column ``j`` follows one mode across the roll angles [1/s].
    eigenvectors : numpy.ndarray, shape (n_rolls, n, n), complex
        Unit right eigenvectors, column ``j`` for eigenvalue ``j``.
    labels : tuple of str
        Label of each tracked mode (column).
    states : tuple of str
        State names (rows of the eigenvectors).
    """

    speed: float
    rolls: np.ndarray
    turns: tuple[SteadyTurn, ...]
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    labels: tuple[str, ...]
    states: tuple[str, ...]

    @property
    def steer(self) -> np.ndarray:
        """Steer angles [rad], shape (n_rolls,)."""
        return np.array([t.steer for t in self.turns])

    @property
    def steer_torque(self) -> np.ndarray:
        """Steer torques [N m], shape (n_rolls,)."""
        return np.array([t.steer_torque for t in self.turns])

    @property
    def yaw_rate(self) -> np.ndarray:
        """Yaw rates [rad/s], shape (n_rolls,)."""
        return np.array([t.yaw_rate for t in self.turns])

    @property
    def radius(self) -> np.ndarray:
        """Turn radii [m] (signed, inf straight), shape (n_rolls,)."""
        return np.array([t.radius for t in self.turns])

    def mode(self, label: str) -> np.ndarray:
        """Eigenvalues of a mode with this label, shape (n_rolls,).

        The column is :func:`motorider_pin.stability.modes.mode_column`'s at the first roll angle
        (of
        a complex pair the member with positive imaginary part, else the least stable).
        """
        return self.eigenvalues[:, mode_column(self.labels, self.eigenvalues, label, 0)]


def _straight_labels(rd: ReducedDynamics, speed: float, lam0: np.ndarray) -> list[str]:
    """Labels of the straight-running modes ``lam0`` at ``speed``, as :func:`eigen_sweep`
    gives them (tracked over a speed range, labelled by content), matched by eigenvalue.

    Members of a complex-conjugate pair get one label (the shorter of the two).
    """
    ref = eigen_sweep(rd, np.array([min(1.0, speed), speed]))
    mu = ref.eigenvalues[-1]
    rows, cols = linear_sum_assignment(np.abs(lam0[:, None] - mu[None, :]))
    labels = [ref.labels[c] for c in cols[np.argsort(rows)]]
    tol = 1e-8 * (1.0 + np.abs(lam0))
    for j, lam in enumerate(lam0):
        if abs(lam.imag) <= tol[j]:
            continue
        k = int(np.argmin(np.abs(lam0 - lam.conjugate())))
        if k != j and abs(lam0[k] - lam.conjugate()) <= tol[j]:
            labels[j] = labels[k] = min(labels[j], labels[k], key=lambda s: (len(s), s))
    return labels


def turn_eigenvalues(
    rd: ReducedDynamics,
    speed: float,
    rolls: Sequence[float] | np.ndarray,
    max_roll_step: float = MAX_ROLL_STEP,
) -> TurnSweep:
    """Eigenvalues of the linearisation about steady turns at several roll angles.

    Parameters
    ----------
    rd : ReducedDynamics
        The model.
    speed : float
        Forward speed [m/s], > 0.
    rolls : sequence of float, shape (n_rolls,)
        Roll angles [rad], at least two; the turns are continued from one to the next in
        this order (and to the first from straight running).
    max_roll_step : float
        Largest roll step [rad] of the continuation and of the path the modes are tracked on.

    Returns
    -------
    TurnSweep

    Notes
    -----
    The linearisation holds the steer torque and the forward speed constant:
    ``A = rd.linearise(V, x_turn, f_turn).A``.

    Modes are tracked with :func:`motorider_pin.stability.modes.track_modes` along a path that
    starts
    at straight running (roll 0) and passes through the requested roll angles, refined to steps
    of at most ``max_roll_step``. Each tracked branch carries the label its straight-running
    mode has in :func:`motorider_pin.stability.eigen_sweep.eigen_sweep` at this speed (tracked over
    speed,
    named with :func:`motorider_pin.stability.modes.name_modes` from their energy by coordinate
    group):
    with mirror symmetry the lateral (weave, wobble, capsize) and in-plane (suspension) modes
    are uncoupled there, so the labels mean what they do for straight running. Labelling by
    content averaged over the turn sweep instead mixes them up once the turn couples them (the
    seed motorcycle's pitch mode would be called weave). A label therefore names the branch
    that *starts* as that mode; its shape may change along the roll angles.

    Raises
    ------
    ValueError
        On a bad speed or roll angle, or if a steady turn is not found.
    """
    speed = _check_speed(speed)
    rolls = np.asarray(rolls, dtype=float).ravel()
    if rolls.size < 2:
        raise ValueError("give at least two roll angles")
    for r in rolls:
        _check_roll(r)
    # Tracking path: straight running, then every requested roll, gaps of at most one step.
    nodes = np.concatenate([[0.0], rolls])
    path, keep = [0.0], []
    for a, b in itertools.pairwise(nodes):
        n = max(1, math.ceil(abs(b - a) / max_roll_step))
        path += list(a + (b - a) * np.arange(1, n + 1) / n)
        path[-1] = float(b)
        keep.append(len(path) - 1)
    eq = _equations(rd, "roll")
    z, p = eq.start(speed), 0.0
    turns, mats = [], []
    for k, roll in enumerate(path):
        z, _ = eq.continuation(z, p, roll, speed, max_roll_step)
        p = roll
        mats.append(eq.evaluate(z, p, speed)["A"])
        if k in keep:
            turns.append(eq.turn(z, p, speed))
    lam, vec = track_modes(*np.linalg.eig(np.array(mats)))
    labels = tuple(_straight_labels(rd, speed, lam[0]))
    return TurnSweep(speed, rolls, tuple(turns), lam[keep], vec[keep], labels, rd.states)
