"""Steering through the body: the steer demand acts on the arm joints, and the handlebar
torque is what the grips transmit (closure reactions)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motorider_pin.control.arms import ArmSteering, arm_element
from motorider_pin.control.gains import ControlGains
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.rider.groups import BIARTICULAR, arm_group, elbow_group
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def bio():
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical"))


def _gains(rider: str, speed: float = 20.0) -> ControlGains:
    """The shipped gains (a schedule in speed) at ``speed`` [m/s]."""
    from motorider_pin.control.gains import default_gains_path

    return ControlGains.from_file(default_gains_path(build_vehicle("seed-motorcycle",
                                                                   rider=rider))).at(speed)


def _rest(rd: ReducedDynamics) -> np.ndarray:
    veh = rd.vehicle
    q = veh.q0.copy()
    q[rd.lin_q] = rd.equilibrium(0.0)[: len(rd.lin_q)]
    q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
    return q


def _arm_forces(arms: ArmSteering, q: np.ndarray, demand: float) -> tuple[np.ndarray, ...]:
    """Tendon forces [N] of the allocation for ``demand`` at rest at ``q`` (the excitations
    as activations), the joint torques on ``x`` and the steer-equivalent moment arms."""
    cmd = arms.command()
    x, xdot = arms.joint_state(q, np.zeros_like(q))
    w = arms.joint_gains(q)
    rest = cmd.initial_state(x)
    u = cmd.derivative(rest, demand, x, xdot, w).excitation
    out = cmd.derivative(u, demand, x, xdot, w)
    r, R = arms.moment_arms(q)
    return out, r, R


def test_static_handlebar_torque_through_the_grips_equals_the_demand(bio):
    """The twelve arm muscles' tendon forces at the activations allocated for a demand,
    their joint torques ``r_ij F_i`` on the elbows and shoulders, held statically (every
    independent coordinate's reduced force cancelled by an ideal holding force): the hands
    then push on the bars with exactly the steer-equivalent torque ``sum R_i F_i`` (which
    is the demand) about the steer axis (virtual work), and the reaction lands on the
    trunk."""
    veh = bio.vehicle
    arms = ArmSteering(bio)
    assert arms.elbow_flexion("left") == pytest.approx(arms.elbow_flexion("right"), abs=1e-12)
    assert 0.2 < arms.elbow_flexion("left") < 2.5  # bent, as the closures need
    q = _rest(bio)
    n, nu = veh.nv, len(bio.ind_v)
    S = np.column_stack([np.asarray(bio.velocity(q, e)).ravel() for e in np.eye(nu)])
    u = np.zeros(nu)
    lam0 = np.asarray(bio.reactions(q, u, np.zeros(n))).ravel()
    ud0 = np.asarray(bio.udot(q, u, np.zeros(n))[0]).ravel()
    for demand in (10.0, -37.5):
        out, r, R = _arm_forces(arms, q, demand)
        F = out.tendon_force
        assert float(R @ F) == pytest.approx(demand, rel=1e-9)  # the allocation meets the demand
        np.testing.assert_allclose(out.joint_torques, r.T @ F, rtol=1e-12)
        tau = arms.C.T @ out.joint_torques
        assert np.abs(tau[[veh.index(f"shoulder_{s}_pitch") for s in arms.sides]]).min() > 0.1
        reduced = dict(zip(veh.independent_speeds, S.T @ tau, strict=True))
        assert reduced["steer"] == pytest.approx(float(R @ F), rel=1e-9)
        assert abs(reduced["waist_lean"]) > 0.1 * abs(demand)  # reaction on the trunk
        held = tau.copy()
        held[bio.ind_v] -= S.T @ tau
        ud = np.asarray(bio.udot(q, u, held)[0]).ravel()
        np.testing.assert_allclose(ud, ud0, atol=1e-10)  # static: nothing accelerates
        lam = np.asarray(bio.reactions(q, u, held)).ravel()
        bar = arms.handlebar_torque(q, lam) - arms.handlebar_torque(q, lam0)
        assert bar == pytest.approx(float(R @ F), rel=1e-9)


def test_arm_muscles_moment_arms_at_elbow_and_shoulder():
    """Arm26's paths with the shoulder elevation a variable: ``r = -dl/dx`` by central
    differences at both joints; brachialis and the lateral/medial triceps do not cross the
    shoulder, the long triceps extends it and the long biceps flexes it; at ``x = 0`` the
    lengths and elbow moment arms are those of the elbow-only group with the shoulder held
    at the same elevation (the same Arm26 geometry)."""
    flex, elev = math.radians(70.0), math.radians(30.0)
    g = arm_group(("left", "right"), flex, elev)
    assert g.joints == ("elbow_left", "shoulder_left_elevation", "elbow_right",
                        "shoulder_right_elevation")
    names = g.muscle_names
    h = 1e-6
    for x in (np.zeros(4), np.array([0.2, -0.3, -0.1, 0.25])):
        r = np.array([act.path.moment_arm(x) for act in g.actuators])
        fd = np.column_stack([(g.mtu_lengths(x + h * e) - g.mtu_lengths(x - h * e)) / (2 * h)
                              for e in np.eye(4)])
        np.testing.assert_allclose(r, -fd, rtol=1e-6, atol=1e-9)
    r = np.array([act.path.moment_arm(np.zeros(4)) for act in g.actuators])
    for side, k in (("l", 0), ("r", 2)):
        for m in ("BRA", "TRIlat", "TRImed"):
            assert r[names.index(f"{m}_{side}"), k + 1] == 0.0
        for m in BIARTICULAR:
            assert r[names.index(f"{m}_{side}"), k + 1] != 0.0
        assert r[names.index(f"TRIlong_{side}"), k + 1] < 0 < r[names.index(f"BIClong_{side}"),
                                                                 k + 1]
        assert not r[6 * (k // 2) : 6 * (k // 2) + 6, 2 - k : 4 - k].any()  # the other arm
    for side in ("left", "right"):
        e = elbow_group(side, flex, elev)
        k = 0 if side == "left" else 6
        np.testing.assert_allclose(g.mtu_lengths(np.zeros(4))[k : k + 6], e.mtu_lengths(0.0),
                                   rtol=1e-14)
        np.testing.assert_allclose(r[k : k + 6, 0 if side == "left" else 2],
                                   e.moment_arms(0.0), rtol=1e-14)


def test_shoulder_frames_and_generalised_forces(bio):
    """The frame map at the design posture: Arm26's thorax axes in the model's trunk frame
    are orthonormal and right-handed, superior along the trunk pitched by the rider's 15 deg,
    right = -y; the elevation axis is nearly -y for both arms (mirror images). The elevation
    rate per shoulder coordinate ``c_k`` equals the finite-difference rotation of the upper
    arm relative to the trunk about the axis, and the shoulder torques ``c m`` equal
    Pinocchio's ``J^T`` of the couple ``m n`` on the upper arm (and ``-m n`` on the trunk)."""
    import pinocchio as pin

    veh = bio.vehicle
    arms = ArmSteering(bio)
    M = arms.thorax_axes()
    np.testing.assert_allclose(M.T @ M, np.eye(3), atol=1e-14)
    assert np.linalg.det(M) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(M[:, 1], [math.sin(math.radians(15.0)), 0.0,
                                         math.cos(math.radians(15.0))], atol=1e-12)
    np.testing.assert_array_equal(M[:, 2], [0.0, -1.0, 0.0])
    nl, nr = arms.elevation_axis("left"), arms.elevation_axis("right")
    np.testing.assert_allclose(nl, [-nr[0], nr[1], -nr[2]], atol=0)
    assert nr[1] < -0.99 and nl[1] < -0.99  # flexion: the arm swings forward about -y
    assert arms.shoulder_elevation("left") == pytest.approx(arms.shoulder_elevation("right"),
                                                            abs=1e-12)
    model, data = veh.model, veh.model.createData()
    m = 3.7  # N m about the elevation axis
    for side in arms.sides:
        cols = veh.indices(arms.shoulders[side])
        ub, ua = model.getJointId("waist_lean"), model.getJointId(arms.shoulders[side][-1])

        def relative(q, ub=ub, ua=ua):
            pin.forwardKinematics(model, data, q)
            return data.oMi[ub].rotation.T @ data.oMi[ua].rotation

        R0, h, n = relative(veh.q0), 1e-6, arms.elevation_axis(side)
        fd = []
        for j in cols:
            dq = np.zeros(veh.nv)
            dq[j] = h
            fd.append(n @ (pin.log3(R0.T @ relative(veh.q0 + dq))
                           - pin.log3(R0.T @ relative(veh.q0 - dq))) / (2 * h))
        c = arms.elevation_coefficients(side)
        np.testing.assert_allclose(c, fd, atol=1e-9)
        # R0 is the identity at the design posture: the relative rotation vector is in the
        # upper arm's frame, which coincides with the trunk's there.
        pin.computeJointJacobians(model, data, veh.q0)
        J = [pin.getJointJacobian(model, data, j, pin.WORLD)[3:] for j in (ua, ub)]
        n_w = data.oMi[ub].rotation @ n
        tau = (J[0] - J[1]).T @ (m * n_w)
        x_torque = np.zeros(arms.C.shape[0])
        x_torque[2 * arms.sides.index(side) + 1] = m
        np.testing.assert_allclose(tau, arms.C.T @ x_torque, atol=1e-12)
        assert np.abs(tau[cols]).max() > 0.9 * m and not np.delete(tau, cols).any()
    q = _rest(bio)
    s = arms.joint_gains(q)
    np.testing.assert_allclose(s[:2], -s[2:], rtol=1e-9)  # the arms mirror each other
    _, R = arms.moment_arms(q)
    np.testing.assert_allclose(R[:6], -R[6:], rtol=1e-9)
    # The capacity: the steer-equivalent torque at which the allocation saturates its first
    # muscle; the tune's input direction has a unit steer-equivalent torque.
    lo, hi = arms.capacity(q)
    assert lo == pytest.approx(-hi, rel=1e-9) and hi > 10.0
    for cap in (lo, hi):
        assert _arm_forces(arms, q, cap)[0].excitation.max() == pytest.approx(1.0, abs=1e-9)
        assert _arm_forces(arms, q, 0.99 * cap)[0].excitation.max() < 1.0
    d = arms.direction(q)
    assert s @ (arms.C @ d) == pytest.approx(1.0, rel=1e-12)
    assert not d[veh.index("steer")]


def test_elbow_group_flexes_with_its_coordinate():
    """Flexors (biceps, brachialis) have positive moment arms about the elbow coordinate,
    extensors (triceps) negative; the moment arm is -dl/dq of each path."""
    g = elbow_group("left", elbow_flexion=math.radians(40.0))
    r = g.moment_arms(0.0)
    names = g.muscle_names
    assert all(r[names.index(f"{m}_l")] > 0 for m in ("BIClong", "BICshort", "BRA"))
    assert all(r[names.index(f"{m}_l")] < 0 for m in ("TRIlong", "TRIlat", "TRImed"))
    h = 1e-6
    np.testing.assert_allclose(r, -(g.mtu_lengths(h) - g.mtu_lengths(-h)) / (2 * h),
                               rtol=1e-6, atol=1e-9)


def test_upper_body_arms_react_on_the_upper_body():
    """Massless arms (upper-body rider): the arms' torque turns the bars and reacts on the
    upper body like their spring, ``Delta = delta + sin(lam) phi_r``."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    veh = rd.vehicle
    d = arm_element(veh)
    assert d[veh.index("steer")] == 1.0 and d[veh.index("rider_lean")] > 0
    run = simulate(rd, MANEUVERS["corner"](math.radians(20.0)), 20.0, 1.2,
                   gains=_gains("upper_body"))
    assert run.completed, run.status
    sig = run.signals
    np.testing.assert_allclose(run.tau[:, veh.index("steer")], sig["steer_delivered"],
                               atol=1e-12)
    np.testing.assert_allclose(
        run.tau[:, veh.index("rider_lean")] - sig["lean_delivered"],
        d[veh.index("rider_lean")] * sig["steer_delivered"], atol=1e-12)
    np.testing.assert_allclose(sig["handlebar_torque"], sig["steer_delivered"])


def test_biomechanical_corner_counter_steers_through_the_arms(bio):
    """The paper's corner (41 deg at 20 m/s), first 1.3 s: no ideal torque at the steer
    joint, the elbows and shoulders carry the steer loop (the shoulders' torques the
    elevation moments along ``c``), and the bars first turn left (counter-steer) for a
    right lean, then right; the grips' torque is in the run."""
    veh = bio.vehicle
    run = simulate(bio, MANEUVERS["corner"](math.radians(41.0)), 20.0, 1.3,
                   gains=_gains("biomechanical"))
    assert run.completed, run.status
    i_steer, i_roll = veh.index("steer"), veh.index("roll")
    assert np.all(run.tau[:, i_steer] == 0.0)
    # Every controller force is internal to the rider (or the speed controller's drive and
    # brakes on the wheels): the elbows and shoulders, the waist and lower-body joints, the
    # pelvis slide; none on the machine's own coordinates.
    arms = ArmSteering(bio)
    driven = {veh.q_names[j] for j in np.flatnonzero(np.abs(run.tau).max(axis=0) > 0)}
    assert driven == {"elbow_left", "elbow_right", "waist_lean", "lower_body_roll",
                      "pelvis_y", "rear_wheel", "front_wheel",
                      *(c for side in arms.sides for c in arms.shoulders[side])}
    sig = run.signals
    for side in ("left", "right"):
        e = veh.index(f"elbow_{side}")
        np.testing.assert_array_equal(run.tau[:, e], sig[f"elbow_{side}_delivered"])
        np.testing.assert_allclose(
            run.tau[:, veh.indices(arms.shoulders[side])],
            np.outer(sig[f"shoulder_{side}_elevation_torque"],
                     arms.elevation_coefficients(side)), rtol=1e-12, atol=1e-12)
        assert sig[f"arm_{side}_activation_mean"].max() > 0.01
    steer = run.q[:, i_steer]
    first = steer[np.argmax(np.abs(steer) > 1e-4)]
    assert first > 0 > steer[-1]
    assert run.q[-1, i_roll] > math.radians(5.0)
    assert np.abs(sig["handlebar_torque"]).max() > 1.0
    assert sig["steer_demand"].max() > 1.0


def test_tune_linearises_the_steer_loop_through_the_body(bio):
    """The gain search sees the plant the simulation drives: elbow torques of the arms' map
    for the biomechanical rider (shipped gains stable so at 20 and 60 m/s), the steer joint
    itself for the rigid rider (identical matrices)."""
    from motorider_pin.studies.tune import closed_loop

    rigid = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))
    g = _gains("rigid")
    np.testing.assert_array_equal(closed_loop(rigid, 20.0, g, through_body=True)[0],
                                  closed_loop(rigid, 20.0, g, through_body=False)[0])
    for V in (20.0, 60.0):
        g = _gains("biomechanical", V)
        body = closed_loop(bio, V, g, through_body=True)[0]
        joint = closed_loop(bio, V, g, through_body=False)[0]
        assert np.abs(body - joint).max() > 1e-6  # a different input path ...
        assert np.linalg.eigvals(body).real.max() < 0  # ... and still a stable loop
