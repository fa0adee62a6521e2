"""Wheel–ground contact: toroidal wheel geometry and rolling constraints on flat ground
(z = 0), and on a road surface ``z = h(x, y)`` (:func:`surface_contact`).

A wheel is a torus: outer radius ``r`` (centre to tread crown) and crown radius ``rho``
(tyre cross-section); ``rho = 0`` is the benchmark's knife edge. The geometry functions use
only indexing and arithmetic, so one implementation serves NumPy arrays (Pinocchio side) and
CasADi expressions (the symbolic twin).

Notes
-----
With the wheel spin axis ``a`` (unit, world axes), the unit vector in the wheel plane pointing
down towards the ground is ``d = (a_z a_x / n, a_z a_y / n, -n)`` with ``n = sqrt(1 - a_z^2)``.
The contact point is ``p = c + (r - rho) d - rho e_z`` (``c``: wheel centre): the lowest point
of the crown circle's centre line, moved down by ``rho``. Its height,
``c_z - (r - rho) n - rho``, is the holonomic constraint; the rolling constraint is that the
wheel's material point at ``p`` has zero velocity. Its normal component equals the time
derivative of the holonomic constraint, so the three rows ``v_p = 0`` per wheel are the
velocity constraints (holonomic and non-holonomic together).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = [
    "WheelContact",
    "contact_height",
    "contact_offset",
    "deflected",
    "radial_direction",
    "surface_contact",
]

#: Newton steps of :func:`surface_contact`'s tangent point, from the flat-ground contact
#: (quadratic convergence: on a 2 cm bump 0.5 m long the contact moves 4e-3, 2e-4, 7e-7 m at
#: steps 1 to 3, the 4th reaches rounding; tests/test_road.py checks the point on the surface).
SURFACE_NEWTON_STEPS = 4


@dataclass(frozen=True)
class WheelContact:
    """A wheel touching flat ground.

    Attributes
    ----------
    name : str
        Contact name (``rear``, ``front``).
    joint : str
        Name of the wheel's spin joint; its frame has the spin axis along local y.
    radius : float
        Outer radius [m].
    crown_radius : float
        Tyre crown radius [m], 0 for a knife edge.
    tread : str or None
        With radial tyre compliance: the prismatic tyre joint whose travel ``delta`` is the
        tyre's radial deflection. The holonomic constraint (and the normal velocity row, its
        rate) is then that of the deflected wheel, radius ``radius - delta`` along the
        wheel-plane direction ``d`` to the ground (:func:`radial_direction`), whatever the
        hub carrier's orientation; the tangential rows roll on the undeflected radius (an
        inextensible tread belt), so that ``V = omega r`` stays the forward speed. None:
        radially rigid.
    """

    name: str
    joint: str
    radius: float
    crown_radius: float
    tread: str | None = None


def _axis_terms(R: Any) -> tuple[Any, Any, Any, Any]:
    ax, ay, az = R[0, 1], R[1, 1], R[2, 1]
    n = (1.0 - az * az) ** 0.5
    return ax, ay, az, n


def radial_direction(R: Any) -> tuple[Any, Any, Any]:
    """Unit vector ``d`` in the wheel plane from the centre towards the ground (world axes)."""
    ax, ay, az, n = _axis_terms(R)
    return (az * ax / n, az * ay / n, -n)


def deflected(wheel: WheelContact, deflection: Any) -> WheelContact:
    """The contact of a wheel whose tyre is deflected radially by ``deflection`` [m]."""
    return WheelContact(
        wheel.name, wheel.joint, wheel.radius - deflection, wheel.crown_radius, wheel.tread
    )


def contact_offset(R: Any, wheel: WheelContact) -> tuple[Any, Any, Any]:
    """Vector from the wheel centre to the contact point, world axes [m].

    Parameters
    ----------
    R : array-like, shape (3, 3)
        Rotation of the wheel joint frame in the world (spin axis = column 1).
    wheel : WheelContact
        Wheel geometry.

    Returns
    -------
    tuple of three scalars (NumPy floats or CasADi expressions).
    """
    ax, ay, az, n = _axis_terms(R)
    k = wheel.radius - wheel.crown_radius
    return (k * az * ax / n, k * az * ay / n, -k * n - wheel.crown_radius)


def contact_offset_rate(R: Any, omega: Any, wheel: WheelContact) -> tuple[Any, Any, Any]:
    """Time derivative of :func:`contact_offset` for wheel angular velocity ``omega`` [m/s].

    ``omega`` is the wheel's angular velocity in world axes [rad/s], shape (3,). The offset
    depends on the spin axis only, whose rate is ``omega x a``.
    """
    ax, ay, az, n = _axis_terms(R)
    wx, wy, wz = omega[0], omega[1], omega[2]
    dax, day, daz = wy * az - wz * ay, wz * ax - wx * az, wx * ay - wy * ax
    dn = -az * daz / n
    k = wheel.radius - wheel.crown_radius
    ddx = (daz * ax + az * dax) / n - az * ax * dn / (n * n)
    ddy = (daz * ay + az * day) / n - az * ay * dn / (n * n)
    return (k * ddx, k * ddy, -k * dn)


def contact_height(R: Any, centre_z: Any, wheel: WheelContact) -> Any:
    """Height of the contact point above the ground [m]: the holonomic constraint residual."""
    _, _, _, n = _axis_terms(R)
    return centre_z - (wheel.radius - wheel.crown_radius) * n - wheel.crown_radius


def _on_plane(s: Any, c: Any, a: Any, k: Any, rho: Any, surface: Any):
    """Contact of the torus with the tangent plane of ``surface`` at ``s`` = (x, y): unit
    normal ``n``, contact point ``p``, height ``n . (c - P0) - k m - rho`` (SX)."""
    import casadi as ca

    xy = ca.SX.sym("xy", 2)
    h_xy = surface(xy[0], xy[1])
    h, grad = ca.substitute([h_xy, ca.gradient(h_xy, xy)], [xy], [s])
    n = ca.vertcat(-grad[0], -grad[1], 1.0)
    n = n / ca.norm_2(n)
    na = ca.dot(n, a)
    m = ca.sqrt(1.0 - na * na)
    d = -(n - na * a) / m
    p = c + k * d - rho * n
    gap = ca.dot(n, c - ca.vertcat(s[0], s[1], h)) - k * m - rho
    return n, p, gap


def surface_contact(R: Any, centre: Any, k: Any, rho: Any, surface: Any):
    """A toroidal wheel on the surface ``z = surface(x, y)`` (CasADi SX).

    Parameters
    ----------
    R : casadi.SX, shape (3, 3)
        Rotation of the wheel joint frame (spin axis = column 1).
    centre : casadi.SX, shape (3,)
        Wheel centre [m].
    k, rho : float or casadi.SX
        Distance from the centre to the crown circle's centre line, ``r - rho`` [m], and the
        crown radius ``rho`` [m].
    surface : callable
        ``(x, y) -> h`` [m], array-generic (:meth:`motorider_pin.model.road.Road.surface`).

    Returns
    -------
    offset : casadi.SX, shape (3,)
        Centre to contact point [m].
    gap : casadi.SX
        Height of the contact point above the surface along its normal [m]: the holonomic
        constraint.
    normal : casadi.SX, shape (3,)
        Unit surface normal at the contact.

    Notes
    -----
    The contact is the point where the torus touches the surface's tangent plane at a point
    ``s``, and ``s`` is the contact point itself (horizontal position): the fixed point
    ``s = p_xy(s)``, solved by :data:`SURFACE_NEWTON_STEPS` Newton steps from the flat
    contact ``s_0``. At the fixed point the plane is the surface's tangent plane *at the
    contact*, so the point, the normal and the gap (to first order in the gap, the distance to
    the surface along the normal) are exact for any surface whose curvature radius exceeds
    the wheel's where it is concave (one contact point); the Newton residual is rounding.
    """
    import casadi as ca

    a = R[:, 1]
    flat = ca.vertcat(*contact_offset(R, WheelContact("", "", k + rho, rho)))
    s = centre[0:2] + flat[0:2]
    sym = ca.SX.sym("s", 2)
    G = sym - _on_plane(sym, centre, a, k, rho, surface)[1][0:2]
    step = ca.solve(ca.jacobian(G, sym), G)
    for _ in range(SURFACE_NEWTON_STEPS):
        s = s - ca.substitute(step, sym, s)
    n, p, gap = _on_plane(s, centre, a, k, rho, surface)
    return p - centre, gap, n
