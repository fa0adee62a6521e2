"""The manoeuvres: what the rider does in a run (roll and speed references, disturbances,
initial perturbation), their registry :data:`MANEUVERS`, and when a closed loop counts as
diverging (:class:`DivergenceRule`).

A manoeuvre's time functions take a float time (the Python loop of
:mod:`motorider_pin.simulation.reference`) or a CasADi symbol (the compiled loop of
:mod:`motorider_pin.simulation.closed_loop` traces them once, with its numeric parameters as
symbols too); :func:`symbolic_smooth_step` and :func:`symbolic_window` are their symbolic
forms. SI units: s, rad, rad/s, N, m/s, m/s^2.
"""

from __future__ import annotations

import functools
import inspect
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

__all__ = [
    "MANEUVERS",
    "DivergenceRule",
    "Maneuver",
    "NotTraceableError",
    "accelerate",
    "brake",
    "corner",
    "is_symbolic",
    "lane_change",
    "passive",
    "pelvis_disturbance",
    "straight",
    "symbolic_smooth_step",
    "symbolic_window",
]


def is_symbolic(x) -> bool:
    """Whether ``x`` is a CasADi symbolic expression (a traced time, say)."""
    return isinstance(x, ca.SX | ca.MX)


class NotTraceableError(TypeError):
    """A manoeuvre's time functions do not accept a symbolic time."""


def symbolic_smooth_step(t, t0: float, t1: float):
    """The cosine ramp of :func:`_smooth_step` for a symbolic time [s]: value [-] and rate
    [1/s]."""
    s = ca.fmin(ca.fmax((t - t0) / (t1 - t0), 0.0), 1.0)
    inside = ca.logic_and(t > t0, t < t1)
    rate = ca.if_else(inside, 0.5 * math.pi * ca.sin(math.pi * s) / (t1 - t0), 0.0)
    return ca.if_else(t <= t0, 0.0, ca.if_else(t >= t1, 1.0, 0.5 - 0.5 * ca.cos(math.pi * s))), rate


def symbolic_window(t, t0: float, t1: float):
    """1 for ``t0 <= t <= t1`` [s], else 0, for a symbolic time."""
    return ca.if_else(ca.logic_and(t >= t0, t <= t1), 1.0, 0.0)


