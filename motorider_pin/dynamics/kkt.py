"""Numeric constrained dynamics with Pinocchio: contact kinematics, constraint rows, KKT solve.

Constraints are rows ``A(q) v = 0`` (three per wheel: the material point at the contact has
zero velocity) with drift ``d(q, v) = dA/dt v``, so that accelerations satisfy
``A a + d = 0``. The holonomic constraints themselves (contact heights, closure gaps) are
:attr:`motorider_pin.dynamics.reduced.ReducedDynamics.f_holonomic`.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from motorider_pin.model.contact import (
    WheelContact,
    contact_offset,
    contact_offset_rate,
    deflected,
    radial_direction,
)
from motorider_pin.model.vehicle import Vehicle

__all__ = [
    "ConstrainedAcceleration",
    "constrained_forward_dynamics",
    "constraint_rows",
    "mechanical_energy",
]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _deflected(vehicle: Vehicle, wc: WheelContact, q: np.ndarray) -> WheelContact:
    """The wheel's contact, deflected by its radial tyre spring's travel (if it has one)."""
    return wc if wc.tread is None else deflected(wc, q[vehicle.index(wc.tread)])


def constraint_rows(
    vehicle: Vehicle, q: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Velocity-constraint matrix and drift at ``(q, v)``.

    Returns
    -------
    A : numpy.ndarray, shape (3 n_contacts, nv)
        Rows mapping v to the world velocity of each wheel's material point at its contact
        [m/s per unit speed].
    drift : numpy.ndarray, shape (3 n_contacts,)
        ``(dA/dt) v`` [m/s^2]: the constraint acceleration at zero joint acceleration.

    Notes
    -----
    With ``r`` the offset centre → contact point and ``omega`` the wheel angular velocity,
    ``A v = v_c + omega x r``. Differentiating at zero joint acceleration gives the classical
    acceleration of the material point plus ``omega x (dr/dt - omega x r)``, the term from
    the contact point moving over the wheel; together ``a_c + alpha x r + omega x dr/dt``.

    On a road (:mod:`motorider_pin.model.road`) this is the road plane (slope and bank are the
    model's gravity); a profile's surface contact is the reduced dynamics' only.

    Raises
    ------
    ValueError
        If the vehicle's road has a profile.
    """
    if vehicle.road is not None and vehicle.road.has_surface:
        raise ValueError(
            "the Pinocchio reference rolls on the road plane only; a road profile's contact"
            " is in ReducedDynamics (contact.surface_contact)"
        )
    model = vehicle.model
    data = model.createData()
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    rows, drift = [], []
    for wc in vehicle.contacts:
        jid = vehicle.joint_id(wc.joint)
        M = data.oMi[jid]
        R = M.rotation
        r = np.array(contact_offset(R, wc))
        J = pin.getJointJacobian(model, data, jid, _LWA)
        row = J[:3] - pin.skew(r) @ J[3:]
        vel = data.v[jid]
        acc = data.a[jid]
        omega = R @ vel.angular
        a_c = R @ (acc.linear + np.cross(vel.angular, vel.linear))
        alpha = R @ acc.angular
        r_dot = np.array(contact_offset_rate(R, omega, wc))
        extra = np.zeros(3)
        if wc.tread is not None:
            # Radial tyre spring (contact.WheelContact.tread): the normal row is the rate of
            # the deflected contact's height, -delta (omega x d)_z - (d delta/dt) d_z more.
            it = vehicle.index(wc.tread)
            delta, rate = q[it], v[it]
            d = np.array(radial_direction(R))
            d_dot = np.array(contact_offset_rate(R, omega, WheelContact("", "", 1.0, 0.0)))
            row[2] += delta * (pin.skew(d) @ J[3:])[2]
            row[2, it] -= d[2]
            extra[2] = -rate * (np.cross(omega, d)[2] + d_dot[2]) - delta * (
                np.cross(alpha, d)[2] + np.cross(omega, d_dot)[2]
            )
        rows.append(row)
        drift.append(a_c + np.cross(alpha, r) + np.cross(omega, r_dot) + extra)
    for cl in vehicle.closures:
        r, d = _closure_rows(vehicle, data, cl)
        rows.append(r)
        drift.append(d)
    return np.vstack(rows), np.concatenate(drift)


def _point_kinematics(model: pin.Model, data: pin.Data, jid: int, local: np.ndarray):
    """World position, Jacobian rows and zero-acceleration classical acceleration of a body
    point, plus the body's angular velocity, Jacobian and acceleration (world axes)."""
    M = data.oMi[jid]
    R = M.rotation
    r = R @ local
    J = pin.getJointJacobian(model, data, jid, _LWA)
    vel, acc = data.v[jid], data.a[jid]
    omega = R @ vel.angular
    alpha = R @ acc.angular
    a_o = R @ (acc.linear + np.cross(vel.angular, vel.linear))
    a_p = a_o + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
    return J[:3] - pin.skew(r) @ J[3:], a_p, omega, J[3:], alpha, R


