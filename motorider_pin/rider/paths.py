"""Muscle paths across one revolute joint: straight lines and cylinder wraps, exact moment arms.

A :class:`JointCrossingPath` is the part of an OpenSim ``GeometryPath`` that crosses one
joint: from its last point on the parent body to its first point on the child body,
optionally wrapping over a cylinder fixed in the parent whose axis is (taken as) the joint
axis. The rest of the path does not move with the joint and enters as a constant
``fixed_length``. The joint angle is a linear function of a rider coordinate,
``theta = offset + gain q``, so one anatomical joint can serve a coordinate of the
motorcycle-rider model (e.g. the elbow serving the steer).

The length is evaluated in closed form and the moment arm ``r = -dl/dq`` analytically (the
derivative of a geodesic's length with respect to an end point is the unit vector of its
last straight segment), so ``r`` and ``l`` agree to rounding; the tests check it by finite
differences. ``length_and_moment_arm`` takes floats or CasADi symbols (the compiled closed
loop traces it): the wrap's cases go through :func:`~motorider_pin.rider.symbolic.select`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motorider_pin.rider.symbolic import is_symbolic, logic_or, ops, select

__all__ = ["JointCrossingPath", "MultiJointPath", "WrapCylinder", "rotate", "rotation_matrix"]

Vector = tuple[float, float, float]


def rotation_matrix(axis: Vector | np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix about the unit ``axis`` by ``angle`` [rad] (Rodrigues), shape (3, 3)."""
    n = np.asarray(axis, dtype=float)
    n = n / np.linalg.norm(n)
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def rotate(axis: Vector | np.ndarray, angle: float, v: Vector | np.ndarray) -> np.ndarray:
    """``v`` rotated about the unit ``axis`` by ``angle`` [rad], shape (3,)."""
    return rotation_matrix(axis, angle) @ np.asarray(v, dtype=float)


@dataclass(frozen=True)
class WrapCylinder:
    """A wrapping cylinder fixed in the parent body, its axis parallel to the joint axis.

    Attributes
    ----------
    center : tuple of 3 floats
        A point of the cylinder axis, parent frame [m].
    radius : float
        Radius [m].
    """

    center: Vector
    radius: float

    def __post_init__(self) -> None:
        if not self.radius > 0:
            raise ValueError("WrapCylinder radius must be > 0")


