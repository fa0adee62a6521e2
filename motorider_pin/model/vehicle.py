"""The vehicle: parameters → URDF → ``pinocchio.Model``, named coordinates, contacts, roles.

There is one way to build a model, :func:`build_vehicle`. The coordinate *roles* drive the
minimal-coordinate linearisation (:mod:`motorider_pin.dynamics.reduced`):

* dependent coordinates — fixed by the holonomic contact constraints (rear-frame height and
  pitch);
* cyclic coordinates — those the dynamics does not depend on (ground-plane position, yaw,
  wheel spin angles on flat ground with axisymmetric wheels);
* independent speeds — roll, steer and rear-wheel spin rates; all other speeds follow from
  the rolling constraints;
* the forward speed is set through the rear wheel's spin rate, ``omega = V / r_R``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from motorider_pin.description.urdf import render_urdf
from motorider_pin.model.contact import WheelContact
from motorider_pin.model.road import Road
from motorider_pin.params.convert import VehicleParameters
from motorider_pin.params.parse import load_parameter_set
from motorider_pin.params.schema import ParameterError
from motorider_pin.params.sets import ParameterSet
from motorider_pin.params.validate import vehicle_parameters
from motorider_pin.rider.posture import HandClosure

__all__ = ["Closure", "Vehicle", "build_vehicle", "passive_forces", "passive_matrices"]

#: Speeds that the rolling constraints determine (one per velocity row of the two wheels).
ROLLING_DEPENDENT_SPEEDS = ("x", "y", "z", "yaw", "pitch", "front_wheel")
#: With tyre forces only the normal and longitudinal rows remain: the ground-plane lateral
#: speed and the yaw rate become free.
TYRE_DEPENDENT_SPEEDS = ("x", "z", "pitch", "front_wheel")
#: With longitudinal slip too only the normal rows remain: the forward speed and the front
#: wheel's spin become free (the rear wheel's is the forward-speed joint already).
SLIP_DEPENDENT_SPEEDS = ("z", "pitch")
#: Coordinates of the optional compliance joints and their mode-naming groups.
COMPLIANCE_GROUPS = {
    "frame_twist": "steer",
    "fork_bending": "steer",
    "rear_tyre": "suspension",
    "front_tyre": "suspension",
}
#: Trunk coordinates a Table-1 revolute hand closure may have to lock, in preference order.
_TRUNK = (
    "lower_body_yaw",
    "lower_body_roll",
    "waist_lean",
    "lower_body_pitch",
    "pelvis_y",
    "pelvis_x",
)


@dataclass(frozen=True)
class Closure:
    """A loop closure between a point of joint ``joint_a``'s body and one of ``joint_b``'s.

    ``spherical``: the two points coincide (3 rows). ``revolute``: also the axes ``axis_a``
    and ``axis_b`` stay parallel (2 more rows, against ``perp_b``). Points and axes are in
    the joints' local frames [m]; ``dependent`` are the coordinates solved from it.
    """

    name: str
    kind: str
    joint_a: str
    point_a: np.ndarray
    axis_a: np.ndarray
    joint_b: str
    point_b: np.ndarray
    perp_b: np.ndarray
    dependent: tuple[str, ...]

    @property
    def rows(self) -> int:
        """Number of scalar constraints."""
        return 3 if self.kind == "spherical" else 5


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A built vehicle. Construct with :func:`build_vehicle`.

    Attributes
    ----------
    parameters : ParameterSet
        The validated parameter set it was built from (its own convention).
    vp : VehicleParameters
        The same, in the model frame (REP-103).
    urdf : str
        The URDF text rendered from the xacro description.
    model : pinocchio.Model
        The multibody model; every joint is 1-DOF, so ``nq == nv``.
    q_names : tuple of str
        One name per coordinate (= joint name), in Pinocchio's order.
    contacts : tuple of WheelContact
        Wheel–ground contacts (rear, front).
    dependent_coordinates, cyclic_coordinates, independent_speeds : tuple of str
        Coordinate roles (see module docstring).
    forward_speed_joint : str
        Independent speed that sets the forward speed ``V`` [m/s].
    forward_speed_scale : float
        ``v[forward_speed_joint] = forward_speed_scale * V`` [rad/m].
    inputs : dict of str to str
        Named inputs (generalised forces) and the joint each acts on, e.g.
        ``{"roll_torque": "roll", "steer_torque": "steer"}`` [N m] (``_force`` [N] on a
        prismatic joint).
    q0 : numpy.ndarray, shape (nq,)
        Reference configuration: upright, straight, design geometry [m, rad].
    closures : tuple of Closure
        Loop closures (the rider's hands on the grips).
    passive_stiffness, passive_damping : numpy.ndarray, shape (nv, nv)
        Passive spring-dampers: ``tau_p = -K (q - q0) - C v + preload`` [SI].
    passive_preload : numpy.ndarray, shape (nv,)
        Constant part of the passive forces: the rider joints' gravity load in the design
        posture, so that the posture is held [N m, N].
    coordinate_groups : dict of str to str
        A group label per coordinate, used to name modes (``rider lean``, ``suspension``...).
    tyre : str
        ``rigid`` (rolling without slip), ``linear`` or ``magic_formula`` (lateral forces from
        side slip and camber, with relaxation).
    road : Road or None
        The road the model lives on (its frame; gravity rotated by slope and bank, wheels on
        its surface); None: flat, level ground.
    """

    parameters: ParameterSet
    vp: VehicleParameters
    urdf: str
    model: pin.Model
    q_names: tuple[str, ...]
    contacts: tuple[WheelContact, ...]
    dependent_coordinates: tuple[str, ...]
    cyclic_coordinates: tuple[str, ...]
    independent_speeds: tuple[str, ...]
    forward_speed_joint: str
    forward_speed_scale: float
    inputs: Mapping[str, str]
    q0: np.ndarray
    closures: tuple[Closure, ...] = ()
    passive_stiffness: np.ndarray | None = None
    passive_damping: np.ndarray | None = None
    passive_preload: np.ndarray | None = None
    coordinate_groups: Mapping[str, str] = field(default_factory=dict)
    tyre: str = "rigid"
    road: Road | None = None

    @property
    def fidelity(self) -> str:
        """Rider fidelity: ``rigid``, ``upper_body`` or ``biomechanical`` (``none``: no rider)."""
        return self.parameters.option("rider") if self.parameters.has_rider else "none"

    def passive_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Passive spring-damper generalised forces [N m, N], shape (nv,)."""
        return passive_forces(
            self.passive_stiffness, self.passive_damping, self.passive_preload, q, self.q0, v
        )

    @property
    def tyre_slip(self) -> str:
        """The wheels' tangential contact: ``lateral`` (rolling, no longitudinal slip) or
        ``combined`` (longitudinal slip and force, option ``tyre_slip``)."""
        return self.parameters.option("tyre_slip")

    @property
    def tyre_load(self) -> str:
        """Normal loads of the tyre laws: ``static`` or ``dynamic`` (option ``tyre_load``)."""
        return self.parameters.option("tyre_load")

    @property
    def name(self) -> str:
        """Name of the parameter set."""
        return self.parameters.name

    @property
    def nv(self) -> int:
        """Number of speeds (= number of coordinates)."""
        return self.model.nv

    def index(self, name: str) -> int:
        """Index in q (and v) of a named coordinate."""
        try:
            return self.q_names.index(name)
        except ValueError:
            raise KeyError(
                f"unknown coordinate '{name}' (known: {', '.join(self.q_names)})"
            ) from None

    def indices(self, names: tuple[str, ...] | list[str]) -> list[int]:
        """Indices of several named coordinates."""
        return [self.index(n) for n in names]

    def joint_id(self, name: str) -> int:
        """Pinocchio joint id of a named joint."""
        return self.model.getJointId(name)

    def total_mass(self) -> float:
        """Total mass [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))


