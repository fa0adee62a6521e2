"""The CasADi twin reproduces Pinocchio: kinematics, RNEA, CRBA, ABA and RNEA derivatives.

Tolerances
----------
``TOL = 1e-12``, absolute on quantities of order one and scaled by ``max(1, max |reference|)``
otherwise: torques of the free-floating human reach ~700 N, and two correct double-precision
implementations of the same recursion agree to a few ulp of the largest entry, not of each
entry (measured: <= 2e-15 relative for kinematics, rnea and crba).

* RNEA derivatives against ``pin.computeRNEADerivatives``: ``DERIV_TOL = 1e-10``, same scaling
  (measured <= 4e-15).
* Forward dynamics solves ``M ddq = b``; two backward-stable solvers differ by up to about
  ``cond(M) eps |ddq|``, and the fixed-base human (no armature, light hands) reaches
  ``cond(M) ~ 1e6``, so ABA uses ``max(TOL, 10 eps cond(M))`` (measured <= 4 eps cond(M)).
* Finite differences: ``FD_RTOL``/``FD_ATOL`` from ``conftest`` applied to the torque divided
  by its magnitude, so the helper sees the order-one function its error analysis assumes.
"""

from __future__ import annotations

import importlib.metadata
import sysconfig
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
from conftest import FD_ATOL, FD_RTOL, central_difference

from motorider_pin.model.twin import SUPPORTED_JOINTS, CasadiTwin

TOL = 1e-12
DERIV_TOL = 1e-10
N_STATES = 3  # random states per model and test


# --------------------------------------------------------------------------- models
def _erd_robots_dir() -> Path | None:
    """``.../share/example-robot-data/robots`` of the installed example-robot-data wheel."""
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        files = []
    for f in files:
        if str(f).endswith("human_description/robots/human.urdf"):
            return Path(f.locate()).resolve().parents[2]
    # Fallback: the cmeel prefix layout inside site-packages.
    guess = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data"
    guess = guess / "robots"
    return guess if guess.is_dir() else None


def _erd_urdf(relative: str) -> str:
    robots = _erd_robots_dir()
    if robots is None or not (robots / relative).is_file():
        pytest.skip(f"example-robot-data URDF {relative} not installed (pip example-robot-data)")
    return str(robots / relative)


def _se3(rng: np.random.Generator, scale: float = 0.3) -> pin.SE3:
    return pin.SE3(pin.exp3(rng.normal(size=3)), scale * rng.normal(size=3))


def _inertia(rng: np.random.Generator, mass: float | None = None) -> pin.Inertia:
    A = rng.normal(size=(3, 3))
    mass = rng.uniform(0.5, 3.0) if mass is None else mass
    return pin.Inertia(mass, 0.2 * rng.normal(size=3), 0.1 * (A @ A.T + 0.1 * np.eye(3)))


# A continuous joint with an unaligned axis: the URDF parser is the only way to get a
# JointModelRevoluteUnboundedUnaligned with a chosen axis from Python.
_TOY_URDF = """<?xml version="1.0"?>
<robot name="toy">
  <link name="base"/>
  <link name="wheel">
    <inertial><origin xyz="0.01 0.02 -0.03"/><mass value="1.3"/>
      <inertia ixx="0.05" ixy="0.001" ixz="0.002" iyy="0.04" iyz="-0.003" izz="0.06"/>
    </inertial>
  </link>
  <joint name="wheel_spin" type="continuous">
    <parent link="base"/><child link="wheel"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0 0.6 0.8"/>
  </joint>
</robot>
"""


