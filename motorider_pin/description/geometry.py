"""Derived geometry of the two-wheeler description, for NumPy floats and CasADi alike.

The xacro description (``xacro/vehicle.urdf.xacro``) writes these numbers into the URDF
(:func:`motorider_pin.description.urdf.xacro_mapping` passes them under ``derived``), and the
parametric twin (:mod:`motorider_pin.model.parametric`) evaluates the same functions on CasADi
symbols: one definition serves both. Like :mod:`motorider_pin.model.contact`, the functions use
only arithmetic and ``sin``/``cos`` dispatched on the argument type; on floats they are
exactly the operations the xacro macros used to evaluate, so the rendered text is unchanged.

Frames are REP-103 (x forward, y left, z up), origin at the rear contact point, design
configuration; lengths in m, angles in rad, masses in kg, inertias in kg m^2.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import casadi as ca

__all__ = ["derived_geometry", "steer_axis", "to_steer_frame"]


def _sin(x: Any) -> Any:
    return ca.sin(x) if isinstance(x, ca.SX | ca.MX | ca.DM) else math.sin(x)


def _cos(x: Any) -> Any:
    return ca.cos(x) if isinstance(x, ca.SX | ca.MX | ca.DM) else math.cos(x)


def steer_axis(wheelbase: Any, trail: Any, steer_axis_tilt: Any, front_radius: Any) -> dict:
    """Steer-axis point and fork offset.

    The steer axis has direction ``(-sin lam, 0, cos lam)`` and meets the ground at
    ``(w + c, 0, 0)``. Returns ``s`` (distance along the axis from that point to the foot of
    the perpendicular from the front wheel centre ``(w, 0, r_F)``), ``fork_offset`` (the
    length of that perpendicular) and ``sx``, ``sz`` (the foot: the steer joint's origin) [m].
    """
    w, c, lam, rF = wheelbase, trail, steer_axis_tilt, front_radius
    s = c * _sin(lam) + rF * _cos(lam)
    return {
        "s": s,
        "fork_offset": rF * _sin(lam) - c * _cos(lam),
        "sx": w + c - s * _sin(lam),
        "sz": s * _cos(lam),
    }


def to_steer_frame(x: Any, z: Any, sx: Any, sz: Any, lam: Any) -> tuple[Any, Any]:
    """A design-frame point ``(x, 0, z)`` in the front frame's axes: x towards the front
    axle, z up the steer axis, origin at the steer joint ``(sx, 0, sz)`` [m]."""
    return (
        _cos(lam) * (x - sx) + _sin(lam) * (z - sz),
        -_sin(lam) * (x - sx) + _cos(lam) * (z - sz),
    )


def derived_geometry(tree: Mapping[str, Any]) -> dict[str, Any]:
    """Every derived number of the description's joints and inertials.

    Parameters
    ----------
    tree : mapping
        The core mapping (:func:`~motorider_pin.description.urdf.description_mapping`
        keys ``wheelbase``, ``trail``, ``steer_axis_tilt``, ``front_wheel``, ``front_frame``),
        plus ``suspension`` and ``handlebar`` (mappings or None); values floats or CasADi.

    Returns
    -------
    dict
        ``sx``, ``sz``, ``fork_offset`` [m]; ``front_frame_x``, ``front_frame_z``: the front
        frame's mass centre in its link frame [m]; ``handlebar_x``, ``handlebar_z``: the grips'
        centre in it (with a handlebar group); ``swingarm`` (``x``, ``z`` [m], ``ixx``, ``iyy``
        [kg m^2]) and ``fork_lower_i`` [kg m^2] with a suspension.
    """
    lam = tree["steer_axis_tilt"]
    out = steer_axis(tree["wheelbase"], tree["trail"], lam, tree["front_wheel"]["radius"])
    sx, sz = out["sx"], out["sz"]
    H = tree["front_frame"]
    out["front_frame_x"], out["front_frame_z"] = to_steer_frame(
        H["com_x"], H["com_z"], sx, sz, lam
    )
    hb = tree.get("handlebar")
    if hb is not None:
        out["handlebar_x"], out["handlebar_z"] = to_steer_frame(hb["x"], hb["z"], sx, sz, lam)
    FT = tree.get("frame_twist")
    if FT is not None:
        # The steer joint in the steering head's frame (the twist joint's: at the joint,
        # axes rotated as the front frame's, so its x is the twist axis).
        out["twist_steer_x"], out["twist_steer_z"] = to_steer_frame(
            sx, sz, FT["joint_x"], FT["joint_z"], lam
        )
    FB = tree.get("fork_bending")
    if FB is not None:
        # The fork bending joint in the front frame (its x is the bending axis).
        out["fork_bending_x"], out["fork_bending_z"] = to_steer_frame(
            FB["joint_x"], FB["joint_z"], sx, sz, lam
        )
    S = tree.get("suspension")
    if S is not None:
        px, pz, rR = S["rear_pivot_x"], S["rear_pivot_z"], tree["rear_wheel"]["radius"]
        m = S["swingarm_mass"]
        # Its mass, if any, at the swingarm's midpoint; a slender rod about it.
        out["swingarm"] = {
            "x": -0.5 * px,
            "z": 0.5 * (rR - pz),
            "ixx": 1e-3 * m,
            "iyy": m * (px * px + (rR - pz) * (rR - pz)) / 12,
        }
        out["fork_lower_i"] = 1e-3 * S["front_lower_mass"]
    return out
