"""A vehicle's numeric model data as one parameter vector, for graphs built once.

:class:`ParametricModel` lists every number of a built vehicle that its parameter set
decides — the URDF's parameter-dependent joint origins, link inertials and rider joint axes
(:func:`~motorider_pin.description.urdf.urdf_fields`), gravity, the wheels' contact radii, the
passive stiffness and damping matrices, the rider's hand-closure points and axes, and the
tyre laws' coefficients — and gives them as CasADi symbols (:attr:`ParametricModel.symbols`)
to :class:`~motorider_pin.model.twin.CasadiTwin` (through :meth:`ParametricModel.twin_parameters`)
and to :class:`~motorider_pin.dynamics.reduced.ReducedDynamics`, whose graphs then serve every
point.

At a point, :meth:`ParametricModel.values` evaluates the same Python pipeline as
:func:`~motorider_pin.build_vehicle` up to, but not including, the xacro rendering and the
URDF parsing (parameters → rider posture and lumping → xacro mapping → derived geometry),
so the graph's input is exactly what the URDF would hold. The joint tree, the coordinate
roles and the loop closures' choice of dependent coordinates are the template vehicle's; a
point whose description would have another structure raises :class:`ValueError`.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import casadi as ca
import numpy as np
import pinocchio as pin

from motorider_pin.description.urdf import urdf_fields, xacro_mapping
from motorider_pin.model.contact import WheelContact
from motorider_pin.model.twin import TwinParameters
from motorider_pin.model.vehicle import Vehicle, passive_matrices
from motorider_pin.params.convert import VehicleParameters
from motorider_pin.params.schema import AERO_KEYS
from motorider_pin.params.sets import ParameterSet
from motorider_pin.params.validate import vehicle_parameters

__all__ = ["ParametricModel"]

_UNALIGNED = ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned")


def _ry(pitch: Any) -> Any:
    """Rotation about y (URDF ``rpy = (0, pitch, 0)``); the constant identity at 0."""
    if isinstance(pitch, int) and pitch == 0:
        return ca.DM.eye(3)
    c, s = ca.cos(pitch), ca.sin(pitch)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


class ParametricModel:
    """The parameter-dependent numbers of a vehicle as a vector of CasADi symbols.

    Parameters
    ----------
    vehicle : Vehicle
        The template, built by :func:`~motorider_pin.build_vehicle`: its joint tree, roles,
        closures and options hold at every point.

    Attributes
    ----------
    template : Vehicle
        The template vehicle.
    names : tuple of str
        One name per parameter entry (``origin.steer[0]``, ``inertial.front_frame[4]``...).
    symbols : casadi.SX
        The parameter vector, ``len(names)`` x 1.
    """

    def __init__(self, vehicle: Vehicle) -> None:
        self.template = vehicle
        fields = self._fields(vehicle.parameters, vehicle.vp)
        # Entries fixed by the description (integer 0) stay constants; others are symbols.
        self._layout: dict[str, list[int | None]] = {}
        names: list[str] = []
        for key, entries in fields.items():
            slots: list[int | None] = []
            for k, value in enumerate(entries):
                if type(value) is int:
                    slots.append(None)
                else:
                    slots.append(len(names))
                    names.append(f"{key}[{k}]")
            self._layout[key] = slots
        self._constants = {
            key: [v if type(v) is int else 0 for v in entries] for key, entries in fields.items()
        }
        self.names = tuple(names)
        self.symbols = ca.SX.sym("p", len(names))
        model = vehicle.model
        kinds = {str(model.names[j]): model.joints[j].shortname() for j in range(1, model.njoints)}
        # Axes of axis-aligned joints are structure (Pinocchio's joint type), not parameters.
        self._fixed_axes = {
            name: np.asarray(axis, dtype=float)
            for name, axis in fields_axes(fields).items()
            if kinds.get(name) not in _UNALIGNED
        }
        self._check_structure(fields)

    # ------------------------------------------------------------------ numbers
    def _fields(self, pset: ParameterSet, vp: VehicleParameters) -> dict[str, list[Any]]:
        """Every parameter-dependent number of the vehicle at ``pset``, by field."""
        urdf = urdf_fields(xacro_mapping(vp, visuals=False))
        out: dict[str, list[Any]] = {"gravity": [float(vp.gravity)]}
        for end, w in (("rear", vp.rear_wheel), ("front", vp.front_wheel)):
            out[f"contact.{end}"] = [float(w.radius), float(w.crown_radius)]
        for kind in ("origins", "inertials", "axes"):
            for name, entries in urdf[kind].items():
                out[f"{kind}.{name}"] = list(entries)
        K, C = passive_matrices(pset, vp, self.template.q_names)
        out["passive.K"] = [float(x) for x in K.ravel()]
        out["passive.C"] = [float(x) for x in C.ravel()]
        for spec in vp.rider.closures if vp.rider is not None else ():
            out[f"closure.{spec.name}"] = [*map(float, spec.point), *map(float, spec.axis)]
        if vp.aero:
            out["aero"] = [float(vp.aero[k]) for k in AERO_KEYS]
        if self.template.tyre != "rigid":
            for key, value in sorted(vp.tyres.items()):
                out[f"tyre.{key}"] = [float(value)]
            if self.template.tyre_slip == "combined":
                for key, value in sorted((vp.tyres_longitudinal or {}).items()):
                    out[f"tyre_longitudinal.{key}"] = [float(value)]
        return out

    def _check_structure(self, fields: dict[str, list[Any]]) -> None:
        if list(fields) != list(self._layout) or any(
            len(fields[k]) != len(self._layout[k])
            or any(
                (type(v) is int) != (s is None)
                for v, s in zip(fields[k], self._layout[k], strict=True)
            )
            for k in fields
        ):
            raise ValueError("the point's description has another structure than the template")
        for name, axis in self._fixed_axes.items():
            if not np.array_equal(np.asarray(fields[f"axes.{name}"], dtype=float), axis):
                raise ValueError(f"joint {name}: an axis-aligned joint's axis changed")

    def values(self, pset: ParameterSet, vp: VehicleParameters | None = None) -> np.ndarray:
        """The parameter vector at a validated parameter set (SI units).

        Raises
        ------
        ValueError
            If the point's description has another structure than the template's.
        """
        if dict(pset.options) != dict(self.template.parameters.options):
            raise ValueError(
                "the point's description has another structure than the template "
                f"(options {dict(pset.options)} vs {dict(self.template.parameters.options)})"
            )
        vp = vehicle_parameters(pset, check=False) if vp is None else vp
        fields = self._fields(pset, vp)
        self._check_structure(fields)
        out = np.empty(len(self.names))
        for key, slots in self._layout.items():
            for value, slot in zip(fields[key], slots, strict=True):
                if slot is not None:
                    out[slot] = value
        return out

    def point_vehicle(self, pset: ParameterSet, vp: VehicleParameters | None = None) -> Vehicle:
        """The template vehicle with the point's parameters, contacts, forward-speed scale and
        passive matrices (its ``model`` and ``urdf`` stay the template's: same joint tree)."""
        vp = vehicle_parameters(pset, check=False) if vp is None else vp
        veh = self.template
        wheels = {"rear": vp.rear_wheel, "front": vp.front_wheel}
        contacts = tuple(
            dataclasses.replace(
                c, radius=wheels[c.name].radius, crown_radius=wheels[c.name].crown_radius
            )
            for c in veh.contacts
        )
        K, C = passive_matrices(pset, vp, veh.q_names)
        return dataclasses.replace(
            veh,
            parameters=pset,
            vp=vp,
            contacts=contacts,
            forward_speed_scale=1.0 / vp.rear_wheel.radius,
            passive_stiffness=K,
            passive_damping=C,
        )

    # ------------------------------------------------------------------ expressions
    def field(self, key: str, p: Any | None = None) -> Any:
        """One field as a column of expressions of ``p`` (SX or MX; default :attr:`symbols`)."""
        p = self.symbols if p is None else p
        slots = self._layout[key]
        first = slots[0]
        if first is not None and slots == list(range(first, first + len(slots))):
            return p[first : first + len(slots)]
        consts = self._constants[key]
        pieces = [p[s] if s is not None else c for s, c in zip(slots, consts, strict=True)]
        return ca.vertcat(*pieces)

    def has(self, key: str) -> bool:
        """Whether the vehicle has this field."""
        return key in self._layout

    def contacts(self, p: Any | None = None) -> tuple[WheelContact, ...]:
        """The template's wheel contacts with symbolic radii."""
        out = []
        for c in self.template.contacts:
            r = self.field(f"contact.{c.name}", p)
            out.append(dataclasses.replace(c, radius=r[0], crown_radius=r[1]))
        return tuple(out)

    def forward_speed_scale(self, p: Any | None = None) -> Any:
        """``1 / r_R`` [rad/m]."""
        return 1.0 / self.field("contact.rear", p)[0]

    def passive(self, p: Any) -> tuple[Any, Any]:
        """Stiffness and damping matrices (n x n) as expressions of ``p``."""
        n = self.template.nv
        # Row-major in the field, CasADi reshapes column-major: transpose back.
        return tuple(ca.reshape(self.field(f"passive.{k}", p), n, n).T for k in ("K", "C"))

    def closure(self, name: str, p: Any | None = None) -> tuple[Any, Any]:
        """A hand closure's grip point [m] and axis (world, design) as expressions."""
        f = self.field(f"closure.{name}", p)
        return f[0:3], f[3:6]

    def tyre_values(self, p: Any) -> dict[str, Any]:
        """The tyre group's coefficients (``vp.tyres`` keys) as expressions of ``p``."""
        return {
            key.partition(".")[2]: self.field(key, p)[0]
            for key in self._layout
            if key.startswith("tyre.")
        }

    def longitudinal_values(self, p: Any) -> dict[str, Any] | None:
        """The ``tyres_longitudinal`` group's values as expressions of ``p`` (None without)."""
        out = {
            key.partition(".")[2]: self.field(key, p)[0]
            for key in self._layout
            if key.startswith("tyre_longitudinal.")
        }
        return out or None

    def twin_parameters(self) -> TwinParameters:
        """Placements, inertias, axes and gravity of the template's joints, as Pinocchio
        reads them from the URDF: placement ``(Ry(pitch), xyz)``; a link's inertia on the
        joint that carries it, lever = inertial origin, rotation ``Ry I Ry^T``."""
        model = self.template.model
        p = self.symbols
        placements, inertias, axes = {}, {}, {}
        for key in self._layout:
            kind, _, name = key.partition(".")
            if kind == "origins":
                f = self.field(key, p)
                placements[name] = (_ry(self._pitch(key, f)), f[0:3])
            elif kind == "inertials":
                frame = model.frames[model.getFrameId(name, pin.FrameType.BODY)]
                if not frame.placement.isIdentity():
                    raise ValueError(f"link {name}: its frame is not its joint's")
                joint = str(model.names[frame.parentJoint])
                if joint in inertias:
                    raise ValueError(f"joint {joint} carries two links with inertials")
                f = self.field(key, p)
                R = _ry(self._pitch(key, f))
                I = ca.vertcat(
                    ca.horzcat(f[5], f[6], f[7]),
                    ca.horzcat(f[6], f[8], f[9]),
                    ca.horzcat(f[7], f[9], f[10]),
                )
                inertias[joint] = (f[4], f[0:3], ca.mtimes([R, I, R.T]))
            elif kind == "axes" and name not in self._fixed_axes:
                axes[name] = self.field(key, p)
        down = ca.vertcat(0, 0, -self.field("gravity", p)[0])
        road = self.template.road  # gravity in the road frame (motorider_pin.model.road)
        if road is not None:
            down = ca.DM(road.rotation.T) @ down
        return TwinParameters(p, placements, inertias, axes, down)

    def _pitch(self, key: str, f: Any) -> Any:
        # A structural zero pitch keeps the rotation a sparse constant.
        return 0 if self._layout[key][3] is None else f[3]


def fields_axes(fields: dict[str, list[Any]]) -> dict[str, list[Any]]:
    """The ``axes.*`` fields by joint name."""
    return {k.partition(".")[2]: v for k, v in fields.items() if k.startswith("axes.")}