def _toy_model() -> pin.Model:
    """Branching tree with every supported joint type, massless links and armature."""
    rng = np.random.default_rng(42)
    model = pin.buildModelFromXML(_TOY_URDF)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    joints = [
        ("rx", pin.JointModelRX()),
        ("ry", pin.JointModelRY()),
        ("ff_mid", pin.JointModelFreeFlyer()),
        ("rz", pin.JointModelRZ()),
        ("r_unaligned", pin.JointModelRevoluteUnaligned(axis)),
        ("rubx", pin.JointModelRUBX()),
        ("ruby", pin.JointModelRUBY()),
        ("rubz", pin.JointModelRUBZ()),
        ("rub_unaligned_default", pin.JointModelRevoluteUnboundedUnaligned()),
        ("px", pin.JointModelPX()),
        ("py", pin.JointModelPY()),
        ("pz", pin.JointModelPZ()),
        ("p_unaligned", pin.JointModelPrismaticUnaligned(-axis)),
    ]
    for k, (name, joint) in enumerate(joints):
        # Branch off the last joint or one of its ancestors: a random tree, still numbered
        # depth first as Pinocchio's crba/aba require (subtrees contiguous in v).
        path = [model.njoints - 1]
        while path[-1] != 0:
            path.append(model.parents[path[-1]])
        parent = path[min(int(rng.geometric(0.6)) - 1, len(path) - 1)]
        jid = model.addJoint(parent, joint, _se3(rng), name)
        # One massless link: composite inertias must not divide by mass.
        model.appendBodyToJoint(jid, _inertia(rng, mass=0.0 if k == 3 else None), _se3(rng))
        model.addFrame(pin.Frame(f"{name}_tip", jid, _se3(rng), pin.FrameType.OP_FRAME))
    model.armature[:] = rng.uniform(0.01, 0.5, size=model.nv)
    return model


def _ff_human() -> pin.Model:
    model = pin.buildModelFromUrdf(
        _erd_urdf("human_description/robots/human.urdf"), pin.JointModelFreeFlyer()
    )
    model.armature[:] = np.random.default_rng(7).uniform(0.0, 0.2, size=model.nv)
    return model


def _panda() -> pin.Model:
    model = pin.buildModelFromUrdf(_erd_urdf("panda_description/urdf/panda.urdf"))
    model.armature[:] = 0.1  # Typical reflected rotor inertia order, exercises armature.
    return model


MODEL_BUILDERS = {
    "toy": _toy_model,
    "ur5": lambda: pin.buildModelFromUrdf(_erd_urdf("ur_description/urdf/ur5_robot.urdf")),
    "panda": _panda,
    "human": lambda: pin.buildModelFromUrdf(_erd_urdf("human_description/robots/human.urdf")),
    "human_ff": _ff_human,
}


@dataclass
class Case:
    name: str
    model: pin.Model
    twin: CasadiTwin


@pytest.fixture(scope="module", params=list(MODEL_BUILDERS))
def case(request: pytest.FixtureRequest) -> Case:
    """Each test model with its twin, built once per module."""
    model = MODEL_BUILDERS[request.param]()
    return Case(request.param, model, CasadiTwin(model))


def _random_q(model: pin.Model, rng: np.random.Generator) -> np.ndarray:
    """Configuration within the joint limits (clipped to [-pi, pi] rad / m where infinite)."""
    q = np.empty(model.nq)
    for joint in model.joints[1:]:
        i, nq, kind = joint.idx_q, joint.nq, joint.shortname()
        if kind == "JointModelFreeFlyer":
            quat = rng.normal(size=4)
            q[i : i + 7] = np.concatenate([rng.uniform(-1, 1, 3), quat / np.linalg.norm(quat)])
        elif nq == 2:  # unbounded revolute: (cos, sin)
            angle = rng.uniform(-np.pi, np.pi)
            q[i : i + 2] = np.cos(angle), np.sin(angle)
        else:
            lo = max(model.lowerPositionLimit[i], -np.pi)
            hi = min(model.upperPositionLimit[i], np.pi)
            q[i] = rng.uniform(lo, hi)
    return q


def _states(model: pin.Model, rng: np.random.Generator):
    for _ in range(N_STATES):
        yield _random_q(model, rng), rng.normal(size=model.nv), rng.normal(size=model.nv)


def _np(x) -> np.ndarray:
    return np.asarray(ca.DM(x).full(), dtype=float)


def assert_matches(actual, expected, tol: float = TOL, what: str = "") -> None:
    """``|actual - expected| <= tol * max(1, max |expected|)`` entry-wise."""
    expected = np.asarray(expected, dtype=float)
    actual = _np(actual).reshape(expected.shape)
    scale = max(1.0, float(np.max(np.abs(expected), initial=0.0)))
    np.testing.assert_allclose(actual, expected, rtol=0.0, atol=tol * scale, err_msg=what)


