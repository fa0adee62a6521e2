"""Nonlinear time simulation: reduced dynamics, the rider's controllers through the neural
command, manoeuvres, events, and the run file.

The state is ``(q, u, F, I, a)``: all coordinates, the independent speeds (the rolling and
loop-closure constraints give the others, ``v = S(q) u``), tyre lateral forces, controller
integrals and muscle activations. SciPy's LSODA integrates it between output times (this
module's Python loop, the reference; by default :func:`simulate` runs the same loop compiled,
:mod:`motorider_pin.simulation.closed_loop`); at each
output time the holonomic constraints' residual is recorded and the dependent coordinates
are projected back onto them (Newton), so the residual stays at the integrator's error.

Controllers, the seed paper's Eq. (9)-(12) in this package's sign conventions (roll
positive to the right about +x, steer positive to the left; ``e = phi_ref - phi``):

* steer torque (Eq. 11): ``T_delta = kp e + ki int(e) - kd dphi/dt``;
* rider lean torque (Eq. 12) on the lean joint (``rider_lean`` or ``waist_lean``), same form;
* rider lateral torque (Eq. 10) on ``lower_body_roll``, on the rider's roll error
  ``phi_ref - (phi + lower_body_roll)``;
* leg force (Eq. 9) on ``pelvis_y``, on the rider's lateral displacement (set point 0);
* the longitudinal controller (:class:`~motorider_pin.control.longitudinal.SpeedController`,
  not part of the rider model) makes the forward speed follow the manoeuvre's speed
  reference (the set speed, or a braking or accelerating ramp): a PI with acceleration
  feedforward whose demand becomes a drive torque on the rear wheel or brake torques on
  both wheels (brake balance ``speed_brake_front_share``), joint torques on the wheel spin joints;
  a passive run has neither controllers nor drive or brakes (torque-free).

The loops are the table of :mod:`motorider_pin.control.loops`. With ``neural=True`` the
steer, lean, lateral and leg demands go through muscle groups of :mod:`motorider_pin.rider.groups`
(:class:`~motorider_pin.control.neural.NeuralCommand`: allocation to excitations, activation
lag, force limits) and act through the body:

* hands on the grips (biomechanical rider): the steer demand becomes excitations of both
  arms' muscles, allocated on their steer-equivalent moment arms
  (:class:`~motorider_pin.control.arms.ArmSteering`); their tendon forces act on the elbows
  and, for the biarticular ones, the shoulders; no torque acts at the steer joint, the
  handlebar torque comes through the closures (signal ``handlebar_torque``, from the
  reactions);
* massless arms (upper-body, rigid rider): the arms' torque acts like their spring-damper
  (:func:`~motorider_pin.control.arms.arm_element`), reacting on the upper body or on the
  rear frame that carries the rider;
* lean and lateral torques act at the rider's own joints, reacting on the body below;
* the leg force [N] is the hip muscles' (group ``leg``) on the pelvis slide ``pelvis_y``,
  reacting on the seat.

``neural=False`` applies every demand as an ideal torque (or force) at its loop's
coordinate (the steer joint for steering), for comparison.

Runs that fail say so: capsize, contact loss, integrator failure and a diverging closed
loop (:class:`DivergenceRule`) end the run, whose ``status``/``outcome`` say what and when.
"""

from __future__ import annotations

import functools
import inspect
import itertools
import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import casadi as ca
import numpy as np
import yaml
from scipy.integrate import solve_ivp
from tqdm import tqdm

from motorider_pin.control.arms import ArmSteering, arm_element, equilibrium_configuration
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.control.loops import LOOPS, active_loops
from motorider_pin.control.neural import NeuralCommand
from motorider_pin.control.pid import PID
from motorider_pin.dynamics.kkt import mechanical_energy
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.rider.groups import muscle_group
from motorider_pin.simulation.closed_loop import (
    NotTraceableError,
    is_symbolic,
    symbolic_smooth_step,
    symbolic_window,
)
from motorider_pin.simulation.closed_loop import run as run_compiled
from motorider_pin.simulation.result import SimulationResult
from motorider_pin.simulation.seat import seat_pair_map

