"""Validation of a parameter set: every rule, checked once before anything is built.

Every failure is a :class:`~motorider_pin.params.schema.ParameterError` whose message is one
line naming the parameter, the rule and, for files, the file and line. :func:`validate`
converts the set (:mod:`motorider_pin.params.convert`), checks it, builds the rider (once,
from plain values: :mod:`motorider_pin.rider` imports nothing of this package) and checks
every body *as built*; it returns what it checked, so that
:func:`motorider_pin.model.vehicle.build_vehicle` validates and builds the rider once per call.

The rider is given either by its anthropometry (``rider.*``: mass, stature, posture; de
Leva 1996 segments, :mod:`motorider_pin.rider.posture`) or by its measured bodies
(``rider.bodies.*``: the rear frame as measured holds the legs, the upper body is one
rigid body on a lean hinge, nothing added; :mod:`motorider_pin.rider.measured`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import replace

import numpy as np

from motorider_pin.formats import plain
from motorider_pin.params.convert import VehicleParameters, _convert
from motorider_pin.params.schema import ParameterError, SetValues
from motorider_pin.rider.anthropometry import compose
from motorider_pin.rider.measured import PREFIX as BODIES
from motorider_pin.rider.measured import measured_rider, upper_body
from motorider_pin.rider.posture import PostureError, build_rider

__all__ = ["validate", "vehicle_parameters"]

#: Where a parameter's value comes from, for messages (:meth:`ParameterSet.where`).
Where = Callable[[str], str]
#: A rule on a value: ``need(key, ok, rule)`` raises the set's error unless ``ok``.
Need = Callable[[str, bool, str], None]


def _check_inertia(I: np.ndarray, what: str, key: str, where: str) -> None:
    """Positive definite and the triangle inequality on the principal moments."""
    eig = np.linalg.eigvalsh(I)
    if eig[0] <= 0.0:
        raise ParameterError(
            f"{where}: parameter '{key}': inertia of the {what} is not positive definite "
            f"(principal moments {', '.join(f'{e:.6g}' for e in eig)} kg m^2)"
        )
    tol = 1e-12 * eig.sum()
    if eig[2] > eig[0] + eig[1] + tol:
        raise ParameterError(
            f"{where}: parameter '{key}': inertia of the {what} breaks the triangle inequality "
            f"(largest principal moment {eig[2]:.6g} > {eig[0]:.6g} + {eig[1]:.6g} kg m^2)"
        )


def validate(pset: SetValues) -> VehicleParameters:
    """Check every rule on a parameter set; raise ParameterError on the first breach.

    Rules: finite values; positive masses, radii and wheelbase; gravity >= 0; crown radius in
    [0, radius); steer axis tilt in (-pi/2, pi/2); positive-definite inertias obeying the
    triangle inequality; wheels that do not overlap; mass centres above the ground; the
    rules of the optional groups; the rider can be posed; and every body *as built* (each
    rider link, and the rear frame with what the rider fidelity lumps into it) has a positive
    mass and a positive-definite inertia obeying the triangle inequality.

    Returns
    -------
    VehicleParameters
        The set in the model frame, its rider built (once): what validation checked is what
        the description is made of (:func:`vehicle_parameters` returns this).
    """
    vp = _convert(pset)
    M = pset.convention == "meijaard2007"
    names = _rule_names(M)
    _check_core(vp, names, pset.where, M)
    _check_bodies(vp, names, pset.where, M)
    if pset.convention == "vehicle":
        _validate_groups(pset)
    vp = _with_rider(pset, vp)
    if vp.rider is not None:
        _check_as_built(pset, vp)
    return vp


def _rule_names(M: bool) -> dict[str, str]:
    """The parameter a rule names, by the quantity it checks, in the benchmark's names
    (``M``) or the vehicle convention's."""
    return {
        "gravity": "g" if M else "gravity",
        "wheelbase": "w" if M else "wheelbase",
        "trail": "c" if M else "trail",
        "steer_axis_tilt": "lam" if M else "steer_axis_tilt",
        "rear_wheel.radius": "rR" if M else "rear_wheel.radius",
        "front_wheel.radius": "rF" if M else "front_wheel.radius",
        "rear_wheel.mass": "mR" if M else "rear_wheel.mass",
        "front_wheel.mass": "mF" if M else "front_wheel.mass",
        "rear_frame.mass": "mB" if M else "rear_frame.mass",
        "front_frame.mass": "mH" if M else "front_frame.mass",
        "rear_wheel.inertia": "IRxx" if M else "rear_wheel.i_spin",
        "front_wheel.inertia": "IFxx" if M else "front_wheel.i_spin",
        "rear_frame.inertia": "IBxz" if M else "rear_frame.ixz",
        "front_frame.inertia": "IHxz" if M else "front_frame.ixz",
        "rear_frame.com": "zB" if M else "rear_frame.com_z",
        "front_frame.com": "zH" if M else "front_frame.com_z",
        "rear_wheel.crown_radius": "rR" if M else "rear_wheel.crown_radius",
        "front_wheel.crown_radius": "rF" if M else "front_wheel.crown_radius",
    }