def build_vehicle(
    model: str | Path | ParameterSet,
    overrides: Mapping[str, float] | None = None,
    rider: str | None = None,
    hand_closure: str | None = None,
    tyre: str | None = None,
    tyre_load: str | None = None,
    tyre_slip: str | None = None,
    road: Road | None = None,
) -> Vehicle:
    """Build a vehicle from a shipped set name, a parameter file, or a parameter set.

    Parameters
    ----------
    model : str, pathlib.Path or ParameterSet
        Shipped name (see :func:`motorider_pin.params.parse.available_sets`), file path, or set.
    overrides : mapping of str to float, optional
        Parameter values replacing those of the set (names in the set's own convention).
    rider : str, optional
        Rider fidelity overriding the set's option: ``rigid``, ``upper_body``,
        ``biomechanical``.
    hand_closure : str, optional
        ``spherical`` or ``revolute`` (biomechanical rider's hands on the grips).
    tyre : str, optional
        ``rigid``, ``linear`` or ``magic_formula``, overriding the set's option.
    tyre_load : str, optional
        ``static`` or ``dynamic`` normal loads in the tyre laws, overriding the set's option.
    tyre_slip : str, optional
        ``lateral`` (rolling) or ``combined`` (longitudinal slip), overriding the set's option.
    road : Road, optional
        The road (:mod:`motorider_pin.model.road`): the model lives in its frame, with gravity
        rotated by its slope and bank (the rider's posture preload is the design posture's
        gravity load on it), and the wheels roll on its surface. None (or a flat road): flat,
        level ground.

    Raises
    ------
    motorider_pin.params.schema.ParameterError
        On an unknown name or file, a parameter breaking a rule, an unknown rider fidelity,
        or a loop closure that is over-constrained or cannot be closed.
    """
    options = {"rider": rider, "hand_closure": hand_closure, "tyre": tyre,
               "tyre_load": tyre_load, "tyre_slip": tyre_slip}
    pset = _configured(model, overrides, options)
    # Validated once, the rider built once: what it checked is what the description renders.
    vp = vehicle_parameters(pset)
    urdf = render_urdf(vp)
    road = None if road is None or road.is_flat else road
    pmodel = _pinocchio_model(urdf, vp, road)
    q_names = tuple(pmodel.names[1:])
    q0 = np.zeros(pmodel.nv)
    idx = {name: i for i, name in enumerate(q_names)}
    K, C = passive_matrices(pset, vp, q_names)
    groups = _coordinate_groups(vp, idx)
    rider_coords, closures = _rider_joints(pset, vp, pmodel, q0, idx, groups)
    preload = _preload(pmodel, q0, rider_coords, idx)
    dependent_q = ("z", "pitch", *(c for cl in closures for c in cl.dependent))
    dependent_v = _dependent_speeds(pset, vp, closures)
    return Vehicle(
        parameters=pset,
        vp=vp,
        urdf=urdf,
        model=pmodel,
        q_names=q_names,
        contacts=_contacts(vp),
        dependent_coordinates=dependent_q,
        cyclic_coordinates=("x", "y", "yaw", "rear_wheel", "front_wheel"),
        independent_speeds=tuple(c for c in q_names if c not in dependent_v),
        forward_speed_joint="rear_wheel",
        forward_speed_scale=1.0 / vp.rear_wheel.radius,
        inputs=_inputs(pmodel, rider_coords),
        q0=q0,
        closures=closures,
        passive_stiffness=K,
        passive_damping=C,
        passive_preload=preload,
        coordinate_groups=groups,
        tyre=pset.option("tyre"),
        road=road,
    )


