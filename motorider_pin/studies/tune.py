"""Heuristic gain search for the rider's PID loops: differential evolution (SciPy) on a
tracking + effort cost, constrained to closed-loop stability, about the manoeuvres'
operating points, and gain scheduling in speed.

The loops are those of the loop table :mod:`motorider_pin.control.loops` (steer Eq. 11,
lean Eq. 12, rider lateral Eq. 10, leg Eq. 9). The plant is the exact linearisation of the
model (tyre lag states included when it has tyres) about an **operating point**
(:func:`operating_point`): straight running at a speed, or a steady turn at a roll angle
(:func:`motorider_pin.stability.turning.steady_turn`), with the forward speed free and held by the
simulation's speed controller (:meth:`ReducedDynamics.linearise_free_speed`). Closed
loop, for a roll reference ``r`` (deviations from the operating point):

    u_k = kp_k (r_k - y_k) + ki_k z_k - kd_k dy_k/dt,   dz_k/dt = r_k - y_k
    dT_k/dt = (u_k - T_k) / tau_k                       (activation lag, muscle loops)

``u_k`` is the loop's demand and ``T_k`` the torque the muscles deliver: each loop driven by
a muscle group (steer, lean, lateral, leg: every loop) lags its demand by a first-
order **activation lag** (:func:`activation_lags`, from the time constants of
:class:`~motorider_pin.rider.muscles.ActivationDynamics`). The steer torque acts as the
simulation applies it by default: through the arms (:func:`closed_loop`).

Cost of a gain vector at one operating point: the integral of ``(r - phi)^2 + w u^T u``
over a step ``target`` in the roll reference (exact discretisation, slow lag), plus

* ``1e3 (1 + max Re lambda + margin)`` when a closed-loop eigenvalue has real part above
  ``-margin``, with ideal torques or either activation lag (fast or slow; the loop must
  hold with each);
* ``limit_weight * sum_k excess_k^2``: ``excess_k`` is how far the peak demand of loop ``k``
  over the step exceeds its muscle group's torque capacity (relative; :func:`loop_capacity`);
* with ``settle = (t_s, tol)``, ``limit_weight * excess^2``: ``excess`` is how far the
  largest roll error after ``t_s`` [s] exceeds ``tol`` times ``target`` (relative); with
  ``overshoot``, the same for the roll's overshoot beyond that fraction of ``target``. The
  integral of the squared error tolerates an overshoot and a slow integral tail that a
  manoeuvre's tolerance does not (the paper's corner: within 1 deg of 41 deg; the roll-
  to-steer lag of counter-steering makes the squared error favour overshooting gains).

:func:`tune` finds one set of gains for several operating points (the mean cost);
:func:`tune_schedule` finds one per scheduled speed, independently (small problems,
warm-started), and returns a gain schedule
(:class:`~motorider_pin.control.gains.ControlGains`,
interpolated linearly in speed) with its closed-loop spectrum.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.linalg import expm
from scipy.optimize import differential_evolution, minimize
from scipy.stats import qmc
from tqdm import tqdm

from motorider_pin.control.arms import arm_steering, equilibrium_configuration, steer_direction
from motorider_pin.control.gains import ControlGains
from motorider_pin.control.loops import LOOPS, active_loops
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.rider.muscles import ActivationDynamics
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate

__all__ = [
    "LOOP_BOUNDS",
    "OperatingPoint",
    "ScheduleResult",
    "TuneResult",
    "activation_lags",
    "closed_loop",
    "corner_cost",
    "loop_capacity",
    "operating_point",
    "point_rolls",
    "setpoint_weights",
    "spectrum",
    "step_cost",
    "tune",
    "tune_schedule",
]

#: Search bounds per gain [SI] and the coordinates each loop acts on (first present), from
#: the loop table :data:`motorider_pin.control.loops.LOOPS`.
LOOP_BOUNDS: dict[
    str, tuple[tuple[str, ...], tuple[float, float], tuple[float, float], tuple[float, float]]
] = {name: (loop.coordinates, *loop.bounds) for name, loop in LOOPS.items()}

#: The error signal of each loop (loops on one signal share its integral).
SIGNAL = {name: loop.signal for name, loop in LOOPS.items()}


def activation_lags(dynamics: ActivationDynamics | None = None) -> tuple[float, float]:
    """The first-order activation lags ``(fast, slow)`` [s] of a muscle loop about rest.

    :class:`~motorider_pin.rider.muscles.ActivationDynamics` has the local time constant
    ``tau_a (0.5 + 1.5 a)`` while activating and ``tau_d / (0.5 + 1.5 a)`` while
    deactivating; about straight running the activations are at ``a_min``, so a small
    demand rises with the first and decays with the second (OpenSim's defaults: 5.2 ms and
    77.7 ms). The loop is linearised with either; the gain search requires stability with
    both and scores the step response with the slow one.
    """
    ad = dynamics or ActivationDynamics()
    a = ad.minimum_activation
    return (ad.activation_time_constant * (0.5 + 1.5 * a),
            ad.deactivation_time_constant / (0.5 + 1.5 * a))


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """A linearisation of the model about straight running or a steady turn.

    Attributes
    ----------
    speed, roll : float
        Forward speed [m/s] and roll angle [rad] (0: straight running).
    A, B : ndarray
        ``dx/dt = A dx + B df`` (states :attr:`ReducedDynamics.states` then the forward
        speed [m/s], inputs :attr:`Vehicle.inputs`): the speed free,
        :meth:`ReducedDynamics.linearise_free_speed`.
    b_drive : ndarray or None
        Response to the rear-wheel drive torque [per N m] (the speed controller's input);
        None with combined slip, where the speed is held (``A``, ``B`` without the speed).
    q : ndarray
        Full configuration at the point [m, rad] (the arms' steer map is evaluated there).
    held : dict of str to float
        Steer torque held in the turn [N m] (``steer``), 0 when straight.
    """

    speed: float
    roll: float
    A: np.ndarray
    B: np.ndarray
    b_drive: np.ndarray
    q: np.ndarray
    held: dict


def operating_point(rd: ReducedDynamics, speed: float, roll: float = 0.0) -> OperatingPoint:
    """The linearisation about straight running (``roll == 0``) or the steady turn at
    ``roll`` [rad] at ``speed`` [m/s], the forward speed free; cached on the model."""
    cache = rd.__dict__.setdefault("_tune_points", {})
    key = (float(speed), float(roll))
    if key not in cache:
        if roll == 0.0:
            x, f = None, None
            q, held = equilibrium_configuration(rd, float(speed)), 0.0
        else:
            from motorider_pin.stability.turning import steady_turn

            turn = steady_turn(rd, float(speed), roll=float(roll))
            x, f, q, held = turn.x, turn.inputs, turn.q, float(turn.steer_torque)
        if rd.slip:  # speed states are deviations from V there: the speed held
            lm = rd.linearise(float(speed), x, f)
            A, B, b = lm.A, lm.B, None
        else:
            A, B, b = rd.linearise_free_speed(float(speed), x, f)
            b = b.ravel()
        cache[key] = OperatingPoint(float(speed), float(roll), A, B, b, q, {"steer": held})
    return cache[key]


def _loops(rd: ReducedDynamics, loops: tuple[str, ...]) -> list[tuple[str, str]]:
    return [(loop.name, coord) for loop, coord in active_loops(rd.coordinates, loops)]


def loop_capacity(rd: ReducedDynamics, loop: str, coord: str,
                  q: np.ndarray | None = None) -> tuple[float, float]:
    """``(min, max)`` demand the loop's muscle group can deliver at rest (full activation of
    the agonists), in the loop's own units (N m; N for the leg force): for steering through
    the hands, the steer-equivalent torque at which the first arm muscle saturates
    (:meth:`~motorider_pin.control.arms.ArmSteering.capacity`).
    ``(-inf, inf)`` for a loop without muscles."""
    from motorider_pin.control.neural import NeuralCommand
    from motorider_pin.rider.groups import muscle_group

    group = LOOPS[loop].muscle_group
    if group is None:
        return (-math.inf, math.inf)
    veh = rd.vehicle

    def cap(g) -> tuple[float, float]:
        cmd = NeuralCommand(g)
        return cmd.derivative(cmd.initial_state(0.0), 0.0, 0.0, 0.0).capacity

    if loop == "steer" and veh.closures:
        q = equilibrium_configuration(rd, 1.0) if q is None else q
        return arm_steering(rd).capacity(q)
    return cap(muscle_group(group, coordinate=coord))


def closed_loop(
    rd: ReducedDynamics,
    speed: float,
    gains: ControlGains,
    loops: tuple[str, ...] = ("steer", "lean", "lateral", "leg"),
    through_body: bool = True,
    activation: bool | float = True,
    roll: float = 0.0,
):
    """Closed-loop state matrix, reference input matrix and output maps at ``speed``.

    With ``through_body`` (as :func:`motorider_pin.simulation.reference.simulate` with its default
    ``neural=True``) the steer loop's input is the body's: the arm muscles' joint torques
    (elbows and shoulders) per N m of steer-equivalent demand with hands on the grips
    (:meth:`~motorider_pin.control.arms.ArmSteering.direction`), the massless arms' spring
    direction otherwise
    (:func:`motorider_pin.control.arms.steer_direction`, at the operating point's
    configuration); else an ideal torque at the steer joint.

    The forward speed is a state, held by the simulation's speed controller
    (:class:`~motorider_pin.control.longitudinal.SpeedController`: the rear-wheel drive
    torque ``speed_kp (V_ref - V) + speed_ki int(V_ref - V)``, the drive branch). Holding
    it exactly instead (an infinitely stiff drive) changes the spectrum in a turn: in the
    41 deg turn at 20 m/s of the seed motorcycle with linear tyres and the biomechanical
    rider's gains shipped before the leg and shoulder muscles the least damped pair is
    +0.25 1/s with the speed held and -0.35 1/s with the controller (ideal steer torque;
    through the arms with the slow lag +0.61 and -1.24 1/s); the simulation settles
    (``tests/test_turn_linearisation.py`` checks this closed loop against the simulation's).

    Parameters
    ----------
    gains : ControlGains
        Gains; a schedule is evaluated at ``speed`` (:meth:`ControlGains.at`).
    activation : bool or float
        Activation lag of the muscle loops (steer, lean, lateral, leg): True, the slow lag of
        :func:`activation_lags`; a number, that time constant [s]; False or 0, ideal
        torques (no lag states).
    roll : float
        Operating point: 0 straight running, else the steady turn at this roll [rad].

    Returns
    -------
    A_cl : ndarray, shape (N, N)
        States: the linear model's (:attr:`ReducedDynamics.states`), the forward speed
        [m/s] (not with combined slip: held), one integral per error signal
        (:data:`SIGNAL`), one delivered torque per lagged loop, then the speed controller's
        integral [m] (when ``speed_ki != 0``).
    B_r : ndarray, shape (N,)
        Response to a unit roll reference.
    C_phi : ndarray, shape (N,)
        Roll angle output row.
    K_u : list of (ndarray, float)
        Per loop, the demand row ``u = K x_cl + k_r r``.
    """
    gains = gains.at(speed)
    tau = activation_lags()[1] if activation is True else float(activation or 0.0)
    op = operating_point(rd, speed, roll)
    free = op.b_drive is not None
    states = [*rd.states, *(["forward_speed"] * free)]
    n = op.A.shape[0]
    active = _loops(rd, loops)
    lagged = [loop for loop, _ in active if tau > 0 and LOOPS[loop].muscle_group is not None]
    # Loops on the same error share one integral (two integrators of one signal would leave
    # their difference uncontrollable: a zero eigenvalue).
    signals = list(dict.fromkeys(SIGNAL[loop] for loop, _ in active))
    m = len(signals)
    speed_ki = free and gains.speed_ki != 0.0  # a speed integral only with integral action
    N = n + m + len(lagged) + speed_ki
    A_cl = _with_speed_controller(op, gains, N, speed_ki)
    B_r, C_phi = np.zeros(N), np.zeros(N)
    C_phi[states.index("roll")] = 1.0
    K_u = [_close(A_cl, B_r, _demand_row(gains, loop, coord, states, N,
                                         n + signals.index(SIGNAL[loop])),
                  _input_column(rd, op, loop, coord, through_body, N, n),
                  n + m + lagged.index(loop) if loop in lagged else None, tau)
           for loop, coord in active]
    return A_cl, B_r, C_phi, K_u


def _with_speed_controller(op, gains, N: int, speed_ki: bool) -> np.ndarray:
    """The closed-loop matrix, ``N x N``, with the plant and the speed controller (the
    drive branch, with a free forward speed): ``dT = -kp dV + ki dI_V``, ``dI_V/dt =
    -dV``."""
    n = op.A.shape[0]
    A_cl = np.zeros((N, N))
    A_cl[:n, :n] = op.A
    if op.b_drive is not None:
        A_cl[:n, n - 1] -= gains.speed_kp * op.b_drive
    if speed_ki:
        A_cl[:n, N - 1] = gains.speed_ki * op.b_drive
        A_cl[N - 1, n - 1] = -1.0
    return A_cl


def _close(A_cl, B_r, row: tuple, b, li: int | None, tau: float):
    """Close one loop (in place), its demand ``u = K x + kr r`` (``row``: K, kr, the measured
    row, the set point per unit reference, the integral's index, of :func:`_demand_row`)
    onto input column ``b``: through its activation lag state ``li`` (``dT/dt = (u - T) /
    tau``, the plant gets ``T``), or directly (``li`` None); its error's integral row once
    per signal. Returns ``(K, kr)``."""
    K, kr, y, ref, j = row
    if li is None:
        A_cl += np.outer(b, K)
        B_r += b * kr
    else:
        A_cl[li, :] += K / tau
        A_cl[li, li] -= 1.0 / tau
        B_r[li] += kr / tau
        A_cl[:, li] += b
    if not A_cl[j].any():  # the integral's own row, once per signal
        A_cl[j, :] -= y
        B_r[j] += ref
    return K, kr


def _demand_row(gains, loop: str, coord: str, states: list, N: int, j: int):
    """The loop's demand as a row of the closed-loop state, ``u = K x + k_r r``: the loop
    table's measurement and PID law (:meth:`~motorider_pin.control.loops.Loop.measure`,
    :meth:`~motorider_pin.control.loops.Loop.demand`, the simulation's) evaluated on unit
    rows (linear in the state and the reference); also the measured row ``y``, the set
    point per unit reference (0 for the leg loop) and ``j``, the error integral's index."""
    law = LOOPS[loop]
    unit = np.eye(N)
    roll, roll_rate = unit[states.index("roll")], unit[states.index("roll_rate")]
    coordinate, rate = unit[states.index(coord)], unit[states.index(f"{coord}_rate")]
    ref, y, dy = law.measure(1.0, roll, roll_rate, coordinate, rate)
    K = law.demand(gains, unit[j], 0.0, y, dy)[0]  # the feedback: u at r = 0
    kr = law.demand(gains, 0.0, ref, 0.0, 0.0)[0]  # the reference's share: u at x = 0
    return K, kr, y, ref, j


def _input_column(rd, op, loop: str, coord: str, through_body: bool, N: int, n: int):
    """How the loop's torque enters the linear plant, a column of the closed-loop state:
    through the body for the steer loop (:func:`~motorider_pin.control.arms.steer_direction`)
    with ``through_body``, else at the loop's coordinate."""
    B, inputs = op.B, list(rd.vehicle.inputs)
    b = np.zeros(N)
    if loop == "steer" and through_body:
        d = steer_direction(rd, op.q)
        b[:n] = sum(B[:, k] * d[rd.vehicle.index(rd.vehicle.inputs[i])]
                    for k, i in enumerate(inputs))
    else:
        name = next(i for i in inputs if rd.vehicle.inputs[i] == coord)
        b[:n] = B[:, inputs.index(name)]
    return b


def spectrum(rd: ReducedDynamics, speed: float, gains: ControlGains,
             loops: tuple[str, ...], rolls: Sequence[float] = (0.0,),
             through_body: bool = True) -> float:
    """Largest closed-loop real part [1/s] at ``speed`` over the operating points
    (``rolls``) and the activation lags (ideal, fast, slow)."""
    worst = -math.inf
    for r in rolls:
        for tau in (0.0, *activation_lags()):
            A_cl = closed_loop(rd, speed, gains, loops, through_body, tau, r)[0]
            worst = max(worst, float(np.linalg.eigvals(A_cl).real.max()))
    return worst


@dataclass(frozen=True)
class TuneResult:
    """Result of :func:`tune`: gains (write with ``gains.to_yaml()``), the cost, and the
    closed-loop eigenvalues per speed (``eigenvalues[k]`` at ``speeds[k]``, 1/s, straight
    running, slow activation lag)."""

    gains: ControlGains
    cost: float
    speeds: np.ndarray
    eigenvalues: list[np.ndarray]
    stable: bool
    evaluations: int


def _point_cost(rd, gains, V, roll, loops, target, horizon, effort, margin, through_body,
                limits, limit_weight, dt=0.01, settle=None, overshoot=None):
    lags = activation_lags()
    worst = -math.inf
    for tau in (0.0, lags[0]):  # ideal torques and the fast lag: a cheap rejection first
        A_cl = closed_loop(rd, V, gains, loops, through_body, tau, roll)[0]
        worst = max(worst, float(np.linalg.eigvals(A_cl).real.max()))
    A_cl, B_r, C_phi, K_u = closed_loop(rd, V, gains, loops, through_body, lags[1], roll)
    worst = max(worst, float(np.linalg.eigvals(A_cl).real.max()))
    if worst > -margin:
        return 1e3 * (1.0 + worst + margin)
    return _response_cost(A_cl, B_r, C_phi, K_u, target, horizon, effort, limits, limit_weight,
                          dt, settle, overshoot)


def _response_cost(A_cl, B_r, C_phi, K_u, target, horizon, effort, limits, limit_weight,
                   dt=0.01, settle=None, overshoot=None) -> float:
    """The step-response part of the cost (module docstring), of a stable closed loop."""
    # Exact discretisation of the step response (zero-order hold on the reference).
    nx = A_cl.shape[0]
    M = np.zeros((nx + 1, nx + 1))
    M[:nx, :nx] = A_cl * dt
    M[:nx, nx] = B_r * dt
    E = expm(M)
    Ad, bd = E[:nx, :nx], E[:nx, nx] * target
    Ku = np.array([K for K, _ in K_u])
    kr = np.array([k for _, k in K_u]) * target
    steps = int(horizon / dt)
    X = np.empty((steps, nx))
    x = np.zeros(nx)
    for s in range(steps):
        x = Ad @ x + bd
        X[s] = x
    err = target - X @ C_phi
    U = X @ Ku.T + kr
    J = float(np.sum(err**2 + effort * np.sum(U**2, axis=1)) * dt)
    lo, hi = limits[:, 0], limits[:, 1]
    excess = np.maximum(np.maximum(U.max(axis=0) / hi, U.min(axis=0) / lo) - 1.0, 0.0)
    J += limit_weight * float(np.sum(excess**2))
    if settle is not None:
        t_s, tol = settle
        late = np.abs(err[int(t_s / dt):]).max() / (tol * abs(target)) - 1.0
        J += limit_weight * max(late, 0.0) ** 2
    if overshoot is not None:
        over = float(np.max((X @ C_phi) / target)) - 1.0
        J += limit_weight * max(over / overshoot - 1.0, 0.0) ** 2
    return J


def step_cost(rd: ReducedDynamics, gains: ControlGains, speed: float, loops: Sequence[str],
              rolls: Sequence[float] = (0.0,), *, target: float = 0.2, horizon: float = 4.0,
              effort: float = 1e-5, through_body: bool = True, limit_weight: float = 10.0,
              settle: tuple[float, float] | None = None, overshoot: float | None = None,
              limits: np.ndarray | None = None, **_ignored) -> float:
    """The step-response part of the module's cost, the mean over the operating points
    ``rolls`` at ``speed`` [m/s] with the slow activation lag, of a closed loop that is
    stable there (the search's cost is this plus its stability penalties). ``limits``
    (internal): the loops' torque capacities, when the caller has them already."""
    gains = gains.at(speed)
    limits = _limits(rd, _loops(rd, tuple(loops))) if limits is None else limits
    tau = activation_lags()[1]
    return float(np.mean([
        _response_cost(*closed_loop(rd, speed, gains, tuple(loops), through_body, tau, r),
                       target, horizon, effort, limits, limit_weight, settle=settle,
                       overshoot=overshoot)
        for r in rolls]))


def corner_cost(rd: ReducedDynamics, gains: ControlGains, speed: float, roll: float, *,
                duration: float = 8.0, limit_weight: float = 10.0,
                settle: tuple[float, float] | None = None, overshoot: float | None = None,
                **_ignored) -> float:
    """The cost of the simulated corner (:func:`motorider_pin.simulation.reference.simulate`, the
    ``corner`` manoeuvre to ``roll`` [rad] at ``speed`` [m/s] for ``duration`` [s], the
    rider's muscles in the loop): the mean squared roll error relative to ``roll`` times the
    duration, plus the module's ``settle`` term (``t_s`` counted from the end of the roll-in,
    2 s) and ``overshoot`` term on the roll; a run that fails (capsize, contact loss,
    divergence) costs ``1e3`` plus the time it did not reach."""
    run = simulate(rd, MANEUVERS["corner"](roll), float(speed), duration, gains=gains.at(speed))
    if not run.completed:
        return 1e3 + duration - float(run.end_time)
    phi = run.q[:, rd.vehicle.index("roll")]
    err = (run.signals["roll_reference"] - phi) / roll
    J = float(np.mean(err**2)) * duration
    if settle is not None:
        t_s, tol = settle
        late = float(np.abs(err[run.t >= 2.0 + t_s]).max()) / tol - 1.0
        J += limit_weight * max(late, 0.0) ** 2
    if overshoot is not None:
        over = float(phi.max() / roll) - 1.0
        J += limit_weight * max(over / overshoot - 1.0, 0.0) ** 2
    return J


def setpoint_weights(rd: ReducedDynamics, gains: ControlGains, speeds: float | Sequence[float],
                     loops: Sequence[str], rolls: Sequence[float] = (0.0,), *,
                     target: float = 0.2, horizon: float = 4.0, effort: float = 1e-5,
                     through_body: bool = True, limit_weight: float = 10.0,
                     settle: tuple[float, float] | None = None,
                     overshoot: float | None = None, corner: float | None = None,
                     corner_evaluations: int = 40, **_ignored) -> ControlGains:
    """``gains`` with the set-point weights ``b`` [-] of the loops on the roll reference
    (:attr:`~motorider_pin.control.loops.Loop.setpoint_weight_name`) chosen in [0, 1], the
    feedback gains kept.

    First they minimise the mean step-response cost over the operating points ``rolls`` at
    ``speeds`` [m/s] (:func:`step_cost`: the module's cost, slow activation lag); then, with
    ``corner`` (a roll [rad]), starting there, the cost of the simulated corner to that roll
    (:func:`corner_cost`, at most ``corner_evaluations`` runs per speed): the 41 deg
    roll-in from straight running is not small, and the linear step's best ``b`` is not
    the nonlinear manoeuvre's. A schedule is evaluated at the first speed (one search per
    scheduled speed is :func:`tune_schedule`'s).

    ``b`` weights the reference in the proportional term only, so the closed-loop
    eigenvalues are those of the feedback gains whatever ``b`` is: the searches are small
    bounded ones (Powell) after the gain search, not part of it. A closed loop that is not
    stable is returned as it is.
    """
    speeds = [float(v) for v in np.atleast_1d(speeds)]
    gains = gains.at(speeds[0])
    active = [lp for lp, _ in _loops(rd, tuple(loops))]
    names = [LOOPS[lp].setpoint_weight_name for lp in active if LOOPS[lp].setpoint_weight_name]
    if not names or any(spectrum(rd, V, gains, tuple(loops), rolls, through_body) >= 0.0
                        for V in speeds):
        return gains
    opts = {"target": target, "horizon": horizon, "effort": effort,
            "through_body": through_body, "limit_weight": limit_weight, "settle": settle,
            "overshoot": overshoot}
    limits = _limits(rd, _loops(rd, tuple(loops)))  # once, not per evaluation

    def weighted(b) -> ControlGains:
        return replace(gains, **dict(zip(names, map(float, np.clip(b, 0.0, 1.0)),
                                         strict=True)))

    def search(cost, x0, **options):
        res = minimize(cost, x0, method="Powell", bounds=[(0.0, 1.0)] * len(names),
                       options=options)
        return np.clip(res.x, 0.0, 1.0) if res.fun < cost(x0) else x0

    def linear(b) -> float:
        return float(np.mean([step_cost(rd, weighted(b), V, loops, rolls, limits=limits,
                                        **opts) for V in speeds]))

    best = search(linear, np.array([getattr(gains, n) for n in names]),
                  xtol=1e-3, ftol=1e-6)
    if corner:
        def simulated(b) -> float:
            return float(np.mean([corner_cost(rd, weighted(b), V, corner, **opts)
                                  for V in speeds]))

        best = search(simulated, best, xtol=1e-2, ftol=1e-4,
                      maxfev=corner_evaluations * len(speeds))
    return weighted(best)


def _closed_loops(rd, active: list[str], base: ControlGains) -> list[tuple[str, str]]:
    """The loops in the closed loop: the tuned ones and those of ``base`` with gains
    (the simulation runs every loop the model has, with the gains it is given)."""
    base_any = base.at(0.0) if base.scheduled else base
    return [(loop, coord) for loop, coord in _loops(rd, tuple(LOOPS))
            if loop in active or any(getattr(base_any, g) != 0 for g in LOOPS[loop].gain_names)
            or (base.scheduled and any(x != 0 for name, vals in base.schedule[1]
                                       if name in LOOPS[loop].gain_names for x in vals))]


def _limits(rd, active, q=None) -> np.ndarray:
    return np.array([loop_capacity(rd, loop, coord, q) for loop, coord in active])


def _search(rd, names, bounds, make, objective, seed, maxiter, popsize, warm, bar, label):
    """Differential evolution with a seeded Latin-hypercube population whose first members
    are the warm starts (clipped to the bounds); progress and best cost on ``bar``."""
    lo = np.array([b[0] for b in bounds])
    hi = np.array([b[1] for b in bounds])
    npop = max(5, popsize * len(bounds))
    init = qmc.scale(qmc.LatinHypercube(d=len(bounds), seed=seed).random(npop), lo, hi)
    for k, w in enumerate(warm[:npop]):
        init[k] = np.clip(w, lo, hi)
    best = [math.inf]

    def f(x):
        c = objective(x)
        best[0] = min(best[0], c)
        return c

    def advance(*args, **kwargs) -> None:  # returning a true value would stop the search
        bar.update(1)
        bar.set_postfix_str(f"{label}best cost {best[0]:.4g}")

    res = differential_evolution(f, bounds, seed=seed, maxiter=maxiter, init=init, tol=1e-6,
                                 polish=False, updating="deferred", workers=1,
                                 callback=advance)
    return res


def tune(
    rd: ReducedDynamics,
    speeds: np.ndarray,
    loops: tuple[str, ...] = ("steer", "lean"),
    seed: int = 0,
    maxiter: int = 40,
    popsize: int = 12,
    target: float = 0.2,
    horizon: float = 4.0,
    effort: float = 1e-5,
    margin: float = 0.05,
    base: ControlGains | None = None,
    through_body: bool = True,
    rolls: Sequence[float] = (0.0,),
    limit_weight: float = 10.0,
    warm: Sequence[ControlGains] = (),
    corner: bool = True,
) -> TuneResult:
    """Search one set of PID gains with differential evolution; reproducible with ``seed``.

    Parameters
    ----------
    rd : ReducedDynamics
        The model (its exact linearisations are used).
    speeds : ndarray
        Speeds [m/s] over which the closed loop must be stable and the cost is averaged.
    loops : tuple of str
        Loops to tune (those whose coordinate the model lacks are skipped).
    seed : int
        Random seed of the search.
    target : float
        Roll reference step [rad] of the cost.
    horizon, effort, margin : float
        Cost horizon [s], effort weight [1/(N m)^2], required stability margin [1/s].
    base : ControlGains, optional
        Gains of the loops not tuned (a schedule is evaluated at the first speed).
    through_body : bool
        The steer loop's input as the simulation's default applies it (see
        :func:`closed_loop`).
    rolls : sequence of float
        Operating points at each speed: 0 straight running, else steady turns at that roll
        [rad].
    limit_weight : float
        Weight of the torque-limit penalty.
    warm : sequence of ControlGains
        Warm starts (members of the initial population).
    corner : bool
        With a steady turn among ``rolls``, refine the set-point weights on the simulated
        corner to the largest roll (:func:`setpoint_weights`).
    """
    speeds = np.asarray(speeds, dtype=float)
    base = (base or ControlGains()).at(float(speeds[0]))
    active_pairs = _loops(rd, loops)
    active = [loop for loop, _ in active_pairs]
    names = [f"{loop}_{g}" for loop in active for g in ("kp", "ki", "kd")]
    bounds = [b for loop in active for b in LOOPS[loop].bounds]
    cl = _closed_loops(rd, active, base)
    limits = _limits(rd, cl)
    count = [0]
    bar = tqdm(total=maxiter, desc="tune", unit="generation", disable=None, leave=False)
    res = _tune_core(rd, speeds, [lp for lp, _ in cl], names, bounds, limits, base, seed,
                     maxiter, popsize,
                     target, horizon, effort, margin, through_body, rolls, limit_weight,
                     warm, count, bar, "", corner=corner)
    bar.close()
    gains = res[0]
    eigs = [np.linalg.eigvals(closed_loop(rd, V, gains, tuple(lp for lp, _ in cl),
                                          through_body)[0])
            for V in speeds]
    stable = all(float(e.real.max()) < 0 for e in eigs)
    return TuneResult(gains, res[1], speeds, eigs, stable, count[0])


def _tune_core(rd, speeds, active, names, bounds, limits, base, seed, maxiter, popsize,
               target, horizon, effort, margin, through_body, rolls, limit_weight, warm,
               count, bar, label, previous=None, settle=None, overshoot=None, corner=False):
    """One search; with ``previous = (speed, gains)`` (the neighbouring scheduled speed's
    result) the straight run half-way between it and this speed, with the gains
    interpolated between the two, must be stable too (the schedule's interpolation)."""
    veh = rd.vehicle

    def make(x) -> ControlGains:
        return replace(
            base,
            **dict(zip(names, map(float, x), strict=True)),
            source=f"motorider tune (differential evolution, seed {seed})",
            model=veh.name,
            rider=veh.fidelity,
            tyre=veh.tyre,
            schedule=None,
        )

    def cost_of(g: ControlGains) -> float:
        cost = sum(
            _point_cost(rd, g, V, r, tuple(active), target, horizon, effort, margin,
                        through_body, limits, limit_weight, settle=settle,
                        overshoot=overshoot)
            for V in speeds for r in rolls
        ) / (len(speeds) * len(rolls))
        if previous is not None and cost < 1e3:
            V0, g0 = previous
            Vm = 0.5 * (V0 + float(speeds[0]))
            mid = replace(g, **{n: 0.5 * (getattr(g0, n) + getattr(g, n)) for n in names})
            worst = spectrum(rd, Vm, mid, tuple(active), (0.0,), through_body)
            if worst > -margin:
                cost += 1e3 * (1.0 + worst + margin)
        return cost

    def objective(x):
        count[0] += 1
        return cost_of(make(x))

    warm_x = [np.array([getattr(w.at(float(speeds[0])), g) for g in names]) for w in warm]
    res = _search(rd, names, bounds, make, objective, seed, maxiter, popsize, warm_x, bar,
                  label)
    # The set-point weights after the gains: they leave the spectrum as it is.
    best = setpoint_weights(rd, make(res.x), speeds, active, rolls, target=target,
                            horizon=horizon, effort=effort, through_body=through_body,
                            limit_weight=limit_weight, settle=settle, overshoot=overshoot,
                            corner=max(rolls) if corner and max(rolls) > 0 else None)
    return best, cost_of(best)


@dataclass(frozen=True)
class ScheduleResult:
    """Result of :func:`tune_schedule`.

    Attributes
    ----------
    gains : ControlGains
        The gain schedule (tuned loops scheduled, the others from ``base``).
    speeds : ndarray
        Scheduled speeds [m/s].
    costs : ndarray
        Best cost per scheduled speed.
    max_real_part : ndarray
        Largest closed-loop real part per scheduled speed [1/s], over the operating points
        and the activation lags (:func:`spectrum`).
    seconds : ndarray
        Wall time of each speed's search [s].
    rolls : tuple of float
        Operating points' roll angles [rad].
    turn_up_to : float
        The steady turns (nonzero ``rolls``) are operating points at the scheduled speeds
        up to this one [m/s]; straight running only above it.
    loops : tuple of str
        Loops in the closed loop (the tuned ones and the base's with gains).
    evaluations : int
        Cost evaluations in all.
    midpoint_max_real_part : ndarray or None
        Largest closed-loop real part half-way between neighbouring scheduled speeds
        (straight running, interpolated gains) [1/s].
    """

    gains: ControlGains
    speeds: np.ndarray
    costs: np.ndarray
    max_real_part: np.ndarray
    seconds: np.ndarray
    rolls: tuple[float, ...]
    loops: tuple[str, ...]
    evaluations: int
    midpoint_max_real_part: np.ndarray | None = None
    turn_up_to: float = math.inf

    @property
    def stable(self) -> bool:
        """Whether every scheduled point is stable, and the straight run half-way between
        neighbouring scheduled speeds with the interpolated gains where that was checked."""
        mids = () if self.midpoint_max_real_part is None else self.midpoint_max_real_part
        return bool(np.all(self.max_real_part < 0) and np.all(np.asarray(mids) < 0))

    def notes(self) -> dict:
        """The ``spectrum`` and ``operating_points`` blocks of the gains file."""
        return {
            "operating_points": {
                "rolls_rad": [float(r) for r in self.rolls],
                **({} if math.isinf(self.turn_up_to) else
                   {"turns_up_to_speed": float(self.turn_up_to)}),
                "activation_lags_s": [round(t, 6) for t in activation_lags()],
                "loops": list(self.loops),
            },
            "spectrum": {
                "speeds": [float(v) for v in self.speeds],
                "max_real_part": [round(float(x), 6) for x in self.max_real_part],
                "cost": [float(f"{c:.6g}") for c in self.costs],
                **({} if self.midpoint_max_real_part is None else {
                    "midpoints": [float(0.5 * (a + b)) for a, b in
                                  itertools.pairwise(self.speeds)],
                    "midpoint_max_real_part": [round(float(x), 6)
                                               for x in self.midpoint_max_real_part],
                }),
            },
        }


def point_rolls(rolls: Sequence[float], speed: float,
                turn_up_to: float = math.inf) -> tuple[float, ...]:
    """The operating points' rolls [rad] at ``speed`` [m/s]: the turns only up to
    ``turn_up_to`` [m/s] (a gains file's ``operating_points.turns_up_to_speed``)."""
    return tuple(float(r) for r in rolls if r == 0.0 or speed <= turn_up_to)


def tune_schedule(
    rd: ReducedDynamics,
    speeds: np.ndarray,
    loops: tuple[str, ...] = ("steer", "lean"),
    seed: int = 0,
    maxiter: int = 30,
    popsize: int = 10,
    rolls: Sequence[float] = (0.0,),
    base: ControlGains | None = None,
    warm: Sequence[ControlGains] = (),
    progress: Callable[[str], None] | None = None,
    midpoints: bool = True,
    turn_up_to: float = math.inf,
    **options,
) -> ScheduleResult:
    """Tune one set of gains per scheduled speed, independently (one small search each),
    and return them as a schedule interpolated linearly in speed.

    Each speed's search is :func:`tune`'s about the operating points ``rolls`` at that
    speed, seeded with ``seed`` and warm-started with ``warm`` (e.g. the rigid-tyre
    schedule) and with the previous speed's result.

    Parameters
    ----------
    speeds : ndarray
        Scheduled speeds [m/s], increasing.
    base : ControlGains, optional
        Gains of the loops not tuned (scheduled or not).
    progress : callable, optional
        Called with one line per finished speed.
    midpoints : bool
        Also require stability half-way between neighbouring scheduled speeds (straight
        running, the gains interpolated as :meth:`ControlGains.at` does): each speed's
        search then depends on the previous speed's result.
    turn_up_to : float
        Speed [m/s] above which only straight running (``rolls`` 0) is an operating point.
    options
        Passed to the cost (``target``, ``horizon``, ``effort``, ``margin``,
        ``through_body``, ``limit_weight``, ``settle``, ``overshoot``: module docstring), and
        ``corner`` (default True: where a steady turn is an operating point, the set-point
        weights are refined on the simulated corner to it, :func:`setpoint_weights`).
    """
    speeds = np.asarray(speeds, dtype=float)
    base = base or ControlGains()
    through_body = options.get("through_body", True)
    active_pairs = _loops(rd, loops)
    active = [loop for loop, _ in active_pairs]
    names = [f"{loop}_{g}" for loop in active for g in ("kp", "ki", "kd")]
    bounds = [b for loop in active for b in LOOPS[loop].bounds]
    cl = _closed_loops(rd, active, base)
    cl_loops = [lp for lp, _ in cl]
    limits = _limits(rd, cl)
    kw = _schedule_options(options)
    count = [0]
    per_speed, costs, worst, secs = [], [], [], []
    bar = tqdm(total=maxiter * len(speeds), desc="tune", unit="generation", disable=None,
               leave=False)
    search = (cl_loops, names, bounds, limits, seed, maxiter, popsize, kw, count, bar)
    for V in speeds:
        t0 = time.perf_counter()
        at = point_rolls(rolls, V, turn_up_to)
        previous = ((float(speeds[len(per_speed) - 1]), per_speed[-1])
                    if midpoints and per_speed else None)
        g, c = _tune_speed(rd, V, at, base, warm, per_speed[-1:], previous, *search)
        w = spectrum(rd, float(V), g, tuple(cl_loops), at, through_body)
        per_speed.append(g)
        costs.append(c)
        worst.append(w)
        secs.append(time.perf_counter() - t0)
        if progress:
            progress(f"tune {V:g} m/s: cost {c:.4g}, max real part {w:.4g} 1/s, "
                     f"{secs[-1]:.1f} s")
    bar.close()
    gains = _schedule_gains(rd, speeds, per_speed, names, cl_loops, base, seed)
    mids = np.array([spectrum(rd, 0.5 * (a + b), gains, tuple(cl_loops), (0.0,), through_body)
                     for a, b in itertools.pairwise(speeds)])
    return ScheduleResult(gains, speeds, np.array(costs), np.array(worst), np.array(secs),
                          tuple(float(r) for r in rolls), tuple(cl_loops), count[0], mids,
                          float(turn_up_to))


def _schedule_options(options: dict) -> dict:
    """The cost and search options of :func:`tune_schedule`: the defaults (``target`` a
    0.2 rad roll step, ``horizon`` 4 s, ...) updated with ``options``."""
    kw = {"target": 0.2, "horizon": 4.0, "effort": 1e-5, "margin": 0.05,
          "through_body": True, "limit_weight": 10.0, "settle": None,
          "overshoot": None, "corner": True}
    kw.update(options)
    return kw


def _tune_speed(rd: ReducedDynamics, V: float, at: tuple[float, ...], base: ControlGains,
                warm: Sequence[ControlGains], last: list, previous, cl_loops, names, bounds,
                limits, seed: int, maxiter: int, popsize: int, kw: dict, count: list, bar):
    """One scheduled speed's search at ``V`` [m/s] about the rolls ``at`` [rad]: the
    operating points solved first (steady turns, outside the search), then :func:`tune`'s
    search warm-started with ``warm`` and ``last`` (the previous speed's gains); ``previous``
    (speed [m/s], gains) adds the midpoint requirement. Returns ``(gains, cost)``."""
    for r in at:  # the operating points first (steady turns), outside the search
        operating_point(rd, float(V), float(r))
    starts = [w.at(float(V)) for w in warm] + last
    bar.set_description(f"tune {V:g} m/s")
    return _tune_core(rd, np.array([V]), cl_loops, names, bounds, limits, base.at(float(V)),
                      seed, maxiter, popsize, kw["target"], kw["horizon"], kw["effort"],
                      kw["margin"], kw["through_body"], at, kw["limit_weight"],
                      starts, count, bar, f"{V:g} m/s ", previous=previous,
                      settle=kw["settle"], overshoot=kw["overshoot"], corner=kw["corner"])


def _schedule_gains(rd: ReducedDynamics, speeds: np.ndarray, per_speed: list, names: list,
                    cl_loops: list, base: ControlGains, seed: int) -> ControlGains:
    """The per-speed gains (speeds [m/s]) as one schedule: the tuned gains, the set-point
    weights, and the base's scheduled gains not tuned."""
    weights = tuple(LOOPS[lp].setpoint_weight_name for lp in cl_loops
                    if LOOPS[lp].setpoint_weight_name)
    sched_names = tuple(names) + weights + tuple(
        g for g in ControlGains.gain_names()
        if base.scheduled and g not in names and g not in weights
        and g in dict(base.schedule[1])
    )
    veh = rd.vehicle
    return ControlGains.scheduled_from(
        speeds, per_speed, names=sched_names,
        source=f"motorider tune --schedule (differential evolution, seed {seed})",
        model=veh.name, rider=veh.fidelity, tyre=veh.tyre,
    )