def _check_core(vp: VehicleParameters, names: Mapping[str, str], where: Where, M: bool) -> None:
    """Masses, radii, wheelbase, gravity, steer axis tilt, overlap of the wheels, trail."""
    for key in ("rear_wheel.mass", "front_wheel.mass", "rear_frame.mass", "front_frame.mass"):
        part, _ = key.split(".")
        mass = getattr(vp, part).mass
        if mass <= 0.0:
            k = names[key]
            raise ParameterError(
                f"{where(k)}: parameter '{k}' must be a positive mass, got {plain(mass)} kg"
            )
    for key in ("rear_wheel.radius", "front_wheel.radius"):
        wheel = getattr(vp, key.split(".")[0])
        if wheel.radius <= 0.0:
            k = names[key]
            raise ParameterError(
                f"{where(k)}: parameter '{k}' must be a positive radius, "
                f"got {plain(wheel.radius)} m"
            )
        if not 0.0 <= wheel.crown_radius < wheel.radius:
            k = key.split(".")[0] + ".crown_radius" if not M else names[key]
            raise ParameterError(
                f"{where(k)}: parameter '{k}': crown radius must satisfy 0 <= crown < radius "
                f"({plain(wheel.crown_radius)} m vs {plain(wheel.radius)} m)"
            )
    if vp.wheelbase <= 0.0:
        k = names["wheelbase"]
        raise ParameterError(
            f"{where(k)}: parameter '{k}' must be a positive wheelbase, got {plain(vp.wheelbase)} m"
        )
    if vp.gravity < 0.0:
        k = names["gravity"]
        raise ParameterError(
            f"{where(k)}: parameter '{k}' must be >= 0, got {plain(vp.gravity)} m/s^2"
        )
    if not abs(vp.steer_axis_tilt) < math.pi / 2:
        k = names["steer_axis_tilt"]
        raise ParameterError(
            f"{where(k)}: parameter '{k}': steer axis tilt must lie in (-pi/2, pi/2) rad, "
            f"got {plain(vp.steer_axis_tilt)}"
        )
    if vp.rear_wheel.radius + vp.front_wheel.radius >= vp.wheelbase:
        k = names["wheelbase"]
        raise ParameterError(
            f"{where(k)}: parameter '{k}': the wheels overlap "
            f"(wheelbase {plain(vp.wheelbase)} m <= "
            f"sum of wheel radii {plain(vp.rear_wheel.radius + vp.front_wheel.radius)} m)"
        )
    _check_steer_geometry(vp, names["trail"], where(names["trail"]))


def _check_bodies(vp: VehicleParameters, names: Mapping[str, str], where: Where, M: bool) -> None:
    """Each wheel's and frame's inertia; each frame's mass centre above the ground."""
    for part in ("rear_wheel", "front_wheel"):
        w = getattr(vp, part)
        I = np.diag([w.i_diametral, w.i_spin, w.i_diametral])
        k = names[f"{part}.inertia"] if M else f"{part}.i_spin"
        _check_inertia(I, part.replace("_", " "), k, where(k))
    for part in ("rear_frame", "front_frame"):
        b = getattr(vp, part)
        k = names[f"{part}.inertia"]
        _check_inertia(b.inertia, part.replace("_", " "), k, where(k))
        if b.com[2] <= 0.0:
            k = names[f"{part}.com"]
            raise ParameterError(
                f"{where(k)}: parameter '{k}': the {part.replace('_', ' ')} mass centre must be "
                f"above the ground (height {plain(b.com[2])} m)"
            )


