"""The rider's control loops, the seed paper's Eq. (9)-(12): one table, read by the
simulation (:mod:`motorider_pin.simulation.reference`) and the gain search (:mod:`.tune`).

Each loop is a PID (derivative on the measurement) acting on one rider coordinate, the first
of its candidates the model has:

===========  ========  ===============================  ==========  =======================
loop         equation  coordinate                       error       muscle group
===========  ========  ===============================  ==========  =======================
``steer``    Eq. 11    ``steer``                        roll        ``steer``; with hands on
                                                                    the grips the arms'
                                                                    (:mod:`.arms`)
``lean``     Eq. 12    ``rider_lean`` / ``waist_lean``  roll        ``rider_lean``
``lateral``  Eq. 10    ``lower_body_roll``              rider roll  ``rider_lateral``
``leg``      Eq. 9     ``pelvis_y``                     pelvis      ``leg`` (hip muscles)
===========  ========  ===============================  ==========  =======================

The leg force [N] on the pelvis' slide is produced by the hip muscles of the ``leg`` group
(:func:`~motorider_pin.rider.groups.leg_group`): the knees are taken as held on the
motorcycle (feet on the pegs, knees against the tank; assumed, not modelled as closures),
so the slide turns the femurs about the hips and the muscles' forces act on ``pelvis_y``
with moment arms in m/m, reacting on the seat.

Errors (``e = set point - measurement``, this package's signs: roll positive right):
``roll`` is ``phi_ref - phi``; ``rider roll`` is ``phi_ref - (phi + lower_body_roll)``;
``pelvis`` is ``0 - pelvis_y`` [m]. Loops on the same error share one integral (two
integrators of one signal would leave their difference uncontrollable).

The paper's equations (seed, section 4.1), as printed, with ``e`` the error and ``I`` its
time integral::

    (9)  F       =  K_p2 [C_2 (phi_d - y_d)] + K_I2 int(phi_d - y_d) dt + K_D2 dy_d/dt
    (10) T_y     =  K_p3 [C_3 (phi_d - phi_rider)] + K_I3 int(...) dt + K_D3 d(...)/dt
    (11) T_delta = -K_strp (phi_ref - phi) - K_strI int(phi_ref - phi) + K_strD dphi/dt
    (12) T_phi   = -K_Ltrp (phi_ref - phi) - K_LtrI int(phi_ref - phi) + K_LtrD dphi/dt

The loops here are :class:`~motorider_pin.control.pid.PID` laws ``kp e + ki I - kd dy/dt``
(derivative on the measurement), with these resolutions of the paper's notation (the tests
check each against the printed equation, ``tests/paper_controllers.py``):

* **C2, C3 multiply the error** inside the proportional term only. Only the product is
  identifiable: the PID's ``kp = K_p C``. The integral and derivative terms carry no ``C``.
* **(9) mixes a roll angle and a displacement** (``phi_d - y_d``): read as set-point minus
  measurement of the one controlled quantity, the rider's lateral displacement ``y`` [m];
  the force is in N, so ``K_p2 C_2`` is in N/m, ``K_I2`` in N/(m s), ``K_D2`` in N s/m.
* **(9)'s derivative term is on the measurement with a + sign**: for a constant set-point
  ``de/dt = -dy/dt``, so ``+K_D2 dy/dt = -K_D2 de/dt`` opposes the P and I terms -- with
  positive gains it feeds velocity back positively (anti-damping; see the tests). Eq. (10),
  the same kind of law, differentiates the error. Resolved as a damping term on the
  measured rate, ``-K_D2 dy/dt`` (``= +K_D2 de/dt`` for a constant set-point, no
  derivative kick on set-point steps); Eq. (10) likewise.
* **(11), (12): the D term acts on dphi/dt, not on the error rate.** With
  ``e = phi_ref - phi`` the printed law is ``-(K_p e + K_I I) + K_D dphi/dt``, i.e. a PID on
  ``phi - phi_ref`` with derivative on the measurement: equal to
  ``-(K_p e + K_I I + K_D de/dt)`` when ``phi_ref`` is constant and free of derivative kick
  when it moves. It is kept exactly (the PID's gains are ``-K``).
* **(11)'s sign assumes steer positive to the right** (benchmark axes, roll positive right):
  a roll to the right gives a positive torque, steering into the fall. This project's model
  steers positive to the *left* (README, "Sign conventions"): the steer loop's gains are
  the printed ones negated. Gains are found by :mod:`.tune` in this package's signs.
* **Set-point weight** (an extension, not in the paper): the proportional term of each loop
  on the roll reference is ``kp (b r - y)`` with ``b = <loop>_setpoint_weight`` [-]
  (default 1, the printed law). The feedback path, and so the closed loop's eigenvalues,
  do not depend on ``b``; it shapes only the answer to the reference. Measured on the seed
  motorcycle with linear tyres (the rigid rider's shipped feedback gains at 20 m/s, a roll
  step in the exact linearisation, slow activation lag): overshoot 42 % with ``b = 1``,
  16 % with 0.5. :func:`~motorider_pin.studies.tune.setpoint_weights` chooses
  ``b`` after the feedback gains: on the same step cost, then on the simulated corner.
* SI units throughout: angles in rad, rates in rad/s, torques in N m, forces in N; e.g.
  ``K_strp`` in N m/rad, ``K_strI`` in N m/(rad s), ``K_strD`` in N m s/rad.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from motorider_pin.control.pid import pid_law

__all__ = ["LOOPS", "Loop", "active_loops"]


@dataclass(frozen=True)
class Loop:
    """One of the rider's PID loops.

    Attributes
    ----------
    name : str
        ``steer``, ``lean``, ``lateral`` or ``leg``; its gains are ``<name>_kp|ki|kd``.
    equation : str
        The seed paper's equation.
    coordinates : tuple of str
        Candidate coordinates, in preference order; the loop acts on the first present.
    signal : str
        Its error signal (``roll``, ``rider_roll``, ``pelvis``).
    muscle_group : str or None
        Name of the :mod:`motorider_pin.rider.groups` group that produces its torque.
    bounds : tuple of 3 (float, float)
        Gain-search bounds of ``kp, ki, kd`` [SI: N m/rad ... or N/m ...].
    """

    name: str
    equation: str
    coordinates: tuple[str, ...]
    signal: str
    muscle_group: str | None
    bounds: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]

    @property
    def gain_names(self) -> tuple[str, str, str]:
        """``(<name>_kp, <name>_ki, <name>_kd)``."""
        return (f"{self.name}_kp", f"{self.name}_ki", f"{self.name}_kd")

    @property
    def setpoint_weight_name(self) -> str | None:
        """``<name>_setpoint_weight``, the loop's set-point weight ``b`` [-] (module
        docstring), for the loops on the roll reference; None for the leg loop, whose set
        point is 0."""
        return None if self.signal == "pelvis" else f"{self.name}_setpoint_weight"

    def setpoint_weight(self, gains) -> float:
        """The loop's ``b`` [-] in ``gains`` (a ``ControlGains``); 1 for the leg loop."""
        return getattr(gains, self.setpoint_weight_name) if self.setpoint_weight_name else 1.0

    def measure(self, reference, roll, roll_rate, coordinate, coordinate_rate):
        """What the loop measures: ``(set point, measurement, its rate)`` of its error signal
        (module docstring) from the roll reference [rad], the vehicle's roll [rad] and rate
        [rad/s] and the loop coordinate's value and rate [rad or m, per s]: ``roll`` and
        ``rider_roll`` follow the roll reference (the rider's roll is the vehicle's plus
        ``lower_body_roll``), ``pelvis`` holds ``pelvis_y`` at 0. Floats, NumPy arrays (the
        gain search passes unit rows of the linear state) or CasADi expressions."""
        if self.signal == "pelvis":
            return 0.0, coordinate, coordinate_rate
        if self.signal == "rider_roll":
            return reference, roll + coordinate, roll_rate + coordinate_rate
        return reference, roll, roll_rate

    def demand(self, gains, integral, setpoint, measurement, measurement_rate):
        """The loop's PID law (:func:`~motorider_pin.control.pid.pid_law`) with its gains
        and set-point weight from ``gains`` (a ``ControlGains``, or any object with the
        names, e.g. the compiled loop's symbols): ``(demand [N m or N], error)``."""
        kp, ki, kd = (getattr(gains, g) for g in self.gain_names)
        return pid_law(kp, ki, kd, integral, setpoint, measurement, measurement_rate,
                       self.setpoint_weight(gains))