__all__ = [
    "MANEUVERS",
    "ControlGains",
    "DivergenceRule",
    "Maneuver",
    "SimulationResult",
    "simulate",
]


#: Fields of :class:`ControlGains` that are not gains.
_GAIN_META = ("source", "model", "rider", "tyre", "schedule")

#: The set-point weights of the loops on the roll reference (:mod:`.control.loops`).
_SETPOINT_WEIGHTS = tuple(lp.setpoint_weight_name for lp in LOOPS.values()
                          if lp.setpoint_weight_name)


@dataclass(frozen=True)
class ControlGains:
    """PID gains of the rider's controllers [SI: N m/rad, N m/(rad s), N m s/rad; N/m ...].

    Names follow the loops (:data:`motorider_pin.control.loops.LOOPS`): ``steer_*``
    (Eq. 11), ``lean_*`` (Eq. 12), ``lateral_*`` (Eq. 10), ``leg_*`` (Eq. 9), each loop on
    the roll reference with its set-point weight ``<loop>_setpoint_weight`` (``b`` in
    ``kp (b r - y)``, [-], in [0, 1]; 1 is the paper's law), ``speed_*``
    (the longitudinal speed controller, N m per m/s and per m) with its brake balance
    ``speed_brake_front_share`` (front share of the braking force [-], 0.7: a sports machine's
    front brake does most of the work) and saturations ``speed_drive_torque_max`` (rear-wheel
    drive torque [N m]) and ``speed_brake_torque_max`` (braking demand, rear-wheel equivalent:
    braking force times the rear radius [N m]); see
    :class:`~motorider_pin.control.longitudinal.SpeedController`. ``model``, ``rider`` and
    ``tyre`` name what the gains were tuned for (None: not recorded); :meth:`check_vehicle`
    refuses another.

    **Gain scheduling in speed.** ``schedule`` is None (one set of gains for every speed) or
    a tuple ``((speeds...), ((name, (values...)), ...))``: the scheduled speeds [m/s],
    strictly increasing, and for each scheduled gain its value at each of them [SI].
    :meth:`at` gives the gains at one forward speed, every scheduled gain interpolated
    linearly in speed between the neighbouring scheduled speeds and held at the end values
    outside them; gains not in the schedule keep the scalar field. A scheduled set is
    resolved with ``gains.at(speed)`` before a run (the manoeuvres hold the forward speed,
    so the gains of the commanded speed are those of the run). In a gains file (YAML)::

        gains:                     # scalar gains: the unscheduled ones (here the throttle)
          speed_kp: 200.0
          speed_ki: 50.0
        schedule:
          speeds: [10.0, 20.0, 40.0]          # m/s
          steer_kp: [310.0, 250.0, 120.0]     # N m/rad, one value per scheduled speed
          steer_ki: [...]
          steer_kd: [...]

    A file without ``schedule:`` (the older format) is one set of gains for every speed.
    """

    steer_kp: float = 0.0
    steer_ki: float = 0.0
    steer_kd: float = 0.0
    lean_kp: float = 0.0
    lean_ki: float = 0.0
    lean_kd: float = 0.0
    lateral_kp: float = 0.0
    lateral_ki: float = 0.0
    lateral_kd: float = 0.0
    leg_kp: float = 0.0
    leg_ki: float = 0.0
    leg_kd: float = 0.0
    steer_setpoint_weight: float = 1.0
    lean_setpoint_weight: float = 1.0
    lateral_setpoint_weight: float = 1.0
    speed_kp: float = 200.0
    speed_ki: float = 50.0
    speed_brake_front_share: float = 0.7
    speed_drive_torque_max: float = 1000.0
    speed_brake_torque_max: float = 2000.0
    source: str = "defaults"
    model: str | None = None
    rider: str | None = None
    tyre: str | None = None
    schedule: tuple | None = None

    def __post_init__(self) -> None:
        share = self.speed_brake_front_share
        if not (math.isfinite(share) and 0.0 <= share <= 1.0):
            raise ValueError(f"speed_brake_front_share {share}: the front share of the "
                             "braking force must lie in [0, 1]")
        for name in ("speed_drive_torque_max", "speed_brake_torque_max"):
            if not getattr(self, name) >= 0.0:  # inf allowed: no saturation
                raise ValueError(f"{name} {getattr(self, name)}: must be >= 0 [N m]")
        for name in _SETPOINT_WEIGHTS:
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} {getattr(self, name)}: a set-point weight must lie "
                                 "in [0, 1]")
        if self.schedule is None:
            return
        try:
            speeds, table = self.schedule
            speeds = tuple(float(v) for v in speeds)
            table = tuple((str(k), tuple(float(x) for x in vals)) for k, vals in table)
        except (TypeError, ValueError):
            raise ValueError("schedule must be ((speeds...), ((gain, (values...)), ...))") \
                from None
        known = set(self.gain_names())
        if not speeds or any(not math.isfinite(v) for v in speeds) or any(
            b <= a for a, b in itertools.pairwise(speeds)
        ):
            raise ValueError("schedule: speeds must be finite and strictly increasing [m/s]")
        for name, vals in table:
            if name not in known:
                raise ValueError(
                    f"schedule: unknown gain '{name}' (known: {', '.join(sorted(known))})"
                )
            if len(vals) != len(speeds) or not all(math.isfinite(x) for x in vals):
                raise ValueError(
                    f"schedule: gain '{name}' needs {len(speeds)} finite values, one per "
                    "scheduled speed"
                )
        if len({name for name, _ in table}) != len(table):
            raise ValueError("schedule: a gain is scheduled twice")
        for name, vals in table:
            if name in _SETPOINT_WEIGHTS and not all(0.0 <= x <= 1.0 for x in vals):
                raise ValueError(f"schedule: {name} must lie in [0, 1] (a set-point weight)")
        object.__setattr__(self, "schedule", (speeds, table))

    @classmethod
    def gain_names(cls) -> tuple[str, ...]:
        """Names of the numeric gains."""
        return tuple(f.name for f in fields(cls) if f.name not in _GAIN_META)

    @property
    def scheduled(self) -> bool:
        """Whether the gains depend on the speed (a ``schedule``)."""
        return self.schedule is not None

    @property
    def schedule_speeds(self) -> np.ndarray:
        """The scheduled speeds [m/s] (empty without a schedule)."""
        return np.array(self.schedule[0] if self.schedule else (), dtype=float)

    def at(self, speed: float) -> ControlGains:
        """The gains at forward speed ``speed`` [m/s], without a schedule: each scheduled
        gain interpolated linearly in speed (held at the first/last value outside the
        scheduled speeds). Unscheduled gains are returned as they are."""
        if self.schedule is None:
            return self
        speeds, table = self.schedule
        values = {name: float(np.interp(float(speed), speeds, vals)) for name, vals in table}
        return replace(self, **values, schedule=None)

    @classmethod
    def scheduled_from(cls, speeds, per_speed: list[ControlGains],
                       names: tuple[str, ...] | None = None, **meta) -> ControlGains:
        """A scheduled set from one set of gains per scheduled speed: the gains ``names``
        (default: those that differ between the speeds) go in the schedule, the others
        are taken from the first set; ``meta`` overrides source/model/rider/tyre."""
        speeds = tuple(float(v) for v in speeds)
        if len(per_speed) != len(speeds) or not per_speed:
            raise ValueError("one set of gains per scheduled speed")
        if names is None:
            names = tuple(g for g in cls.gain_names()
                          if len({getattr(p, g) for p in per_speed}) > 1)
        table = tuple((g, tuple(float(getattr(p, g)) for p in per_speed)) for g in names)
        first = {g: 0.0 if g in names else getattr(per_speed[0], g) for g in cls.gain_names()}
        base = {k: getattr(per_speed[0], k) for k in ("source", "model", "rider", "tyre")}
        base.update(meta)
        return cls(**first, **base, schedule=(speeds, table) if names else None)

    @classmethod
    def from_file(cls, path: str | Path) -> ControlGains:
        """Read gains from a YAML file: a ``gains:`` mapping (unknown names are an error),
        optionally ``tuned_for: {model, rider, tyre}`` and ``schedule: {speeds: [...],
        <gain>: [...]}`` (see the class docstring); other top-level entries (``units``,
        ``spectrum``, ``operating_points``) are notes and are not read."""
        doc = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
        if not isinstance(doc, dict):
            raise ValueError(f"{path}: expected a mapping with 'gains:'")
        gains = doc.get("gains", doc)
        known = set(cls.gain_names())
        if not isinstance(gains, dict):
            raise ValueError(f"{path}: 'gains' must be a mapping of gain names to numbers")
        unknown = sorted(set(gains) - known - ({"source", "tuned_for"} if gains is doc else set()))
        if unknown:
            raise ValueError(
                f"{path}: unknown gain '{unknown[0]}' (known: {', '.join(sorted(known))})"
            )
        values = {}
        for k, v in gains.items():
            if k not in known:
                continue
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise ValueError(f"{path}: gain '{k}' must be a finite number, got {v!r}")
            values[k] = float(v)
        meta = doc.get("tuned_for") or {}
        if not isinstance(meta, dict) or set(meta) - {"model", "rider", "tyre"}:
            raise ValueError(f"{path}: 'tuned_for' must map model, rider, tyre to names")
        meta = {k: str(v) for k, v in meta.items()}
        schedule = None
        if doc.get("schedule") is not None:
            sch = doc["schedule"]
            if not isinstance(sch, dict) or not isinstance(sch.get("speeds"), list):
                raise ValueError(f"{path}: 'schedule' must map 'speeds' and gain names to lists")
            for k, v in sch.items():
                if not isinstance(v, list) or any(
                    isinstance(x, bool) or not isinstance(x, int | float) for x in v
                ):
                    raise ValueError(f"{path}: schedule '{k}' must be a list of numbers")
            table = tuple((k, tuple(v)) for k, v in sch.items() if k != "speeds")
            schedule = (tuple(sch["speeds"]), table)
        try:
            return cls(**values, source=str(doc.get("source", path)), **meta,
                       schedule=schedule)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None

    def to_yaml(self, extra: Mapping | None = None) -> str:
        """The gains as a YAML document (SI units), with what they were tuned for and the
        schedule if any; ``extra`` adds top-level notes (e.g. ``spectrum``)."""
        d = asdict(self)
        meta = {k: d.pop(k) for k in ("model", "rider", "tyre")}
        src = d.pop("source")
        schedule = d.pop("schedule")
        doc = {"source": src}
        if any(v is not None for v in meta.values()):
            doc["tuned_for"] = {k: v for k, v in meta.items() if v is not None}
        doc["units"] = ("SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, "
                        "speed_ki N m/m, speed_*_torque_max N m, speed_brake_front_share and "
                        "*_setpoint_weight 1)")
        if schedule is not None:
            speeds, table = self.schedule
            names = {name for name, _ in table}
            doc["gains"] = {k: v for k, v in d.items() if k not in names}
            doc["schedule"] = {"speeds": list(speeds), **{k: list(v) for k, v in table}}
        else:
            doc["gains"] = d
        if extra:
            doc.update(extra)
        return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)

    def check_vehicle(self, vehicle) -> None:
        """Raise ``ValueError`` (one line) if the gains were tuned for another model, rider
        fidelity or tyre model than ``vehicle``'s, or give a loop the model lacks (e.g. lean
        gains for a rigid rider: gains of another rider)."""
        have = {"model": vehicle.name, "rider": vehicle.fidelity, "tyre": vehicle.tyre}
        for key, value in have.items():
            mine = getattr(self, key)
            if mine is not None and mine != value:
                raise ValueError(
                    f"gains tuned for {key} '{mine}', not for this model's {key} '{value}'; "
                    "tune gains for it with 'motorider tune'"
                )
        present = {loop.name for loop, _ in active_loops(vehicle.q_names)}
        scheduled = dict(self.schedule[1]) if self.schedule else {}
        for name, loop in LOOPS.items():
            if name not in present and any(
                getattr(self, g) != 0 or any(x != 0 for x in scheduled.get(g, ()))
                for g in loop.gain_names
            ):
                raise ValueError(
                    f"gains for the {name} loop ({loop.equation}), which the "
                    f"{vehicle.fidelity} rider lacks: gains tuned for another rider"
                )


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


