"""The force pair between the rider's pelvis and the seat (the seed paper's disturbance).

The seed paper disturbs the straight run at 60 m/s "by moving the driver's pelvis" through
its Table 1 pelvis-main frame planar joint. Here that is an action-reaction pair: a force
``f`` [N] along the seat's lateral axis (the rear frame's +y, to the left) on the rider's
body at the **pelvis centre of mass** (the de Leva lower-trunk segment's, in the design
posture, a point fixed on that body), and ``-f`` on the rear frame (the seat) at the same
point. Its generalised force is ``Q = (J_rider(P) - J_seat(P))^T e_y f`` with the two
bodies' point Jacobians at the current configuration: no external force, no torque about
the rear contact, zero net wrench on the system (what moves is the rider relative to the
machine). What it does depends on how the rider is joined to the frame:

* **biomechanical**: the pelvis slides on the planar joint; ``Q = f`` on ``pelvis_y``;
* **upper body**: the lower body is welded to the frame and only the upper body moves (the
  lean hinge at the waist, above the pelvis), so the pair acts on the upper body at the
  pelvis centre of mass, below the hinge: a lean torque of ``f`` times the height of the
  waist above that point (0.086 m for the seed rider), reacting on the frame;
* **rigid**: rider and frame are one rigid body; the two Jacobians are equal and the pair
  does nothing (``Q = 0``). A welded rider cannot move their pelvis; the paper's
  disturbance has no rigid-rider analogue that is not an external force, so none is made.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin

from motorider_pin.dynamics.reduced import ReducedDynamics

__all__ = ["PELVIS_BODIES", "SEAT_BODY", "seat_pair_map", "seat_pair_point"]

#: Rider-side body of the pair, in order of preference: the pelvis (biomechanical), the
#: upper body (upper-body rider: the lower body is part of the rear frame), the rear frame
#: itself (rigid rider, lumped into it).
PELVIS_BODIES = ("pelvis", "upper_body", "rear_frame")

#: The seat side: the rear (main) frame.
SEAT_BODY = "rear_frame"


def _joint_of(model: pin.Model, body: str) -> int:
    fid = model.getFrameId(body, pin.FrameType.BODY)
    if fid >= len(model.frames):
        raise ValueError(f"no body '{body}' in the model")
    return model.frames[fid].parentJoint


def seat_pair_point(rd: ReducedDynamics) -> tuple[str, np.ndarray]:
    """The rider-side body of the pair and the pelvis centre of mass [m] in the design
    posture (world frame = rear-frame frame at the design configuration).

    Raises
    ------
    ValueError
        If the model has no rider.
    """
    veh = rd.vehicle
    rider = veh.vp.rider
    if rider is None:
        raise ValueError(f"model '{veh.name}' has no rider: the pelvis disturbance is a force "
                         "between the rider's pelvis and the seat")
    names = {f.name for f in veh.model.frames if f.type == pin.FrameType.BODY}
    body = next(b for b in PELVIS_BODIES if b in names)
    return body, np.asarray(rider.segments["lower_body"].com, dtype=float)


def seat_pair_map(rd: ReducedDynamics) -> ca.Function:
    """``q -> Q`` (nv): the generalised force [N, N m] of a unit pair (1 N on the rider's
    pelvis along the seat's lateral axis, -1 N on the seat, at the pelvis centre of mass).

    A CasADi function of the coordinates (call it with numbers or SX); multiply by the
    force [N]. Built from the twin's kinematics: the point of each body at the pelvis
    centre of mass and the seat's lateral axis, ``Q = d((v_rider(P) - v_seat(P)) . e_y)/dv``.
    """
    veh, twin = rd.vehicle, rd.twin
    body, point = seat_pair_point(rd)
    model = veh.model
    ja, jb = _joint_of(model, body), _joint_of(model, SEAT_BODY)
    data = model.createData()
    pin.forwardKinematics(model, data, veh.q0)
    local = np.asarray(data.oMi[ja].actInv(point))  # the point, fixed on the rider's body
    q, v = ca.SX.sym("q", veh.nv), ca.SX.sym("v", veh.nv)
    placements, velocities = twin.joint_placements(q), twin.joint_velocities(q, v)
    (Ra, pa), (Rb, pb) = placements[ja], placements[jb]
    P = pa + Ra @ ca.DM(local)

    def point_velocity(R, p, jid):
        lin, ang = velocities[jid]
        return R @ lin + ca.cross(R @ ang, P - p)

    slip = ca.dot(point_velocity(Ra, pa, ja) - point_velocity(Rb, pb, jb), Rb[:, 1])
    # The pair's power f (v_a - v_b) . e_y is linear in v: its gradient is the force.
    Q = ca.substitute(ca.jacobian(slip, v).T, v, ca.DM.zeros(veh.nv))
    return ca.Function("seat_pair_map", [q], [ca.densify(Q)], ["q"], ["Q"])
