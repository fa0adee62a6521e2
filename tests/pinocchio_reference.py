"""Holonomic constraints and contact points evaluated with Pinocchio, independently of the
CasADi reduction (test helper: the tests check the descriptions and the reduced dynamics
against them)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from motorider_pin.model.contact import WheelContact, contact_height, contact_offset, deflected
from motorider_pin.model.vehicle import Vehicle


def _deflected(vehicle: Vehicle, wc: WheelContact, q: np.ndarray) -> WheelContact:
    """The wheel's contact, deflected by its radial tyre spring's travel (if it has one)."""
    return wc if wc.tread is None else deflected(wc, q[vehicle.index(wc.tread)])


def holonomic_residual(vehicle: Vehicle, q: np.ndarray) -> np.ndarray:
    """Holonomic constraint residuals: contact-point heights [m], then each loop closure's
    point gap [m] (and, for a revolute closure, two axis products [-])."""
    model = vehicle.model
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    out = []
    for wc in vehicle.contacts:
        M = data.oMi[vehicle.joint_id(wc.joint)]
        wc = _deflected(vehicle, wc, q)
        out.append(contact_height(M.rotation, M.translation[2], wc))
    for cl in vehicle.closures:
        Ma, Mb = data.oMi[vehicle.joint_id(cl.joint_a)], data.oMi[vehicle.joint_id(cl.joint_b)]
        out += list(Ma.act(cl.point_a) - Mb.act(cl.point_b))
        if cl.kind == "revolute":
            axis = Ma.rotation @ cl.axis_a
            out += [axis @ (Mb.rotation @ cl.perp_b[k]) for k in range(2)]
    return np.array(out)


def contact_points(vehicle: Vehicle, q: np.ndarray) -> np.ndarray:
    """Contact points in the world [m], shape (n_contacts, 3)."""
    model = vehicle.model
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    pts = []
    for wc in vehicle.contacts:
        M = data.oMi[vehicle.joint_id(wc.joint)]
        wc = _deflected(vehicle, wc, q)
        pts.append(M.translation + np.array(contact_offset(M.rotation, wc)))
    return np.array(pts)
