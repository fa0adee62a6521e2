"""The pelvis disturbance: an internal force pair between the rider's pelvis and the seat.

Checked against Pinocchio's point Jacobians (an independent implementation of the map),
by momentum (an internal pair leaves the total momentum rate unchanged), by mirror
symmetry (+F and -F give mirrored motions) and by its impulse (force x 0.2 s).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import quad

import motorider_pin.simulation.closed_loop as closed_loop
from motorider_pin.cli.main import main
from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS, pelvis_disturbance
from motorider_pin.simulation.reference import simulate
from motorider_pin.simulation.seat import SEAT_BODY, seat_pair_map, seat_pair_point

RIDERS = ("rigid", "upper_body", "biomechanical")


@pytest.fixture(scope="module")
def seed():
    return {r: ReducedDynamics(build_vehicle("seed-motorcycle", rider=r)) for r in RIDERS}


def _joint(model, body):
    return model.frames[model.getFrameId(body, pin.FrameType.BODY)].parentJoint


def _point_jacobian(model, data, jid, point):
    """Pinocchio's world-aligned Jacobian of a point [m] moving with joint ``jid``."""
    J = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    r = point - data.oMi[jid].translation
    return J[:3] - pin.skew(r) @ J[3:]


def _pinocchio_pair(rd, q):
    """The pair's generalised force per newton from Pinocchio: ``(J_a(P) - J_b(P))^T e_y``,
    and the rider-side point Jacobian (for an external force at the same point)."""
    veh = rd.vehicle
    model, data = veh.model, veh.model.createData()
    body, design = seat_pair_point(rd)
    ja, jb = _joint(model, body), _joint(model, SEAT_BODY)
    pin.forwardKinematics(model, data, veh.q0)
    local = data.oMi[ja].actInv(design)
    pin.computeJointJacobians(model, data, q)
    P = data.oMi[ja].act(local)
    e = data.oMi[jb].rotation[:, 1]
    Ja = _point_jacobian(model, data, ja, P)
    Jb = _point_jacobian(model, data, jb, P)
    return (Ja - Jb).T @ e, Ja.T @ e


@pytest.mark.parametrize("rider", RIDERS)
def test_pair_map_equals_pinocchio_point_jacobians(seed, rider, rng):
    rd = seed[rider]
    veh = rd.vehicle
    f = seat_pair_map(rd)
    for q in (veh.q0, veh.q0 + rng.uniform(-0.3, 0.3, veh.nv)):
        ref, _ = _pinocchio_pair(rd, q)
        np.testing.assert_allclose(np.asarray(f(q)).ravel(), ref, rtol=0, atol=1e-12)
    Q0 = np.asarray(f(veh.q0)).ravel()
    expected = np.zeros(veh.nv)
    if rider == "biomechanical":  # the pelvis slides on its planar joint: f on pelvis_y
        expected[veh.index("pelvis_y")] = 1.0
    elif rider == "upper_body":  # at the pelvis centre of mass, below the waist's lean hinge
        waist_z = veh.parameters.values["rider.waist_z"]
        expected[veh.index("rider_lean")] = waist_z - seat_pair_point(rd)[1][2]
        assert 0.05 < expected[veh.index("rider_lean")] < 0.15  # [m]
    # rigid: rider and seat are one body, the pair cancels
    np.testing.assert_allclose(Q0, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("rider", RIDERS)
def test_pair_is_internal(seed, rider, rng):
    """Pinocchio's ABA with and without the pair at a random state: the centroidal momentum
    rate does not change (zero net external wrench). An external force at the same point
    on the rider alone changes the linear momentum rate by that force (the check sees it)."""
    rd = seed[rider]
    veh = rd.vehicle
    model, data = veh.model, veh.model.createData()
    q = veh.q0 + rng.uniform(-0.2, 0.2, veh.nv)
    v, tau = rng.normal(size=veh.nv), rng.normal(size=veh.nv)
    force = 200.0
    pair, external = _pinocchio_pair(rd, q)

    def momentum_rate(t):
        a = pin.aba(model, data, q, v, t)
        return pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a).vector.copy()

    base = momentum_rate(tau)
    np.testing.assert_allclose(momentum_rate(tau + force * pair), base, rtol=0,
                               atol=1e-9 * force)
    pin.forwardKinematics(model, data, q)
    e = data.oMi[_joint(model, SEAT_BODY)].rotation[:, 1]
    np.testing.assert_allclose(momentum_rate(tau + force * external)[:3] - base[:3], force * e,
                               rtol=0, atol=1e-9 * force)