@dataclass(frozen=True)
class JointCrossingPath:
    """The segment of a muscle path that crosses a revolute joint.

    Attributes
    ----------
    origin : tuple of 3 floats
        Last path point on the parent body, parent frame [m].
    insertion : tuple of 3 floats
        First path point on the child body, in the child frame at joint angle 0 (the child
        frame's origin is the joint centre; any fixed posture rotation already applied) [m].
    joint_center : tuple of 3 floats
        Joint centre, parent frame [m].
    axis : tuple of 3 floats
        Joint axis, parent frame (normalised here); the child rotates by ``+theta`` about it.
    gain : float
        ``d theta / dq`` [rad per unit of q].
    offset : float
        ``theta`` at ``q = 0`` [rad].
    fixed_length : float
        Length of the rest of the muscle-tendon path, which does not move with ``q`` [m].
    wrap : WrapCylinder or None
        Optional cylinder the segment wraps over when the straight line would cross it
        (both ways round, the shorter taken: OpenSim's quadrant ``all``).
    """

    origin: Vector
    insertion: Vector
    joint_center: Vector
    axis: Vector
    gain: float = 1.0
    offset: float = 0.0
    fixed_length: float = 0.0
    wrap: WrapCylinder | None = None

    def __post_init__(self) -> None:
        if not np.linalg.norm(self.axis) > 0:
            raise ValueError("JointCrossingPath axis must be non-zero")
        if self.fixed_length < 0:
            raise ValueError("JointCrossingPath fixed_length must be >= 0")

    def joint_angle(self, q: float) -> float:
        """``theta = offset + gain q`` [rad]."""
        return self.offset + self.gain * q

    def insertion_point(self, q: float) -> np.ndarray:
        """The child point in the parent frame at coordinate ``q`` [m], shape (3,)."""
        return np.asarray(self.joint_center, dtype=float) + rotate(
            self.axis, self.joint_angle(q), self.insertion
        )

    def _segment(self, theta: float) -> tuple[float, float]:
        """Segment length [m] and its derivative with respect to ``theta`` [m/rad] (floats
        or CasADi symbols)."""
        m = ops(theta, numeric=math)  # the constants below stay floats
        n = _unit(self.axis)
        o = self.joint_center
        P = _sub(self.origin, o)
        Q = _rodrigues(n, theta, self.insertion, m)
        dz = _dot(_sub(Q, P), n)  # constant: a rotation about n keeps axial components
        p, q = _sub(P, _scale(n, _dot(P, n))), _sub(Q, _scale(n, _dot(Q, n)))
        qdot = _cross(n, q)  # velocity of the child point per unit theta
        c = None
        if self.wrap is not None:
            cw = _sub(self.wrap.center, o)
            c = _sub(cw, _scale(n, _dot(cw, n)))
        L, grad = _planar_geodesic(p, q, c, self.wrap.radius if self.wrap else 0.0, n, m)
        length = m.hypot(L, dz)
        return length, (L / _divisor(length)) * _dot(grad, qdot)

    def length_and_moment_arm(self, q: float) -> tuple[float, float]:
        """``(l_MT(q) [m], r(q) [m])`` in one evaluation (``q`` a float or a CasADi symbol)."""
        seg, dseg = self._segment(self.joint_angle(q))
        return self.fixed_length + seg, -self.gain * dseg

    def mtu_length(self, q: float) -> float:
        """Muscle-tendon length ``fixed_length + segment(q)`` [m]."""
        return self.fixed_length + self._segment(self.joint_angle(q))[0]

    def moment_arm(self, q: float) -> float:
        """``r(q) = -dl/dq = -gain dl/dtheta`` [m per unit of q]."""
        return -self.gain * self._segment(self.joint_angle(q))[1]


@dataclass(frozen=True)
class MultiJointPath:
    """A muscle path crossing several revolute joints, each served by one coordinate.

    The path's moving segments are independent (each joint moves only its own crossing
    segment: the segments share no point), so ``l(x) = fixed_length + sum_j seg_j(x_j)`` and
    the moment arm about coordinate ``j`` is ``r_j = -dl/dx_j`` of its crossing alone.

    Attributes
    ----------
    crossings : tuple of (int, JointCrossingPath)
        Coordinate index and the joint crossing it drives (``fixed_length`` 0 in each).
    n_coordinates : int
        Length of the coordinate vector ``x`` [rad].
    fixed_length : float
        Length of the path within the bodies (between the crossings) [m].
    """

    crossings: tuple[tuple[int, JointCrossingPath], ...]
    n_coordinates: int
    fixed_length: float = 0.0

    def __post_init__(self) -> None:
        if any(not 0 <= j < self.n_coordinates for j, _ in self.crossings):
            raise ValueError("MultiJointPath coordinate index out of range")
        if any(c.fixed_length != 0.0 for _, c in self.crossings):
            raise ValueError("MultiJointPath crossings must have fixed_length 0")

    def length_and_moment_arm(self, x) -> tuple[float, np.ndarray]:
        """``(l_MT(x) [m], r(x) [m/rad], shape (n_coordinates,))``; with CasADi symbols in
        ``x`` (a sequence), ``r`` is a list."""
        symbolic = is_symbolic(*x)
        length, r = self.fixed_length, [0.0] * self.n_coordinates
        for j, c in self.crossings:
            seg, r[j] = c.length_and_moment_arm(x[j] if symbolic else float(x[j]))
            length += seg
        return length, (r if symbolic else np.array(r))

    def mtu_length(self, x) -> float:
        """Muscle-tendon length [m] at the coordinates ``x``."""
        return self.length_and_moment_arm(x)[0]

    def moment_arm(self, x) -> np.ndarray:
        """``r_j(x) = -dl_MT/dx_j`` [m/rad], shape (n_coordinates,)."""
        return self.length_and_moment_arm(x)[1]


# 3-vector helpers on tuples: the paths are evaluated inside ODE right-hand sides, where
# numpy's per-call overhead on 3-vectors dominates.
V3 = tuple[float, float, float]