def _aba_tol(M: np.ndarray) -> float:
    """Tolerance for forward dynamics: round-off grows with the conditioning of ``M``."""
    return max(TOL, 10 * np.finfo(float).eps * np.linalg.cond(M))


def _full_crba(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """pin.crba symmetrised from its upper triangle.

    Pinocchio's C++ crba has historically filled only the upper triangle; 4.1's binding
    returns the full matrix, which this leaves unchanged.
    """
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


# ----------------------------------------------------------------------- kinematics
def test_twin_reads_model_sizes_and_names(case: Case) -> None:
    m, t = case.model, case.twin
    assert (t.nq, t.nv, t.njoints) == (m.nq, m.nv, m.njoints)
    assert t.names == tuple(m.names)
    assert t.idx_q == tuple(m.idx_qs)
    assert t.idx_v == tuple(m.idx_vs)


def test_kinematics_match_pinocchio(case: Case, rng: np.random.Generator) -> None:
    m, t = case.model, case.twin
    data = m.createData()
    for q, v, _ in _states(m, rng):
        pin.forwardKinematics(m, data, q, v)
        pin.updateFramePlacements(m, data)
        for i, ((R, p), (lin, ang)) in enumerate(
            zip(t.joint_placements(q), t.joint_velocities(q, v), strict=True)
        ):
            assert_matches(R, data.oMi[i].rotation, what=f"oMi[{i}].R")
            assert_matches(p, data.oMi[i].translation, what=f"oMi[{i}].p")
            assert_matches(lin, data.v[i].linear, what=f"v[{i}].linear")
            assert_matches(ang, data.v[i].angular, what=f"v[{i}].angular")
        for fid, frame in enumerate(m.frames):
            R, p = t.frame_placement(q, fid)
            assert_matches(R, data.oMf[fid].rotation, what=f"oMf[{frame.name}].R")
            assert_matches(p, data.oMf[fid].translation, what=f"oMf[{frame.name}].p")
        R, p = t.frame_placement(q, m.frames[-1].name)
        assert_matches(p, data.oMf[m.nframes - 1].translation, what="frame by name")


# ------------------------------------------------------------------------- dynamics
def test_dynamics_match_pinocchio(case: Case, rng: np.random.Generator) -> None:
    m, t = case.model, case.twin
    data = m.createData()
    m0 = pin.Model(m)
    m0.gravity = pin.Motion.Zero()
    data0 = m0.createData()
    for q, v, a in _states(m, rng):
        tau = pin.rnea(m, data, q, v, a).copy()
        assert_matches(t.rnea(q, v, a), tau, what="rnea")
        assert_matches(t.rnea(q, v, a, gravity=False), pin.rnea(m0, data0, q, v, a), what="g=0")
        assert_matches(t.nonlinear_effects(q, v), pin.nonLinearEffects(m, data, q, v), what="nle")
        M = _full_crba(m, data, q)
        M_twin = _np(t.crba(q))
        assert_matches(M_twin, M, what="crba")
        np.testing.assert_array_equal(M_twin, M_twin.T)
        ddq = pin.aba(m, data, q, v, tau).copy()
        ddq_twin = t.aba(q, v, tau)
        assert_matches(ddq_twin, ddq, tol=_aba_tol(M), what="aba")
        assert_matches(ddq_twin, a, tol=_aba_tol(M), what="aba(rnea(a)) == a")


def test_armature_enters_rnea_and_crba_like_pinocchio() -> None:
    """Pinocchio 4 adds armature * a to rnea and armature to the crba diagonal only."""
    m = _toy_model()
    t_with = CasadiTwin(m)
    q, v, a = _random_q(m, np.random.default_rng(3)), np.ones(m.nv), np.ones(m.nv)
    m_without = pin.Model(m)
    m_without.armature[:] = 0.0
    t_without = CasadiTwin(m_without)
    d_tau = _np(t_with.rnea(q, v, a) - t_without.rnea(q, v, a)).ravel()
    assert_matches(d_tau, m.armature * a)
    assert_matches(_np(t_with.crba(q) - t_without.crba(q)), np.diag(m.armature))


# The MX path and integrate matter most where nq != nv: the toy model and the floating human.
@pytest.mark.parametrize("case", ["toy", "human_ff"], indirect=True)
def test_mx_inputs_give_the_same_numbers(case: Case, rng: np.random.Generator) -> None:
    m, t = case.model, case.twin
    q, v, a = next(_states(m, rng))
    qs, vs, as_ = ca.MX.sym("q", m.nq), ca.MX.sym("v", m.nv), ca.MX.sym("a", m.nv)
    R_last, p_last = t.joint_placements(qs)[-1]
    f = ca.Function(
        "f",
        [qs, vs, as_],
        [t.rnea(qs, vs, as_), t.crba(qs), t.aba(qs, vs, as_), R_last, p_last],
    )
    tau, M, ddq, R, p = f(q, v, a)
    data = m.createData()
    assert_matches(tau, pin.rnea(m, data, q, v, a), what="MX rnea")
    assert_matches(M, _full_crba(m, data, q), what="MX crba")
    assert_matches(ddq, pin.aba(m, data, q, v, a), tol=_aba_tol(_np(M)), what="MX aba")
    pin.forwardKinematics(m, data, q)
    assert_matches(R, data.oMi[m.njoints - 1].rotation, what="MX oMi R")
    assert_matches(p, data.oMi[m.njoints - 1].translation, what="MX oMi p")


# ------------------------------------------------------------------ casadi.Function
def test_functions_match_pinocchio(case: Case, rng: np.random.Generator) -> None:
    m, t = case.model, case.twin
    data = m.createData()
    fk, rnea, crba = t.function("fk"), t.function("rnea"), t.function("crba")
    nle, aba = t.function("nle"), t.function("aba")
    assert t.function("rnea") is rnea  # cached
    for q, v, a in _states(m, rng):
        pin.forwardKinematics(m, data, q)
        p, R = (_np(x) for x in fk(q))
        assert p.shape == (3, m.njoints)
        assert R.shape == (3, 3 * m.njoints)
        for i in range(m.njoints):
            assert_matches(p[:, i], data.oMi[i].translation, what=f"fk p[{i}]")
            assert_matches(R[:, 3 * i : 3 * i + 3], data.oMi[i].rotation, what=f"fk R[{i}]")
        tau = pin.rnea(m, data, q, v, a).copy()
        assert_matches(rnea(q, v, a), tau, what="rnea")
        M = _full_crba(m, data, q)
        assert_matches(crba(q), M, what="crba")
        assert_matches(nle(q, v), pin.nonLinearEffects(m, data, q, v), what="nle")
        assert_matches(aba(q, v, tau), pin.aba(m, data, q, v, tau), tol=_aba_tol(M), what="aba")


def test_function_rejects_unknown_name() -> None:
    with pytest.raises(ValueError, match="unknown function"):
        CasadiTwin(_toy_model()).function("jacobian")


def test_wrong_input_size_is_rejected() -> None:
    t = CasadiTwin(_toy_model())
    with pytest.raises(ValueError, match="q must have"):
        t.rnea(np.zeros(t.nq + 1), np.zeros(t.nv), np.zeros(t.nv))


# ---------------------------------------------------------------------- integrate
@pytest.mark.parametrize("case", ["toy", "human_ff"], indirect=True)
def test_integrate_matches_pinocchio(case: Case, rng: np.random.Generator) -> None:
    m, t = case.model, case.twin
    qs, dvs = ca.SX.sym("q", m.nq), ca.SX.sym("dv", m.nv)
    f = ca.Function("f", [qs, dvs], [t.integrate(qs, dvs)])
    for q, _, _ in _states(m, rng):
        for scale in (1.0, 1e-3, 1e-7, 0.0):  # across the Taylor switch of exp6, and at 0
            dv = scale * rng.normal(size=m.nv)
            expected = pin.integrate(m, q, dv)
            assert_matches(t.integrate(q, dv), expected, what=f"integrate, |dv| ~ {scale}")
            assert_matches(f(q, dv), expected, what=f"SX integrate, |dv| ~ {scale}")


# ------------------------------------------------------------------ AD derivatives
@pytest.fixture(scope="module")
def rnea_jacobians(case: Case) -> ca.Function:
    """(q, v, a) -> d tau / d(dq, v, a) with dq the tangent displacement of q at 0.

    The twin's rnea is composed with the twin's ``integrate(q, dq)`` and differentiated at
    dq = 0.  That is the Jacobian with respect to the right-trivialised tangent of the
    configuration manifold, the convention of ``pin.computeRNEADerivatives`` and of
    finite differences through ``pin.integrate``; for nq == nv models it is d tau / d q.
    """
    t = case.twin
    q = ca.SX.sym("q", t.nq)
    dq, v, a = ca.SX.sym("dq", t.nv), ca.SX.sym("v", t.nv), ca.SX.sym("a", t.nv)
    tau = t.rnea(t.integrate(q, dq), v, a)
    jac = [ca.jacobian(tau, x) for x in (dq, v, a)]
    jac = [ca.substitute(J, dq, ca.SX.zeros(t.nv)) for J in jac]
    return ca.Function("drnea", [q, v, a], jac, ["q", "v", "a"], ["dq", "dv", "da"])


def test_rnea_jacobians_match_pinocchio_derivatives(
    case: Case, rnea_jacobians: ca.Function, rng: np.random.Generator
) -> None:
    m = case.model
    data = m.createData()
    for q, v, a in _states(m, rng):
        dq, dv, da = pin.computeRNEADerivatives(m, data, q, v, a)
        Jq, Jv, Ja = (_np(J) for J in rnea_jacobians(q, v, a))
        assert_matches(Jq, dq, tol=DERIV_TOL, what="dtau/dq")
        assert_matches(Jv, dv, tol=DERIV_TOL, what="dtau/dv")
        da = np.triu(da) + np.triu(da, 1).T  # in case the binding returns the upper half
        assert_matches(Ja, da, tol=DERIV_TOL, what="dtau/da")


def test_rnea_jacobians_match_finite_differences(
    case: Case, rnea_jacobians: ca.Function, rng: np.random.Generator
) -> None:
    m = case.model
    data = m.createData()
    q, v, a = next(_states(m, rng))
    # Torques of the floating human reach ~700 N; divide by the magnitude so that the
    # O(eps |f| / h) rounding of central differences is O(1e-10), as FD_ATOL assumes.
    s = max(1.0, float(np.max(np.abs(pin.rnea(m, data, q, v, a)))))
    fd_q = central_difference(
        lambda dq: pin.rnea(m, data, pin.integrate(m, q, dq), v, a) / s, np.zeros(m.nv)
    )
    fd_v = central_difference(lambda x: pin.rnea(m, data, q, x, a) / s, v)
    fd_a = central_difference(lambda x: pin.rnea(m, data, q, v, x) / s, a)
    for J, fd, what in zip(rnea_jacobians(q, v, a), (fd_q, fd_v, fd_a), "qva", strict=True):
        np.testing.assert_allclose(_np(J) / s, fd, rtol=FD_RTOL, atol=FD_ATOL, err_msg=what)


# ------------------------------------------------------------------ joint coverage
def test_toy_model_covers_every_supported_joint() -> None:
    kinds = {j.shortname() for j in _toy_model().joints[1:]}
    assert kinds == set(SUPPORTED_JOINTS)


@pytest.mark.parametrize(
    "joint",
    [
        pin.JointModelSpherical(),
        pin.JointModelSphericalZYX(),
        pin.JointModelPlanar(),
        pin.JointModelTranslation(),
        pin.JointModelUniversal(np.array([1.0, 0, 0]), np.array([0, 1.0, 0])),
        pin.JointModelHX(0.1),
        pin.JointModelComposite(pin.JointModelRX()),
    ],
    ids=lambda j: j.shortname(),
)
def test_unsupported_joint_raises(joint: pin.JointModel) -> None:
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "fine")
    model.addJoint(jid, joint, pin.SE3.Identity(), "rider_shoulder")
    with pytest.raises(ValueError, match="rider_shoulder") as info:
        CasadiTwin(model)
    message = str(info.value)
    assert joint.shortname() in message
    assert "\n" not in message