def _configured(
    model: str | Path | ParameterSet,
    overrides: Mapping[str, float] | None,
    options: Mapping[str, str | None],
) -> ParameterSet:
    """The set read (unvalidated), its options (None: the set's) and overrides applied."""
    pset = model if isinstance(model, ParameterSet) else load_parameter_set(model, check=False)
    if any(o is not None for o in options.values()):
        pset = pset.with_options(**options)
    if overrides:
        pset = pset.with_overrides(overrides, check=False)
    return pset


def _pinocchio_model(urdf: str, vp: VehicleParameters, road: Road | None) -> pin.Model:
    """The description as a Pinocchio model, gravity [m/s^2] in the road's frame."""
    pmodel = pin.buildModelFromXML(urdf)
    down = np.array([0.0, 0.0, -vp.gravity]) if road is None else road.gravity(vp.gravity)
    pmodel.gravity = pin.Motion(down, np.zeros(3))
    if pmodel.nq != pmodel.nv:
        raise RuntimeError("every joint of the description must be 1-DOF (nq == nv)")
    return pmodel


def _contacts(vp: VehicleParameters) -> tuple[WheelContact, WheelContact]:
    """The wheels' contacts: radius, crown radius [m], and the radial tyre joint if any."""
    tread = ("rear_tyre", "front_tyre") if vp.tyre_radial else (None, None)
    return (
        WheelContact(
            "rear", "rear_wheel", vp.rear_wheel.radius, vp.rear_wheel.crown_radius, tread[0]
        ),
        WheelContact(
            "front", "front_wheel", vp.front_wheel.radius, vp.front_wheel.crown_radius, tread[1]
        ),
    )


def _coordinate_groups(vp: VehicleParameters, idx: Mapping[str, int]) -> dict[str, str]:
    """The mode-naming group of the two-wheeler's coordinates (the rider's are added later)."""
    groups = {"roll": "roll", "steer": "steer"}
    if vp.suspension:
        groups.update(front_suspension="suspension", rear_suspension="suspension")
    # Mode naming: the structural compliances move the front assembly laterally (steer
    # family); the tyre springs are in-plane (the suspension family: wheel hop).
    for name, group in COMPLIANCE_GROUPS.items():
        if name in idx:
            groups[name] = group
    return groups


