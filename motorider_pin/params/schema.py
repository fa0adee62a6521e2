"""Parameter schemas: every name a set may hold, with its unit and description; the optional
groups of the ``vehicle`` convention; the string options; and the one-line error of a set.

A parameter set is a flat mapping ``name -> float`` in one of the known *conventions*:

``meijaard2007``
    The 26 parameters of Meijaard et al. (2007), Table 1, in the benchmark axes
    (x forward, y right, z **down**, origin at the rear contact point).
``vehicle``
    The model's own convention: REP-103 axes (x forward, y left, z up), origin at the
    rear contact point in the design configuration, inertias about each body's mass
    centre in world-aligned axes. Names are dotted (``rear_frame.mass``); in a file they
    may be written nested (``rear_frame: {mass: ...}``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from motorider_pin.formats import did_you_mean, finite_number, plain

__all__ = [
    "AERO_KEYS",
    "OPTIONAL_GROUPS",
    "OPTIONS",
    "SCHEMAS",
    "ParameterError",
    "SetValues",
    "Spec",
    "all_names",
    "group_of",
    "schema_of",
]


class ParameterError(ValueError):
    """A parameter set breaks a rule; the message is one line naming the parameter and rule."""


@dataclass(frozen=True)
class Spec:
    """One parameter of a schema: unit and description (both required and tested)."""

    unit: str
    description: str


def _body_specs(prefix: str, what: str) -> dict[str, Spec]:
    return {
        f"{prefix}.mass": Spec("kg", f"mass of the {what}"),
        f"{prefix}.com_x": Spec("m", f"{what} mass centre, forward of the rear contact point"),
        f"{prefix}.com_z": Spec("m", f"{what} mass centre, height above the ground"),
        f"{prefix}.ixx": Spec(
            "kg m^2", f"{what} moment of inertia about x through its mass centre"
        ),
        f"{prefix}.iyy": Spec(
            "kg m^2", f"{what} moment of inertia about y through its mass centre"
        ),
        f"{prefix}.izz": Spec(
            "kg m^2", f"{what} moment of inertia about z through its mass centre"
        ),
        f"{prefix}.ixz": Spec(
            "kg m^2", f"{what} product of inertia, the xz entry of its inertia matrix (z up)"
        ),
    }


def _wheel_specs(prefix: str, what: str) -> dict[str, Spec]:
    return {
        f"{prefix}.radius": Spec("m", f"{what} outer radius (wheel centre to tread crown)"),
        f"{prefix}.crown_radius": Spec(
            "m", f"{what} tyre cross-section (crown) radius; 0 is a knife edge"
        ),
        f"{prefix}.mass": Spec("kg", f"{what} mass"),
        f"{prefix}.i_diametral": Spec("kg m^2", f"{what} moment of inertia about a diameter"),
        f"{prefix}.i_spin": Spec("kg m^2", f"{what} moment of inertia about its spin axis"),
    }


#: Parameter schemas by convention, in canonical order.
SCHEMAS: dict[str, dict[str, Spec]] = {
    "meijaard2007": {
        "w": Spec("m", "wheelbase: distance between the wheel contact points"),
        "c": Spec("m", "trail: front contact point to the steer axis' ground point"),
        "lam": Spec("rad", "steer axis tilt (pi/2 - head angle)"),
        "g": Spec("m/s^2", "gravitational acceleration"),
        "rR": Spec("m", "rear wheel radius"),
        "mR": Spec("kg", "rear wheel mass"),
        "IRxx": Spec("kg m^2", "rear wheel moment of inertia about a diameter"),
        "IRyy": Spec("kg m^2", "rear wheel moment of inertia about its spin axis"),
        "xB": Spec("m", "rear body mass centre x (benchmark axes, forward)"),
        "zB": Spec("m", "rear body mass centre z (benchmark axes, down: negative above ground)"),
        "mB": Spec("kg", "rear body (frame and rider) mass"),
        "IBxx": Spec("kg m^2", "rear body inertia xx about its mass centre (benchmark axes)"),
        "IByy": Spec("kg m^2", "rear body inertia yy about its mass centre (benchmark axes)"),
        "IBzz": Spec("kg m^2", "rear body inertia zz about its mass centre (benchmark axes)"),
        "IBxz": Spec("kg m^2", "rear body inertia xz about its mass centre (benchmark axes)"),
        "xH": Spec("m", "front frame mass centre x (benchmark axes, forward)"),
        "zH": Spec("m", "front frame mass centre z (benchmark axes, down)"),
        "mH": Spec("kg", "front frame (fork and handlebar) mass"),
        "IHxx": Spec("kg m^2", "front frame inertia xx about its mass centre (benchmark axes)"),
        "IHyy": Spec("kg m^2", "front frame inertia yy about its mass centre (benchmark axes)"),
        "IHzz": Spec("kg m^2", "front frame inertia zz about its mass centre (benchmark axes)"),
        "IHxz": Spec("kg m^2", "front frame inertia xz about its mass centre (benchmark axes)"),
        "rF": Spec("m", "front wheel radius"),
        "mF": Spec("kg", "front wheel mass"),
        "IFxx": Spec("kg m^2", "front wheel moment of inertia about a diameter"),
        "IFyy": Spec("kg m^2", "front wheel moment of inertia about its spin axis"),
    },
    "vehicle": {
        "gravity": Spec("m/s^2", "gravitational acceleration"),
        "wheelbase": Spec("m", "distance between the wheel contact points, upright"),
        "trail": Spec(
            "m", "distance from the front contact point back to the steer axis' ground intersection"
        ),
        "steer_axis_tilt": Spec("rad", "steer axis tilt back from vertical (caster angle)"),
        **_wheel_specs("rear_wheel", "rear wheel"),
        **_wheel_specs("front_wheel", "front wheel"),
        **_body_specs("rear_frame", "rear frame (with lumped rider)"),
        **_body_specs("front_frame", "front frame (fork and handlebar)"),
    },
}


def _s(unit: str, description: str) -> Spec:
    return Spec(unit, description)


#: Optional groups of the ``vehicle`` convention: a group is present when any of its keys is
#: given, and then all of its keys are required. ``rider`` and ``handlebar`` come together.
OPTIONAL_GROUPS: dict[str, dict[str, Spec]] = {
    "suspension": {
        "suspension.front_stiffness": _s("N/m", "fork spring rate along the steer axis"),
        "suspension.front_damping": _s("N s/m", "fork damping along the steer axis"),
        "suspension.front_lower_mass": _s("kg", "sliding fork lower (unsprung) mass; 0: none"),
        "suspension.rear_pivot_x": _s("m", "swingarm pivot, forward of the rear contact point"),
        "suspension.rear_pivot_z": _s("m", "swingarm pivot height above the ground"),
        "suspension.rear_stiffness": _s("N/m", "rear spring rate at the wheel (vertical)"),
        "suspension.rear_damping": _s("N s/m", "rear damping at the wheel (vertical)"),
        "suspension.swingarm_mass": _s("kg", "swingarm mass (at its midpoint); 0: massless"),
    },
    "tyres": {
        **{
            f"tyres.{end}_{k}": _s(u, f"{end} tyre {d}")
            for end in ("rear", "front")
            for k, u, d in (
                ("cornering_stiffness", "N/rad", "cornering stiffness C_alpha"),
                ("camber_stiffness", "N/rad", "camber stiffness C_gamma"),
                ("relaxation_length", "m", "relaxation length sigma"),
                ("pneumatic_trail", "m", "pneumatic trail (aligning moment -t_p F_y)"),
                ("twist_stiffness", "N m/rad", "twisting moment per camber angle"),
            )
        },
        "tyres.mf_shape": _s("1", "magic formula shape factor C (side slip)"),
        "tyres.mf_curvature": _s("1", "magic formula curvature factor E (side slip)"),
        "tyres.mf_camber_shape": _s("1", "magic formula shape factor C_gamma (camber)"),
        "tyres.mf_camber_curvature": _s("1", "magic formula curvature factor E_gamma (camber)"),
        "tyres.mf_friction": _s("1", "magic formula peak friction coefficient mu (D = mu F_z)"),
    },
    "steering": {
        "steering.damper": _s("N m s/rad", "steering damper between front and rear frames"),
    },
    # Structural compliance as revolute joints (Sharp, Evangelou & Limebeer 2004 style); both
    # axes are perpendicular to the steer axis, in the plane of symmetry, at design.
    "compliance.fork_bending": {
        "compliance.fork_bending.stiffness": _s(
            "N m/rad", "fork lateral bending stiffness (joint below the steer head)"
        ),
        "compliance.fork_bending.damping": _s("N m s/rad", "fork lateral bending damping"),
        "compliance.fork_bending.joint_x": _s(
            "m", "fork bending joint, forward of the rear contact point (design)"
        ),
        "compliance.fork_bending.joint_z": _s("m", "fork bending joint height (design)"),
    },
    "compliance.frame_twist": {
        "compliance.frame_twist.stiffness": _s(
            "N m/rad", "frame twist stiffness (rear frame to steering head)"
        ),
        "compliance.frame_twist.damping": _s("N m s/rad", "frame twist damping"),
        "compliance.frame_twist.joint_x": _s(
            "m", "frame twist joint, forward of the rear contact point (design)"
        ),
        "compliance.frame_twist.joint_z": _s("m", "frame twist joint height (design)"),
    },
    # Radial tyre compliance: a prismatic joint per wheel along the wheel-plane radial
    # direction (separate from `tyres`, whose keys feed the lateral laws and are all required).
    "tyre_radial": {
        f"tyre_radial.{end}_{k}": _s(u, f"{end} tyre radial (vertical) {d}")
        for end in ("rear", "front")
        for k, u, d in (("stiffness", "N/m", "stiffness"), ("damping", "N s/m", "damping"))
    },
    # Longitudinal slip (option tyre_slip: combined) for the fitted laws: a .tir file's MF
    # replaces them. Friction: tyres.mf_friction (one friction ellipse, tyres.TyreModel).
    "tyres_longitudinal": {
        **{
            f"tyres_longitudinal.{end}_{k}": _s(u, f"{end} tyre {d}")
            for end in ("rear", "front")
            for k, u, d in (
                ("stiffness", "N", "longitudinal slip stiffness C_kappa (dF_x/dkappa at 0)"),
                ("relaxation_length", "m", "longitudinal relaxation length sigma_kappa"),
            )
        },
        "tyres_longitudinal.shape": _s("1", "magic formula shape factor C_x (longitudinal)"),
    },
    "aero": {
        "aero.air_density": _s("kg/m^3", "air density rho"),
        "aero.drag_area": _s("m^2", "drag coefficient times frontal area C_D A"),
        "aero.lift_area": _s("m^2", "lift coefficient times frontal area C_L A (> 0: up)"),
        "aero.pitch_moment_volume": _s(
            "m^3", "pitching moment coefficient x area x length C_M A l (> 0: nose up)"
        ),
        "aero.centre_of_pressure_x": _s(
            "m", "centre of pressure (on the rear frame), forward of the rear contact point"
        ),
        "aero.centre_of_pressure_z": _s("m", "centre of pressure height (design)"),
    },
    "handlebar": {
        "handlebar.x": _s("m", "grip position, forward of the rear contact point (design)"),
        "handlebar.z": _s("m", "grip height above the ground (design)"),
        "handlebar.half_width": _s("m", "lateral distance of each grip from the mid-plane"),
    },
    "rider": {
        "rider.mass": _s("kg", "rider body mass (scales the de Leva 1996 segment masses)"),
        "rider.height": _s("m", "rider stature (scales the de Leva 1996 segment lengths)"),
        "rider.waist_x": _s(
            "m", "waist joint (lower/upper body, lean axis) x from the rear contact point"
        ),
        "rider.waist_z": _s("m", "waist joint height above the ground"),
        "rider.pitch": _s("rad", "trunk forward pitch from vertical"),
        "rider.upper_body_mass": _s("kg", "upper body (thorax) mass"),
        "rider.upper_body_com_dx": _s("m", "upper body mass centre, forward of the waist joint"),
        "rider.upper_body_com_dz": _s("m", "upper body mass centre, above the waist joint"),
        "rider.upper_body_ixx": _s("kg m^2", "upper body inertia xx about its mass centre"),
        "rider.upper_body_iyy": _s("kg m^2", "upper body inertia yy about its mass centre"),
        "rider.upper_body_izz": _s("kg m^2", "upper body inertia zz about its mass centre"),
        "rider.upper_body_ixz": _s("kg m^2", "upper body inertia xz about its mass centre (z up)"),
        "rider.shoulder_half_width": _s("m", "lateral distance of each shoulder joint centre"),
        "rider.hip_half_width": _s("m", "lateral distance of each hip joint centre"),
        "rider.thigh_angle": _s("rad", "thigh angle below horizontal (forward)"),
        "rider.shank_angle": _s("rad", "shank angle from vertical (backward)"),
        "rider.limb_radius": _s("m", "radius of the limb visuals (display only)"),
        "rider.lean_stiffness": _s("N m/rad", "upper-body lean (waist) stiffness K_phi"),
        "rider.lean_damping": _s("N m s/rad", "upper-body lean (waist) damping C_phi"),
        "rider.arm_stiffness": _s("N m/rad", "arm stiffness K_a (steer spring; arm joints)"),
        "rider.arm_damping": _s("N m s/rad", "arm damping C_a (steer damper; arm joints)"),
        "rider.pelvis_slide_stiffness": _s("N/m", "pelvis-saddle shear stiffness (x and y)"),
        "rider.pelvis_slide_damping": _s("N s/m", "pelvis-saddle shear damping (x and y)"),
        "rider.lumbar_stiffness": _s("N m/rad", "lower body (lumbar) joint stiffness, each axis"),
        "rider.lumbar_damping": _s("N m s/rad", "lower body (lumbar) joint damping, each axis"),
        "rider.neck_stiffness": _s("N m/rad", "neck joint stiffness"),
        "rider.neck_damping": _s("N m s/rad", "neck joint damping"),
        "rider.head_stiffness": _s("N m/rad", "head joint stiffness, each axis"),
        "rider.head_damping": _s("N m s/rad", "head joint damping, each axis"),
        "rider.hip_stiffness": _s("N m/rad", "hip joint stiffness"),
        "rider.hip_damping": _s("N m s/rad", "hip joint damping"),
        "rider.knee_stiffness": _s("N m/rad", "knee joint stiffness, each axis"),
        "rider.knee_damping": _s("N m s/rad", "knee joint damping, each axis"),
        "rider.joint_stiffness_scale": _s(
            "1", "multiplies every passive rider-joint stiffness (not the damping)"
        ),
    },
    # The rider given by its measured bodies instead (e.g. Moore 2012): the rear frame as
    # measured holds what of the rider is rigid with it (the legs); the upper body is one
    # rigid body on a lean hinge. Nothing is added from anthropometric tables.
    "rider.bodies": {
        "rider.bodies.lean_x": _s(
            "m", "measured rider: lean hinge point, forward of the rear contact point"
        ),
        "rider.bodies.lean_z": _s("m", "measured rider: lean hinge point, height above the ground"),
        "rider.bodies.lean_axis_pitch": _s(
            "rad",
            "measured rider: lean hinge axis (cos p, 0, -sin p), REP-103: 0 is horizontal "
            "forward, > 0 tips its forward end down",
        ),
        **{
            "rider.bodies." + name: Spec(spec.unit, "measured rider: " + spec.description)
            for name, spec in _body_specs("upper_body", "upper body (on the lean hinge)").items()
        },
        "rider.bodies.lean_stiffness": _s("N m/rad", "measured rider: lean hinge stiffness K_phi"),
        "rider.bodies.lean_damping": _s("N m s/rad", "measured rider: lean hinge damping C_phi"),
        "rider.bodies.arm_stiffness": _s(
            "N m/rad", "measured rider: arms' steer stiffness K_a (0: hands off)"
        ),
        "rider.bodies.arm_damping": _s(
            "N m s/rad", "measured rider: arms' steer damping C_a (0: hands off)"
        ),
    },
}

#: The ``aero`` group's keys, in the order the reduced dynamics reads them.
AERO_KEYS = tuple(k.partition(".")[2] for k in OPTIONAL_GROUPS["aero"])

#: String options of a parameter set and their allowed values (first = default).
OPTIONS: dict[str, tuple[str, ...]] = {
    "rider": ("rigid", "upper_body", "biomechanical"),
    "hand_closure": ("spherical", "revolute"),
    "tyre": ("rigid", "linear", "magic_formula"),
    # Normal loads the tyre laws read: the straight-running static ones, or the contact
    # reactions of the current state (linear.ReducedDynamics.dynamic_loads).
    "tyre_load": ("static", "dynamic"),
    # The wheels' tangential contact: rolling (no longitudinal slip) or a longitudinal slip
    # and force combined with the lateral one (linear.ReducedDynamics.slip).
    "tyre_slip": ("lateral", "combined"),
}


def schema_of(convention: str, values: Mapping[str, Any]) -> dict[str, Spec]:
    """The parameters a set has: the convention's schema plus the optional groups present."""
    schema = dict(SCHEMAS[convention])
    if convention == "vehicle":
        present = {group_of(k) for k in values}
        for group, specs in OPTIONAL_GROUPS.items():
            if group in present:
                schema.update(specs)
        if "rider.mass" in schema:
            schema.update(OPTIONAL_GROUPS["handlebar"])
    return schema