def _check_as_built(pset: SetValues, vp: VehicleParameters) -> None:
    """Every body that enters the description, as built: the rear frame with what the rider
    fidelity lumps into it, and each rider link (massless interface links excepted)."""
    rider = vp.rider
    measured = pset.rider_given_by_bodies
    key = (BODIES + "upper_body.") if measured else "rider.upper_body_"
    parts = (vp.rear_frame, *rider.lumped_into_rear_frame)
    lumped = compose(parts)
    if len(parts) > 1:
        what = f"rear frame with the rider's lumped bodies ({rider.fidelity} rider) as built"
        k = _culprit(lumped.inertia, "rear_frame.")
        _check_inertia(lumped.inertia, what, k, pset.where(k))
    for link in rider.links:
        if link.body.mass == 0.0:
            continue
        # The measured or Table-2 upper body is the user's; other links are de Leva segments
        # scaled by the rider's mass and stature.
        given = measured or link.name == "upper_body"
        if link.body.mass < 0.0:
            k = f"{key}mass" if given else "rider.mass"
            raise ParameterError(
                f"{pset.where(k)}: parameter '{k}': rider link {link.name} as built has "
                f"a negative mass ({plain(link.body.mass)} kg)"
            )
        k = _culprit(link.body.inertia, key) if given else "rider.mass"
        _check_inertia(link.body.inertia, f"rider link {link.name} as built", k, pset.where(k))


def _culprit(I: np.ndarray, prefix: str) -> str:
    """The parameter to name for an inertia that fails a check: a non-positive diagonal
    entry, else the product (not positive definite), else the largest moment (triangle)."""
    diag = dict(zip(("ixx", "iyy", "izz"), np.diag(I), strict=True))
    if np.linalg.eigvalsh(I)[0] <= 0.0:
        low = min(diag, key=diag.__getitem__)
        return prefix + (low if diag[low] <= 0.0 else "ixz")
    return prefix + max(diag, key=diag.__getitem__)


def _check_steer_geometry(vp: VehicleParameters, k: str, where: str) -> None:
    """Trail within physical bounds: shorter than the wheelbase either way, and a steer axis
    that passes through the front wheel (fork offset below the wheel's radius).

    The fork offset is ``rF sin(lam) - c cos(lam)``, the distance of the steer axis from the
    front wheel centre (the description draws the fork crown that long).
    """
    c, w, rF, lam = vp.trail, vp.wheelbase, vp.front_wheel.radius, vp.steer_axis_tilt
    if not abs(c) < w:
        raise ParameterError(
            f"{where}: parameter '{k}': trail {plain(c)} m must be shorter than the wheelbase "
            f"({plain(w)} m), ahead or behind"
        )
    offset = rF * math.sin(lam) - c * math.cos(lam)
    if not abs(offset) < rF:
        raise ParameterError(
            f"{where}: parameter '{k}': trail {plain(c)} m puts the steer axis {abs(offset):.4g} m "
            f"from the front wheel centre (fork offset); it must pass through the wheel, "
            f"closer than its radius {plain(rF)} m"
        )


def _check_group_value(key: str, v: Mapping[str, float], need: Need) -> None:
    """The sign and range rules of one value of an optional group."""
    group, _, name = key.partition(".")
    if group == "tyres":
        if name.endswith(("cornering_stiffness", "relaxation_length")) or name in (
            "mf_shape",
            "mf_friction",
        ):
            need(key, v[key] > 0.0, "must be positive")
        elif name.endswith(("camber_stiffness", "pneumatic_trail")) or name in ("mf_camber_shape",):
            need(key, v[key] >= 0.0, "must be >= 0")
        elif name in ("mf_curvature", "mf_camber_curvature"):
            need(key, v[key] <= 1.0, "must be <= 1 (Pacejka's curvature factor)")
        return
    if group == "steering":
        need(key, v[key] >= 0.0, "must be >= 0")
        return
    if group == "tyres_longitudinal":
        need(key, v[key] > 0.0, "must be positive")
        return
    if group in ("compliance", "tyre_radial"):
        if name.endswith("stiffness"):
            need(key, v[key] > 0.0, "must be a positive stiffness")
        elif name.endswith("damping"):
            need(key, v[key] >= 0.0, "must be >= 0")
        return
    if group == "aero":
        if name in ("air_density", "drag_area"):
            need(key, v[key] >= 0.0, "must be >= 0")
        return
    if group not in ("suspension", "rider"):
        return
    if name.endswith("stiffness"):
        need(
            key,
            v[key] > 0.0 if group == "suspension" else v[key] >= 0.0,
            "must be a positive stiffness" if group == "suspension" else "must be >= 0",
        )
    elif name.endswith("damping") or name.endswith("_mass"):
        need(key, v[key] >= 0.0, "must be >= 0")