def _rider_joints(
    pset: ParameterSet,
    vp: VehicleParameters,
    pmodel: pin.Model,
    q0: np.ndarray,
    idx: Mapping[str, int],
    groups: dict[str, str],
) -> tuple[tuple[str, ...], tuple[Closure, ...]]:
    """The rider's coordinates and its hand closures resolved (none without a rider); the
    coordinates' groups are added to ``groups``."""
    if vp.rider is None:
        return (), ()
    groups.update(vp.rider.coordinate_groups)
    return vp.rider.coordinates, _closures(pset, pmodel, q0, vp.rider.closures, idx)


def _preload(
    pmodel: pin.Model, q0: np.ndarray, rider_coords: tuple[str, ...], idx: Mapping[str, int]
) -> np.ndarray:
    """Preload: rider joints carry their gravity load in the design posture [N m, N]."""
    preload = np.zeros(pmodel.nv)
    if rider_coords:
        data = pmodel.createData()
        g = pin.computeGeneralizedGravity(pmodel, data, q0)
        preload[[idx[c] for c in rider_coords]] = g[[idx[c] for c in rider_coords]]
    return preload


def _dependent_speeds(
    pset: ParameterSet, vp: VehicleParameters, closures: tuple[Closure, ...]
) -> tuple[str, ...]:
    """The speeds the rolling (or slip) constraints and the closures determine."""
    rolling = ROLLING_DEPENDENT_SPEEDS if pset.option("tyre") == "rigid" else TYRE_DEPENDENT_SPEEDS
    if pset.option("tyre_slip") == "combined":
        _check_slip(pset, vp)
        rolling = SLIP_DEPENDENT_SPEEDS
    return rolling + tuple(c for cl in closures for c in cl.dependent)


def _inputs(pmodel: pin.Model, rider_coords: tuple[str, ...]) -> dict[str, str]:
    """Input names and the coordinate each acts on: roll and steer torques, and a torque (or
    force, for a prismatic joint) at every rider joint."""
    inputs = {"roll_torque": "roll", "steer_torque": "steer"}
    for c in rider_coords:
        kind = (
            "force"
            if pmodel.joints[pmodel.getJointId(c)].shortname().startswith("JointModelP")
            else "torque"
        )
        inputs[f"{c}_{kind}"] = c
    return inputs


def _check_slip(pset: ParameterSet, vp: VehicleParameters) -> None:
    """Longitudinal slip needs a tyre model and, per wheel, a longitudinal law: a ``.tir``
    file (magic formula) or the ``tyres_longitudinal`` group."""
    tyre = pset.option("tyre")
    if tyre == "rigid":
        raise ParameterError(
            f"{pset.origin}: option tyre_slip: combined needs a tyre model (tyre: linear or "
            "magic_formula)"
        )
    files = (vp.tyre_files or {}) if tyre == "magic_formula" else {}
    if vp.tyres_longitudinal is None and not {"rear", "front"} <= set(files):
        raise ParameterError(
            f"{pset.origin}: option tyre_slip: combined needs the longitudinal tyre data "
            "(tyres_longitudinal.*, or tyre_files for both wheels with magic_formula)"
        )


def passive_forces(K, C, preload, q, q0, v):
    """Passive spring-damper generalised forces ``-K (q - q0) - C v + preload`` [N m, N]
    (NumPy arrays or CasADi expressions)."""
    return -K @ (q - q0) - C @ v + preload