@dataclass(frozen=True)
class Maneuver:
    """A manoeuvre: roll reference [rad] and its rate, disturbances, initial perturbation.

    Attributes
    ----------
    name : str
        Registry name.
    roll_reference : callable
        ``t -> (phi_ref, dphi_ref/dt)`` [rad, rad/s].
    disturbance : callable
        ``t -> {coordinate: generalised force}`` [N m or N] added to the joint forces.
    seat_force : callable or None
        ``t -> f`` [N]: the force of the seat on the rider's pelvis along the seat's lateral
        axis (+y, left), with its reaction on the seat, an internal pair applied through
        the two bodies' point Jacobians (:mod:`motorider_pin.simulation.seat`); recorded as the
        signal ``pelvis_seat_force`` [N]. None: no such pair.
    breakpoints : tuple of float
        Times [s] at which the disturbance jumps: the compiled loop's integrator restarts
        at the output time at or after each (an integrator left to grow its step on a
        steady state could step over a short pulse).
    initial_roll_rate : float
        Initial roll rate [rad/s] (a passive run from rest on the equilibrium stays there).
    controlled : bool
        Whether the rider's controllers act.
    speed_reference : callable
        ``t -> (dV_ref, d2V_ref/dt2)``: the speed reference's change from the set speed
        [m/s] and its rate [m/s^2] (zero: hold the set speed).
    end_time : callable
        ``speed -> t_end`` [s]: the latest end of a run from set speed ``speed`` [m/s]
        (inf: none; the brake manoeuvre ends before standstill), see :meth:`stop`.
    needs_forward_motion : bool
        Whether it needs a speed > 0 (controlled manoeuvres: the steer loop acts through
        the forward speed); a passive run accepts standing still.
    parameters : dict
        The registry factory's numeric arguments (name -> value [SI: rad, N, s, m/s^2]),
        set by the factory; the compiled closed loop makes them inputs of its graph
        (:meth:`traced`), so one compiled library serves every value.
    factory : callable or None
        The registry factory that made it (None: a manoeuvre built by hand, whose
        functions are traced with their constants).
    """

    name: str
    roll_reference: Callable[[float], tuple[float, float]]
    disturbance: Callable[[float], Mapping[str, float]] = field(default=lambda t: {})
    seat_force: Callable[[float], float] | None = None
    breakpoints: tuple[float, ...] = ()
    initial_roll_rate: float = 0.0
    controlled: bool = True
    needs_forward_motion: bool = True
    speed_reference: Callable[[float], tuple[float, float]] = field(
        default=lambda t: (0.0, 0.0))
    end_time: Callable[[float], float] = field(default=lambda speed: math.inf)
    parameters: Mapping[str, float] = field(default_factory=dict, compare=False)
    factory: Callable[..., Maneuver] | None = field(default=None, compare=False)

    def forces(self, vehicle, t, q, seat_pair=None):
        """The disturbance at time ``t`` [s] and coordinates ``q``: its generalised forces,
        shape (nv,) [N, N m] (:attr:`disturbance` on the coordinates the model has, the
        pelvis-seat pair through ``seat_pair``, the map ``q -> Q`` of
        :func:`~motorider_pin.simulation.seat.seat_pair_map`, needed with a
        :attr:`seat_force`), and its signals (``pelvis_seat_force`` [N]). Floats and NumPy,
        or a symbolic time or ``q`` (then an SX column)."""
        idx = {c: i for i, c in enumerate(vehicle.q_names)}
        symbolic = is_symbolic(t) or is_symbolic(q)
        tau = ca.SX.zeros(vehicle.nv) if symbolic else np.zeros(vehicle.nv)
        for coord, force in self.disturbance(t).items():
            if coord in idx:
                tau[idx[coord]] += force
        if self.seat_force is None:
            return tau, {}
        f = self.seat_force(t)
        if is_symbolic(f) or f:  # no pair to evaluate while the force is off
            pair = seat_pair(q)
            tau += f * (pair if symbolic else np.asarray(pair).ravel())
        return tau, {"pelvis_seat_force": f}

    def traced(self, values: Mapping) -> Maneuver:
        """The same manoeuvre with its :attr:`parameters` replaced by ``values`` (symbols
        of the compiled loop): the factory called again; itself without a factory."""
        return self if self.factory is None else self.factory(**values)

    def stop(self, speed: float, duration: float) -> tuple[float, str | None]:
        """The run's duration [s] from set speed ``speed`` [m/s]: ``duration``, or the
        manoeuvre's earlier end (:attr:`end_time`) with a note saying why."""
        end = self.end_time(speed)
        if end >= duration:
            return duration, None
        v_end = speed + self.speed_reference(end)[0]
        return end, (f"the {self.name} manoeuvre ends at t = {end:.3f} s, where the speed "
                     f"reference is down to {v_end:.3g} m/s, before standstill")

    def check_speed(self, speed: float) -> None:
        """Raise ``ValueError`` (one line) unless ``speed`` [m/s] suits the manoeuvre."""
        if not math.isfinite(speed):
            raise ValueError(f"speed {speed}: must be finite [m/s]")
        if self.needs_forward_motion and not speed > 0:
            raise ValueError(f"speed {speed:g} m/s: the {self.name} manoeuvre needs forward "
                             "motion (speed > 0)")
        if speed < 0:
            raise ValueError(f"speed {speed:g} m/s: must be >= 0 (forward)")


def _smooth_step(t: float, t0: float, t1: float) -> tuple[float, float]:
    """0 -> 1 between t0 and t1 (cosine ramp) and its rate [1/s]."""
    if is_symbolic(t):  # traced by the compiled closed loop
        return symbolic_smooth_step(t, t0, t1)
    if t <= t0:
        return 0.0, 0.0
    if t >= t1:
        return 1.0, 0.0
    s = (t - t0) / (t1 - t0)
    return 0.5 - 0.5 * math.cos(math.pi * s), 0.5 * math.pi * math.sin(math.pi * s) / (t1 - t0)


def _ramp_integral(t, t0: float, t1: float):
    """The time integral of :func:`_smooth_step` from ``t0`` to ``t`` [s] (floats or a
    symbolic time): ``T (s/2 - sin(pi s) / (2 pi)) + max(t - t1, 0)``, ``s`` clipped."""
    T = t1 - t0
    if is_symbolic(t):
        s = ca.fmin(ca.fmax((t - t0) / T, 0.0), 1.0)
        return T * (s / 2 - ca.sin(math.pi * s) / (2 * math.pi)) + ca.fmax(t - t1, 0.0)
    s = min(max((t - t0) / T, 0.0), 1.0)
    return T * (s / 2 - math.sin(math.pi * s) / (2 * math.pi)) + max(t - t1, 0.0)