def _mirror(veh) -> np.ndarray:
    """The left-right mirror map on the coordinates (y -> -y: rotations about -M a,
    translations along M a, left and right joints swapped), from the joint axes."""
    m, d = veh.model, veh.model.createData()
    J = pin.computeJointJacobians(m, d, veh.q0)
    Mr = np.diag([1.0, -1.0, 1.0])
    names = list(veh.q_names)
    P = np.zeros((veh.nv, veh.nv))
    for i, c in enumerate(names):
        j = names.index(c.replace("left", "@").replace("right", "left").replace("@", "right"))
        a, b = J[:, i], J[:, j]
        rot = np.linalg.norm(a[3:]) > 0.5
        P[j, i] = float(b[3:] @ (-Mr @ a[3:])) if rot else float(b[:3] @ (Mr @ a[:3]))
    assert np.allclose(np.abs(P).sum(axis=0), 1.0)
    return P


@pytest.mark.parametrize("rider", RIDERS)
def test_pair_map_is_mirror_odd(seed, rider, rng):
    """The pair at the mirrored configuration is the mirror of the opposite pair."""
    rd = seed[rider]
    veh = rd.vehicle
    P = _mirror(veh)
    np.testing.assert_allclose(P @ veh.q0, veh.q0, atol=1e-12)
    f = seat_pair_map(rd)
    q = veh.q0 + rng.uniform(-0.3, 0.3, veh.nv)
    np.testing.assert_allclose(np.asarray(f(P @ q)).ravel(), -P @ np.asarray(f(q)).ravel(),
                               rtol=0, atol=1e-12)


def test_opposite_pulses_give_mirrored_runs():
    """Upper-body rider, linear tyres, 60 m/s, the pulse at 0.1-0.3 s: the runs of +200 N and
    -200 N are mirror images (the lateral coordinates change sign, the others are equal), to
    the integrator's tolerance (at these, 2e-10 against a lean of 1.6e-2 rad)."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body", tyre="linear"))
    gains = ControlGains.from_file(default_gains_path(rd.vehicle))
    runs = [simulate(rd, pelvis_disturbance(f, start=0.1), 60.0, 1.0, gains=gains, rtol=1e-9,
                     atol=1e-11)
            for f in (200.0, -200.0)]
    assert all(r.completed for r in runs), [r.status for r in runs]
    plus, minus = runs
    P = _mirror(rd.vehicle)
    lean = np.abs(plus.q[:, rd.vehicle.index("rider_lean")]).max()
    assert lean > 1e-3  # the pulse moves the rider [rad]
    np.testing.assert_allclose(minus.q, plus.q @ P.T, rtol=0, atol=1e-6 * lean)
    np.testing.assert_allclose(minus.signals["pelvis_seat_force"],
                               -plus.signals["pelvis_seat_force"])


def test_compiled_loop_restarts_at_the_pulse():
    """A pulse off the compiled loop's block boundaries (0.37-0.57 s) acts as in a run that
    restarts the integrator at every output time (it cannot step over the pulse)."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    gains = ControlGains.from_file(default_gains_path(rd.vehicle))
    m = pelvis_disturbance(200.0, start=0.37)
    assert m.breakpoints == pytest.approx((0.37, 0.57))
    cl = closed_loop.build_closed_loop(rd, m, 20.0, gains)
    runs = [closed_loop.run(rd, m, 20.0, 1.0, gains, True, 0.01, 1.2, 1e-7, 1e-9, loop=cl,
                            block=b) for b in (closed_loop.BLOCK, 1)]
    lean = [np.abs(r.q[:, rd.vehicle.index("rider_lean")]).max() for r in runs]
    assert lean[1] > 1e-3  # [rad]
    assert lean[0] == pytest.approx(lean[1], rel=1e-5)