def group_of(key: str) -> str | None:
    """The optional group a name belongs to (the longest matching prefix), or None."""
    groups = [g for g in OPTIONAL_GROUPS if key.startswith(g + ".")]
    return max(groups, key=len) if groups else None


def all_names(convention: str) -> dict[str, Spec]:
    """Every parameter name a set of this convention may hold."""
    out = dict(SCHEMAS[convention])
    if convention == "vehicle":
        for specs in OPTIONAL_GROUPS.values():
            out.update(specs)
    return out


class SetValues(Protocol):
    """What conversion and validation read of a :class:`~motorider_pin.params.sets.ParameterSet`
    (named here so that they need not import the set, whose overrides they validate)."""

    @property
    def name(self) -> str: ...

    @property
    def convention(self) -> str: ...

    @property
    def values(self) -> Mapping[str, float]: ...

    @property
    def tyre_files(self) -> Mapping[str, str]: ...

    def option(self, name: str) -> str: ...

    def where(self, key: str) -> str: ...

    @property
    def has_rider(self) -> bool: ...

    @property
    def rider_given_by_bodies(self) -> bool: ...

    @property
    def has_suspension(self) -> bool: ...


# ----------------------------------------------------------------------------- values


def _did_you_mean(key: str, names: Mapping[str, Any]) -> str:
    close = did_you_mean(key, names)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _shown(val: Any) -> str:
    """A value as a message shows it: numbers plainly (``-0.5``), anything else by repr."""
    if isinstance(val, int | float | np.number) and not isinstance(val, bool):
        return plain(val)
    return repr(val)


def _as_float(val: Any, key: str, where: str) -> float:
    if isinstance(val, bool) or not isinstance(val, int | float | str):
        raise ParameterError(f"{where}: parameter '{key}' must be a number, got {_shown(val)}")
    try:
        out = finite_number(val) if isinstance(val, str) else float(val)
    except OverflowError:  # an integer beyond the float range
        out = math.inf
    except ValueError as exc:
        raise ParameterError(f"{where}: parameter '{key}' {exc}, got {_shown(val)}") from None
    if not math.isfinite(out):
        raise ParameterError(f"{where}: parameter '{key}' must be finite, got {_shown(val)}")
    return out


def _check_option(key: str, val: Any, where: str) -> None:
    if key not in OPTIONS:
        raise ParameterError(f"{where} '{key}' is unknown (known: {', '.join(OPTIONS)})")
    if val not in OPTIONS[key]:
        raise ParameterError(
            f"{where} {key}: unknown value '{val}' (known: {', '.join(OPTIONS[key])})"
        )
