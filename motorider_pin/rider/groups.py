"""The rider's muscle groups on a motorcycle, from published musculoskeletal models.

Each group is a set of antagonist Hill-type muscles (:class:`~.muscles.MuscleActuator`)
acting on one named rider coordinate, the three actions of the seed paper (section 4.1):

``steer`` -- steering through the arms (REP-103: positive steer to the **left**)
    Elbow flexors (biceps long and short heads, brachialis) and extensors (triceps long,
    lateral, medial heads) of both arms, Arm26 / Holzbaur et al. (2005). Choice: each arm
    muscle acts on its elbow, and the elbow angle follows the steer through the hand on the
    grip: steering left by ``delta`` moves the right grip forward and the left grip back by
    about ``w delta`` (``w`` = handlebar half-width), which extends the right elbow and
    flexes the left by ``w delta / l_f`` (``l_f`` = elbow-to-grip lever). So
    ``theta_elbow = theta_0 -/+ (w / l_f) delta`` (right/left) and the steer moment arm is
    ``-/+ (w / l_f) r_elbow`` -- the brief's "handlebar half-width x arm moment arm /
    forearm length", obtained here from ``r = -dl/d delta`` of the elbow path itself.
    Assumed: shoulders fixed on the trunk, the forearm moving in the elbow's plane with the
    grip displacement normal to it, small steer angles, steer-axis rake ignored.

``rider_lean`` -- trunk lean (lateral bending about the lumbar joint, positive to the right)
    Erector spinae, internal and external obliques of both sides, from Gait2392 (OpenSim;
    trunk muscles of Anderson & Pandy 1999), about the model's back joint, with the trunk
    rotated about the pelvis' longitudinal axis. Rectus abdominis is not in that model; it
    contributes little to lateral bending.

``rider_lateral`` -- hip lateral motion (pelvis roll on the thighs, positive to the right)
    Gluteus medius (three parts) and the adductors (longus, brevis, magnus in three parts)
    of both hips, Gait2392 / Delp et al. (1990). The thighs are held by the tank and
    foot-pegs, so rolling the pelvis by ``phi`` relative to the motorcycle rotates each femur
    relative to the pelvis by ``-phi`` about the pelvis' antero-posterior axis: it abducts
    the right hip and adducts the left.

``leg`` -- the legs on the pelvis' lateral slide (``pelvis_y`` [m], positive to the left)
    Gluteus maximus (three parts) and minimus (parts 2-3), piriformis, gemelli, pectineus,
    iliacus and psoas of both hips, Gait2392 / Delp et al. (1990): the hip muscles with a
    moment arm about the slide, disjoint from ``rider_lateral``'s. The feet are on the pegs
    and the knees against the tank (the assumption of ``rider_lateral``, not modelled as
    closures), so the knees stay where they are on the motorcycle: sliding the pelvis by
    ``y`` moves each knee by ``-y`` relative to the pelvis, which rotates each femur about
    its hip centre by ``y / |d|`` (``d`` hip-to-knee, ``|d|`` = 0.414 m) about the axis
    ``d x lateral`` -- for ``y > 0`` it abducts the right hip and adducts the left (to
    first order in ``y``; the knee's O(y^2) drift along the thigh neglected).
    At 90 deg knee flexion that axis is the shank's long axis: relative to the shank the
    femur turns about it (knee axial rotation, which a flexed knee allows; Gait2392's knee
    is a hinge), so the knee flexion does not change and the knee-only muscles are not
    involved; the biarticular ones (hamstrings, rectus femoris, gracilis, sartorius,
    tensor fasciae latae) would change length through the pelvis-to-tibia span and are left
    out (their path would need the shank, fixed to the motorcycle, as a third body).

Path geometry and all muscle properties (``max_isometric_force`` [N],
``optimal_fiber_length`` [m], ``tendon_slack_length`` [m], ``pennation_angle_at_optimal``
[rad]) are copied from the OpenSim model files named in each muscle's ``source``
(opensim-org/opensim-models: ``Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim``,
``Models/Arm26/arm26.osim``); left-side muscles mirror the right ones (both models are
symmetric, z -> -z). Moment arms are computed from that geometry (straight lines between
the path points, the Arm26 "TRI" elbow wrap cylinder for triceps and brachialis), not
fitted. The riding posture is an assumption, stated in :data:`POSTURE` and overridable.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from motorider_pin.rider.muscles import MuscleActuator, MuscleParameters, Thelen2003Curves
from motorider_pin.rider.paths import (
    JointCrossingPath,
    MultiJointPath,
    Vector,
    WrapCylinder,
    rotate,
)

__all__ = [
    "BIARTICULAR",
    "MUSCLE_GROUPS",
    "POSTURE",
    "MuscleGroup",
    "arm_group",
    "elbow_group",
    "hip_lateral_group",
    "leg_group",
    "muscle_group",
    "steer_group",
    "trunk_lean_group",
]

GAIT2392 = ("Gait2392 (OpenSim, Delp et al. 1990 lower limb; Anderson & Pandy 1999 trunk), "
            "opensim-models Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim")
ARM26 = ("Arm26 (OpenSim, from Holzbaur, Murray & Delp 2005), "
         "opensim-models Models/Arm26/arm26.osim")

#: The assumed riding posture and handlebar (SI units). None of these is given by the seed
#: paper except the 15 deg rider pitch (Table 2, theta_r).
POSTURE: dict[str, tuple[float, str]] = {
    "hip_flexion": (math.radians(70.0),
                    "rad; thighs 20 deg below horizontal with the pelvis upright (the "
                    "seed-motorcycle set's thigh_angle assumption)"),
    "knee_flexion": (math.radians(90.0),
                     "rad; thighs 20 deg below horizontal and shanks 20 deg back from vertical "
                     "(the seed-motorcycle set's thigh_angle and shank_angle assumptions), "
                     "feet on the pegs, knees against the tank"),
    "lumbar_flexion": (math.radians(15.0),
                       "rad; the trunk pitched forward by the seed's Table 2 theta_r = 15 deg, "
                       "taken at the lumbar joint"),
    "elbow_flexion": (math.radians(30.0), "rad; assumption (arms slightly bent on the bars)"),
    "shoulder_flexion": (math.radians(45.0), "rad; assumption (arms reaching forward-down)"),
    "handlebar_half_width": (0.30, "m; the seed-motorcycle set's handlebar.half_width "
                                   "(an assumption there too)"),
    "grip_lever": (0.2689 + 0.5 * 0.0862,
                   "m; elbow to grip: de Leva (1996) Table 4 male forearm (EJC-WJC, 268.9 mm) "
                   "plus half the hand (WJC-MET3, 86.2 mm), grip taken at mid-palm"),
}


@dataclass(frozen=True)
class _Muscle:
    """One muscle as read from an OpenSim model (right side, model frames)."""

    name: str
    max_isometric_force: float
    optimal_fiber_length: float
    tendon_slack_length: float
    pennation_angle_at_optimal: float
    proximal: tuple[Vector, ...]  # parent-side path points, in path order (parent frame)
    insertion: Vector  # first child-side point (child frame)
    wrap: bool = False  # over the Arm26 TRI cylinder
    distal: tuple[Vector, ...] = ()  # further child-side points (child frame)

    def fixed_length(self) -> float:
        """Length of the path within the parent and within the child body [m]."""
        pts = (self.proximal, (self.insertion, *self.distal))
        return float(sum(np.linalg.norm(np.subtract(b, a))
                         for seg in pts for a, b in itertools.pairwise(seg)))


# --- Gait2392 (right side; pelvis frame: x anterior, y superior, z right) --------------
_HIP_CENTER: Vector = (-0.0707, -0.0661, 0.0835)  # hip_r location_in_parent (pelvis)
_HIP_ABDUCTORS = (
    _Muscle("glut_med1", 819.0, 0.0535, 0.078, 0.13962634,
            ((-0.0408, 0.0304, 0.1209),), (-0.0218, -0.0117, 0.0555)),
    _Muscle("glut_med2", 573.0, 0.0845, 0.053, 0.0,
            ((-0.0855, 0.0445, 0.0766),), (-0.0258, -0.0058, 0.0527)),
    _Muscle("glut_med3", 653.0, 0.0646, 0.053, 0.33161256,
            ((-0.1223, 0.0105, 0.0648),), (-0.0309, -0.0047, 0.0518)),
)
_HIP_ADDUCTORS = (
    _Muscle("add_long", 627.0, 0.138, 0.11, 0.10471976,
            ((-0.0316, -0.0836, 0.0169),), (0.005, -0.2111, 0.0234)),
    _Muscle("add_brev", 429.0, 0.133, 0.02, 0.0,
            ((-0.0587, -0.0915, 0.0164),), (0.0009, -0.1196, 0.0294)),
    _Muscle("add_mag1", 381.0, 0.087, 0.06, 0.08726646,
            ((-0.0732, -0.1174, 0.0255),), (-0.0045, -0.1211, 0.0339)),
    _Muscle("add_mag2", 343.0, 0.121, 0.12, 0.05235988,
            ((-0.0831, -0.1192, 0.0308),), (0.0054, -0.2285, 0.0227)),
    _Muscle("add_mag3", 488.0, 0.131, 0.249, 0.08726646,
            ((-0.11108, -0.11413, 0.04882),), (0.007, -0.3837, -0.0266)),
)
# The hip muscles of the ``leg`` group (right side). Gait2392 has no wrap objects for them;
# iliacus and psoas's pelvis point P3 is conditional (hip_flexion in [-1.5708, 0.7854] rad)
# and inactive at the seated flexion, so their crossing segment runs from P2 to P4.
_HIP_SLIDE = (
    _Muscle("glut_max1", 573.0, 0.142, 0.125, 0.08726646,
            ((-0.1195, 0.0612, 0.07), (-0.1291, 0.0012, 0.0886)), (-0.0457, -0.0248, 0.0392),
            distal=((-0.0277, -0.0566, 0.047),)),
    _Muscle("glut_max2", 819.0, 0.147, 0.127, 0.0,
            ((-0.1349, 0.0176, 0.0563), (-0.1376, -0.052, 0.0914)), (-0.0426, -0.053, 0.0293),
            distal=((-0.0156, -0.1016, 0.0419),)),
    _Muscle("glut_max3", 552.0, 0.144, 0.145, 0.08726646,
            ((-0.1556, -0.0314, 0.0058), (-0.1529, -0.1052, 0.0403)),
            (-0.0299, -0.1041, 0.0135), distal=((-0.006, -0.1419, 0.0411),)),
    _Muscle("glut_min2", 285.0, 0.056, 0.026, 0.0,
            ((-0.0633, -0.0065, 0.0991),), (-0.0096, -0.0104, 0.056)),
    _Muscle("glut_min3", 323.0, 0.038, 0.051, 0.01745329,
            ((-0.0834, -0.0063, 0.0856),), (-0.0135, -0.0083, 0.055)),
    _Muscle("peri", 444.0, 0.026, 0.115, 0.17453293,
            ((-0.1396, 0.0003, 0.0235), (-0.1193, -0.0276, 0.0657)), (-0.0148, -0.0036, 0.0437)),
    _Muscle("gem", 164.0, 0.024, 0.039, 0.0,
            ((-0.1133, -0.082, 0.0714),), (-0.0142, -0.0033, 0.0443)),
    _Muscle("pect", 266.0, 0.1, 0.033, 0.0,
            ((-0.0431, -0.0768, 0.0451),), (-0.0122, -0.0822, 0.0253)),
    _Muscle("iliacus", 1073.0, 0.1, 0.1, 0.12217305,
            ((-0.0674, 0.0365, 0.0854), (-0.0258, -0.055, 0.0811)), (0.0017, -0.0543, 0.0057),
            distal=((-0.0193, -0.0621, 0.0129),)),
    _Muscle("psoas", 1113.0, 0.1, 0.16, 0.13962634,
            ((-0.0647, 0.0887, 0.0289), (-0.0238, -0.057, 0.0759)), (0.0016, -0.0507, 0.0038),
            distal=((-0.0188, -0.0597, 0.0104),)),
)
# knee_r's translation splines (SimmSpline, natural cubic): the knee centre in the femur
# frame as a function of knee_angle_r [rad] (negative = flexion).
_KNEE_SPLINE_X = ((-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533,
                   0.197344, 0.337395, 0.490178, 1.52146, 2.0944),
                  (-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227,
                   -0.005435, -0.005574, -0.005435, -0.00525))
_KNEE_SPLINE_Y = ((-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944),
                  (-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396))
_BACK_CENTER: Vector = (-0.1007, 0.0815, 0.0)  # back joint location_in_parent (pelvis)
_TRUNK = (
    _Muscle("ercspn", 2500.0, 0.12, 0.03, 0.0, ((-0.14, 0.0439, 0.0436),), (-0.055, 0.11, 0.0241)),
    _Muscle("intobl", 900.0, 0.1, 0.1, 0.0, ((-0.04, 0.07, 0.1157),), (0.07, 0.16, 0.015)),
    _Muscle("extobl", 900.0, 0.12, 0.14, 0.0, ((-0.03, -0.0636, 0.01),), (0.065, 0.11, 0.11)),
)

# --- Arm26 (right arm; thorax "ground" frame x anterior, y superior, z right) ----------
_SHOULDER_CENTER: Vector = (-0.017545, 0.993, 0.17)  # r_shoulder location_in_parent
_SHOULDER_AXIS: Vector = (-0.05889802, 0.0023, 0.99826136)  # r_shoulder_elev
_ELBOW_CENTER: Vector = (0.0061, -0.2904, -0.0123)  # r_elbow location_in_parent (humerus)
_ELBOW_AXIS: Vector = (0.04940001, 0.03660001, 0.99810825)  # r_elbow_flex
# "TRI" WrapCylinder on r_humerus: translation (0.0028, -0.2919, -0.0069), radius 0.016; its
# axis lies within 7 deg of the elbow axis and is taken parallel to it.
_TRI_CYLINDER = WrapCylinder((0.0028, -0.2919, -0.0069), 0.016)
# Path points: ("g", p) on the thorax, ("h", p) on the humerus; the last is the proximal end
# of the elbow-crossing segment. Shoulder wrap objects are ignored (they only lengthen the
# constant part of the biarticular muscles).
_ARM_POINTS: dict[str, tuple[tuple[str, Vector], ...]] = {
    "TRIlong": (("g", (-0.05365, 0.98627, 0.14723)), ("h", (-0.02714, -0.11441, -0.00664)),
                ("h", (-0.03184, -0.22637, -0.01217)), ("h", (-0.01743, -0.26757, -0.01208))),
    "TRIlat": (("h", (-0.00599, -0.12646, 0.00428)), ("h", (-0.02344, -0.14528, 0.00928)),
               ("h", (-0.03184, -0.22637, -0.01217)), ("h", (-0.01743, -0.26757, -0.01208))),
    "TRImed": (("h", (-0.00838, -0.13695, -0.00906)), ("h", (-0.02601, -0.15139, -0.0108)),
               ("h", (-0.03184, -0.22637, -0.01217)), ("h", (-0.01743, -0.26757, -0.01208))),
    "BIClong": (("g", (-0.039235, 1.00347, 0.14795)), ("g", (-0.028945, 1.01391, 0.15639)),
                ("h", (0.02131, 0.01793, 0.01028)), ("h", (0.02378, -0.00511, 0.01201)),
                ("h", (0.01345, -0.02827, 0.00136)), ("h", (0.01068, -0.07736, -0.00165)),
                ("h", (0.01703, -0.12125, 0.00024)), ("h", (0.0228, -0.1754, -0.0063))),
    "BICshort": (("g", (0.004675, 0.98769, 0.13475)), ("g", (-0.007075, 0.95996, 0.14507)),
                 ("h", (0.01117, -0.07576, -0.01101)), ("h", (0.01703, -0.12125, -0.01079)),
                 ("h", (0.0228, -0.1754, -0.0063))),
    "BRA": (("h", (0.0068, -0.1739, -0.0036)),),
}
_ARM = {  # name: (F0 [N], l_opt [m], l_s [m], alpha_0 [rad], ulna point, wraps TRI)
    "BIClong": (624.3, 0.1157, 0.2723, 0.0, (0.00751, -0.04839, 0.02179), False),
    "BICshort": (435.56, 0.1321, 0.1923, 0.0, (0.00751, -0.04839, 0.02179), False),
    "BRA": (987.26, 0.0858, 0.0535, 0.0, (-0.0032, -0.0239, 0.0009), True),
    "TRIlong": (798.52, 0.134, 0.143, 0.20943951, (-0.0219, 0.01046, -0.00078), True),
    "TRIlat": (624.3, 0.1138, 0.098, 0.15707963, (-0.0219, 0.01046, -0.00078), True),
    "TRImed": (624.3, 0.1138, 0.0908, 0.15707963, (-0.0219, 0.01046, -0.00078), True),
}


@dataclass(frozen=True)
class MuscleGroup:
    """Antagonist muscles acting on one coordinate.

    Attributes
    ----------
    name : str
        Registry name.
    coordinate : str
        The rider coordinate the group drives (its generalised force is the sum of
        ``r_i(q) F_T,i``).
    actuators : tuple of MuscleActuator
        The muscles, each with its path over ``coordinate``.
    description : str
        What the group is and how it maps to the coordinate.
    sources : tuple of str
        Where the numbers come from.
    assumptions : tuple of str
        What had to be assumed or aggregated.
    joints : tuple of str
        For muscles crossing several joints (:class:`~.paths.MultiJointPath`): the names of
        the joint coordinates ``x`` their paths take, in order; empty when every path is on
        ``coordinate`` alone.
    """

    name: str
    coordinate: str
    actuators: tuple[MuscleActuator, ...]
    description: str
    sources: tuple[str, ...] = ()
    assumptions: tuple[str, ...] = ()
    joints: tuple[str, ...] = ()

    @property
    def muscle_names(self) -> tuple[str, ...]:
        """Names of the muscles, in state order."""
        return tuple(act.name for act in self.actuators)

    def moment_arms(self, q: float) -> np.ndarray:
        """Moment arms ``r_i(q)`` [m], shape (n_muscles,)."""
        return np.array([act.moment_arm(q) for act in self.actuators])

    def mtu_lengths(self, q: float) -> np.ndarray:
        """Muscle-tendon lengths ``l_MT,i(q)`` [m], shape (n_muscles,)."""
        return np.array([act.mtu_length(q) for act in self.actuators])


def _mirror(v: Vector) -> Vector:
    return (v[0], v[1], -v[2])


def _params(m: _Muscle, name: str, source: str) -> MuscleParameters:
    return MuscleParameters(name, m.max_isometric_force, m.optimal_fiber_length,
                            m.tendon_slack_length, m.pennation_angle_at_optimal, 10.0, source)


def _hip_actuators(muscles, hip_flexion: float, axis, gain: float,
                   curves: Thelen2003Curves) -> list[MuscleActuator]:
    """Both hips' actuators for the Gait2392 ``muscles``: the femur posed at ``hip_flexion``
    [rad], each path crossing the hip centre about ``axis`` (pelvis frame) with ``gain``
    [rad per unit of the group's coordinate]; the left side mirrored (z -> -z)."""
    out = []
    for side, mirror in (("r", False), ("l", True)):
        center = _mirror(_HIP_CENTER) if mirror else _HIP_CENTER
        for m in muscles:
            origin = _mirror(m.proximal[-1]) if mirror else m.proximal[-1]
            insertion = _mirror(m.insertion) if mirror else m.insertion
            posed = tuple(rotate((0.0, 0.0, 1.0), hip_flexion, insertion))
            path = JointCrossingPath(origin, posed, center, axis, gain=gain,
                                     fixed_length=m.fixed_length())
            out.append(MuscleActuator(_params(m, f"{m.name}_{side}", GAIT2392), path, curves))
    return out


def hip_lateral_group(
    hip_flexion: float = POSTURE["hip_flexion"][0],
    coordinate: str = "rider_lateral",
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Hip abductors and adductors of both hips acting on the pelvis roll ``coordinate``.

    Parameters
    ----------
    hip_flexion : float
        Fixed hip flexion of the seated rider [rad] (Gait2392 ``hip_flexion``).
    coordinate : str
        Name of the rider coordinate: pelvis roll relative to the motorcycle about its
        longitudinal axis [rad], positive to the right (REP-103 roll).
    curves : Thelen2003Curves, optional
        Muscle curves (default :class:`Thelen2003Curves`).
    """
    # femur relative to pelvis: R_x(-phi) R_z(hip_flexion)
    actuators = _hip_actuators(_HIP_ABDUCTORS + _HIP_ADDUCTORS, hip_flexion, (1.0, 0.0, 0.0),
                               -1.0, curves or Thelen2003Curves())
    return MuscleGroup(
        "rider_lateral", coordinate, tuple(actuators),
        "hip abductors (gluteus medius) and adductors (adductor longus, brevis, magnus) of "
        "both hips; pelvis roll phi on thighs held by the tank rotates each femur by -phi "
        "relative to the pelvis about its antero-posterior axis",
        (GAIT2392,),
        (f"hip flexion fixed at {hip_flexion:.4f} rad (seated posture)",
         "straight-line paths of Gait2392 (it has no wrap objects for these muscles)",
         "left side mirrored from the right (z -> -z)"),
    )


def leg_group(
    hip_flexion: float = POSTURE["hip_flexion"][0],
    knee_flexion: float = POSTURE["knee_flexion"][0],
    coordinate: str = "pelvis_y",
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Hip muscles of both legs acting on the pelvis' lateral slide ``coordinate``.

    The knees stay on the motorcycle (feet on the pegs, knees against the tank), so a slide
    ``y`` [m] of the pelvis to the left moves each knee by ``y`` to the right relative to the
    pelvis: each femur turns about its hip centre by ``theta = y / |d|`` about
    ``d x z`` (Gait2392 pelvis frame, ``z`` to the right; ``d`` the hip-to-knee vector at
    the posture, normal to ``z``). The moment arms ``r = -dl_MT/dy`` are in m/m and the
    generalised force ``sum r_i F_T,i`` in N.

    Parameters
    ----------
    hip_flexion : float
        Fixed hip flexion of the seated rider [rad] (Gait2392 ``hip_flexion``).
    knee_flexion : float
        Knee flexion [rad] (Gait2392 ``knee_angle = -knee_flexion``): places the knee
        centre on the femur (``knee_r``'s translation splines) and so sets ``d``.
    coordinate : str
        Name of the rider coordinate: the pelvis' slide on the seat [m], positive to the
        left (REP-103 y).
    curves : Thelen2003Curves, optional
        Muscle curves (default :class:`Thelen2003Curves`).
    """
    curves = curves or Thelen2003Curves()
    knee = (float(CubicSpline(*_KNEE_SPLINE_X, bc_type="natural")(-knee_flexion)),
            float(CubicSpline(*_KNEE_SPLINE_Y, bc_type="natural")(-knee_flexion)), 0.0)
    d = rotate((0.0, 0.0, 1.0), hip_flexion, knee)  # hip to knee, pelvis frame (d_z = 0)
    axis = tuple(np.cross(d, (0.0, 0.0, 1.0)) / np.linalg.norm(d))  # knee moves along +z
    gain = 1.0 / float(np.linalg.norm(d))  # rad per m
    actuators = _hip_actuators(_HIP_SLIDE, hip_flexion, axis, gain, curves)
    return MuscleGroup(
        "leg", coordinate, tuple(actuators),
        "gluteus maximus (1-3) and minimus (2-3), piriformis, gemelli, pectineus, iliacus "
        "and psoas of both hips; the pelvis slide y with the knees held on the motorcycle "
        f"turns each femur by y/|d| (|d| = {1.0 / gain:.4f} m) about d x lateral",
        (GAIT2392,),
        (f"hip flexion {hip_flexion:.4f} rad and knee flexion {knee_flexion:.4f} rad fixed "
         "(seated posture, feet on the pegs, knees against the tank)",
         "first order in y: the knee's O(y^2) drift along the thigh neglected, knee flexion "
         "unchanged (the femur turns about the shank's long axis: knee axial rotation)",
         "biarticular knee muscles (hamstrings, rectus femoris, gracilis, sartorius, tensor "
         "fasciae latae) left out; gluteus minimus 1 and quadratus femoris left out (moment "
         "arm below 6 mm/m at the posture)",
         "iliacus and psoas without their conditional path point (inactive at this flexion)",
         "left side mirrored from the right (z -> -z)"),
    )


def trunk_lean_group(
    lumbar_flexion: float = POSTURE["lumbar_flexion"][0],
    coordinate: str = "rider_lean",
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Erector spinae and obliques of both sides acting on the trunk lean ``coordinate``.

    Parameters
    ----------
    lumbar_flexion : float
        Fixed forward flexion of the trunk at the lumbar joint [rad] (Gait2392
        ``lumbar_extension = -lumbar_flexion``).
    coordinate : str
        Upper-body lean relative to the pelvis about the pelvis' longitudinal axis [rad],
        positive to the right.
    curves : Thelen2003Curves, optional
    """
    curves = curves or Thelen2003Curves()
    actuators = []
    for side, mirror in (("r", False), ("l", True)):
        for m in _TRUNK:
            origin = _mirror(m.proximal[0]) if mirror else m.proximal[0]
            insertion = _mirror(m.insertion) if mirror else m.insertion
            # torso relative to pelvis: R_x(psi) R_z(-lumbar_flexion)
            posed = tuple(rotate((0.0, 0.0, 1.0), -lumbar_flexion, insertion))
            path = JointCrossingPath(origin, posed, _BACK_CENTER, (1.0, 0.0, 0.0), gain=1.0)
            actuators.append(MuscleActuator(_params(m, f"{m.name}_{side}", GAIT2392), path,
                                            curves))
    return MuscleGroup(
        "rider_lean", coordinate, tuple(actuators),
        "erector spinae, internal and external obliques of both sides about Gait2392's back "
        "joint; lean psi rotates the torso by psi about the pelvis' longitudinal axis",
        (GAIT2392,),
        (f"lumbar flexion fixed at {lumbar_flexion:.4f} rad (rider pitch)",
         "one lumbar joint (Gait2392's back joint) stands for the lumbar spine",
         "rectus abdominis absent from the source model",
         "left side mirrored from the right (z -> -z)"),
    )


def steer_group(
    elbow_flexion: float = POSTURE["elbow_flexion"][0],
    shoulder_flexion: float = POSTURE["shoulder_flexion"][0],
    handlebar_half_width: float = POSTURE["handlebar_half_width"][0],
    grip_lever: float = POSTURE["grip_lever"][0],
    coordinate: str = "steer",
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Elbow flexors and extensors of both arms acting on the steer ``coordinate``.

    Parameters
    ----------
    elbow_flexion : float
        Elbow flexion at zero steer [rad] (Arm26 ``r_elbow_flex``).
    shoulder_flexion : float
        Fixed shoulder elevation [rad] (Arm26 ``r_shoulder_elev``); sets the constant part
        of the biarticular muscles' lengths.
    handlebar_half_width : float
        Lateral distance of each grip from the steer axis [m].
    grip_lever : float
        Elbow-to-grip distance ``l_f`` [m].
    coordinate : str
        Steer angle [rad], positive to the left (REP-103, this project's model).
    curves : Thelen2003Curves, optional
    """
    if not (handlebar_half_width > 0 and grip_lever > 0):
        raise ValueError("handlebar_half_width and grip_lever must be > 0 m")
    curves = curves or Thelen2003Curves()
    k = handlebar_half_width / grip_lever
    actuators = []
    for side, gain in (("r", -k), ("l", k)):  # steering left extends the right elbow
        actuators += _elbow_actuators(side, gain, elbow_flexion, shoulder_flexion, curves)
    return MuscleGroup(
        "steer", coordinate, tuple(actuators),
        "elbow flexors (biceps long/short, brachialis) and extensors (triceps long/lateral/"
        "medial) of both arms; the elbow angle follows the steer, theta = theta_0 -/+ "
        "(w/l_f) delta for the right/left arm, so the steer moment arm is -/+ (w/l_f) "
        "r_elbow",
        (ARM26, "de Leva (1996) J. Biomech. 29:1223, Table 4 (grip lever)"),
        (f"elbow flexion {elbow_flexion:.4f} rad and shoulder elevation {shoulder_flexion:.4f}"
         " rad at zero steer",
         f"handlebar half-width {handlebar_half_width} m, grip lever {grip_lever:.4f} m",
         "shoulders fixed, grip displacement normal to the forearm, small steer, rake ignored",
         "shoulder wrap objects ignored; the TRI cylinder's axis taken along the elbow axis",
         "left arm identical to the right (mirror image), with the opposite steer coupling"),
    )


def _elbow_actuators(
    side: str, gain: float, elbow_flexion: float, shoulder_flexion: float,
    curves: Thelen2003Curves,
) -> list[MuscleActuator]:
    """Arm26's six elbow muscles of one arm (``r``/``l``) on a coordinate ``q`` with elbow
    flexion ``elbow_flexion + gain q`` [rad]; the shoulder held at ``shoulder_flexion`` (the
    shoulder crossing of :func:`_arm_paths` a constant length)."""
    out = []
    for name, (F0, lopt, ls, alpha, _, _) in _ARM.items():
        full = _arm_paths(name, elbow_flexion, shoulder_flexion, 0, 1, 2)
        (_, elbow), *shoulder = full.crossings
        fixed = full.fixed_length + sum(c.mtu_length(0.0) for _, c in shoulder)
        path = dataclasses.replace(elbow, gain=gain, fixed_length=fixed)
        muscle = MuscleParameters(f"{name}_{side}", F0, lopt, ls, alpha, 10.0, ARM26)
        out.append(MuscleActuator(muscle, path, curves))
    return out


def elbow_group(
    side: str = "right",
    elbow_flexion: float = POSTURE["elbow_flexion"][0],
    shoulder_flexion: float = POSTURE["shoulder_flexion"][0],
    coordinate: str | None = None,
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Elbow flexors and extensors of one arm acting on its elbow joint.

    The rider's own elbow coordinate (biomechanical rider, ``elbow_<side>``; positive =
    flexion, its axis being ``(E - S) x (G - E)``) is the deviation from the design posture,
    so the Arm26 flexion is ``elbow_flexion + q`` [rad], the shoulder held fixed. The
    simulation steers with :func:`arm_group` instead, whose biarticular muscles also act at
    the shoulder.

    Parameters
    ----------
    side : {"right", "left"}
        Which arm.
    elbow_flexion : float
        Elbow flexion at the coordinate's zero [rad] (Arm26 ``r_elbow_flex``).
    shoulder_flexion : float
        Fixed shoulder elevation [rad]: the constant part of the biarticular muscles.
    coordinate : str, optional
        Default ``elbow_<side>``.
    curves : Thelen2003Curves, optional
    """
    if side not in ("right", "left"):
        raise ValueError(f"side must be 'right' or 'left', not '{side}'")
    curves = curves or Thelen2003Curves()
    acts = _elbow_actuators(side[0], 1.0, elbow_flexion, shoulder_flexion, curves)
    return MuscleGroup(
        f"elbow_{side}", coordinate or f"elbow_{side}", tuple(acts),
        f"elbow flexors (biceps long/short, brachialis) and extensors (triceps long/lateral/"
        f"medial) of the {side} arm on its elbow joint (flexion positive)",
        (ARM26,),
        (f"elbow flexion {elbow_flexion:.4f} rad at the coordinate's zero, shoulder elevation "
         f"{shoulder_flexion:.4f} rad fixed (biarticular muscles' shoulder part constant)",
         "shoulder wrap objects ignored; the TRI cylinder's axis taken along the elbow axis",
         "left arm identical to the right (mirror image)"),
    )


#: The Arm26 muscles whose paths start on the thorax/scapula and cross the shoulder too.
BIARTICULAR = tuple(name for name, pts in _ARM_POINTS.items() if pts[0][0] == "g")


def _arm_paths(name: str, elbow_flexion: float, shoulder_elevation: float, elbow: int,
               shoulder: int, n: int) -> MultiJointPath:
    """Arm26 path of muscle ``name`` over the coordinates ``x`` (length ``n``): the elbow
    flexion ``elbow_flexion + x[elbow]`` and, for a muscle starting on the thorax, the
    shoulder elevation ``shoulder_elevation + x[shoulder]`` [rad] (about ``r_shoulder_elev``,
    its crossing from the last thorax point to the first humerus point)."""
    pts = _ARM_POINTS[name]
    thorax = [np.asarray(p) for body, p in pts if body == "g"]
    humerus = [np.asarray(p) for body, p in pts if body == "h"]
    fixed = float(sum(np.linalg.norm(b - a) for seg in (thorax, humerus)
                      for a, b in itertools.pairwise(seg)))
    wraps, ulna = _ARM[name][5], _ARM[name][4]
    crossings = [(elbow, JointCrossingPath(tuple(humerus[-1]), ulna, _ELBOW_CENTER, _ELBOW_AXIS,
                                           offset=elbow_flexion,
                                           wrap=_TRI_CYLINDER if wraps else None))]
    if thorax:
        crossings.append((shoulder, JointCrossingPath(tuple(thorax[-1]), tuple(humerus[0]),
                                                      _SHOULDER_CENTER, _SHOULDER_AXIS,
                                                      offset=shoulder_elevation)))
    return MultiJointPath(tuple(crossings), n, fixed)


def arm_group(
    sides: tuple[str, ...] = ("left", "right"),
    elbow_flexion: float = POSTURE["elbow_flexion"][0],
    shoulder_elevation: float = POSTURE["shoulder_flexion"][0],
    coordinate: str = "steer",
    curves: Thelen2003Curves | None = None,
) -> MuscleGroup:
    """Arm26's six muscles of each arm, each acting at every joint its path crosses.

    The joint coordinates are, per side in ``sides``, ``elbow_<side>`` (flexion deviation
    from ``elbow_flexion``) and ``shoulder_<side>_elevation`` (Arm26 ``r_shoulder_elev``
    deviation from ``shoulder_elevation``, flexion positive) [rad]: :attr:`MuscleGroup.joints`.
    The paths (:class:`~.paths.MultiJointPath`) give ``l_MT(x)`` and ``r_ij = -dl_i/dx_j``:
    brachialis and the lateral and medial triceps cross the elbow only; biceps (long,
    short) and the long triceps cross the shoulder too (:data:`BIARTICULAR`). ``coordinate``
    names what the group's demand is on (the steer, through the arms' map
    :class:`~motorider_pin.control.arms.ArmSteering`).

    Parameters
    ----------
    sides : tuple of {"left", "right"}
    elbow_flexion, shoulder_elevation : float
        Arm26 elbow flexion and shoulder elevation at ``x = 0`` [rad] (both arms alike).
    coordinate : str
    curves : Thelen2003Curves, optional
    """
    if any(side not in ("right", "left") for side in sides):
        raise ValueError(f"sides must be 'right' or 'left', not {sides}")
    curves = curves or Thelen2003Curves()
    n = 2 * len(sides)
    acts = []
    for k, side in enumerate(sides):
        for name, (F0, lopt, ls, alpha, _, _) in _ARM.items():
            path = _arm_paths(name, elbow_flexion, shoulder_elevation, 2 * k, 2 * k + 1, n)
            muscle = MuscleParameters(f"{name}_{side[0]}", F0, lopt, ls, alpha, 10.0, ARM26)
            acts.append(MuscleActuator(muscle, path, curves))
    joints = tuple(j for side in sides for j in (f"elbow_{side}", f"shoulder_{side}_elevation"))
    return MuscleGroup(
        "arms", coordinate, tuple(acts),
        "elbow flexors (biceps long/short, brachialis) and extensors (triceps long/lateral/"
        "medial) of each arm at the elbow, and the biarticular biceps and long triceps at "
        "the shoulder's elevation too",
        (ARM26,),
        (f"elbow flexion {elbow_flexion:.4f} rad and shoulder elevation "
         f"{shoulder_elevation:.4f} rad at x = 0",
         "Arm26's one shoulder axis (elevation in its plane); no abduction or rotation "
         "moment arms, no pure shoulder muscles (Arm26 has none)",
         "shoulder wrap objects ignored; the TRI cylinder's axis taken along the elbow axis",
         "left arm identical to the right (mirror image)"),
        joints,
    )


#: Registry of the groups acting on one coordinate with both sides: name -> builder (keyword
#: arguments: the posture and coordinate). One arm's :func:`elbow_group` is built directly.
MUSCLE_GROUPS: dict[str, Callable[..., MuscleGroup]] = {
    "leg": leg_group,
    "rider_lateral": hip_lateral_group,
    "rider_lean": trunk_lean_group,
    "steer": steer_group,
}


def muscle_group(name: str, **posture: float | str) -> MuscleGroup:
    """The muscle group ``name`` (``leg``, ``rider_lateral``, ``rider_lean``, ``steer``).

    Keyword arguments go to the group's builder (posture angles, ``coordinate``); unknown
    ones raise ``TypeError``.

    Raises
    ------
    ValueError
        If ``name`` is not a registered group; the message lists the valid names.
    """
    try:
        builder = MUSCLE_GROUPS[name]
    except KeyError:
        valid = ", ".join(sorted(MUSCLE_GROUPS))
        raise ValueError(f"unknown muscle group '{name}' (valid: {valid})") from None
    return builder(**posture)
