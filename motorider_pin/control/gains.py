"""The rider's controller gains: :class:`ControlGains` (PID gains of the loops of
:mod:`motorider_pin.control.loops`, the speed controller's, set-point weights, a schedule in
speed, the gains file) and where the shipped gains file of a model and rider lives:
``motorider_pin/data/gains/<model>-<rider>-<tyre>.yaml``, made with ``motorider tune`` and
read with :meth:`ControlGains.from_file`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from motorider_pin.control.loops import LOOPS, active_loops

__all__ = ["ControlGains", "default_gains_path", "shipped_gains_dir"]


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


def shipped_gains_dir() -> Path:
    """The folder of the shipped gains files."""
    return Path(str(resources.files("motorider_pin") / "data" / "gains"))


def default_gains_path(vehicle) -> Path:
    """The shipped gains file for a vehicle's model, rider fidelity and tyre model (it may
    not exist: check ``is_file()``)."""
    return shipped_gains_dir() / f"{vehicle.name}-{vehicle.fidelity}-{vehicle.tyre}.yaml"