def test_pulse_impulse_is_force_times_0_2_s():
    """The pulse is 200 N from 1.0 to 1.2 s: impulse 40 N s, in the Python function, in its
    symbolic trace (the compiled loop's) and in the recorded signal (to the sampling)."""
    m = MANEUVERS["pelvis_disturbance"]()
    impulse, _ = quad(m.seat_force, 0.0, 3.0, points=(1.0, 1.2), epsabs=1e-12)
    assert impulse == pytest.approx(200.0 * 0.2, rel=1e-12)
    t = ca.SX.sym("t")
    traced = ca.Function("f", [t], [m.seat_force(t)])
    for s in np.linspace(0.0, 3.0, 3001):
        assert float(traced(s)) == m.seat_force(s)
    # A Riemann sum of the samples converges to it at the sampling's order.
    for h in (1e-3, 1e-4):
        ts = np.arange(0.0, 3.0, h) + 0.5 * h
        assert abs(sum(m.seat_force(s) for s in ts) * h - 40.0) <= 200.0 * h + 1e-9
    assert pelvis_disturbance(100.0, 2.0, 0.5).seat_force(2.4) == 100.0


def test_run_records_the_force_and_rigid_rider_feels_nothing():
    """The run file's ``pelvis_seat_force`` [N] is the pulse; a rigid rider (welded to the
    frame) does not move: the pair cancels within one rigid body."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))
    run = simulate(rd, MANEUVERS["pelvis_disturbance"](), 20.0, 1.5)
    f = run.signals["pelvis_seat_force"]
    on = (run.t >= 1.0) & (run.t <= 1.2)
    assert np.all(f[on] == 200.0) and np.all(f[~on] == 0.0)
    assert np.abs(run.q[:, rd.vehicle.index("roll")]).max() < 1e-12
    assert math.isclose(run.end_time, 1.5)


def test_cli_pelvis_disturbance_without_a_rider_is_exit_2(tmp_path, capsys):
    gains = tmp_path / "g.yaml"
    gains.write_text("gains: {speed_kp: 200.0, speed_ki: 50.0}\n")
    out = tmp_path / "run.npz"
    code = main(["simulate", "benchmark", "--maneuver", "pelvis_disturbance", "--speed", "5",
                 "--gains", str(gains), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "has no rider" in err and err.count("\n") == 1
    assert not out.exists()


@pytest.mark.parametrize("rider", RIDERS)
def test_compiled_loop_applies_the_pair(seed, rider, rng):
    """In the compiled loop's graph, the applied forces with the pulse on minus those with
    it off, at one random state, are the pair's generalised force times 200 N; the signal
    records the force."""
    rd = seed[rider]
    cl = closed_loop.build_closed_loop(rd, MANEUVERS["pelvis_disturbance"](), 20.0,
                                       ControlGains())
    z = cl.z0 + 1e-2 * rng.normal(size=cl.z0.size)
    on, off = (cl.outputs(t, z, cl.p) for t in (1.1, 0.9))
    q = z[: rd.vehicle.nv]
    np.testing.assert_allclose(np.asarray(on[1] - off[1]).ravel(),
                               200.0 * np.asarray(seat_pair_map(rd)(q)).ravel(),
                               rtol=0, atol=1e-9)
    k = cl.signal_names.index("pelvis_seat_force")
    assert float(on[2][k]) == 200.0 and float(off[2][k]) == 0.0
