"""Parameter sets: schemas with units and descriptions, YAML/JSON I/O, validation, shipped sets.

A parameter set is a flat mapping ``name -> float`` in one of the known *conventions*:

``meijaard2007``
    The 26 parameters of Meijaard et al. (2007), Table 1, in the benchmark axes
    (x forward, y right, z **down**, origin at the rear contact point).
``vehicle``
    The model's own convention: REP-103 axes (x forward, y left, z up), origin at the
    rear contact point in the design configuration, inertias about each body's mass
    centre in world-aligned axes. Names are dotted (``rear_frame.mass``); in a file they
    may be written nested (``rear_frame: {mass: ...}``).

A file is either a bare mapping holding exactly the 26 Meijaard names, or a document::

    name: benchmark
    convention: meijaard2007       # or: vehicle
    source: "Meijaard et al. (2007) ..."
    parameters: {...}
    tyre_files: {rear: r.tir}      # vehicle sets with tyres.*: .tir files (relative paths
                                   # from the set's folder), see motorider_pin.tyres.laws

Validation happens once, here, before anything is built, and every failure is a
:class:`ParameterError` whose message is one line naming the parameter, the rule and,
for files, the file and line. The benchmark's z-down axes are converted to REP-103 here,
once (:func:`vehicle_parameters`). :func:`validate` converts the set, checks it, builds
the rider (once, from plain values: :mod:`motorider_pin.rider` imports nothing of this
module) and checks every body *as built*; it returns what it checked, so that
:func:`motorider_pin.model.vehicle.build_vehicle` validates and builds the rider once per call.

The rider is given either by its anthropometry (``rider.*``: mass, stature, posture; de
Leva 1996 segments, :mod:`motorider_pin.rider.posture`) or by its measured bodies
(``rider.bodies.*``: the rear frame as measured holds the legs, the upper body is one
rigid body on a lean hinge, nothing added; :mod:`motorider_pin.rider.measured`).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from motorider_pin.formats import did_you_mean, finite_number, plain, yaml_syntax_error
from motorider_pin.rider.anthropometry import RigidBody, compose
from motorider_pin.rider.measured import MEASURED_FIDELITIES, measured_rider, upper_body
from motorider_pin.rider.measured import PREFIX as BODIES
from motorider_pin.rider.posture import PostureError, RiderModel, build_rider
from motorider_pin.tyres.magic_formula import load_magic_formula
from motorider_pin.tyres.tir import TirError

__all__ = [
    "SCHEMAS",
    "ParameterError",
    "ParameterSet",
    "VehicleParameters",
    "available_sets",
    "load_parameter_set",
    "vehicle_parameters",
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

_META_KEYS = {
    "name",
    "convention",
    "source",
    "description",
    "units",
    "parameters",
    "notes",
    "options",
    "tyre_files",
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


@dataclass(frozen=True)
class ParameterSet:
    """A named parameter set in one convention, validated (unless read with ``check=False``).

    Attributes
    ----------
    name : str
        Registry name or file stem.
    convention : str
        Key of :data:`SCHEMAS`.
    values : dict[str, float]
        Parameter values in SI units (see :data:`SCHEMAS` for each unit).
    source : str
        Provenance: the publication or measurement the values come from.
    origin : str
        Where the set was read from (file path or ``<builtin>``), for error messages.
    """

    name: str
    convention: str
    values: Mapping[str, float]
    source: str = ""
    origin: str = "<builtin>"
    lines: Mapping[str, int] = field(default_factory=dict, repr=False, compare=False)
    overridden: frozenset[str] = field(default_factory=frozenset, repr=False, compare=False)
    options: Mapping[str, str] = field(default_factory=dict)
    #: ``.tir`` tyre property files by wheel ("rear", "front"), absolute paths (validated).
    tyre_files: Mapping[str, str] = field(default_factory=dict)

    def option(self, name: str) -> str:
        """A string option (:data:`OPTIONS`), or its default."""
        return self.options.get(name, OPTIONS[name][0])

    @property
    def has_rider(self) -> bool:
        """Whether the set describes a rider separately from the rear frame."""
        return "rider.mass" in self.values or self.rider_given_by_bodies

    @property
    def rider_given_by_bodies(self) -> bool:
        """Whether the rider is given by its measured bodies (``rider.bodies.*``)."""
        return BODIES + "upper_body.mass" in self.values

    @property
    def rider_fidelities(self) -> tuple[str, ...]:
        """The rider fidelities this set can be built in (none: the rider is the rear frame's)."""
        if not self.has_rider:
            return ()
        return MEASURED_FIDELITIES if self.rider_given_by_bodies else OPTIONS["rider"]

    @property
    def has_tyres(self) -> bool:
        """Whether the set has tyre force data (for the linear and magic-formula tyres)."""
        return "tyres.rear_cornering_stiffness" in self.values

    @property
    def has_suspension(self) -> bool:
        """Whether the set has front and rear suspension."""
        return "suspension.front_stiffness" in self.values

    def with_options(self, **options: str | None) -> ParameterSet:
        """A copy with string options replaced (``None`` leaves one unchanged).

        Raises
        ------
        ParameterError
            On an unknown option or value, or a rider option on a set without a rider.
        """
        new = dict(self.options)
        for key, val in options.items():
            if val is None:
                continue
            _check_option(key, val, "option")
            if key == "rider" and not self.has_rider:
                raise ParameterError(
                    f"--rider {val}: model '{self.name}' has no rider parameters (its rider is "
                    "part of the rear frame)"
                )
            if key == "rider" and val not in self.rider_fidelities:
                raise ParameterError(
                    f"--rider {val}: model '{self.name}' gives its rider by its measured bodies "
                    f"(rider.bodies), built {' or '.join(self.rider_fidelities)}"
                )
            if key == "tyre" and val != "rigid" and not self.has_tyres:
                raise ParameterError(
                    f"--tyre {val}: model '{self.name}' has no tyre data (tyres.* parameters)"
                )
            new[key] = val
        return ParameterSet(
            self.name,
            self.convention,
            self.values,
            self.source,
            self.origin,
            self.lines,
            self.overridden,
            new,
            self.tyre_files,
        )

    def where(self, key: str) -> str:
        """Where a parameter's value comes from, for error messages (file:line or --set)."""
        if key in self.overridden:
            return f"--set {key}"
        return f"{self.origin}:{self.lines[key]}" if key in self.lines else self.origin

    def with_overrides(self, overrides: Mapping[str, float], check: bool = True) -> ParameterSet:
        """Return a copy with some values replaced (``--set NAME=VALUE``), validated.

        ``check=False`` leaves the validation to the caller (:func:`build_vehicle` validates
        the set it builds once, after its options and overrides are applied).

        Raises
        ------
        ParameterError
            If a name is not a parameter of this set's convention, or the result breaks a rule.
        """
        schema = schema_of(self.convention, self.values)
        values = dict(self.values)
        for key, val in overrides.items():
            if key not in schema:
                if group_of(key) == "rider" and self.rider_given_by_bodies:
                    raise ParameterError(
                        f"--set {key}: model '{self.name}' gives its rider by its measured "
                        "bodies (rider.bodies.*), not by anthropometry"
                    )
                if key in all_names(self.convention):
                    raise ParameterError(
                        f"--set {key}: model '{self.name}' has no {group_of(key)} group"
                    )
                raise ParameterError(
                    f"--set {key}: unknown parameter for a {self.convention} set"
                    f"{_did_you_mean(key, schema)}"
                )
            values[key] = _as_float(val, key, f"--set {key}")
        out = ParameterSet(
            self.name,
            self.convention,
            values,
            self.source,
            self.origin,
            self.lines,
            self.overridden | frozenset(overrides),
            self.options,
            self.tyre_files,
        )
        if check:
            validate(out)
        return out

    def as_dict(self) -> dict[str, float]:
        """Values in schema order, as plain floats (for JSON output)."""
        return {k: float(self.values[k]) for k in schema_of(self.convention, self.values)}


@dataclass(frozen=True)
class Wheel:
    """A wheel in the model frame: radius, crown radius [m], mass [kg], inertias [kg m^2]."""

    radius: float
    crown_radius: float
    mass: float
    i_diametral: float
    i_spin: float


#: A rigid body in the design configuration, REP-103 world-aligned axes: mass [kg], mass
#: centre [m] (origin at the rear contact point), inertia about it [kg m^2]. One type for
#: every body (frames and rider segments): :class:`motorider_pin.rider.anthropometry.RigidBody`.
Body = RigidBody


@dataclass(frozen=True)
class VehicleParameters:
    """The two-wheeler in the model's frame (REP-103), ready for the description."""

    name: str
    gravity: float
    wheelbase: float
    trail: float
    steer_axis_tilt: float
    rear_wheel: Wheel
    front_wheel: Wheel
    rear_frame: Body
    front_frame: Body
    suspension: Mapping[str, float] | None = None
    tyres: Mapping[str, float] | None = None
    steering_damper: float = 0.0
    rider: RiderModel | None = None  # None: the rider (if any) is part of the rear frame
    handlebar: Mapping[str, float] | None = None
    tyre_files: Mapping[str, str] | None = None  # .tir files by wheel (tyres.tyre_models)
    fork_bending: Mapping[str, float] | None = None  # compliance.fork_bending.*
    frame_twist: Mapping[str, float] | None = None  # compliance.frame_twist.*
    tyre_radial: Mapping[str, float] | None = None  # tyre_radial.*
    tyres_longitudinal: Mapping[str, float] | None = None  # tyres_longitudinal.*
    aero: Mapping[str, float] | None = None  # aero.*

    def description_mapping(self) -> dict[str, Any]:
        """The core (two-wheeler) parameters as a nested plain-float mapping, vehicle names."""

        def body(b: Body) -> dict[str, float]:
            I = b.inertia
            return {
                "mass": b.mass,
                "com_x": float(b.com[0]),
                "com_z": float(b.com[2]),
                "ixx": float(I[0, 0]),
                "iyy": float(I[1, 1]),
                "izz": float(I[2, 2]),
                "ixz": float(I[0, 2]),
            }

        def wheel(w: Wheel) -> dict[str, float]:
            return {
                "radius": w.radius,
                "crown_radius": w.crown_radius,
                "mass": w.mass,
                "i_diametral": w.i_diametral,
                "i_spin": w.i_spin,
            }

        return {
            "name": self.name,
            "gravity": self.gravity,
            "wheelbase": self.wheelbase,
            "trail": self.trail,
            "steer_axis_tilt": self.steer_axis_tilt,
            "rear_wheel": wheel(self.rear_wheel),
            "front_wheel": wheel(self.front_wheel),
            "rear_frame": body(self.rear_frame),
            "front_frame": body(self.front_frame),
        }


# ----------------------------------------------------------------------------- reading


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


def _yaml_key_lines(text: str, origin: str = "<text>") -> dict[str, int]:
    """Map dotted key paths of a YAML document to their 1-based line numbers.

    Raises
    ------
    ParameterError
        On a key given twice in one mapping (YAML loaders silently keep the last).
    """
    lines: dict[str, int] = {}

    def walk(node: yaml.Node, prefix: str) -> None:
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for k, v in node.value:
                line = k.start_mark.line + 1
                key = str(k.value)
                if key in seen:
                    raise ParameterError(
                        f"{origin}:{line}: duplicate key '{prefix}{key}' "
                        f"(first given on line {seen[key]})"
                    )
                seen[key] = line
                name = f"{prefix}{key}"
                lines[name] = line
                walk(v, name + ".")

    try:
        root = yaml.compose(text)
    except yaml.YAMLError:
        return lines
    if root is not None:
        walk(root, "")
    return lines


def _reject_duplicate_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``json.loads`` hook: a JSON object with a key given twice is an error."""
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKeyError(k)
        out[k] = v
    return out


class _DuplicateKeyError(ValueError):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _json_duplicate_line(text: str, key: str) -> int:
    """Line of the second occurrence of ``"key":`` in a JSON text (1 if not found)."""
    hits = [m.start() for m in re.finditer(rf'"{re.escape(key)}"\s*:', text)]
    return text.count("\n", 0, hits[1]) + 1 if len(hits) > 1 else 1


def _json_key_lines(text: str, origin: str) -> dict[str, int]:
    """Map dotted key paths of a JSON document to their 1-based lines.

    A JSON document is a YAML flow mapping, so YAML's composer gives every nested key its
    line (duplicates were refused by the JSON parser already); where it cannot read the text
    (JSON that YAML 1.1 rejects, e.g. tabs inside flow collections), the first line of each
    bare key name is the fallback.
    """
    lines = _yaml_key_lines(text, origin)
    if lines:
        return lines
    for n, line in enumerate(text.splitlines(), start=1):
        for m in re.finditer(r'"([^"\\]+)"\s*:', line):
            lines.setdefault(m.group(1), n)
    return lines


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for k, v in tree.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            flat.update(_flatten(v, name + "."))
        else:
            flat[name] = v
    return flat


def parse_parameter_text(
    text: str, origin: str, name: str, check: bool = True, base: Path | None = None
) -> ParameterSet:
    """Parse a YAML or JSON parameter document (see module docstring) and validate it.

    ``check=False`` skips :func:`validate` (the rules on values), for a caller that
    validates the set it finally builds; names, units and options are always checked.
    ``base``: the folder relative ``tyre_files`` paths start from (default: the folder
    of ``origin``).

    Raises
    ------
    ParameterError
        On syntax errors, unknown or missing keys, or any validation rule.
    """
    is_json = origin.endswith(".json")
    try:
        doc = (
            json.loads(text, object_pairs_hook=_reject_duplicate_pairs)
            if is_json
            else yaml.safe_load(text)
        )
    except _DuplicateKeyError as exc:
        line = _json_duplicate_line(text, exc.key)
        raise ParameterError(f"{origin}:{line}: duplicate key '{exc.key}'") from None
    except json.JSONDecodeError as exc:
        raise ParameterError(f"{origin}:{exc.lineno}: not valid JSON: {exc.msg}") from None
    except yaml.YAMLError as exc:
        raise ParameterError(yaml_syntax_error(origin, exc)) from None
    if not isinstance(doc, Mapping):
        raise ParameterError(f"{origin}: a parameter file must hold a mapping at its top level")
    key_lines = _json_key_lines(text, origin) if is_json else _yaml_key_lines(text, origin)

    if "parameters" in doc or "convention" in doc:
        unknown_meta = sorted(set(doc) - _META_KEYS)
        if unknown_meta:
            k = unknown_meta[0]
            raise ParameterError(
                f"{origin}:{key_lines.get(k, 1)}: unknown top-level key '{k}' "
                f"(allowed: {', '.join(sorted(_META_KEYS))})"
            )
        convention = doc.get("convention", "vehicle")
        if convention not in SCHEMAS:
            raise ParameterError(
                f"{origin}:{key_lines.get('convention', 1)}: unknown convention '{convention}' "
                f"(known: {', '.join(SCHEMAS)})"
            )
        raw = doc.get("parameters")
        if not isinstance(raw, Mapping):
            raise ParameterError(f"{origin}: 'parameters' must be a mapping of name to value")
        name = str(doc.get("name", name))
        source = str(doc.get("source", ""))
        prefix = "parameters."
        options = doc.get("options") or {}
        if not isinstance(options, Mapping):
            raise ParameterError(
                f"{origin}:{key_lines.get('options', 1)}: 'options' must be a "
                "mapping of name to value"
            )
        for k, v in options.items():
            _check_option(str(k), v, f"{origin}:{key_lines.get('options.' + str(k), 1)}: option")
        tyre_files = _tyre_files(doc.get("tyre_files"), origin, key_lines, base)
    else:
        convention, raw, source, prefix, options = "meijaard2007", doc, "", "", {}
        tyre_files = {}
    flat = _flatten(raw) if convention == "vehicle" else dict(raw)
    lines = {k: key_lines.get(prefix + k, key_lines.get(k.rsplit(".", 1)[-1], 1)) for k in flat}
    schema = schema_of(convention, flat)

    def where(k: str) -> str:
        return f"{origin}:{lines.get(k, 1)}"

    for k in flat:
        if k not in schema:
            raise ParameterError(
                f"{where(k)}: unknown parameter '{k}' for the {convention} convention"
                f"{_did_you_mean(k, schema)}"
            )
    if "rider.mass" in schema and BODIES + "upper_body.mass" in schema:
        k = next(k for k in flat if group_of(k) == "rider")
        raise ParameterError(
            f"{where(k)}: a rider is given either by its anthropometry (rider.mass, ...) or "
            "by its measured bodies (rider.bodies.*), not both"
        )
    missing = [k for k in schema if k not in flat]
    if missing:
        raise ParameterError(
            f"{origin}: missing parameter '{missing[0]}' ({schema[missing[0]].description}, "
            f"{schema[missing[0]].unit})"
            + (f" and {len(missing) - 1} more" if len(missing) > 1 else "")
        )
    values = {k: _as_float(flat[k], k, where(k)) for k in schema}
    pset = ParameterSet(
        name,
        convention,
        values,
        source,
        origin,
        lines,
        frozenset(),
        {str(k): str(v) for k, v in options.items()},
        tyre_files,
    )
    if tyre_files and not pset.has_tyres:
        raise ParameterError(
            f"{origin}:{key_lines.get('tyre_files', 1)}: tyre_files needs the tyre data "
            "(tyres.*: relaxation lengths and the linear law's stiffnesses)"
        )
    if pset.option("tyre") != "rigid" and not pset.has_tyres:
        raise ParameterError(
            f"{origin}: option tyre: {pset.option('tyre')} needs the tyre data (tyres.*)"
        )
    if pset.option("rider") != "rigid" and not pset.has_rider:
        raise ParameterError(
            f"{origin}: option rider: {pset.option('rider')} needs the rider parameters (rider.*)"
        )
    if pset.has_rider and pset.option("rider") not in pset.rider_fidelities:
        raise ParameterError(
            f"{origin}:{key_lines.get('options.rider', 1)}: option rider: "
            f"{pset.option('rider')} needs the anthropometric rider (rider.mass, ...); a rider "
            f"given by its measured bodies is {' or '.join(pset.rider_fidelities)}"
        )
    if check:
        validate(pset)
    return pset


def _tyre_files(
    raw: Any, origin: str, key_lines: Mapping[str, int], base: Path | None
) -> dict[str, str]:
    """``tyre_files: {rear: PATH, front: PATH}``: each a ``.tir`` file (MF 5.2/6.1), read
    and checked here (a malformed file is a ParameterError naming its file, line and key)."""
    if not raw:
        return {}
    at = f"{origin}:{key_lines.get('tyre_files', 1)}"
    if not isinstance(raw, Mapping):
        raise ParameterError(f"{at}: 'tyre_files' must map 'rear'/'front' to .tir paths")
    folder = Path(origin).parent if base is None else base
    out = {}
    for end, value in raw.items():
        where = f"{origin}:{key_lines.get(f'tyre_files.{end}', 1)}: tyre_files.{end}"
        if end not in ("rear", "front"):
            raise ParameterError(f"{where}: unknown wheel (known: rear, front)")
        if not isinstance(value, str) or not value:
            raise ParameterError(f"{where}: must be the path of a .tir file, got {value!r}")
        path = Path(value) if Path(value).is_absolute() else folder / value
        if not path.is_file():
            raise ParameterError(f"{where}: no such .tir file: {path}")
        try:
            load_magic_formula(path)
        except TirError as exc:  # the same one line (file:line: key ...), as a set error
            raise ParameterError(str(exc)) from None
        out[str(end)] = str(path.resolve())
    return out


def _check_option(key: str, val: Any, where: str) -> None:
    if key not in OPTIONS:
        raise ParameterError(f"{where} '{key}' is unknown (known: {', '.join(OPTIONS)})")
    if val not in OPTIONS[key]:
        raise ParameterError(
            f"{where} {key}: unknown value '{val}' (known: {', '.join(OPTIONS[key])})"
        )


# ----------------------------------------------------------------------------- validation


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


def validate(pset: ParameterSet) -> VehicleParameters:
    """Check every rule on a parameter set; raise :class:`ParameterError` on the first breach.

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
    conv = pset.convention
    M = conv == "meijaard2007"

    where = pset.where
    names = {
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
    if conv == "vehicle":
        _validate_groups(pset)
    vp = _with_rider(pset, vp)
    if vp.rider is not None:
        _check_as_built(pset, vp)
    return vp


def _check_as_built(pset: ParameterSet, vp: VehicleParameters) -> None:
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


def _validate_groups(pset: ParameterSet) -> None:
    """Rules of the optional suspension, rider and handlebar groups."""
    v, where = pset.values, pset.where

    def need(key: str, ok: bool, rule: str) -> None:
        if not ok:
            raise ParameterError(f"{where(key)}: parameter '{key}' {rule}, got {plain(v[key])}")

    for key in v:
        group, _, name = key.partition(".")
        if group == "tyres":
            if name.endswith(("cornering_stiffness", "relaxation_length")) or name in (
                "mf_shape",
                "mf_friction",
            ):
                need(key, v[key] > 0.0, "must be positive")
            elif name.endswith(("camber_stiffness", "pneumatic_trail")) or name in (
                "mf_camber_shape",
            ):
                need(key, v[key] >= 0.0, "must be >= 0")
            elif name in ("mf_curvature", "mf_camber_curvature"):
                need(key, v[key] <= 1.0, "must be <= 1 (Pacejka's curvature factor)")
            continue
        if group == "steering":
            need(key, v[key] >= 0.0, "must be >= 0")
            continue
        if group == "tyres_longitudinal":
            need(key, v[key] > 0.0, "must be positive")
            continue
        if group in ("compliance", "tyre_radial"):
            if name.endswith("stiffness"):
                need(key, v[key] > 0.0, "must be a positive stiffness")
            elif name.endswith("damping"):
                need(key, v[key] >= 0.0, "must be >= 0")
            continue
        if group == "aero":
            if name in ("air_density", "drag_area"):
                need(key, v[key] >= 0.0, "must be >= 0")
            continue
        if group not in ("suspension", "rider"):
            continue
        if name.endswith("stiffness"):
            need(
                key,
                v[key] > 0.0 if group == "suspension" else v[key] >= 0.0,
                "must be a positive stiffness" if group == "suspension" else "must be >= 0",
            )
        elif name.endswith("damping") or name.endswith("_mass"):
            need(key, v[key] >= 0.0, "must be >= 0")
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
    if "rider.mass" not in v:
        return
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


def _validate_measured_rider(pset: ParameterSet, need: Any) -> None:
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


# ----------------------------------------------------------------------------- conversion


def _body(mass: float, x: float, z: float, ixx: float, iyy: float, izz: float, ixz: float) -> Body:
    I = np.array([[ixx, 0.0, ixz], [0.0, iyy, 0.0], [ixz, 0.0, izz]])
    return Body(mass, np.array([x, 0.0, z]), I)


def vehicle_parameters(
    pset: ParameterSet, check: bool = True, with_rider: bool = True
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


def _with_rider(pset: ParameterSet, vp: VehicleParameters) -> VehicleParameters:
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


def _convert(pset: ParameterSet) -> VehicleParameters:
    """The set in the model frame, without its rider and without the rules."""
    v = pset.values
    if pset.convention == "meijaard2007":
        return VehicleParameters(
            name=pset.name,
            gravity=v["g"],
            wheelbase=v["w"],
            trail=v["c"],
            steer_axis_tilt=v["lam"],
            rear_wheel=Wheel(v["rR"], 0.0, v["mR"], v["IRxx"], v["IRyy"]),
            front_wheel=Wheel(v["rF"], 0.0, v["mF"], v["IFxx"], v["IFyy"]),
            rear_frame=_body(
                v["mB"], v["xB"], -v["zB"], v["IBxx"], v["IByy"], v["IBzz"], -v["IBxz"]
            ),
            front_frame=_body(
                v["mH"], v["xH"], -v["zH"], v["IHxx"], v["IHyy"], v["IHzz"], -v["IHxz"]
            ),
        )

    def wheel(p: str) -> Wheel:
        return Wheel(
            v[f"{p}.radius"],
            v[f"{p}.crown_radius"],
            v[f"{p}.mass"],
            v[f"{p}.i_diametral"],
            v[f"{p}.i_spin"],
        )

    def body(p: str) -> Body:
        return _body(
            *(v[f"{p}.{k}"] for k in ("mass", "com_x", "com_z", "ixx", "iyy", "izz", "ixz"))
        )

    def group(prefix: str) -> dict[str, float] | None:
        out = {k[len(prefix) + 1 :]: x for k, x in v.items() if k.startswith(prefix + ".")}
        return out or None

    return VehicleParameters(
        name=pset.name,
        gravity=v["gravity"],
        wheelbase=v["wheelbase"],
        trail=v["trail"],
        steer_axis_tilt=v["steer_axis_tilt"],
        rear_wheel=wheel("rear_wheel"),
        front_wheel=wheel("front_wheel"),
        rear_frame=body("rear_frame"),
        front_frame=body("front_frame"),
        suspension=group("suspension"),
        tyres=group("tyres"),
        steering_damper=v.get("steering.damper", 0.0),
        handlebar=group("handlebar"),
        tyre_files=dict(pset.tyre_files) or None,
        fork_bending=group("compliance.fork_bending"),
        frame_twist=group("compliance.frame_twist"),
        tyre_radial=group("tyre_radial"),
        tyres_longitudinal=group("tyres_longitudinal"),
        aero=group("aero"),
    )


# ----------------------------------------------------------------------------- registry


def _data_dir() -> Path:
    return Path(str(resources.files("motorider_pin") / "data"))


def available_sets() -> list[str]:
    """Names of the shipped parameter sets."""
    return sorted(p.stem for p in _data_dir().glob("*.yaml"))


def load_parameter_set(name_or_path: str | Path, check: bool = True) -> ParameterSet:
    """Load a shipped set by name, or a YAML/JSON parameter file by path, validated.

    ``check=False``: see :func:`parse_parameter_text`.

    Raises
    ------
    ParameterError
        If the name is neither a shipped set nor a readable file (the message lists the
        shipped names), or the file breaks a rule.
    """
    text_name = str(name_or_path)
    path = Path(text_name)
    if text_name in available_sets():
        path = _data_dir() / f"{text_name}.yaml"
    elif not path.is_file():
        raise ParameterError(
            f"unknown model '{text_name}': not a shipped set ({', '.join(available_sets())}) "
            "and not a parameter file"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{path}: cannot read parameter file: {exc}") from None
    origin = path.name if path.parent == _data_dir() else str(path)
    return parse_parameter_text(text, origin, path.stem, check, base=path.parent)