def _validate_groups(pset: SetValues) -> None:
    """Rules of the optional suspension, rider and handlebar groups."""
    v, where = pset.values, pset.where

    def need(key: str, ok: bool, rule: str) -> None:
        if not ok:
            raise ParameterError(f"{where(key)}: parameter '{key}' {rule}, got {plain(v[key])}")

    for key in v:
        _check_group_value(key, v, need)
    if pset.has_suspension:
        need(
            "suspension.rear_pivot_x",
            v["suspension.rear_pivot_x"] > 0.0,
            "must be > 0 (pivot ahead of the rear axle)",
        )
        need("suspension.rear_pivot_z", v["suspension.rear_pivot_z"] > 0.0, "must be > 0")
        need(
            "suspension.rear_pivot_x",
            v["suspension.rear_pivot_x"] < v["wheelbase"],
            f"must be less than the wheelbase {plain(v['wheelbase'])} m (pivot between the wheels)",
        )
    if pset.rider_given_by_bodies:
        _validate_measured_rider(pset, need)
    if "rider.mass" in v:
        _validate_anthropometric_rider(pset, need)


def _validate_anthropometric_rider(pset: SetValues, need: Need) -> None:
    """Rules of the ``rider`` and ``handlebar`` groups: positive sizes, angles within a
    quarter turn, an upper body lighter than the rider and a physical inertia."""
    v, where = pset.values, pset.where
    for key in (
        "rider.mass",
        "rider.height",
        "rider.upper_body_mass",
        "rider.joint_stiffness_scale",
        "rider.shoulder_half_width",
        "rider.hip_half_width",
        "rider.limb_radius",
        "handlebar.half_width",
    ):
        need(key, v[key] > 0.0, "must be positive")
    need(
        "rider.upper_body_mass",
        v["rider.upper_body_mass"] < v["rider.mass"],
        "must be less than rider.mass",
    )
    for key in ("rider.pitch", "rider.thigh_angle", "rider.shank_angle"):
        need(key, abs(v[key]) < math.pi / 2, "must lie in (-pi/2, pi/2) rad")
    I = np.array(
        [
            [v["rider.upper_body_ixx"], 0.0, v["rider.upper_body_ixz"]],
            [0.0, v["rider.upper_body_iyy"], 0.0],
            [v["rider.upper_body_ixz"], 0.0, v["rider.upper_body_izz"]],
        ]
    )
    _check_inertia(I, "rider upper body", "rider.upper_body_ixz", where("rider.upper_body_ixz"))


def _validate_measured_rider(pset: SetValues, need: Need) -> None:
    """Rules of ``rider.bodies``: the upper body as measured is a body in its own right."""
    v, u = pset.values, BODIES + "upper_body."
    need(u + "mass", v[u + "mass"] > 0.0, "must be a positive mass")
    need(u + "com_z", v[u + "com_z"] > 0.0, "must be above the ground (a height > 0)")
    need(BODIES + "lean_z", v[BODIES + "lean_z"] > 0.0, "must be above the ground (a height > 0)")
    need(
        BODIES + "lean_axis_pitch",
        abs(v[BODIES + "lean_axis_pitch"]) < math.pi / 2,
        "must lie in (-pi/2, pi/2) rad",
    )
    I = upper_body(v).inertia
    k = _culprit(I, u)
    _check_inertia(I, "rider's measured upper body", k, pset.where(k))


def vehicle_parameters(
    pset: SetValues, check: bool = True, with_rider: bool = True
) -> VehicleParameters:
    """Convert a parameter set to the model frame (REP-103), its rider built once.

    ``check=True`` is :func:`validate` (which converts, checks and builds the rider in one
    pass); ``check=False`` converts without the rules; ``with_rider=False`` leaves the rider
    out (``rider=None``).

    Notes
    -----
    The benchmark axes are the REP-103 axes rotated by pi about x: ``y -> -y``, ``z -> -z``.
    Positions ``(x, z)`` become ``(x, -z)``; an inertia ``I`` becomes ``R I R^T`` with
    ``R = diag(1, -1, -1)``, which keeps the diagonal and flips the sign of ``Ixz``.
    """
    if check:
        vp = validate(pset)
        return vp if with_rider else replace(vp, rider=None)
    vp = _convert(pset)
    return _with_rider(pset, vp) if with_rider else vp


def _with_rider(pset: SetValues, vp: VehicleParameters) -> VehicleParameters:
    """``vp`` with the set's rider built in its fidelity (plain values in, rider model out)."""
    if not pset.has_rider:
        return vp
    v, fidelity = pset.values, pset.option("rider")
    try:
        if pset.rider_given_by_bodies:
            rider = measured_rider(v, fidelity, v["steer_axis_tilt"])
        else:
            rider = build_rider(v, fidelity, pset.option("hand_closure"), v["steer_axis_tilt"])
    except PostureError as exc:
        k = "handlebar.x" if "handlebar.x" in v else "rider"
        raise ParameterError(f"{pset.where(k)}: {exc}") from None
    return replace(vp, rider=rider)