def simulate(
    rd: ReducedDynamics,
    maneuver: Maneuver,
    speed: float,
    duration: float,
    gains: ControlGains | None = None,
    neural: bool = True,
    output_step: float = 0.01,
    roll_limit: float = 1.2,
    rtol: float = 1e-7,
    atol: float = 1e-9,
    emg=None,
    divergence: DivergenceRule | None = DivergenceRule(),
    compiled: bool = True,
    jit: str = "auto",
) -> SimulationResult:
    """Simulate a manoeuvre from straight running at ``speed`` [m/s] for ``duration`` [s]
    (or until the manoeuvre's end, :meth:`Maneuver.stop`: braking ends before standstill).

    Parameters
    ----------
    rd : ReducedDynamics
        The model.
    maneuver : Maneuver
        What the rider does (see :data:`MANEUVERS`).
    gains : ControlGains, optional
        Controller gains (default: zero rider gains, throttle only); a schedule in speed is
        evaluated at ``speed`` (:meth:`ControlGains.at`).
    neural : bool
        Rider torques through the muscles (True) or as ideal torques (False).
    output_step : float
        Output interval [s]; the constraints are projected at each output time.
    roll_limit : float
        Capsize event: ``|roll|`` beyond it [rad] ends the run.
    rtol, atol : float
        Integrator tolerances.
    emg : motorider_pin.rider.emg.EMGRecording, optional
        A recorded EMG: a muscle group all of whose muscles are columns of it is driven
        open-loop by the recorded excitations (its controller's demand is ignored).
    divergence : DivergenceRule or None
        When a controlled run counts as diverging (None: never); passive runs are not
        checked (an unstable open loop is a result, not a failure).
    compiled : bool
        Integrate the compiled closed loop (the default:
        :mod:`motorider_pin.simulation.closed_loop`,
        one CasADi graph with the same loops, arms, muscles, signals and divergence rule,
        CVODES with its exact Jacobian); False runs this module's Python loop (SciPy
        LSODA), the reference. Manoeuvres whose functions cannot take a symbolic time,
        and recorded EMG, run the Python loop.
    jit : {"auto", "on", "off"}
        The compiled closed loop as C (:func:`motorider_pin.simulation.closed_loop.jit_decision`):
        "auto" when a C compiler is present and the library is cached or the run is long
        enough to pay for compiling it; "on" always (``NoCompilerError`` without a
        compiler); "off": CasADi's virtual machine.

    Returns
    -------
    SimulationResult
        What was computed up to the end, an event, or a failure (``status`` says which).

    Raises
    ------
    ValueError
        If the speed does not suit the manoeuvre (:meth:`Maneuver.check_speed`).
    """
    maneuver.check_speed(speed)
    duration, _ = maneuver.stop(speed, duration)  # e.g. braking: before standstill
    veh = rd.vehicle
    gains = (gains or ControlGains()).at(speed)  # a schedule in speed: the set speed's gains
    if compiled and emg is None:
        try:
            return run_compiled(rd, maneuver, speed, duration, gains, neural, output_step,
                                roll_limit, rtol, atol, jit=jit, divergence=divergence)
        except NotTraceableError:
            pass  # untraceable manoeuvre or massless coordinate: the Python loop below
    n, nu, nt = veh.nv, len(rd.ind_v), rd.n_forces
    idx = {c: i for i, c in enumerate(veh.q_names)}
    ui = {c: k for k, c in enumerate(veh.independent_speeds)}

    # The loop table; the PID's derivative acts on the measurement, as Eq. 11-12 write it.
    loops = {
        loop.name: (coord, PID(*(getattr(gains, g) for g in loop.gain_names), name=loop.name,
                               setpoint_weight=loop.setpoint_weight(gains)))
        for loop, coord in active_loops(veh.q_names)
    }
    group_of = {k: v.muscle_group for k, v in LOOPS.items() if v.muscle_group}
    # Steering through the body (neural=True): with hands on the grips, the steer demand is
    # allocated to the arm muscles (elbows and shoulders) and the handlebar torque comes
    # through the closures; with massless arms (upper body), the arms' torque acts like their
    # spring.
    arms = ArmSteering(rd) if neural and veh.closures else None
    arm_dir = arm_element(veh) if neural and arms is None else None
    commands: dict[str, list[tuple[str, NeuralCommand]]] = {}  # loop -> [(coordinate, cmd)]

    def loop_commands(loop: str, coord: str, mode: str) -> list[tuple[str, NeuralCommand]]:
        if loop == "steer" and arms is not None:  # one channel: both arms' muscles
            return [("arms", arms.command(mode))]
        return [(coord, NeuralCommand(muscle_group(group_of[loop], coordinate=coord),
                                      mode=mode))]

    for loop, (coord, *_) in loops.items():
        if loop in group_of and maneuver.controlled:
            commands[loop] = loop_commands(loop, coord, "muscle" if neural else "ideal_torque")
    if emg is not None:  # open loop: groups the recording covers get their own commands
        for loop, (coord, *_) in loops.items():
            if loop in group_of and loop not in commands:
                commands[loop] = loop_commands(loop, coord, "muscle")
    open_loop = {
        (loop, c): [emg.muscles.index(mu) for mu in cmd.group.muscle_names]
        for loop, cmds in commands.items()
        for c, cmd in cmds
        if emg is not None and set(cmd.group.muscle_names) <= set(emg.muscles)
    }
    names = list(loops)
    sizes = [sum(cmd.state_size for _, cmd in commands.get(k, [])) for k in names]
    offs = np.cumsum([0, *sizes])
    # One integral per error signal (loops on the same error share it), and the throttle's.
    signal_names = list(dict.fromkeys(LOOPS[k].signal for k in names))
    n_int = len(signal_names) + 1

    q0 = equilibrium_configuration(rd, speed)
    u0 = rd.configuration(rd.equilibrium(speed), speed)[1].copy()  # rolling at the speed
    u0[ui["roll"]] = maneuver.initial_roll_rate
    muscles0 = [cmd.initial_state(0.0) for k in names for _, cmd in commands.get(k, [])]
    wheel = veh.index(veh.forward_speed_joint)
    front_wheel = veh.index("front_wheel")
    longitudinal = SpeedController.of(rd, gains)
    I0 = np.zeros(n_int)  # the speed integral starts at the torque that holds the speed
    I0[-1] = longitudinal.initial_integral(rd.drive_torque(speed))
    z0 = np.concatenate([q0, u0, np.zeros(nt), I0, *muscles0])
    loads = rd.tyre_loads()
    seat_pair = seat_pair_map(rd) if maneuver.seat_force is not None else None

    def controls(t, q, v, I, m):
        """Applied joint forces and the signals, at a state."""
        tau = np.zeros(n)
        sig: dict[str, float] = {}
        phi, dphi = q[idx["roll"]], v[idx["roll"]]
        ref, dref = maneuver.roll_reference(t)
        dI = np.zeros(n_int)
        m_dots: list[np.ndarray] = []
        sig["roll_reference"] = ref
        sig["roll_reference_rate"] = dref
        for k, loop in enumerate(names):
            coord, law = loops[loop]
            if loop == "leg":  # set point 0 on the pelvis displacement
                setpoint, meas, meas_rate = 0.0, q[idx[coord]], v[idx[coord]]
            elif loop == "lateral":  # the rider's roll: vehicle roll + lower-body roll
                setpoint, meas, meas_rate = ref, phi + q[idx[coord]], dphi + v[idx[coord]]
            else:
                setpoint, meas, meas_rate = ref, phi, dphi
            j = signal_names.index(LOOPS[loop].signal)
            out_pid = law.evaluate(I[j], setpoint, meas, meas_rate)
            demand = out_pid.output if maneuver.controlled else 0.0
            dI[j] = out_pid.integral_rate
            sig[f"{loop}_demand"] = demand
            if loop not in commands:  # an ideal torque (or force) on the coordinate
                tau[idx[coord]] += demand
                sig[f"{loop}_delivered"] = demand
                continue
            cmds, state = commands[loop], m[offs[k] : offs[k + 1]]
            through_arms = loop == "steer" and arms is not None
            delivered, start, acts, excs = 0.0, 0, [], []
            for c, cmd in cmds:
                x = state[start : start + cmd.state_size]
                start += cmd.state_size
                if through_arms:  # the arm joints' coordinates and the steer map
                    qc, vc = arms.joint_state(q, v)
                    w = arms.joint_gains(q)
                else:
                    qc, vc, w = q[idx[c]], v[idx[c]], None
                if (loop, c) in open_loop:  # recorded EMG drives the group; no demand
                    u_emg = np.asarray(emg.excitation_at(t)).ravel()[open_loop[loop, c]]
                    a = cmd.activation_dynamics.clamp(x)
                    m_dots.append(cmd.activation_dynamics.derivative(a, u_emg))
                    out = cmd.derivative(x, 0.0, qc, vc, w)  # its forces, not its rates
                    activation, excitation = a, u_emg
                else:
                    out = cmd.derivative(x, demand, qc, vc, w)
                    activation, excitation = out.activation, out.excitation
                    m_dots.append(out.state_derivative)
                torque = out.delivered_torque  # steer-equivalent through the arms
                if through_arms:  # at every joint the muscles cross
                    tau += arms.C.T @ out.joint_torques
                    sig.update(arms.signals(out.joint_torques, activation))
                elif arm_dir is not None and loop == "steer":
                    tau += torque * arm_dir  # the arms turn the bars, reacting on the body
                else:
                    tau[idx[c]] += torque
                delivered += torque
                acts.append(activation)
                excs.append(excitation)
                for mu, a_i, u_i in zip(cmd.group.muscle_names, activation, excitation,
                                        strict=True):
                    sig[f"activation_{mu}"], sig[f"excitation_{mu}"] = a_i, u_i
            sig[f"{loop}_activation_mean"] = float(np.mean(np.concatenate(acts)))
            sig[f"{loop}_excitation_max"] = float(np.max(np.concatenate(excs)))
            sig[f"{loop}_delivered"] = delivered
        # Longitudinal control: the forward speed (rear wheel rate) follows the reference.
        dv_ref, a_ref = maneuver.speed_reference(t)
        err_v = speed + dv_ref - v[wheel] / veh.forward_speed_scale
        lt = longitudinal.torques(err_v, I[-1], a_ref)
        if maneuver.controlled:
            tau[wheel] += lt.rear
            tau[front_wheel] += lt.front_brake
            sig.update(speed_reference=speed + dv_ref, drive_torque=lt.drive,
                       front_brake_torque=lt.front_brake, rear_brake_torque=lt.rear_brake)
        dI[-1] = err_v
        for coord, force in maneuver.disturbance(t).items():
            if coord in idx:
                tau[idx[coord]] += force
        if seat_pair is not None:  # the pelvis-seat pair through the point Jacobians
            f = maneuver.seat_force(t)
            if f:
                tau += f * np.asarray(seat_pair(q)).ravel()
            sig["pelvis_seat_force"] = f
        return tau, sig, dI, (np.concatenate(m_dots) if m_dots else np.zeros(0))

    def split(z):
        return (
            z[:n],
            z[n : n + nu],
            z[n + nu : n + nu + nt],
            z[n + nu + nt : n + nu + nt + n_int],
            z[n + nu + nt + n_int :],
        )

    def rhs(t, z):
        q, u, F, I, m = split(z)
        # The speeds do not depend on the applied forces: one cheap call for the controllers,
        # then the equations of motion in one call.
        v = np.asarray(rd.velocity(q, u)).ravel()
        tau, _, dI, m_dot = controls(t, q, v, I, m)
        _, ud, dF = rd.ode(q, u, tau, F, loads)
        return np.concatenate([v, np.asarray(ud).ravel(), np.asarray(dF).ravel(), dI, m_dot])

    times = np.arange(0.0, duration + 0.5 * output_step, output_step)
    rec: dict[str, list] = {"q": [], "v": [], "tau": [], "energy": [], "residual": []}
    signals: dict[str, list[float]] = {}
    z = z0.copy()
    status = "completed"

    def record(t, z, residual):
        q, u, F, I, m = split(z)
        v = np.asarray(rd.velocity(q, u)).ravel()
        tau, sig, _, _ = controls(t, q, v, I, m)
        args = [q, u, tau, F] if nt else [q, u, tau]
        lam = np.asarray(rd.reactions(*args)).ravel()
        sig.update(
            {
                f"{wc.name}_normal_load": lam[i]
                for wc, i in zip(veh.contacts, rd.normal_rows, strict=True)
            }
        )
        for k, end in enumerate(rd.tyres):
            sig[f"{end}_lateral_force"] = F[k]
        sig.update(rd.contact_signals(q, lam, F))
        # Handlebar torque of the rider's active arms: through the grips' closure reactions
        # (hands on the grips; passive arm forces included), else the arms' torque itself.
        if arms is not None:
            sig["handlebar_torque"] = arms.handlebar_torque(q, lam)
        elif "steer_delivered" in sig:
            sig["handlebar_torque"] = sig["steer_delivered"]
        sig["forward_speed"] = v[wheel] / veh.forward_speed_scale
        rec["q"].append(q.copy())
        rec["v"].append(v)
        rec["tau"].append(tau)
        rec["energy"].append(mechanical_energy(veh, q, v))
        rec["residual"].append(residual)
        for key, val in sig.items():
            signals.setdefault(key, []).append(float(val))
        return sig

    record(0.0, z, float(np.abs(np.asarray(rd.f_holonomic(z[:n]))).max()))
    # Progress on stderr when it is a terminal (tqdm disables itself otherwise).
    bar = tqdm(
        total=len(times) - 1,
        desc=f"simulate {maneuver.name}",
        unit="step",
        disable=None,
        leave=False,
    )
    # Divergence watch: every complete window of output samples (controlled runs only).
    watch = divergence if maneuver.controlled else None
    per_window = max(1, round(watch.window / output_step)) if watch else 0
    steer_i = idx["steer"]
    outcome = "completed"
    for k in range(1, len(times)):
        bar.update(1)
        t0, t1 = times[k - 1], times[k]
        try:
            sol = solve_ivp(rhs, (t0, t1), z, method="LSODA", rtol=rtol, atol=atol)
        except (RuntimeError, ValueError, FloatingPointError) as exc:
            status = f"failed at t = {t0:.4f} s: {exc}".splitlines()[0]
            outcome = "integrator_failure"
            break
        if not sol.success or not np.all(np.isfinite(sol.y[:, -1])):
            reason = sol.message if not sol.success else "the state is not finite"
            status, outcome = f"failed at t = {t0:.4f} s: {reason}", "integrator_failure"
            break
        z = sol.y[:, -1].copy()
        q = z[:n]
        residual = float(np.abs(np.asarray(rd.f_holonomic(q))).max())
        try:
            q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
        except RuntimeError as exc:
            status = f"failed at t = {t1:.4f} s: constraint projection: {exc}"
            outcome = "integrator_failure"
            break
        z[:n] = q
        sig = record(t1, z, residual)
        if abs(q[idx["roll"]]) > roll_limit:
            status, outcome = f"capsize at t = {t1:.3f} s (|roll| > {roll_limit} rad)", "capsize"
            break
        lost = [wc.name for wc in veh.contacts if sig[f"{wc.name}_normal_load"] <= 0.0]
        if lost:
            status = f"contact loss ({', '.join(lost)} wheel) at t = {t1:.3f} s"
            outcome = "contact_loss"
            break
        if watch and k % per_window == 0:
            found = watch.check(
                per_window,
                np.array(rec["v"])[:, steer_i],
                np.asarray(signals["roll_reference"]) - np.array(rec["q"])[:, idx["roll"]],
                np.asarray(signals["roll_reference_rate"]) == 0.0,
            )
            if found:
                status, outcome = f"diverged at t = {t1:.3f} s: {found}", "diverged"
                break
    bar.close()
    completed = outcome == "completed"
    status = "completed" if completed else status
    m = len(rec["q"])
    return SimulationResult(
        t=times[:m],
        q=np.array(rec["q"]),
        v=np.array(rec["v"]),
        q_names=veh.q_names,
        tau=np.array(rec["tau"]),
        energy=np.array(rec["energy"]),
        constraint_residual=np.array(rec["residual"]),
        signals={k: np.array(v) for k, v in signals.items()},
        urdf=veh.urdf, road=veh.road.to_yaml() if veh.road else "",
        completed=completed,
        status=status,
        outcome=outcome,
        end_time=float(times[m - 1]),
    )
