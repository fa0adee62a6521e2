"""The longitudinal controller: a speed PI with acceleration feedforward and a drive/brake
split, producing joint torques on the wheel spin joints (SI: N m, m/s, m/s^2).

With rolling contacts (no longitudinal slip), a torque on a wheel's spin joint acts between
the wheel and the body that carries it (rear frame or swing arm, fork), and the contact's
tangential reaction is the longitudinal tyre force. The controller computes one demand, a
rear-wheel-equivalent torque ``T`` [N m] (the longitudinal force ``T / r_R``)::

    T = m_eff r_R dV_ref/dt + kp (V_ref - V) + ki int(V_ref - V) dt

with ``m_eff`` the machine's effective mass in straight running (kinetic energy
``m_eff V^2 / 2``: all bodies plus the wheels' spin inertia, from the model), and splits it:

* ``T >= 0``: drive torque ``min(T, drive_torque_max)`` on the rear wheel;
* ``T < 0``: a braking demand ``B = min(-T, brake_torque_max)``, a share ``front_share``
  of the braking force on the front wheel: front brake torque ``-front_share B r_F / r_R``,
  rear brake torque ``-(1 - front_share) B`` (both oppose forward spin).

The same function works on floats (the Python loop of :mod:`motorider_pin.simulation.reference`)
and on
CasADi expressions (the compiled loop of :mod:`motorider_pin.simulation.closed_loop`).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

__all__ = ["LongitudinalTorques", "SpeedController", "effective_mass"]


def _clip(x, lo: float, hi: float):
    if isinstance(x, ca.SX | ca.MX):
        return ca.fmin(ca.fmax(x, lo), hi)
    return min(max(x, lo), hi)


@dataclass(frozen=True)
class LongitudinalTorques:
    """One evaluation of :class:`SpeedController` [N m]: the demand ``T`` (rear-wheel
    equivalent), the drive torque on the rear wheel and the brake torques on the front
    and rear wheels (negative: they oppose forward spin)."""

    demand: object
    drive: object
    front_brake: object
    rear_brake: object

    @property
    def rear(self):
        """Total torque on the rear wheel's spin joint [N m]."""
        return self.drive + self.rear_brake


@dataclass(frozen=True)
class SpeedController:
    """Speed PI with acceleration feedforward and a drive/brake split (module docstring).

    Attributes
    ----------
    kp : float
        Proportional gain [N m per m/s] (``ControlGains.speed_kp``).
    ki : float
        Integral gain [N m per m] (``ControlGains.speed_ki``).
    front_share : float
        Front share of the braking force [-], in [0, 1] (``speed_brake_front_share``).
    drive_torque_max : float
        Largest drive torque on the rear wheel [N m], >= 0 (``speed_drive_torque_max``).
    brake_torque_max : float
        Largest braking demand ``B`` [N m], rear-wheel equivalent (braking force times
        ``r_R``), >= 0 (``speed_brake_torque_max``); the values are checked by
        ``ControlGains``.
    effective_mass : float
        ``m_eff`` [kg] of the feedforward (:func:`effective_mass`).
    rear_radius, front_radius : float
        Wheel radii [m].
    """

    kp: float
    ki: float
    front_share: float
    drive_torque_max: float
    brake_torque_max: float
    effective_mass: float
    rear_radius: float
    front_radius: float

    @classmethod
    def of(cls, rd, gains) -> SpeedController:
        """The controller of the reduced dynamics ``rd`` with ``gains``
        (:class:`~motorider_pin.control.gains.ControlGains`)."""
        vp = rd.vehicle.vp
        return cls(gains.speed_kp, gains.speed_ki, gains.speed_brake_front_share,
                   gains.speed_drive_torque_max, gains.speed_brake_torque_max, effective_mass(rd),
                   vp.rear_wheel.radius, vp.front_wheel.radius)

    def torques(self, error, integral, accel_ref) -> LongitudinalTorques:
        """Torques at speed error ``V_ref - V`` [m/s], its integral [m] and the reference
        acceleration ``dV_ref/dt`` [m/s^2]."""
        T = (self.effective_mass * self.rear_radius * accel_ref + self.kp * error
             + self.ki * integral)
        B = _clip(-T, 0.0, self.brake_torque_max)
        return LongitudinalTorques(
            demand=T,
            drive=_clip(T, 0.0, self.drive_torque_max),
            front_brake=-self.front_share * B * self.front_radius / self.rear_radius,
            rear_brake=-(1.0 - self.front_share) * B,
        )

    def speed_loop(self, vehicle, speed, reference, v, integral, controlled: bool = True):
        """The speed loop of a run: the forward speed (the rear wheel's spin rate over
        ``vehicle.forward_speed_scale``, from all speeds ``v``) follows the set speed
        ``speed`` [m/s] plus the manoeuvre's reference ``(dV_ref [m/s], dV_ref/dt
        [m/s^2])``; ``integral`` [m] is the error's integral.

        Returns ``(tau, error, signals)``: the joint torques, shape (nv,) [N m] (drive and
        rear brake on the forward-speed joint, front brake on ``front_wheel``; zero unless
        ``controlled``), the speed error [m/s] (the integral's rate) and the recorded
        signals (``speed_reference`` [m/s], ``drive_torque``, ``front_brake_torque``,
        ``rear_brake_torque`` [N m]; none unless ``controlled``). Floats and NumPy, or
        CasADi expressions (then ``tau`` is an SX column)."""
        wheel, front = vehicle.index(vehicle.forward_speed_joint), vehicle.index("front_wheel")
        dv_ref, a_ref = reference
        error = speed + dv_ref - v[wheel] / vehicle.forward_speed_scale
        tau = ca.SX.zeros(vehicle.nv) if isinstance(error, ca.SX) else np.zeros(vehicle.nv)
        if not controlled:
            return tau, error, {}
        lt = self.torques(error, integral, a_ref)
        tau[wheel] += lt.rear
        tau[front] += lt.front_brake
        return tau, error, {"speed_reference": speed + dv_ref, "drive_torque": lt.drive,
                            "front_brake_torque": lt.front_brake,
                            "rear_brake_torque": lt.rear_brake}

    def initial_integral(self, torque: float) -> float:
        """The integral state [m] whose demand is ``torque`` [N m] at zero error and zero
        reference acceleration (0 without integral action)."""
        return torque / self.ki if self.ki else 0.0


def effective_mass(rd) -> float:
    """The effective mass of straight running [kg]: ``2 T / V^2`` with ``T`` the kinetic
    energy at speed ``V`` on the straight-running equilibrium (every body's translation and
    the wheels' spin; ``v^T M(q) v / V^2`` with ``v = S(q) u``)."""
    q, u = rd.configuration(rd.equilibrium(1.0), 1.0)
    v = np.asarray(rd.velocity(q, u)).ravel()
    M = np.asarray(rd.f_mass(q))
    return float(v @ M @ v)
