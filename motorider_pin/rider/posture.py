"""The rider's segments, joints, passive elements and hand closures, for each fidelity.

Three fidelities are built from **one** set of segments (de Leva 1996 scaled to the rider's
mass and stature, the seed's Table 2 where it gives values), posed for riding, so that their
total mass and mass centre agree exactly:

``rigid``
    Every segment lumped into the rear frame; the arms are a massless steer spring-damper
    ``K_a, C_a`` between handlebar and rear frame.
``upper_body``
    Upper body (Table 2 upper body with head, neck and arms lumped in) hinged to the rear
    frame about a longitudinal lean axis through the waist point, spring-damper
    ``K_phi, C_phi``; arms a steer spring-damper acting on the handlebar's rotation relative
    to the upper body about the steer axis, ``Delta = delta + sin(lam) phi_r``.
``biomechanical``
    The segments and joints of the seed's Table 1 (see README, "Rider joints"): pelvis on a
    planar saddle joint, lower body, upper body, neck, head, upper arms, forearms (hands
    rigid with them), upper legs, lower legs (feet rigid with them); spherical joints as
    chains of three revolutes; hands closed on the handlebar grips by loop closures; a
    passive spring-damper at every rider joint; a torque input at every rider joint.

All link frames are world-aligned in the design posture with their origin at the link's
proximal joint, so each joint axis is given in world axes (REP-103).

A joint's spring has its rest position at the design posture, and a constant preload equal
to the gravity load there (computed when the model is built), so the design posture is a
static equilibrium of the rider: the passive elements "hold posture". Suspension sag then
moves the rider a little; :mod:`motorider_pin.dynamics.reduced` solves that equilibrium.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from motorider_pin.rider.anthropometry import (
    DE_LEVA_MALE,
    HEAD_TO_C7,
    REFERENCE_STATURE,
    RigidBody,
    compose,
    segment_body,
)

__all__ = [
    "FIDELITIES",
    "HandClosure",
    "JointSpec",
    "LinkSpec",
    "PassiveElement",
    "PostureError",
    "RiderModel",
    "build_rider",
]

FIDELITIES = ("rigid", "upper_body", "biomechanical")


class PostureError(ValueError):
    """The rider cannot be posed (e.g. the grips are out of reach); one line."""


@dataclass(frozen=True)
class JointSpec:
    """A 1-DOF joint: ``kind`` is ``revolute`` or ``prismatic``, ``axis`` a unit vector (world)."""

    name: str
    kind: str
    axis: tuple[float, float, float]


@dataclass(frozen=True)
class Visual:
    """A visual primitive in world axes at the design posture: a cylinder or a sphere [m]."""

    shape: str
    start: tuple[float, float, float]
    end: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.05


@dataclass(frozen=True)
class LinkSpec:
    """A rider link, attached to ``parent`` through a chain of 1-DOF joints at ``origin``.

    Attributes
    ----------
    origin : tuple of 3 floats
        World position of the joint chain (and of the link frame) in the design posture [m].
    body : RigidBody
        Inertial properties in world axes.
    """

    name: str
    parent: str
    origin: tuple[float, float, float]
    joints: tuple[JointSpec, ...]
    body: RigidBody
    visuals: tuple[Visual, ...] = ()


@dataclass(frozen=True)
class PassiveElement:
    """A linear spring-damper on ``Delta = sum(c_i q_i)``.

    Generalised forces ``tau_i = -c_i (K (Delta - Delta_0) + C dDelta/dt)``, with
    ``Delta_0 = 0`` (rest at the design posture). ``stiffness`` [N m/rad or N/m],
    ``damping`` [N m s/rad or N s/m]; the stiffness of ``scaled`` elements is multiplied by
    ``rider.joint_stiffness_scale`` (the damping is not, so that a stiff rider's joint modes
    move to high frequency and the limit is the rigid rider).
    """

    name: str
    coefficients: Mapping[str, float]
    stiffness: float
    damping: float
    scaled: bool = True


@dataclass(frozen=True)
class HandClosure:
    """A hand held on a handlebar grip: point ``point`` (world, design) of link ``link``.

    ``kind``: ``spherical`` (3 position constraints, wrist free) or ``revolute`` (Table 1's
    forearm–front-frame revolute about the grip axis ``axis``: 3 position + 2 orientation
    constraints). ``candidates``: coordinates that may be solved from it (the arm's joints).
    """

    name: str
    link: str
    point: tuple[float, float, float]
    kind: str
    axis: tuple[float, float, float]
    candidates: tuple[str, ...]


@dataclass(frozen=True)
class RiderModel:
    """Everything the description and the model need to know about the rider."""

    fidelity: str
    links: tuple[LinkSpec, ...]
    lumped_into_rear_frame: tuple[RigidBody, ...]
    passive: tuple[PassiveElement, ...]
    closures: tuple[HandClosure, ...]
    segments: Mapping[str, RigidBody] = field(repr=False)
    coordinate_groups: Mapping[str, str] = field(default_factory=dict)
    lumped_visuals: tuple[Visual, ...] = ()

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Names of the rider's joint coordinates."""
        return tuple(j.name for link in self.links for j in link.joints)

    def total(self) -> RigidBody:
        """The whole rider as one rigid body in the design posture."""
        return compose(self.segments.values())


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _t(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def _spherical(prefix: str) -> tuple[JointSpec, ...]:
    """A spherical joint as roll (x), pitch (y), yaw (z) revolutes, world axes at design."""
    return (
        JointSpec(f"{prefix}_roll", "revolute", X),
        JointSpec(f"{prefix}_pitch", "revolute", Y),
        JointSpec(f"{prefix}_yaw", "revolute", Z),
    )


def _elbow(
    shoulder: np.ndarray, grip: np.ndarray, l1: float, l2: float, side: float, name: str
) -> np.ndarray:
    """Elbow position for a two-link arm reaching ``grip``, elbow pointing down and outward."""
    d = grip - shoulder
    dist = float(np.linalg.norm(d))
    if dist >= 0.999 * (l1 + l2):
        raise PostureError(
            f"rider.{name}: the handlebar grip is out of reach ({dist:.3f} m from the shoulder, "
            f"arm {l1 + l2:.3f} m): impossible loop closure"
        )
    if dist <= abs(l1 - l2) * 1.001:
        raise PostureError(f"rider.{name}: the grip is too close to the shoulder ({dist:.3f} m)")
    e = d / dist
    a = (l1**2 - l2**2 + dist**2) / (2 * dist)
    h = np.sqrt(max(l1**2 - a**2, 0.0))
    pref = np.array([0.0, 0.5 * side, -1.0])
    p = _unit(pref - (pref @ e) * e)
    return shoulder + a * e + h * p


def build_rider(
    values: Mapping[str, float], fidelity: str, hand_closure: str, steer_axis_tilt: float
) -> RiderModel:
    """Pose the rider and build the chosen fidelity.

    The build is staged: the bodies (every segment posed, ``_define_bodies``), then for the
    biomechanical rider the kinematics (links and joints, ``_define_kinematics``), the loads
    (a passive element per joint, ``_define_loads``) and the constraints (the hands' loop
    closures, ``_define_constraints``).

    Parameters
    ----------
    values : mapping
        The parameter set's values (names ``rider.*`` and ``handlebar.*``, SI units).
    fidelity : str
        One of :data:`FIDELITIES`.
    hand_closure : str
        ``spherical`` or ``revolute`` (biomechanical fidelity only).
    steer_axis_tilt : float
        lam [rad], for the upper-body arms coupling.

    Raises
    ------
    PostureError
        If the hands cannot reach the grips.
    """
    posture = _define_bodies(values)
    if fidelity == "rigid":
        return _rigid_rider(posture)
    if fidelity == "upper_body":
        return _upper_body_rider(posture, steer_axis_tilt)
    if fidelity != "biomechanical":
        raise PostureError(f"unknown rider fidelity '{fidelity}' (known: {', '.join(FIDELITIES)})")
    links = _define_kinematics(posture)
    passive, groups = _define_loads(links, posture.r)
    closures = _define_constraints(posture, hand_closure)
    return RiderModel(
        fidelity, tuple(links), (), tuple(passive), tuple(closures), posture.segments, groups
    )


@dataclass(frozen=True)
class _Posture:
    """The rider's bodies posed for riding, with their visuals and the joint points the links
    are placed at (design posture, world-aligned REP-103 axes, origin at the rear contact
    point; positions in m)."""

    r: Mapping[str, float]  # the rider.* values by their short name
    waist: np.ndarray
    hip_mid: np.ndarray
    suprasternale: np.ndarray
    neck_top: np.ndarray
    hip_axis: np.ndarray  # the hips' revolute axis (the knee moves sideways)
    arms: Mapping[str, Mapping[str, Any]]  # by side: S, E, G, upper_arm, forearm, elbow_axis
    legs: Mapping[str, Mapping[str, Any]]  # by side: H, K, ankle, thigh, shank
    segments: dict[str, RigidBody]
    visuals: Mapping[str, tuple[Visual, ...]]


def _define_bodies(values: Mapping[str, float]) -> _Posture:
    """Every segment, posed: trunk, neck and head, arms reaching the grips, legs."""
    r = {k.split(".", 1)[1]: float(v) for k, v in values.items() if k.startswith("rider.")}
    hb = {k.split(".", 1)[1]: float(v) for k, v in values.items() if k.startswith("handlebar.")}
    m, H = r["mass"], r["height"]
    k = H / REFERENCE_STATURE
    pitch = r["pitch"]
    up = np.array([np.sin(pitch), 0.0, np.cos(pitch)])  # trunk axis, pitched forward
    W = np.array([r["waist_x"], 0.0, r["waist_z"]])  # waist: lower body / upper body joint
    trunk, points = _trunk(r, m, H, k, up, W)
    hip_mid, suprasternale, neck_top, head_top = points
    arms = _arms(r, hb, m, H, k, suprasternale)
    legs, hip_axis = _legs(r, m, H, k, hip_mid)
    segments: dict[str, RigidBody] = dict(trunk)
    for side in ("left", "right"):
        segments[f"upper_arm_{side}"] = arms[side]["upper_arm"]
        segments[f"forearm_{side}"] = arms[side]["forearm"]
        segments[f"upper_leg_{side}"] = legs[side]["thigh"]
        segments[f"lower_leg_{side}"] = legs[side]["shank"]

    cyl = r["limb_radius"]
    vis = {
        "lower_body": (Visual("cylinder", _t(hip_mid), _t(W), 0.13 * k),),
        "upper_body": (Visual("cylinder", _t(W), _t(suprasternale), 0.14 * k),),
        "neck": (Visual("cylinder", _t(suprasternale), _t(neck_top), 0.05 * k),),
        "head": (Visual("sphere", _t(0.5 * (neck_top + head_top)), radius=0.11 * k),),
    }
    for side in ("left", "right"):
        a, lg = arms[side], legs[side]
        vis[f"upper_arm_{side}"] = (Visual("cylinder", _t(a["S"]), _t(a["E"]), cyl),)
        vis[f"forearm_{side}"] = (Visual("cylinder", _t(a["E"]), _t(a["G"]), 0.8 * cyl),)
        vis[f"upper_leg_{side}"] = (Visual("cylinder", _t(lg["H"]), _t(lg["K"]), 1.4 * cyl),)
        vis[f"lower_leg_{side}"] = (Visual("cylinder", _t(lg["K"]), _t(lg["ankle"]), cyl),)
    return _Posture(r, W, hip_mid, suprasternale, neck_top, hip_axis, arms, legs, segments, vis)


def _trunk(
    r: Mapping[str, float], m: float, H: float, k: float, up: np.ndarray, W: np.ndarray
) -> tuple[dict[str, RigidBody], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """Lower body, upper body, neck and head (rider mass ``m`` [kg], stature ``H`` [m],
    ``k = H`` over the reference stature, trunk axis ``up``, waist ``W`` [m]); and the hips'
    midpoint, the suprasternale, the neck's top and the head's top [m]."""
    T = DE_LEVA_MALE
    # Trunk: lower trunk (de Leva LPT) below the waist; above it the seed's upper body.
    l_lpt = T["lower_trunk"].length * k
    hip_mid = W - l_lpt * up
    lower_body = segment_body(T["lower_trunk"], m, H, W, -up)
    I_ub = np.array(
        [
            [r["upper_body_ixx"], 0.0, r["upper_body_ixz"]],
            [0.0, r["upper_body_iyy"], 0.0],
            [r["upper_body_ixz"], 0.0, r["upper_body_izz"]],
        ]
    )
    ub_com = W + np.array([r["upper_body_com_dx"], 0.0, r["upper_body_com_dz"]])
    upper_body = RigidBody(r["upper_body_mass"], ub_com, I_ub)
    suprasternale = W + (T["upper_trunk"].length + T["middle_trunk"].length) * k * up

    # Neck and head (de Leva's head mass includes the neck; split by length, assumption).
    l_neck = (HEAD_TO_C7 - T["head"].length) * k
    neck_frac = T["head"].mass * (HEAD_TO_C7 - T["head"].length) / HEAD_TO_C7
    head_top = suprasternale + l_neck * up + T["head"].length * k * np.array([0.0, 0.0, 1.0])
    neck_top = suprasternale + l_neck * up
    neck = segment_body(T["head"], m, H, suprasternale, up, mass_fraction=neck_frac, length=l_neck)
    neck = RigidBody(neck.mass, 0.5 * (suprasternale + neck_top), neck.inertia)
    head = segment_body(
        T["head"],
        m,
        H,
        head_top,
        np.array([0.0, 0.0, -1.0]),
        mass_fraction=T["head"].mass - neck_frac,
    )
    bodies = {"lower_body": lower_body, "upper_body": upper_body, "neck": neck, "head": head}
    return bodies, (hip_mid, suprasternale, neck_top, head_top)


def _arms(
    r: Mapping[str, float],
    hb: Mapping[str, float],
    m: float,
    H: float,
    k: float,
    suprasternale: np.ndarray,
) -> dict[str, dict[str, Any]]:
    """Each arm reaching its grip (``hb``: the handlebar's values [m]): shoulder ``S``, elbow
    ``E``, grip ``G`` [m], the upper arm, the forearm, the elbow's axis."""
    T = DE_LEVA_MALE
    # Arms to the grips; hands rigid with the forearms, gripping at the hand's mass centre.
    l_ua = T["upper_arm"].length * k
    l_fa = T["forearm"].length * k
    grip_offset = T["hand"].com * T["hand"].length * k
    arms: dict[str, dict[str, Any]] = {}
    for side, s in (("left", 1.0), ("right", -1.0)):
        S = suprasternale + np.array([0.0, s * r["shoulder_half_width"], 0.0])
        G = np.array([hb["x"], s * hb["half_width"], hb["z"]])
        E = _elbow(S, G, l_ua, l_fa + grip_offset, s, f"{side} arm")
        fa_dir = _unit(G - E)
        ua = segment_body(T["upper_arm"], m, H, S, E - S, length=l_ua)
        wrist = E + l_fa * fa_dir
        fa = compose(
            [
                segment_body(T["forearm"], m, H, E, fa_dir, length=l_fa),
                segment_body(T["hand"], m, H, wrist, fa_dir),
            ]
        )
        axis = _unit(np.cross(E - S, G - E))
        arms[side] = {"S": S, "E": E, "G": G, "upper_arm": ua, "forearm": fa, "elbow_axis": axis}
    return arms


def _legs(
    r: Mapping[str, float], m: float, H: float, k: float, hip_mid: np.ndarray
) -> tuple[dict[str, dict[str, Any]], np.ndarray]:
    """Each leg: hip ``H``, knee ``K``, ankle [m], the thigh, the shank with the foot; and
    the hips' revolute axis."""
    T = DE_LEVA_MALE
    # Legs: thighs forward and down, shanks down and back; feet rigid with the shanks.
    theta_t, theta_s = r["thigh_angle"], r["shank_angle"]
    d_thigh = np.array([np.cos(theta_t), 0.0, -np.sin(theta_t)])
    d_shank = np.array([-np.sin(theta_s), 0.0, -np.cos(theta_s)])
    hip_axis = np.array([np.sin(theta_t), 0.0, np.cos(theta_t)])  # knee moves sideways
    legs: dict[str, dict[str, Any]] = {}
    for side, s in (("left", 1.0), ("right", -1.0)):
        Hj = hip_mid + np.array([0.0, s * r["hip_half_width"], 0.0])
        K = Hj + T["thigh"].length * k * d_thigh
        ankle = K + T["shank"].length * k * d_shank
        thigh = segment_body(T["thigh"], m, H, Hj, d_thigh)
        foot = segment_body(
            T["foot"], m, H, ankle + np.array([-0.05 * k, 0, -0.04 * k]), np.array([1.0, 0.0, 0.0])
        )
        shank = compose([segment_body(T["shank"], m, H, K, d_shank), foot])
        legs[side] = {"H": Hj, "K": K, "ankle": ankle, "thigh": thigh, "shank": shank}
    return legs, hip_axis


def _rigid_rider(p: _Posture) -> RiderModel:
    """Every segment lumped into the rear frame; the arms a steer spring-damper."""
    r, segments = p.r, p.segments
    return RiderModel(
        "rigid",
        (),
        tuple(segments.values()),
        (PassiveElement("arms", {"steer": 1.0}, r["arm_stiffness"], r["arm_damping"]),),
        (),
        segments,
        {},
        tuple(v for vs in p.visuals.values() for v in vs),
    )


def _upper_body_rider(p: _Posture, steer_axis_tilt: float) -> RiderModel:
    """The upper body (with head, neck and arms) on a lean hinge at the waist; the arms a
    steer spring-damper relative to it; the rest lumped into the rear frame."""
    r, segments, vis = p.r, p.segments, p.visuals
    K_a, C_a = r["arm_stiffness"], r["arm_damping"]
    K_phi, C_phi = r["lean_stiffness"], r["lean_damping"]
    upper = compose(
        [segments["upper_body"], segments["neck"], segments["head"]]
        + [segments[f"{q}_{s}"] for q in ("upper_arm", "forearm") for s in ("left", "right")]
    )
    rear = [segments["lower_body"]] + [
        segments[f"{q}_{s}"] for q in ("upper_leg", "lower_leg") for s in ("left", "right")
    ]
    link = LinkSpec(
        "upper_body",
        "rear_frame",
        _t(p.waist),
        (JointSpec("rider_lean", "revolute", X),),
        upper,
        vis["upper_body"]
        + vis["neck"]
        + vis["head"]
        + tuple(
            v for s in ("left", "right") for q in ("upper_arm", "forearm") for v in vis[f"{q}_{s}"]
        ),
    )
    passive = (
        PassiveElement("rider_lean", {"rider_lean": 1.0}, K_phi, C_phi),
        PassiveElement(
            "arms", {"steer": 1.0, "rider_lean": float(np.sin(steer_axis_tilt))}, K_a, C_a
        ),
    )
    legs = tuple(
        v
        for q in ("upper_leg", "lower_leg")
        for side in ("left", "right")
        for v in vis[f"{q}_{side}"]
    )
    return RiderModel(
        "upper_body",
        (link,),
        tuple(rear),
        passive,
        (),
        segments,
        {"rider_lean": "rider lean"},
        vis["lower_body"] + legs,
    )


def _define_kinematics(p: _Posture) -> list[LinkSpec]:
    """The biomechanical rider's links and joints (Table 1): pelvis, lower body, upper body,
    neck, head, then per side the upper arm, forearm, upper leg and lower leg."""
    seg, vis, hip_mid, W = p.segments, p.visuals, p.hip_mid, p.waist
    links: list[LinkSpec] = [
        # Table 1's planar pelvis-saddle joint: its two translations. Its rotation (about the
        # vertical) would be coaxial with the lower body's spherical yaw through the massless
        # pelvis (a singular mass matrix), so the spherical joint provides it.
        LinkSpec(
            "pelvis",
            "rear_frame",
            _t(hip_mid),
            (JointSpec("pelvis_x", "prismatic", X), JointSpec("pelvis_y", "prismatic", Y)),
            RigidBody(0.0, hip_mid, np.zeros((3, 3))),
        ),
        LinkSpec(
            "lower_body",
            "pelvis",
            _t(hip_mid),
            _spherical("lower_body"),
            seg["lower_body"],
            vis["lower_body"],
        ),
        LinkSpec(
            "upper_body",
            "lower_body",
            _t(W),
            (JointSpec("waist_lean", "revolute", X),),
            seg["upper_body"],
            vis["upper_body"],
        ),
        LinkSpec(
            "neck",
            "upper_body",
            _t(p.suprasternale),
            (JointSpec("neck_pitch", "revolute", Y),),
            seg["neck"],
            vis["neck"],
        ),
        LinkSpec("head", "neck", _t(p.neck_top), _spherical("head"), seg["head"], vis["head"]),
    ]
    for side in ("left", "right"):
        links += _limb_links(p, side)
    return links


def _limb_links(p: _Posture, side: str) -> list[LinkSpec]:
    """One side's upper arm, forearm (shoulder spherical, elbow revolute), upper leg and
    lower leg (hip revolute, knee spherical)."""
    vis = p.visuals
    a, lg = p.arms[side], p.legs[side]
    elbow = JointSpec(f"elbow_{side}", "revolute", _t(a["elbow_axis"]))
    hip = JointSpec(f"hip_{side}", "revolute", _t(p.hip_axis))
    return [
        LinkSpec(
            f"upper_arm_{side}",
            "upper_body",
            _t(a["S"]),
            _spherical(f"shoulder_{side}"),
            a["upper_arm"],
            vis[f"upper_arm_{side}"],
        ),
        LinkSpec(
            f"forearm_{side}",
            f"upper_arm_{side}",
            _t(a["E"]),
            (elbow,),
            a["forearm"],
            vis[f"forearm_{side}"],
        ),
        LinkSpec(
            f"upper_leg_{side}",
            "lower_body",
            _t(lg["H"]),
            (hip,),
            lg["thigh"],
            vis[f"upper_leg_{side}"],
        ),
        LinkSpec(
            f"lower_leg_{side}",
            f"upper_leg_{side}",
            _t(lg["K"]),
            _spherical(f"knee_{side}"),
            lg["shank"],
            vis[f"lower_leg_{side}"],
        ),
    ]


#: Which parameters give a rider joint's spring-damper (``rider.{key}_stiffness`` and
#: ``_damping``), and its coordinate group, by the joint's name prefix.
_JOINT_LOADS = {
    "pelvis_x": ("pelvis_slide", "rider fore-aft"),
    "pelvis_y": ("pelvis_slide", "rider lateral"),
    "lower_body": ("lumbar", "rider lower body"),
    "waist": ("lean", "rider lean"),
    "neck": ("neck", "rider head"),
    "head": ("head", "rider head"),
    "shoulder": ("arm", "rider arms"),
    "elbow": ("arm", "rider arms"),
    "hip": ("hip", "rider legs"),
    "knee": ("knee", "rider legs"),
}


def _define_loads(
    links: list[LinkSpec], r: Mapping[str, float]
) -> tuple[list[PassiveElement], dict[str, str]]:
    """A passive spring-damper at every rider joint, and each joint's coordinate group."""
    passive = []
    groups: dict[str, str] = {}
    for c in (j.name for link in links for j in link.joints):
        key, group = next(v for prefix, v in _JOINT_LOADS.items() if c.startswith(prefix))
        passive.append(PassiveElement(c, {c: 1.0}, r[f"{key}_stiffness"], r[f"{key}_damping"]))
        groups[c] = group
    return passive, groups


def _define_constraints(p: _Posture, hand_closure: str) -> list[HandClosure]:
    """The hands closed on the grips (``hand_closure``: spherical or revolute about y); each
    closure's candidate coordinates to solve for are its arm's shoulder and elbow."""
    closures = []
    for side in ("left", "right"):
        shoulder = _spherical(f"shoulder_{side}")
        closures.append(
            HandClosure(
                f"hand_{side}",
                f"forearm_{side}",
                _t(p.arms[side]["G"]),
                hand_closure,
                Y,
                (*(j.name for j in shoulder), f"elbow_{side}"),
            )
        )
    return closures