def passive_matrices(
    pset: ParameterSet, vp: VehicleParameters, q_names: tuple[str, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping matrices of the passive spring-dampers (suspension, steering
    damper, frame twist, fork bending, radial tyres, rider joints),
    ``tau_p = -K (q - q0) - C v`` [SI], shape (nv, nv) each."""
    n = len(q_names)
    idx = {name: i for i, name in enumerate(q_names)}
    K, C = np.zeros((n, n)), np.zeros((n, n))

    def add(coefficients: Mapping[str, float], k: float, c: float) -> None:
        vec = np.zeros(n)
        for name, coef in coefficients.items():
            vec[idx[name]] = coef
        K[:] += k * np.outer(vec, vec)
        C[:] += c * np.outer(vec, vec)

    if vp.steering_damper:
        add({"steer": 1.0}, 0.0, vp.steering_damper)
    if vp.suspension:
        s = vp.suspension
        add({"front_suspension": 1.0}, s["front_stiffness"], s["front_damping"])
        # Wheel rate to swingarm rate: the wheel moves by pivot_x * angle (small angles).
        L2 = s["rear_pivot_x"] ** 2
        add({"rear_suspension": 1.0}, s["rear_stiffness"] * L2, s["rear_damping"] * L2)
    for group, joint in ((vp.frame_twist, "frame_twist"), (vp.fork_bending, "fork_bending")):
        if group:
            add({joint: 1.0}, group["stiffness"], group["damping"])
    if vp.tyre_radial:
        for end in ("rear", "front"):
            t = vp.tyre_radial
            add({f"{end}_tyre": 1.0}, t[f"{end}_stiffness"], t[f"{end}_damping"])
    if vp.rider is not None:
        scale = pset.values.get("rider.joint_stiffness_scale", 1.0)
        for el in vp.rider.passive:
            add(el.coefficients, (scale if el.scaled else 1.0) * el.stiffness, el.damping)
    return K, C


def _closures(
    pset: ParameterSet, model: pin.Model, q0: np.ndarray, specs, idx
) -> tuple[Closure, ...]:
    """Resolve the rider's hand closures and choose the coordinates each one determines.

    Raises
    ------
    ParameterError
        If the constraints cannot be solved for coordinates of the rider (over-constrained,
        or singular: e.g. an arm stretched straight).
    """
    if not specs:
        return ()
    data = model.createData()
    pin.forwardKinematics(model, data, q0)
    pin.computeJointJacobians(model, data, q0)
    steer = model.getJointId("steer")
    resolved, rows = [], []
    for spec in specs:
        ja = model.frames[model.getFrameId(spec.link)].parentJoint
        G = np.array(spec.point)
        Ma, Mb = data.oMi[ja], data.oMi[steer]
        axis = np.array(spec.axis)
        perp = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # perpendicular to the grip (y)
        Ja = pin.getJointJacobian(model, data, ja, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        Jb = pin.getJointJacobian(model, data, steer, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        J = (Ja[:3] - pin.skew(G - Ma.translation) @ Ja[3:]) - (
            Jb[:3] - pin.skew(G - Mb.translation) @ Jb[3:]
        )
        if spec.kind == "revolute":
            J = np.vstack([J, np.cross(axis, perp) @ (Ja[3:] - Jb[3:])])
        rows.append(J)
        resolved.append((spec, ja, Ma, Mb, axis, perp))
    J = np.vstack(rows)
    chosen, per_closure = _dependent_coordinates(pset, [spec for spec, *_ in resolved], J, idx)
    Jd = J[:, [idx[c] for c in chosen]]
    sv = np.linalg.svd(Jd, compute_uv=False)
    if sv[-1] < 1e-6 * sv[0]:
        raise ParameterError(
            f"{pset.where('handlebar.x')}: singular loop closure (condition {sv[0] / sv[-1]:.2g}):"
            " an arm is (nearly) stretched straight or its joints are aligned"
        )
    out = []
    for (spec, ja, Ma, Mb, axis, perp), dep in zip(resolved, per_closure, strict=True):
        out.append(
            Closure(
                name=spec.name,
                kind=spec.kind,
                joint_a=model.names[ja],
                point_a=Ma.actInv(np.array(spec.point)),
                axis_a=Ma.rotation.T @ axis,
                joint_b="steer",
                point_b=Mb.actInv(np.array(spec.point)),
                perp_b=(Mb.rotation.T @ perp.T).T,
                dependent=dep,
            )
        )
    return tuple(out)


def _dependent_coordinates(
    pset: ParameterSet, specs: list[HandClosure], J: np.ndarray, idx: Mapping[str, int]
) -> tuple[list[str], list[tuple[str, ...]]]:
    """The rider coordinates the closures' constraint rows ``J`` determine: all of them, and
    each closure's own."""
    # Greedy choice: each closure's own arm joints first, then trunk joints if it needs more;
    # a coordinate is taken if it raises the rank of the rows so far.
    chosen: list[str] = []
    per_closure: list[tuple[str, ...]] = []
    offset = 0
    tol = 1e-9 * max(1.0, np.abs(J).max())
    for spec in specs:
        nr = 3 if spec.kind == "spherical" else 5
        block = J[: offset + nr]
        mine: list[str] = []
        for c in spec.candidates + _TRUNK:
            if c not in idx or c in chosen or len(mine) == nr:
                continue
            cols = [idx[x] for x in [*chosen, *mine, c]]
            if np.linalg.matrix_rank(block[:, cols], tol=tol) == len(cols):
                mine.append(c)
        if len(mine) < nr:
            raise ParameterError(
                f"{pset.where('handlebar.x')}: over-constrained loop closure {spec.name} "
                f"({spec.kind}): {nr} constraints but only {len(mine)} independent rider "
                "coordinates can satisfy them"
            )
        chosen += mine
        per_closure.append(tuple(mine))
        offset += nr
    return chosen, per_closure