#: Speed changes: the ramp of the acceleration (start, end of the ramp) [s]; the
#: acceleration then holds.
SPEED_CHANGE = (1.0, 1.5)


def _speed_change(accel: float) -> Callable[[float], tuple[float, float]]:
    """Speed reference change [m/s] and rate [m/s^2]: acceleration ``accel`` [m/s^2]
    (negative: braking) reached by a cosine ramp over :data:`SPEED_CHANGE`."""
    t0, t1 = SPEED_CHANGE

    def ref(t):
        return accel * _ramp_integral(t, t0, t1), accel * _smooth_step(t, t0, t1)[0]

    return ref


def _check_rate(name: str, value: float) -> float:
    if is_symbolic(value):  # a parameter of the compiled closed loop
        return value
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} {value}: must be a finite number > 0 [m/s^2]")
    return value


def _parametrised(factory: Callable[..., Maneuver]) -> Callable[..., Maneuver]:
    """A registry factory whose manoeuvres record their numeric arguments and the factory
    (:attr:`Maneuver.parameters`, :attr:`Maneuver.factory`)."""
    signature = inspect.signature(factory)

    @functools.wraps(factory)
    def make(*args, **kwargs) -> Maneuver:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        values = {k: float(v) for k, v in bound.arguments.items()}
        return replace(factory(**values), parameters=values, factory=factory)

    return make


def straight() -> Maneuver:
    """Straight running: the rider's loops hold the machine upright (roll reference 0),
    the speed controller holds the set speed."""
    return Maneuver("straight", lambda t: (0.0, 0.0))


@_parametrised
def brake(decel: float = 5.0, target: float = 0.0) -> Maneuver:
    """Braking at ``decel`` [m/s^2] (> 0) from t = 1 s, reached within 0.5 s (cosine
    ramp), held; upright, or in a turn at roll ``target`` [rad] (the roll reference ramps
    to it over 0-1 s, so braking begins as the turn is reached). The run ends when the
    speed reference is down to half the set speed (:meth:`Maneuver.stop`), before
    standstill: the rider's gains are those of the set speed."""
    decel = _check_rate("decel", decel)
    ref_v = _speed_change(-decel)
    t0, t1 = SPEED_CHANGE

    def roll(t):
        s, ds = _smooth_step(t, 0.0, 1.0)
        return target * s, target * ds

    def end(speed: float) -> float:  # dV(t) = -decel (t - t1 + (t1 - t0) / 2) after t1
        return max(t1, 0.5 * speed / decel + t1 - 0.5 * (t1 - t0))

    return Maneuver("brake", roll, speed_reference=ref_v, end_time=end)


@_parametrised
def accelerate(accel: float = 2.0) -> Maneuver:
    """Accelerating at ``accel`` [m/s^2] (> 0) from t = 1 s, reached within 0.5 s (cosine
    ramp), held; upright."""
    return Maneuver("accelerate", lambda t: (0.0, 0.0),
                    speed_reference=_speed_change(_check_rate("accel", accel)))


@_parametrised
def corner(target: float = math.radians(30.0)) -> Maneuver:
    """Steady cornering: roll reference ramps to ``target`` [rad] between 0.5 and 2 s."""

    def ref(t: float) -> tuple[float, float]:
        s, ds = _smooth_step(t, 0.5, 2.0)
        return target * s, target * ds

    return Maneuver("corner", ref)


@_parametrised
def lane_change(target: float = math.radians(15.0)) -> Maneuver:
    """Lane change: roll to ``target``, through to ``-target``, back upright (0.5-4.5 s)."""

    def ref(t: float) -> tuple[float, float]:
        a, da = _smooth_step(t, 0.5, 1.5)
        b, db = _smooth_step(t, 1.5, 3.5)
        c, dc = _smooth_step(t, 3.5, 4.5)
        return target * (a - 2 * b + c), target * (da - 2 * db + dc)

    return Maneuver("lane_change", ref)


@_parametrised
def pelvis_disturbance(force: float = 200.0, start: float = 1.0,
                       length: float = 0.2) -> Maneuver:
    """The seed paper's disturbance: a lateral force pulse of ``force`` [N] between the
    rider's pelvis and the seat from ``start`` for ``length`` seconds (impulse ``force *
    length`` [N s]), an internal pair (:mod:`motorider_pin.simulation.seat`: the pelvis slides on
    the biomechanical rider, the upper body leans, a rigid rider feels nothing). The
    controllers hold upright."""
    end = start + length

    def pulse(t: float) -> float:
        if is_symbolic(t):  # traced by the compiled closed loop
            return force * symbolic_window(t, start, end)
        return force if start <= t <= end else 0.0

    return Maneuver("pelvis_disturbance", lambda t: (0.0, 0.0), seat_force=pulse,
                    breakpoints=(start, end))