def _closure_rows(vehicle: Vehicle, data: pin.Data, cl) -> tuple[np.ndarray, np.ndarray]:
    """Velocity rows and drift of a loop closure (data holds kinematics at v, a = 0).

    Notes
    -----
    Point rows: the two material points' velocities are equal; their drift is the difference
    of their classical accelerations. Revolute rows: ``g_k = a . e_k`` (``a`` the forearm's
    grip axis, ``e_k`` the handlebar's perpendiculars) has rate ``(a x e_k) . (w_a - w_b)``;
    its drift adds ``((w_a x a) x e_k + a x (w_b x e_k)) . (w_a - w_b)`` to
    ``(a x e_k) . (alpha_a - alpha_b)``.
    """
    model = vehicle.model
    Ja, acc_a, wa, Jwa, al_a, Ra = _point_kinematics(
        model, data, vehicle.joint_id(cl.joint_a), cl.point_a
    )
    Jb, acc_b, wb, Jwb, al_b, Rb = _point_kinematics(
        model, data, vehicle.joint_id(cl.joint_b), cl.point_b
    )
    rows, drift = [Ja - Jb], [acc_a - acc_b]
    if cl.kind == "revolute":
        a = Ra @ cl.axis_a
        for k in range(2):
            e = Rb @ cl.perp_b[k]
            c = np.cross(a, e)
            rows.append((c @ (Jwa - Jwb))[None, :])
            dc = np.cross(np.cross(wa, a), e) + np.cross(a, np.cross(wb, e))
            drift.append(np.array([dc @ (wa - wb) + c @ (al_a - al_b)]))
    return np.vstack(rows), np.concatenate(drift)


@dataclass(frozen=True)
class ConstrainedAcceleration:
    """Result of :func:`constrained_forward_dynamics`.

    Attributes
    ----------
    a : numpy.ndarray, shape (nv,)
        Joint accelerations [m/s^2, rad/s^2].
    contact_forces : numpy.ndarray, shape (n_contacts, 3)
        Ground force on each wheel at its contact point, world axes [N].
    closure_forces : numpy.ndarray, shape (n_closure_rows,)
        Multipliers of the loop closures (force on body a [N]; moments [N m]).
    """

    a: np.ndarray
    contact_forces: np.ndarray
    closure_forces: np.ndarray


def constrained_forward_dynamics(
    vehicle: Vehicle, q: np.ndarray, v: np.ndarray, tau: np.ndarray, baumgarte: float = 0.0
) -> ConstrainedAcceleration:
    """Accelerations and contact forces for joint torques ``tau`` under rolling contact.

    Solves ``[[M, A^T], [A, 0]] [a; -f] = [tau + tau_p - h; -drift - 2 k A v]`` with
    Pinocchio's CRBA and RNEA (``tau_p``: the vehicle's passive spring-dampers;
    ``k = baumgarte`` [1/s], 0 for the exact dynamics).

    Parameters
    ----------
    q, v, tau : numpy.ndarray, shape (nv,)
        Coordinates [m, rad], speeds [m/s, rad/s], joint forces [N, N m].
    """
    model = vehicle.model
    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.nonLinearEffects(model, data, q, v) - vehicle.passive_forces(q, v)
    A, drift = constraint_rows(vehicle, q, v)
    nc = A.shape[0]
    K = np.block([[M, A.T], [A, np.zeros((nc, nc))]])
    rhs = np.concatenate([tau - h, -drift - 2.0 * baumgarte * (A @ v)])
    sol = np.linalg.solve(K, rhs)
    lam = -sol[model.nv :]
    nc = 3 * len(vehicle.contacts)
    return ConstrainedAcceleration(sol[: model.nv], lam[:nc].reshape(-1, 3), lam[nc:])


def mechanical_energy(vehicle: Vehicle, q, v, dynamics=None):
    """Kinetic + gravitational + spring potential energy [J].

    The springs' potential is ``(q - q0)^T K (q - q0) / 2 - preload^T (q - q0)``, so that
    ``dE/dt = v^T (tau - C v)`` for applied joint forces ``tau``. NumPy ``q, v``
    [m, rad; m/s, rad/s] give a float (Pinocchio's kinetic and potential energy); CasADi
    ones an expression, the same sums on ``dynamics`` (a
    :class:`~motorider_pin.dynamics.reduced.ReducedDynamics` of ``vehicle``): ``v^T M(q) v
    / 2`` and ``-sum m g . c`` over the bodies' centres of mass from its CasADi twin.
    """
    dq = q - vehicle.q0
    springs = 0.5 * dq.T @ vehicle.passive_stiffness @ dq - dq.T @ vehicle.passive_preload
    if isinstance(q, ca.SX | ca.MX):
        return _kinetic_and_potential(dynamics, q, v) + springs
    model = vehicle.model
    data = model.createData()
    return float(
        pin.computeKineticEnergy(model, data, q, v)
        + pin.computePotentialEnergy(model, data, q)
        + springs
    )


def _kinetic_and_potential(rd, q, v):
    """``v^T M(q) v / 2 - sum m g . c`` (CasADi), from ``rd``'s mass matrix and twin."""
    model = rd.vehicle.model
    kinetic = 0.5 * ca.dot(v, ca.mtimes(rd.f_mass(q), v))
    g = np.asarray(model.gravity.linear)
    potential = 0.0
    for jid, (R, p) in enumerate(rd.twin.joint_placements(q)):
        if jid == 0 or model.inertias[jid].mass == 0.0:
            continue
        inertia = model.inertias[jid]
        com = p + ca.mtimes(R, ca.DM(np.asarray(inertia.lever)))
        potential -= inertia.mass * ca.dot(ca.DM(g), com)
    return kinetic + potential
