"""Quasi-steady braking and acceleration: straight running at speed ``V`` with a constant
deceleration ``a`` held, and its linearisation (Limebeer, Sharp & Evangelou 2001, "The
stability of motorcycles under acceleration and braking", Proc. IMechE C 215, 1095-1109).

In the frame that travels with the machine and decelerates at ``a`` along its heading,
every body's COM has the frame's acceleration ``-a e_x`` plus the relative motion; the
d'Alembert force of the frame's acceleration is ``+m_i a e_x`` at each COM, a uniform body
force like gravity. So the decelerating machine is exactly the machine in the *tilted
effective gravity* ``g_eff = (a, 0, -g)`` [m/s^2] (model frame, REP-103): that is how it is
built here (:func:`decelerating`), with the same single reduction (:class:`ReducedDynamics`),
equilibrium and eigen-sweep as level running. The forward speed is held at ``V`` (the
quasi-steady assumption: the speed changes slowly against the modes' time scales), the
heading is cyclic so the tilted field follows it. The braking force is split by the brake
balance: a constant front brake torque ``-front_share m a r_F`` on the front wheel joint
(a constant generalised force, entered as part of the vehicle's constant passive force
``passive_preload``); the rear-wheel torque that holds the speed, which the linear model
solves for, takes the rest (and the drag). Accelerating (``a < 0``): the rear wheel drives.

What it leaves out: the wheels' spin deceleration ``a / r`` (frozen with the speed), whose
d'Alembert couples ``I_spin a / r`` add ``a sum(I_k / r_k) / w`` to the front load of a
real braking run (1.4 % of the transfer for seed-motorcycle: the simulation's check in
tests/test_braking.py has it); the tyres' longitudinal slip (rigid rolling).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pinocchio as pin

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import Vehicle

__all__ = ["decelerating", "quasi_steady"]


def decelerating(vehicle: Vehicle, decel: float, front_share: float) -> Vehicle:
    """The vehicle in the effective gravity of deceleration ``decel`` [m/s^2] (negative:
    accelerating), with the front brake's constant torque for brake balance
    ``front_share`` [-] (module docstring).

    Raises
    ------
    ValueError
        On a non-finite deceleration or a front share outside [0, 1].
    """
    decel, front_share = float(decel), float(front_share)
    if not math.isfinite(decel):
        raise ValueError(f"deceleration {decel}: must be finite [m/s^2]")
    if not (math.isfinite(front_share) and 0.0 <= front_share <= 1.0):
        raise ValueError(f"front share {front_share}: must lie in [0, 1]")
    model = pin.Model(vehicle.model)
    g = np.array(model.gravity.linear)
    # Added to the model's gravity, which is a road's slope and bank when it has one.
    model.gravity = pin.Motion(g + np.array([decel, 0.0, 0.0]), np.zeros(3))
    preload = np.array(vehicle.passive_preload, dtype=float)
    if decel > 0:
        preload[vehicle.index("front_wheel")] -= (
            front_share * vehicle.total_mass() * decel * vehicle.vp.front_wheel.radius)
    return replace(vehicle, model=model, passive_preload=preload)


def quasi_steady(vehicle: Vehicle, decel: float, front_share: float) -> ReducedDynamics:
    """Reduced dynamics of quasi-steady running at deceleration ``decel`` [m/s^2]
    (:func:`decelerating`), with the tyre normal loads of that state (the load transfer:
    the contact reactions on the equilibrium with the speed-holding rear torque), so that
    :func:`~motorider_pin.stability.eigen_sweep.eigen_sweep` and ``linearise`` give its modes.
    ``normal_loads`` holds those loads [N] (rear, front)."""
    rd = ReducedDynamics(decelerating(vehicle, decel, front_share))
    veh = rd.vehicle
    # At 1 m/s, as the static loads: the deceleration's transfer, aerodynamic loads left out.
    speed = 1.0
    x = rd.equilibrium(speed)
    nl, nt = len(rd.lin_q), rd.n_forces
    drive = rd.linear_function(x=x, V=speed, f=np.zeros(len(rd.input_idx)), fq=np.zeros(nl),
                               Fz=rd.tyre_loads())["drive"]
    q, u = rd.configuration(x, speed)
    tau = np.zeros(veh.nv)
    tau[veh.index(veh.forward_speed_joint)] = float(drive)  # the rear torque that holds V
    lam = np.asarray(rd.reactions(*([q, u, tau, np.zeros(nt)] if nt else [q, u, tau]))).ravel()
    loads = lam[rd.normal_rows].copy()
    rd.cache.normal_loads = loads
    rd.cache.at_equilibrium.clear()  # linearisations made with the static loads
    return rd
