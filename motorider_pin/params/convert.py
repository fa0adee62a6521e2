"""The conversion of a parameter set to the model frame (REP-103): wheels, bodies and the
two-wheeler as the description is made of them.

The benchmark axes are the REP-103 axes rotated by pi about x: ``y -> -y``, ``z -> -z``.
Positions ``(x, z)`` become ``(x, -z)``; an inertia ``I`` becomes ``R I R^T`` with
``R = diag(1, -1, -1)``, which keeps the diagonal and flips the sign of ``Ixz``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motorider_pin.params.schema import SetValues
from motorider_pin.rider.anthropometry import RigidBody
from motorider_pin.rider.posture import RiderModel

__all__ = ["Body", "VehicleParameters", "Wheel"]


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


def _body(mass: float, x: float, z: float, ixx: float, iyy: float, izz: float, ixz: float) -> Body:
    I = np.array([[ixx, 0.0, ixz], [0.0, iyy, 0.0], [ixz, 0.0, izz]])
    return Body(mass, np.array([x, 0.0, z]), I)


def _convert(pset: SetValues) -> VehicleParameters:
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
