"""CasADi twin of a :class:`pinocchio.Model`: kinematics and dynamics as CasADi expressions.

The PyPI ``pin`` wheel ships without ``pinocchio.casadi``, so this module re-implements the
few algorithms we need (forward kinematics, RNEA, CRBA, ABA) on top of CasADi operations.
:class:`CasadiTwin` reads the Pinocchio model once (joints, parents, placements, inertias,
armature, gravity, frames) and then evaluates everything with CasADi ops, so the same code
accepts ``casadi.SX``, ``casadi.MX``, ``casadi.DM`` and plain numpy arrays.

Conventions are Pinocchio's, so results can be compared entry by entry:

* spatial motion and force vectors are ``(linear, angular)``;
* ``oMi[i] = oMi[parent[i]] * jointPlacements[i] * XJ(q_i)``;
* joint velocities ``data.v[i]`` are expressed in the local joint frame;
* a body inertia is (mass, lever = COM in the joint frame, rotational inertia about the COM);
* gravity enters through the base acceleration ``a_0 = -model.gravity``;
* ``model.armature`` is added as ``armature * a`` to the RNEA torque and on the diagonal of
  the CRBA mass matrix (and of the ABA joint-space inertia), as Pinocchio 4 does.

Supported joints (``joint.shortname()``): ``JointModelRX/RY/RZ``,
``JointModelRevoluteUnaligned``, ``JointModelRUBX/RUBY/RUBZ`` and
``JointModelRevoluteUnboundedUnaligned`` (q = (cos, sin)), ``JointModelPX/PY/PZ``,
``JointModelPrismaticUnaligned`` and ``JointModelFreeFlyer``
(q = (x, y, z, qx, qy, qz, qw), v = local spatial velocity (linear, angular)).
Any other joint raises :class:`ValueError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np
import pinocchio as pin

__all__ = ["SUPPORTED_JOINTS", "CasadiTwin", "TwinParameters"]

Expr = ca.SX | ca.MX | ca.DM
"""A CasADi matrix; numeric inputs come back as ``casadi.DM``."""
ArrayLike = ca.SX | ca.MX | ca.DM | np.ndarray | list | tuple
Placement = tuple[Expr, Expr]
"""``(R, p)``: rotation (3 x 3) and translation (3 x 1, m) of a frame in its parent."""
Motion = tuple[Expr, Expr]
"""``(linear, angular)`` 3 x k blocks of spatial motion (m/s, rad/s) or force (N, N m)."""

_REVOLUTE_ALIGNED = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}
_UNBOUNDED_ALIGNED = {"JointModelRUBX": 0, "JointModelRUBY": 1, "JointModelRUBZ": 2}
_PRISMATIC_ALIGNED = {"JointModelPX": 0, "JointModelPY": 1, "JointModelPZ": 2}
SUPPORTED_JOINTS = (
    *_REVOLUTE_ALIGNED,
    "JointModelRevoluteUnaligned",
    *_UNBOUNDED_ALIGNED,
    "JointModelRevoluteUnboundedUnaligned",
    *_PRISMATIC_ALIGNED,
    "JointModelPrismaticUnaligned",
    "JointModelFreeFlyer",
)

# Below this squared rotation angle (rad^2) exp6 uses Taylor series: the closed forms divide
# by theta and would give NaN values and derivatives at theta = 0.  The dropped term of each
# series is O(theta^6) < 1e-12 / 5040, far below double rounding.
_EXP_TAYLOR_THETA2 = 1e-4


def _dm(x: np.ndarray) -> ca.DM:
    """Constant as a DM with exact zeros made structural, so SX/MX graphs stay small."""
    return ca.sparsify(ca.DM(np.asarray(x, dtype=float)))


def _skew(w: Expr) -> Expr:
    """Skew matrix ``[w]x`` (3 x 3) of a 3 x 1 vector, so that ``[w]x b = w x b``."""
    zero = ca.DM(1, 1)
    return ca.vertcat(
        ca.horzcat(zero, -w[2], w[1]),
        ca.horzcat(w[2], zero, -w[0]),
        ca.horzcat(-w[1], w[0], zero),
    )


def _skew_np(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _compose(a: Placement, b: Placement) -> Placement:
    """SE3 product ``a * b``."""
    Ra, pa = a
    Rb, pb = b
    return ca.mtimes(Ra, Rb), pa + ca.mtimes(Ra, pb)


def _motion_act_inv(M: Placement, m: Motion) -> Motion:
    """Express in the child frame a motion given in the parent frame (``M.actInv(m)``)."""
    R, p = M
    lin, ang = m
    return ca.mtimes(R.T, lin - ca.mtimes(_skew(p), ang)), ca.mtimes(R.T, ang)


def _force_act(M: Placement, f: Motion) -> Motion:
    """Express in the parent frame a force (3 x k blocks) given in the child frame."""
    R, p = M
    lin = ca.mtimes(R, f[0])
    return lin, ca.mtimes(R, f[1]) + ca.mtimes(_skew(p), lin)


def _motion_cross(v: Motion, m: Motion) -> Motion:
    """Spatial motion cross product ``v x m``."""
    return (
        ca.cross(v[1], m[0]) + ca.cross(v[0], m[1]),
        ca.cross(v[1], m[1]),
    )


def _force_cross(v: Motion, f: Motion) -> Motion:
    """Spatial force cross product ``v x* f``."""
    return (
        ca.cross(v[1], f[0]),
        ca.cross(v[1], f[1]) + ca.cross(v[0], f[0]),
    )


@dataclass(frozen=True)
class _Inertia:
    """Rigid-body inertia about the frame origin, kept additive (no division by mass).

    ``mass`` (kg), ``h = mass * com`` (kg m, 3 x 1) and ``Ibar`` (kg m^2, 3 x 3) the
    rotational inertia about the frame origin, ``Ibar = I_com - mass [com]x^2``.  Summing
    composite inertias in this form is safe for massless links, unlike (mass, com, I_com).
    """

    mass: Expr
    h: Expr
    Ibar: Expr

    @classmethod
    def from_pinocchio(cls, inertia: pin.Inertia) -> _Inertia:
        m = float(inertia.mass)
        c = np.asarray(inertia.lever, dtype=float)
        Sc = _skew_np(c)
        return cls(_dm(m), _dm(m * c), _dm(np.asarray(inertia.inertia) - m * Sc @ Sc))

    def apply(self, m: Motion) -> Motion:
        """Momentum ``I * m`` (N s or N, 3 x k blocks) of motion blocks ``m``."""
        Sh = _skew(self.h)
        return (
            self.mass * m[0] - ca.mtimes(Sh, m[1]),
            ca.mtimes(Sh, m[0]) + ca.mtimes(self.Ibar, m[1]),
        )

    def to_parent(self, M: Placement) -> _Inertia:
        """Same body inertia expressed in the parent frame of placement ``M = (R, p)``."""
        R, p = M
        Rh = ca.mtimes(R, self.h)
        Sp, SRh = _skew(p), _skew(Rh)
        Ibar = (
            ca.mtimes([R, self.Ibar, R.T])
            - ca.mtimes(SRh, Sp)
            - ca.mtimes(Sp, SRh)
            - self.mass * ca.mtimes(Sp, Sp)
        )
        return _Inertia(self.mass, Rh + self.mass * p, Ibar)

    def __add__(self, other: _Inertia) -> _Inertia:
        return _Inertia(self.mass + other.mass, self.h + other.h, self.Ibar + other.Ibar)

    def matrix(self) -> Expr:
        """6 x 6 spatial inertia matrix in ``(linear, angular)`` ordering."""
        Sh = _skew(self.h)
        return ca.blockcat([[self.mass * ca.DM.eye(3), -Sh], [Sh, self.Ibar]])


@dataclass(frozen=True)
class _Joint:
    """What the twin keeps of one Pinocchio joint."""

    jid: int
    name: str
    kind: str  # "revolute", "unbounded", "prismatic" or "freeflyer"
    axis: np.ndarray | Expr | None  # unit axis for 1-dof joints (an expression if parametric)
    aligned: int | None  # 0/1/2 for x/y/z-aligned joints: explicit, sparse rotations
    parent: int
    idx_q: int
    nq: int
    idx_v: int
    nv: int
    placement: Placement
    inertia: _Inertia
    armature: np.ndarray
    S: Expr  # motion subspace (6 x nv), constant in the joint frame for all kinds

    def axis_expr(self) -> Expr:
        """The unit axis as a CasADi column (a constant, or an expression of parameters)."""
        return _dm(self.axis) if isinstance(self.axis, np.ndarray) else self.axis

    def motion(self, qd: Expr) -> Motion:
        """Joint spatial velocity (or acceleration) ``S qd`` in the joint frame."""
        if self.kind == "freeflyer":
            return qd[0:3, :], qd[3:6, :]
        if self.kind == "prismatic":
            return self.axis_expr() * qd, ca.DM(3, 1)
        return ca.DM(3, 1), self.axis_expr() * qd

    def project(self, f: Motion) -> Expr:
        """``S^T f`` (nv x k) for force blocks ``f``."""
        if self.kind == "freeflyer":
            return ca.vertcat(f[0], f[1])
        block = f[0] if self.kind == "prismatic" else f[1]
        if self.aligned is not None:
            return block[self.aligned, :]
        return ca.mtimes(self.axis_expr().T, block)

    def transform(self, qj: Expr) -> Placement:
        """Joint transform ``XJ(q_j)`` (rotation, translation in m)."""
        if self.kind in ("revolute", "unbounded"):
            if self.kind == "revolute":
                c, s = ca.cos(qj[0]), ca.sin(qj[0])
            else:
                # Pinocchio uses (cos, sin) as stored, without normalising.
                c, s = qj[0], qj[1]
            return _rotation(self.axis, self.aligned, c, s), ca.DM(3, 1)
        if self.kind == "prismatic":
            return ca.DM.eye(3), self.axis_expr() * qj[0]
        return _quat_to_matrix(qj[3:7]), qj[0:3]


def _rotation(axis: np.ndarray, aligned: int | None, c: Expr, s: Expr) -> Expr:
    """Rotation matrix about a unit ``axis`` given cos and sin of the angle."""
    zero, one = ca.DM(1, 1), ca.DM(1)
    if aligned == 0:
        rows = [[one, zero, zero], [zero, c, -s], [zero, s, c]]
    elif aligned == 1:
        rows = [[c, zero, s], [zero, one, zero], [-s, zero, c]]
    elif aligned == 2:
        rows = [[c, -s, zero], [s, c, zero], [zero, zero, one]]
    else:
        # Pinocchio's toRotationMatrix: c I + (1 - c) a a^T + s [a]x.
        if not isinstance(axis, np.ndarray):  # an expression of the twin's parameters
            return c * ca.DM.eye(3) + (1 - c) * ca.mtimes(axis, axis.T) + s * _skew(axis)
        return c * ca.DM.eye(3) + (1 - c) * _dm(np.outer(axis, axis)) + s * _dm(_skew_np(axis))
    return ca.vertcat(*[ca.horzcat(*row) for row in rows])


def _quat_to_matrix(quat: Expr) -> Expr:
    """Rotation matrix of quaternion ``(x, y, z, w)``.

    Eigen's ``toRotationMatrix`` formula, which (like Pinocchio) assumes a unit quaternion and
    does not normalise.
    """
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return ca.vertcat(
        ca.horzcat(1 - (tyy + tzz), txy - twz, txz + twy),
        ca.horzcat(txy + twz, 1 - (txx + tzz), tyz - twx),
        ca.horzcat(txz - twy, tyz + twx, 1 - (txx + tyy)),
    )


def _quat_mul(a: Expr, b: Expr) -> Expr:
    """Hamilton product of quaternions stored as ``(x, y, z, w)``."""
    va, wa, vb, wb = a[0:3], a[3], b[0:3], b[3]
    return ca.vertcat(wa * vb + wb * va + ca.cross(va, vb), wa * wb - ca.dot(va, vb))


def _exp6_coefficients(theta2: Expr) -> tuple[Expr, Expr, Expr, Expr, Expr]:
    """Smooth ``sin(t)/t``, ``(1-cos t)/t^2``, ``(t-sin t)/t^3``, ``sin(t/2)/t``, ``cos(t/2)``.

    ``theta2 = t^2`` (rad^2).  Closed forms are evaluated at a safe argument away from zero,
    so neither branch of the ``if_else`` produces NaN, and AD at ``t = 0`` is exact.
    """
    small = theta2 < _EXP_TAYLOR_THETA2
    t2 = ca.if_else(small, 1.0, theta2)
    t = ca.sqrt(t2)
    s, s_half = ca.sin(t), ca.sin(t / 2)
    a_exact = s / t
    b_exact = 2 * s_half**2 / t2  # 1 - cos t = 2 sin^2(t/2), no cancellation
    c_exact = (1 - a_exact) / t2
    h_exact = s_half / t
    k_exact = ca.cos(t / 2)
    x = theta2
    a = ca.if_else(small, 1 - x / 6 + x**2 / 120, a_exact)
    b = ca.if_else(small, 0.5 - x / 24 + x**2 / 720, b_exact)
    c = ca.if_else(small, 1.0 / 6 - x / 120 + x**2 / 5040, c_exact)
    h = ca.if_else(small, 0.5 - x / 48 + x**2 / 3840, h_exact)
    k = ca.if_else(small, 1 - x / 8 + x**2 / 384, k_exact)
    return a, b, c, h, k


def _as_column(x: ArrayLike, n: int, what: str) -> Expr:
    """Column vector of length ``n`` as a CasADi matrix (numeric input becomes DM)."""
    if isinstance(x, (ca.SX, ca.MX, ca.DM)):
        if x.shape == (1, n) and n != 1:
            x = x.T
        if x.shape != (n, 1):
            raise ValueError(f"{what} must have {n} entries, got shape {x.shape}")
        return x
    arr = np.asarray(x, dtype=float)
    if arr.size != n or arr.ndim > 2 or (arr.ndim == 2 and 1 not in arr.shape):
        raise ValueError(f"{what} must have {n} entries, got shape {arr.shape}")
    return ca.DM(arr.reshape(n, 1))


@dataclass(frozen=True)
class TwinParameters:
    """Placements, inertias and joint axes of a model as expressions of a parameter vector.

    Attributes
    ----------
    symbols : casadi.SX
        The parameter vector (a column of pure symbols).
    placements : mapping of str to (R, t)
        Per joint name: the joint's placement in its parent joint frame, rotation (3 x 3) and
        translation (3 x 1) [m], like ``model.jointPlacements``.
    inertias : mapping of str to (mass, lever, inertia)
        Per joint name: the body the joint carries, mass [kg], mass centre in the joint
        frame (3 x 1) [m] and rotational inertia about it (3 x 3) [kg m^2], like
        ``model.inertias``.
    axes : mapping of str to axis
        Per joint name: the unit axis (3 x 1) of a ``*Unaligned`` joint.
    gravity : expression, optional
        Linear gravity acceleration (3 x 1) [m/s^2], like ``model.gravity.linear``.

    Joints left out keep the ``pinocchio.Model``'s constants.
    """

    symbols: ca.SX
    placements: dict = field(default_factory=dict)
    inertias: dict = field(default_factory=dict)
    axes: dict = field(default_factory=dict)
    gravity: Expr | None = None


class CasadiTwin:
    """CasADi twin of a Pinocchio model.

    Parameters
    ----------
    model : pinocchio.Model
        The model to mirror.  It is read once: later edits of ``model`` are not seen.
    parameters : TwinParameters, optional
        Placements, inertias, axes and gravity given as expressions of a parameter vector
        instead of the model's constants (the joint tree stays the model's).  Functions of
        :meth:`function` then take the parameter vector as their last input, ``p``.

    Attributes
    ----------
    nq, nv : int
        Sizes of the configuration and tangent (velocity) spaces.
    njoints : int
        Number of joints including the universe (index 0).
    names : tuple of str
        Joint names, index 0 = ``"universe"`` (same order as ``model.names``).
    parents : tuple of int
        Parent joint of each joint (``model.parents``).
    idx_q, idx_v, nqs, nvs : tuple of int
        Start index and size of each joint in ``q`` and in ``v`` (universe: 0, 0).

    Notes
    -----
    Every method accepts ``casadi.SX``, ``casadi.MX``, ``casadi.DM`` or array-like inputs and
    returns CasADi matrices of the input's type (``DM`` for numeric input; use ``.full()`` for
    numpy).  Vectors may be columns or rows.  Do not mix SX and MX in one call.

    Raises
    ------
    ValueError
        If the model contains a joint type outside :data:`SUPPORTED_JOINTS`.
    """

    def __init__(self, model: pin.Model, parameters: TwinParameters | None = None) -> None:
        self.nq = int(model.nq)
        self.nv = int(model.nv)
        self.njoints = int(model.njoints)
        self.names = tuple(str(n) for n in model.names)
        self.parents = tuple(int(p) for p in model.parents)
        self.idx_q = tuple(int(i) for i in model.idx_qs)
        self.idx_v = tuple(int(i) for i in model.idx_vs)
        self.nqs = tuple(int(n) for n in model.nqs)
        self.nvs = tuple(int(n) for n in model.nvs)
        g = model.gravity
        self._gravity: Motion = (_dm(g.linear), _dm(g.angular))
        armature = np.asarray(model.armature, dtype=float)
        self._joints = tuple(
            self._read_joint(model, jid, armature) for jid in range(1, self.njoints)
        )
        # Frames: (parent joint, constant placement in that joint frame).
        self._frames = tuple(
            (int(f.parentJoint), (_dm(f.placement.rotation), _dm(f.placement.translation)))
            for f in model.frames
        )
        self._frame_ids: dict[str, int] = {}
        for i, f in enumerate(model.frames):
            self._frame_ids.setdefault(str(f.name), i)
        self._functions: dict[str, ca.Function] = {}
        #: The parameter vector (0 x 1 without parameters).
        self.parameters: ca.SX = ca.SX(0, 1) if parameters is None else parameters.symbols
        if parameters is not None:
            self._apply(parameters)

    def _apply(self, par: TwinParameters) -> None:
        """Replace the model's constants by the parameters' expressions."""
        names = {j.name: j for j in self._joints}
        unknown = sorted((set(par.placements) | set(par.inertias) | set(par.axes)) - set(names))
        if unknown:
            raise ValueError(f"TwinParameters name joints the model does not have: {unknown}")
        joints = []
        for j in self._joints:
            changes: dict = {}
            if j.name in par.placements:
                R, t = par.placements[j.name]
                changes["placement"] = (ca.SX(R), ca.SX(t))
            if j.name in par.inertias:
                m, c, I = (ca.SX(x) for x in par.inertias[j.name])
                Sc = _skew(c)
                changes["inertia"] = _Inertia(m, m * c, I - m * ca.mtimes(Sc, Sc))
            if j.name in par.axes:
                if j.aligned is not None or j.kind == "freeflyer":
                    raise ValueError(f"joint '{j.name}' is axis-aligned: no axis parameter")
                a = ca.SX(par.axes[j.name])
                zero = ca.SX(3, 1)
                S = ca.vertcat(a, zero) if j.kind == "prismatic" else ca.vertcat(zero, a)
                changes.update(axis=a, S=S)
            joints.append(replace(j, **changes) if changes else j)
        self._joints = tuple(joints)
        if par.gravity is not None:
            self._gravity = (ca.SX(par.gravity), self._gravity[1])

    @staticmethod
    def _read_joint(model: pin.Model, jid: int, armature: np.ndarray) -> _Joint:
        joint = model.joints[jid]
        kind_name = joint.shortname()
        axis: np.ndarray | None = None
        aligned: int | None = None
        if kind_name in _REVOLUTE_ALIGNED:
            kind, aligned = "revolute", _REVOLUTE_ALIGNED[kind_name]
        elif kind_name in _UNBOUNDED_ALIGNED:
            kind, aligned = "unbounded", _UNBOUNDED_ALIGNED[kind_name]
        elif kind_name in _PRISMATIC_ALIGNED:
            kind, aligned = "prismatic", _PRISMATIC_ALIGNED[kind_name]
        elif kind_name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
            kind = "revolute" if "Revolute" in kind_name else "prismatic"
            axis = np.asarray(joint.extract().axis, dtype=float).copy()
        elif kind_name == "JointModelRevoluteUnboundedUnaligned":
            # The Python binding exposes no axis accessor; the motion subspace S = (0, axis)
            # is constant, so read it from the joint data at the neutral (cos, sin) = (1, 0).
            kind = "unbounded"
            jdata = joint.createData()
            joint.calc(jdata, np.array([1.0, 0.0]))
            axis = np.asarray(jdata.S, dtype=float).reshape(6)[3:].copy()
        elif kind_name == "JointModelFreeFlyer":
            kind = "freeflyer"
        else:
            raise ValueError(
                f"CasadiTwin: joint '{model.names[jid]}' (id {jid}) has unsupported type "
                f"{kind_name}; supported types: {', '.join(SUPPORTED_JOINTS)}"
            )
        if aligned is not None:
            axis = np.eye(3)[aligned]
        nv = int(joint.nv)
        if kind == "freeflyer":
            S = np.eye(6)
        elif kind == "prismatic":
            S = np.concatenate([axis, np.zeros(3)]).reshape(6, 1)
        else:
            S = np.concatenate([np.zeros(3), axis]).reshape(6, 1)
        Mp = model.jointPlacements[jid]
        return _Joint(
            jid=jid,
            name=str(model.names[jid]),
            kind=kind,
            axis=axis,
            aligned=aligned,
            parent=int(model.parents[jid]),
            idx_q=int(joint.idx_q),
            nq=int(joint.nq),
            idx_v=int(joint.idx_v),
            nv=nv,
            placement=(_dm(Mp.rotation), _dm(Mp.translation)),
            inertia=_Inertia.from_pinocchio(model.inertias[jid]),
            armature=armature[joint.idx_v : joint.idx_v + nv].copy(),
            S=_dm(S),
        )

    # ------------------------------------------------------------------ helpers
    def _q(self, q: ArrayLike) -> Expr:
        return _as_column(q, self.nq, "q")

    def _v(self, v: ArrayLike, what: str) -> Expr:
        return _as_column(v, self.nv, what)

    def _local_placements(self, q: Expr) -> list[Placement]:
        """``liMi`` = placement of joint i in its parent joint frame, index-aligned with ids."""
        out: list[Placement] = [(ca.DM.eye(3), ca.DM(3, 1))]
        for j in self._joints:
            XJ = j.transform(q[j.idx_q : j.idx_q + j.nq])
            out.append(_compose(j.placement, XJ))
        return out

    def _stack_v(self, blocks: list[Expr]) -> Expr:
        """Stack per-joint tangent blocks (joint order 1..n) into an nv x k matrix by idx_v."""
        order = sorted(range(len(self._joints)), key=lambda k: self._joints[k].idx_v)
        return ca.vertcat(*[blocks[k] for k in order])

    # --------------------------------------------------------------- kinematics
    def joint_placements(self, q: ArrayLike) -> list[Placement]:
        """World placement of every joint frame, like ``data.oMi`` after ``forwardKinematics``.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration (rad, m; unit quaternions and (cos, sin) pairs where applicable).

        Returns
        -------
        list of (R, p)
            ``njoints`` entries; ``R`` is 3 x 3, ``p`` is 3 x 1 in m.  Entry 0 (universe) is
            the identity.
        """
        liMi = self._local_placements(self._q(q))
        oMi = [liMi[0]]
        for j in self._joints:
            oMi.append(_compose(oMi[j.parent], liMi[j.jid]))
        return oMi

    def joint_velocities(self, q: ArrayLike, v: ArrayLike) -> list[Motion]:
        """Spatial velocity of every joint frame in that frame, like ``data.v``.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.
        v : (nv,) array-like or CasADi column
            Joint velocity (rad/s, m/s; free-flyer: local (linear, angular)).

        Returns
        -------
        list of (linear, angular)
            ``njoints`` pairs of 3 x 1 vectors (m/s, rad/s); entry 0 (universe) is zero.
        """
        q, v = self._q(q), self._v(v, "v")
        liMi = self._local_placements(q)
        vel: list[Motion] = [(ca.DM(3, 1), ca.DM(3, 1))]
        for j in self._joints:
            vj = j.motion(v[j.idx_v : j.idx_v + j.nv])
            lin, ang = _motion_act_inv(liMi[j.jid], vel[j.parent])
            vel.append((lin + vj[0], ang + vj[1]))
        return vel

    def frame_placement(self, q: ArrayLike, frame: int | str) -> Placement:
        """World placement of one frame, like ``data.oMf`` after ``updateFramePlacements``.

        Only the joints between the universe and the frame are evaluated.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.
        frame : int or str
            Frame index in ``model.frames`` or frame name (first match, like
            ``model.getFrameId``).

        Returns
        -------
        (R, p)
            Rotation (3 x 3) and position (3 x 1, m) in the world frame.
        """
        q = self._q(q)
        fid = self._frame_ids[frame] if isinstance(frame, str) else int(frame)
        parent, placement = self._frames[fid]
        chain = []
        while parent > 0:
            chain.append(self._joints[parent - 1])
            parent = chain[-1].parent
        oMf = (ca.DM.eye(3), ca.DM(3, 1))
        for j in reversed(chain):
            oMf = _compose(oMf, _compose(j.placement, j.transform(q[j.idx_q : j.idx_q + j.nq])))
        return _compose(oMf, placement)

    def integrate(self, q: ArrayLike, dv: ArrayLike) -> Expr:
        """Configuration reached from ``q`` along the tangent vector ``dv``, like pin.integrate.

        Vector-space joints add ``dv``; unbounded revolute joints rotate (cos, sin) by ``dv``;
        a free flyer moves by ``M(q) * exp6(dv)`` with the quaternion product, Pinocchio's
        first-order renormalisation and (for rotations below pi) the same quaternion sign.
        Smooth at ``dv = 0``, so CasADi derivatives there give the tangent-space Jacobians
        that ``pin.computeRNEADerivatives`` returns.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.
        dv : (nv,) array-like or CasADi column
            Tangent displacement (rad, m; free-flyer: local (linear, angular)).

        Returns
        -------
        (nq, 1) CasADi matrix
        """
        q, dv = self._q(q), self._v(dv, "dv")
        blocks = []
        for j in sorted(self._joints, key=lambda jj: jj.idx_q):
            qj = q[j.idx_q : j.idx_q + j.nq]
            dj = dv[j.idx_v : j.idx_v + j.nv]
            if j.kind == "unbounded":
                c, s = ca.cos(dj[0]), ca.sin(dj[0])
                r = ca.vertcat(qj[0] * c - qj[1] * s, qj[1] * c + qj[0] * s)
                blocks.append(r * (3 - ca.dot(r, r)) / 2)
            elif j.kind == "freeflyer":
                vlin, w = dj[0:3], dj[3:6]
                a, b, c, h, k = _exp6_coefficients(ca.dot(w, w))
                trans = a * vlin + c * ca.dot(w, vlin) * w + b * ca.cross(w, vlin)
                pos = qj[0:3] + ca.mtimes(_quat_to_matrix(qj[3:7]), trans)
                quat = _quat_mul(qj[3:7], ca.vertcat(h * w, k))
                # Pinocchio keeps the result in the hemisphere of q, then renormalises to
                # first order.
                quat = ca.if_else(ca.dot(quat, qj[3:7]) < 0, -quat, quat)
                quat = quat * (3 - ca.dot(quat, quat)) / 2
                blocks.append(ca.vertcat(pos, quat))
            else:
                blocks.append(qj + dj)
        return ca.vertcat(*blocks) if blocks else q

    # ----------------------------------------------------------------- dynamics
    def rnea(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, gravity: bool = True) -> Expr:
        """Inverse dynamics by the recursive Newton-Euler algorithm, like ``pin.rnea``.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.
        v : (nv,) array-like or CasADi column
            Joint velocity (rad/s, m/s).
        a : (nv,) array-like or CasADi column
            Joint acceleration (rad/s^2, m/s^2).
        gravity : bool, default True
            Use ``model.gravity``; ``False`` means zero gravity.

        Returns
        -------
        (nv, 1) CasADi matrix
            Joint torques/forces (N m, N), including ``armature * a``.
        """
        q, v, a = self._q(q), self._v(v, "v"), self._v(a, "a")
        liMi = self._local_placements(q)
        zero = (ca.DM(3, 1), ca.DM(3, 1))
        vel: list[Motion] = [zero]
        acc: list[Motion] = [(-self._gravity[0], -self._gravity[1]) if gravity else zero]
        force: list[Motion] = [zero]
        for j in self._joints:
            vj = j.motion(v[j.idx_v : j.idx_v + j.nv])
            aj = j.motion(a[j.idx_v : j.idx_v + j.nv])
            vp = _motion_act_inv(liMi[j.jid], vel[j.parent])
            vi = (vp[0] + vj[0], vp[1] + vj[1])
            ap = _motion_act_inv(liMi[j.jid], acc[j.parent])
            # S is constant in the joint frame for every supported joint, so c_J = 0 and the
            # only velocity-product term is v_i x v_J.
            cor = _motion_cross(vi, vj)
            ai = (ap[0] + aj[0] + cor[0], ap[1] + aj[1] + cor[1])
            Ia, Iv = j.inertia.apply(ai), j.inertia.apply(vi)
            fc = _force_cross(vi, Iv)
            vel.append(vi)
            acc.append(ai)
            force.append((Ia[0] + fc[0], Ia[1] + fc[1]))
        tau: list[Expr | None] = [None] * len(self._joints)
        for k in range(len(self._joints) - 1, -1, -1):
            j = self._joints[k]
            fi = force[j.jid]
            tau[k] = j.project(fi) + _dm(j.armature) * a[j.idx_v : j.idx_v + j.nv]
            if j.parent > 0:
                fp = _force_act(liMi[j.jid], fi)
                f0 = force[j.parent]
                force[j.parent] = (f0[0] + fp[0], f0[1] + fp[1])
        return self._stack_v(tau) if tau else ca.DM(0, 1)

    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike) -> Expr:
        """Coriolis, centrifugal and gravity torques ``rnea(q, v, 0)`` (nv x 1, N m / N)."""
        return self.rnea(q, v, ca.DM(self.nv, 1))

    def crba(self, q: ArrayLike) -> Expr:
        """Joint-space inertia matrix by the composite-rigid-body algorithm, like ``pin.crba``.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.

        Returns
        -------
        (nv, nv) CasADi matrix
            Symmetric mass matrix (kg, kg m, kg m^2) with ``armature`` on the diagonal.
            Entries coupling joints on different branches are structural zeros.
        """
        q = self._q(q)
        liMi = self._local_placements(q)
        Yc: list[_Inertia | None] = [None] + [j.inertia for j in self._joints]
        blocks: dict[tuple[int, int], Expr] = {}
        for k in range(len(self._joints) - 1, -1, -1):
            j = self._joints[k]
            # F = Yc_i S_i: the force of unit joint motion, carried to every ancestor frame.
            F = Yc[j.jid].apply(j.motion(ca.DM.eye(j.nv)))
            Mii = j.project(F)
            if j.nv > 1:  # round-off would leave the free-flyer block slightly asymmetric
                Mii = (Mii + Mii.T) / 2
            blocks[(j.jid, j.jid)] = Mii + ca.diag(_dm(j.armature))
            anc = j.jid
            while self.parents[anc] > 0:
                F = _force_act(liMi[anc], F)
                anc = self.parents[anc]
                blocks[(anc, j.jid)] = self._joints[anc - 1].project(F)
            if j.parent > 0:
                Yc[j.parent] = Yc[j.parent] + Yc[j.jid].to_parent(liMi[j.jid])
        order = sorted(self._joints, key=lambda jj: jj.idx_v)
        kind = type(q) if isinstance(q, (ca.SX, ca.MX)) else ca.DM
        rows = []
        for ji in order:
            row = []
            for jk in order:
                if (ji.jid, jk.jid) in blocks:
                    blk = blocks[(ji.jid, jk.jid)]
                elif (jk.jid, ji.jid) in blocks:
                    blk = blocks[(jk.jid, ji.jid)].T
                else:
                    blk = ca.DM(ji.nv, jk.nv)
                row.append(kind(blk) if isinstance(blk, ca.DM) else blk)
            rows.append(row)
        return ca.blockcat(rows) if rows else ca.DM(0, 0)

    def aba(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> Expr:
        """Forward dynamics by the articulated-body algorithm, like ``pin.aba``.

        O(n) and free of a dense symbolic factorisation; equals
        ``solve(crba(q), tau - nonlinear_effects(q, v))`` including armature.

        Parameters
        ----------
        q : (nq,) array-like or CasADi column
            Configuration.
        v : (nv,) array-like or CasADi column
            Joint velocity (rad/s, m/s).
        tau : (nv,) array-like or CasADi column
            Joint torques/forces (N m, N).

        Returns
        -------
        (nv, 1) CasADi matrix
            Joint accelerations (rad/s^2, m/s^2).
        """
        q, v, tau = self._q(q), self._v(v, "v"), self._v(tau, "tau")
        liMi = self._local_placements(q)
        n = self.njoints
        X: list[Expr | None] = [None] * n  # 6 x 6 motion transform parent -> child (actInv)
        c: list[Expr | None] = [None] * n  # bias acceleration v_i x v_J (6 x 1)
        IA: list[Expr | None] = [None] * n
        pA: list[Expr | None] = [None] * n
        vel: list[Motion | None] = [(ca.DM(3, 1), ca.DM(3, 1))] + [None] * (n - 1)
        for j in self._joints:
            R, p = liMi[j.jid]
            RT = R.T
            X[j.jid] = ca.blockcat([[RT, -ca.mtimes(RT, _skew(p))], [ca.DM(3, 3), RT]])
            vj = j.motion(v[j.idx_v : j.idx_v + j.nv])
            vp = _motion_act_inv(liMi[j.jid], vel[j.parent])
            vi = (vp[0] + vj[0], vp[1] + vj[1])
            vel[j.jid] = vi
            c[j.jid] = ca.vertcat(*_motion_cross(vi, vj))
            IA[j.jid] = j.inertia.matrix()
            pA[j.jid] = ca.vertcat(*_force_cross(vi, j.inertia.apply(vi)))
        U: list[Expr | None] = [None] * n
        u_all: list[Expr | None] = [None] * n
        D: list[Expr | None] = [None] * n
        for k in range(len(self._joints) - 1, -1, -1):
            j = self._joints[k]
            i = j.jid
            S = j.S
            U[i] = ca.mtimes(IA[i], S)
            # Armature adds to the joint-space inertia seen by the joint, as in pin.aba.
            D[i] = ca.mtimes(S.T, U[i]) + ca.diag(_dm(j.armature))
            u = tau[j.idx_v : j.idx_v + j.nv] - ca.mtimes(S.T, pA[i])
            if j.parent > 0:
                UDinv = _solve_right(U[i], D[i])
                Ia = IA[i] - ca.mtimes(UDinv, U[i].T)
                pa = pA[i] + ca.mtimes(Ia, c[i]) + ca.mtimes(UDinv, u)
                IA[j.parent] = IA[j.parent] + ca.mtimes([X[i].T, Ia, X[i]])
                pA[j.parent] = pA[j.parent] + ca.mtimes(X[i].T, pa)
            u_all[i] = u
        acc: list[Expr | None] = [None] * n
        g = ca.vertcat(-self._gravity[0], -self._gravity[1])
        acc[0] = g
        ddq: list[Expr | None] = [None] * len(self._joints)
        for k, j in enumerate(self._joints):
            i = j.jid
            ai = ca.mtimes(X[i], acc[j.parent]) + c[i]
            qdd = _solve(D[i], u_all[i] - ca.mtimes(U[i].T, ai))
            acc[i] = ai + ca.mtimes(j.S, qdd)
            ddq[k] = qdd
        return self._stack_v(ddq) if ddq else ca.DM(0, 1)

    # ---------------------------------------------------------------- functions
    def function(self, name: str) -> ca.Function:
        """Cached :class:`casadi.Function` built from SX symbols.

        Parameters
        ----------
        name : {'fk', 'rnea', 'crba', 'nle', 'aba'}
            * ``'fk'``: ``q -> (p, R)``; ``p`` is 3 x njoints with column i the position (m)
              of ``oMi[i]``, ``R`` is 3 x (3 njoints) with ``R[:, 3i:3i+3]`` its rotation.
              Column/block 0 is the universe (identity), so indices match joint ids.
            * ``'rnea'``: ``(q, v, a) -> tau``.
            * ``'crba'``: ``q -> M``.
            * ``'nle'``: ``(q, v) -> nle``.
            * ``'aba'``: ``(q, v, tau) -> ddq``.

        Returns
        -------
        casadi.Function
            With named inputs/outputs as listed; numeric calls return ``DM``.
        """
        if name in self._functions:
            return self._functions[name]
        q = ca.SX.sym("q", self.nq)
        v = ca.SX.sym("v", self.nv)
        a = ca.SX.sym("a", self.nv)
        if name == "fk":
            oMi = self.joint_placements(q)
            p = ca.horzcat(*[ca.SX(pi) for _, pi in oMi])
            R = ca.horzcat(*[ca.SX(Ri) for Ri, _ in oMi])
            ins, outs, i_names, o_names = [q], [p, R], ["q"], ["p", "R"]
        elif name == "rnea":
            ins, outs, i_names, o_names = [q, v, a], [self.rnea(q, v, a)], ["q", "v", "a"], ["tau"]
        elif name == "crba":
            ins, outs, i_names, o_names = [q], [self.crba(q)], ["q"], ["M"]
        elif name == "nle":
            ins, outs = [q, v], [self.nonlinear_effects(q, v)]
            i_names, o_names = ["q", "v"], ["nle"]
        elif name == "aba":
            tau = ca.SX.sym("tau", self.nv)
            ins, outs = [q, v, tau], [self.aba(q, v, tau)]
            i_names, o_names = ["q", "v", "tau"], ["ddq"]
        else:
            raise ValueError(f"unknown function {name!r}; expected fk, rnea, crba, nle or aba")
        if self.parameters.numel():
            ins, i_names = [*ins, self.parameters], [*i_names, "p"]
        fun = ca.Function(name, ins, outs, i_names, o_names)
        self._functions[name] = fun
        return fun


def _solve(D: Expr, b: Expr) -> Expr:
    """``D^-1 b`` for the small joint inertia ``D`` (1 x 1 or 6 x 6)."""
    if D.shape == (1, 1):
        return b / D
    return ca.solve(D, b)


def _solve_right(U: Expr, D: Expr) -> Expr:
    """``U D^-1`` with symmetric ``D``."""
    if D.shape == (1, 1):
        return U / D
    return ca.solve(D, U.T).T