def _sub(a: V3, b: V3) -> V3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _scale(a: V3, k: float) -> V3:
    return (a[0] * k, a[1] * k, a[2] * k)


def _div(a: V3, k: float) -> V3:
    return (a[0] / k, a[1] / k, a[2] / k)


def _dot(a: V3, b: V3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: V3, b: V3) -> V3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _divisor(x: float) -> float:
    """``x`` if positive, else infinity: dividing by it gives a zero-length segment the
    direction 0. (Not ``select(x > 0, ..., 0)``: CasADi hoists a zero branch over every
    product it enters, and the moment arm enters the allocation's ~n^2 products.)"""
    return select(x > 0, lambda: x, lambda: math.inf)


# ``m`` below: math, or its CasADi counterparts for a symbolic joint angle (symbolic.ops)
def _norm(a: V3, m=math) -> float:
    return m.sqrt(_dot(a, a))


def _unit(a: V3, m=math) -> V3:
    return _div(a, _norm(a, m))


def _rodrigues(n: V3, angle: float, v: V3, m=math) -> V3:
    """``v`` rotated about the unit ``n`` by ``angle``."""
    c, s = m.cos(angle), m.sin(angle)
    nxv, ndv = _cross(n, v), _dot(n, v) * (1.0 - c)
    return (v[0] * c + nxv[0] * s + n[0] * ndv, v[1] * c + nxv[1] * s + n[1] * ndv,
            v[2] * c + nxv[2] * s + n[2] * ndv)


def _planar_geodesic(p: V3, q: V3, c: V3 | None, R: float, n: V3,
                     m=math) -> tuple[float, V3]:
    """Shortest planar path from ``p`` to ``q`` around the wrap circle, and ``dL/dq``.

    All vectors are relative to the joint centre and lie in the plane normal to the axis;
    ``c`` is the circle centre (None: no wrap), ``R`` its radius. Without a wrap, or when
    the straight segment clears the circle, ``L = |q - p|``. Otherwise (the angle ``gamma``
    between ``a = p - c`` and ``b = q - c`` exceeds the two tangent half-angles
    ``acos(R/d)``) the path is tangent-arc-tangent,
    ``L = t1 + t2 + R (gamma - acos(R/d1) - acos(R/d2))`` with ``t = sqrt(d^2 - R^2)``; its
    gradient with respect to ``q`` is the unit vector from the second tangent point to
    ``q``: ``(t2/d2) b_hat - (R/d2) u``, ``u`` the unit vector normal to ``b`` towards ``a``
    (when ``a`` and ``b`` are opposite both ways round are equally short and the length has
    a kink; ``u = n x b_hat`` then picks one side).
    """
    chord = _sub(q, p)
    straight = _norm(chord, m)
    straight_grad = _div(chord, _divisor(straight))
    if c is None:
        return straight, straight_grad
    a, b = _sub(p, c), _sub(q, c)  # p and c are fixed in the parent: a, d1 are floats
    d1, d2 = _norm(a), _norm(b, m)

    def unwrapped() -> tuple:
        return straight, straight_grad

    def around(beta) -> tuple:
        t1, t2 = math.sqrt(d1 * d1 - R * R), m.sqrt(d2 * d2 - R * R)
        b_hat, a_hat = _div(b, d2), _div(a, d1)
        u = _sub(a_hat, _scale(b_hat, _dot(a_hat, b_hat)))
        u = select(_norm(u, m) > 1e-12, lambda: _unit(u, m), lambda: _unit(_cross(n, b_hat), m))
        grad = _sub(_div(_scale(b_hat, t2), d2), _div(_scale(u, R), d2))
        return t1 + t2 + R * beta, grad

    def outside() -> tuple:
        gamma = m.atan2(_norm(_cross(a, b), m), _dot(a, b))
        beta = gamma - math.acos(R / d1) - m.acos(R / d2)
        return select(beta <= 0.0, unwrapped, lambda: around(beta))

    # an end point inside the cylinder: no wrapping solution
    return select(logic_or(d1 <= R, d2 <= R), unwrapped, outside)