#: The loops, in evaluation order.
LOOPS: dict[str, Loop] = {
    loop.name: loop
    for loop in (
        Loop("steer", "Eq. 11", ("steer",), "roll", "steer",
             ((-400.0, 400.0), (-400.0, 400.0), (-100.0, 100.0))),
        Loop("lean", "Eq. 12", ("rider_lean", "waist_lean"), "roll", "rider_lean",
             ((-2000.0, 2000.0), (-2000.0, 2000.0), (-500.0, 500.0))),
        Loop("lateral", "Eq. 10", ("lower_body_roll",), "rider_roll", "rider_lateral",
             ((-2000.0, 2000.0), (-2000.0, 2000.0), (-500.0, 500.0))),
        Loop("leg", "Eq. 9", ("pelvis_y",), "pelvis", "leg",
             ((-2e4, 2e4), (-2e4, 2e4), (-2e3, 2e3))),
    )
}


def active_loops(
    coordinates: Iterable[str], loops: Iterable[str] = tuple(LOOPS)
) -> list[tuple[Loop, str]]:
    """The loops among ``loops`` (in that order) a model with these ``coordinates`` has, with
    the coordinate each acts on (an unknown loop name raises ``KeyError``)."""
    have = set(coordinates)
    out = []
    for name in dict.fromkeys(loops):
        if name not in LOOPS:
            raise KeyError(f"unknown loop '{name}' (loops: {', '.join(LOOPS)})")
        loop = LOOPS[name]
        coord = next((c for c in loop.coordinates if c in have), None)
        if coord is not None:
            out.append((loop, coord))
    return out