def passive() -> Maneuver:
    """No control input; an initial roll rate of 0.1 rad/s sets the motion going."""
    return Maneuver("passive", lambda t: (0.0, 0.0), initial_roll_rate=0.1, controlled=False,
                    needs_forward_motion=False)


#: Manoeuvre registry: name -> factory.
MANEUVERS: dict[str, Callable[[], Maneuver]] = {
    "passive": passive,
    "corner": corner,
    "lane_change": lane_change,
    "pelvis_disturbance": pelvis_disturbance,
    "straight": straight,
    "brake": brake,
    "accelerate": accelerate,
}


@dataclass(frozen=True)
class DivergenceRule:
    """When a closed loop counts as diverging, from the recorded signals.

    The run is cut into consecutive windows of ``window`` seconds. For two signals, the
    steer rate ``d delta/dt`` [rad/s] (a growing oscillation: the weave or wobble of a loop
    with too much gain or phase lag) and the roll error ``phi_ref - phi`` [rad] (an
    unbounded error: a slow drift), the envelope of a window is the largest magnitude in it.
    The loop is diverging when, over ``windows`` consecutive windows in which the roll
    reference is steady (its rate exactly zero, so a manoeuvre's own transients never
    count), that envelope grows by at least the factor ``growth`` from each window to the
    next, and the last envelope is above the signal's floor (below it the growth is of
    harmless size).

    The defaults (0.5 s windows, growth 1.1 in each of 4 windows) flag a sustained
    exponential growth rate of at least ``ln(1.1) / 0.5 = 0.19`` 1/s, seen for 2 s: the
    4 Hz steer oscillation of a loop that grows 10x in 6 s (0.38 1/s) is caught within
    about 2.5 s of crossing the floor, while every decaying or steady oscillation of
    period below ~8 s (whose window maxima cannot rise four times in a row) never is.
    Needs ``window`` to hold several output steps.

    Attributes
    ----------
    window : float
        Window length [s].
    growth : float
        Least growth factor of the envelope per window [-], > 1.
    windows : int
        Consecutive growing windows needed.
    steer_rate_floor : float
        Floor of the steer-rate envelope [rad/s].
    roll_error_floor : float
        Floor of the roll-error envelope [rad].
    """

    window: float = 0.5
    growth: float = 1.1
    windows: int = 4
    steer_rate_floor: float = 0.02
    roll_error_floor: float = 0.05

    def __post_init__(self) -> None:
        if not (self.window > 0 and self.growth > 1 and self.windows >= 1):
            raise ValueError("DivergenceRule needs window > 0 s, growth > 1, windows >= 1")

    def check(
        self,
        samples_per_window: int,
        steer_rate: np.ndarray,
        roll_error: np.ndarray,
        steady: np.ndarray,
    ) -> str | None:
        """What diverges in the samples so far (one line), or None.

        Parameters
        ----------
        samples_per_window : int
            Output samples per window.
        steer_rate, roll_error : ndarray, shape (n,)
            The signals at the output times [rad/s, rad].
        steady : ndarray of bool, shape (n,)
            Whether the roll reference is steady at each sample.
        """
        k, m = samples_per_window, self.windows + 1
        n = (len(steer_rate) - 1) // k  # complete windows after the first sample
        if n < m or not steady[1 + (n - m) * k :].all():
            return None
        for name, signal, floor, unit in (
            ("steer-rate", steer_rate, self.steer_rate_floor, "rad/s"),
            ("roll-error", roll_error, self.roll_error_floor, "rad"),
        ):
            env = np.array([np.abs(signal[1 + j * k : 1 + (j + 1) * k]).max()
                            for j in range(n - m, n)])
            if env[-1] > floor and np.all(env[1:] >= self.growth * env[:-1]):
                rate = math.log(env[-1] / env[0]) / (self.windows * self.window)
                kind = "growing oscillation" if name == "steer-rate" else "unbounded error"
                return (f"{kind}: the {name} envelope grew {env[-1] / env[0]:.3g}x in "
                        f"{self.windows * self.window:g} s ({env[0]:.3g} -> {env[-1]:.3g} "
                        f"{unit}, {rate:.2f} 1/s)")
        return None
