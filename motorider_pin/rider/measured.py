"""A rider given by its measured bodies: an upper body on a lean hinge, nothing added.

Some data sets measure the rider's bodies directly instead of building them from
anthropometric tables: Moore (2012) measured (Yeadon model from body measurements) a rider
whose legs are rigid with the bicycle's rear frame, and whose upper body (torso, arms,
head) leans relative to it about a hinge. Such a rider is given by the ``rider.bodies``
group of a parameter set (see :mod:`motorider_pin.params.schema`): the rear frame *as measured*
already holds the legs, and the upper body is one rigid body on a revolute hinge. No de
Leva (1996) segment is added anywhere.

Two fidelities, of the same two bodies:

``rigid``
    The upper body lumped into the rear frame (their rigid union); the arms, if given a
    stiffness, a steer spring-damper between handlebar and rear frame.
``upper_body``
    The upper body on the lean hinge (``rider_lean``), spring-damper ``K_phi, C_phi``; the
    arms a spring-damper on the handlebar's rotation relative to the upper body about the
    steer axis, ``Delta = delta + sin(lam + pitch_axis) phi_r`` (for a horizontal hinge,
    the ``upper_body`` fidelity's ``delta + sin(lam) phi_r``).

This module takes plain data (a mapping of names to floats) and imports nothing of the
package outside :mod:`motorider_pin.rider`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motorider_pin.rider.anthropometry import RigidBody
from motorider_pin.rider.posture import (
    JointSpec,
    LinkSpec,
    PassiveElement,
    PostureError,
    RiderModel,
    Visual,
)

__all__ = ["MEASURED_FIDELITIES", "PREFIX", "lean_axis", "measured_rider", "upper_body"]

#: Name prefix of the measured-bodies group in a parameter set.
PREFIX = "rider.bodies."
#: Fidelities a measured rider can be built in (it has no segments for ``biomechanical``).
MEASURED_FIDELITIES = ("rigid", "upper_body")


def lean_axis(values: Mapping[str, float]) -> np.ndarray:
    """Unit lean-hinge axis in world axes (REP-103): x rotated about y by the axis pitch.

    ``(cos p, 0, -sin p)``: p = 0 is the horizontal forward axis; p > 0 tips its forward end
    down (a positive rotation about y, REP-103).
    """
    p = float(values[PREFIX + "lean_axis_pitch"])
    return np.array([np.cos(p), 0.0, -np.sin(p)])


def upper_body(values: Mapping[str, float]) -> RigidBody:
    """The measured upper body: mass, mass centre and inertia about it, world axes."""
    u = PREFIX + "upper_body."
    I = np.array(
        [
            [values[u + "ixx"], 0.0, values[u + "ixz"]],
            [0.0, values[u + "iyy"], 0.0],
            [values[u + "ixz"], 0.0, values[u + "izz"]],
        ],
        dtype=float,
    )
    com = np.array([values[u + "com_x"], 0.0, values[u + "com_z"]], dtype=float)
    return RigidBody(float(values[u + "mass"]), com, I)


def measured_rider(
    values: Mapping[str, float], fidelity: str, steer_axis_tilt: float
) -> RiderModel:
    """Build the measured rider in the chosen fidelity.

    Parameters
    ----------
    values : mapping
        Names ``rider.bodies.*`` (SI units, REP-103, origin at the rear contact point).
    fidelity : str
        One of :data:`MEASURED_FIDELITIES`.
    steer_axis_tilt : float
        lam [rad], for the arms' coupling in the ``upper_body`` fidelity.

    Raises
    ------
    PostureError
        On a fidelity this rider cannot be built in.
    """
    if fidelity not in MEASURED_FIDELITIES:
        raise PostureError(
            f"rider fidelity '{fidelity}' needs the anthropometric rider (rider.mass, ...); "
            f"a rider given by its bodies (rider.bodies) is {' or '.join(MEASURED_FIDELITIES)}"
        )
    body = upper_body(values)
    hinge = np.array([values[PREFIX + "lean_x"], 0.0, values[PREFIX + "lean_z"]], dtype=float)
    axis = lean_axis(values)
    # Display only: a trunk from the hinge axis (its point nearest the mass centre) through
    # the mass centre, as far again beyond it.
    foot = hinge + float((body.com - hinge) @ axis) * axis
    visuals = (Visual("cylinder", _t(foot), _t(2.0 * body.com - foot), 0.14),)
    K_a, C_a = values[PREFIX + "arm_stiffness"], values[PREFIX + "arm_damping"]
    segments = {"upper_body": body}
    if fidelity == "rigid":
        return RiderModel(
            fidelity,
            (),
            (body,),
            (PassiveElement("arms", {"steer": 1.0}, K_a, C_a, scaled=False),),
            (),
            segments,
            {},
            visuals,
        )
    link = LinkSpec(
        "upper_body",
        "rear_frame",
        _t(hinge),
        (JointSpec("rider_lean", "revolute", _t(axis)),),
        body,
        visuals,
    )
    # The steer axis points up along (-sin lam, 0, cos lam); the lean turns the upper body by
    # phi_r about `axis`, i.e. by phi_r (axis . steer) = -sin(lam + p) phi_r about the steer
    # axis, so the handlebar turns relative to the upper body by delta + sin(lam + p) phi_r.
    steer = np.array([-np.sin(steer_axis_tilt), 0.0, np.cos(steer_axis_tilt)])
    coupling = -float(axis @ steer)
    passive = (
        PassiveElement(
            "rider_lean",
            {"rider_lean": 1.0},
            values[PREFIX + "lean_stiffness"],
            values[PREFIX + "lean_damping"],
            scaled=False,
        ),
        PassiveElement("arms", {"steer": 1.0, "rider_lean": coupling}, K_a, C_a, scaled=False),
    )
    return RiderModel(
        fidelity, (link,), (), passive, (), segments, {"rider_lean": "rider lean"}, ()
    )


def _t(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
