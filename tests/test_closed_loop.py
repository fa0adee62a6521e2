"""The compiled closed loop (motorider_pin.simulation.closed_loop) against the Python reference
loop."""

from __future__ import annotations

import importlib
import math
import shutil

import casadi as ca
import numpy as np
import pytest

import motorider_pin.simulation.closed_loop as closed_loop
from motorider_pin.cli.main import main
from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.dynamics.kkt import mechanical_energy
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS, Maneuver, symbolic_window
from motorider_pin.simulation.reference import simulate

pytestmark = pytest.mark.slow
# The module itself (the package exports a function of the same name).
sim = importlib.import_module("motorider_pin.simulation.reference")


class _CapturedError(Exception):
    pass


def python_rhs(monkeypatch, rd, maneuver, speed, gains, neural=True):
    """The right-hand side ``(t, z) -> dz/dt`` that reference.py's Python loop integrates
    (taken from its first integrator call) and its initial state."""
    got = {}

    def capture(fun, t_span, y0, **kwargs):
        got["rhs"], got["z0"] = fun, np.array(y0, dtype=float)
        raise _CapturedError

    monkeypatch.setattr(sim, "solve_ivp", capture)
    with pytest.raises(_CapturedError):
        simulate(rd, maneuver, speed, 0.02, gains=gains, neural=neural, compiled=False)
    monkeypatch.undo()
    return got["rhs"], got["z0"]


def rigid_rolling_gains(rider: str) -> ControlGains:
    """The shipped gains of the rider on rigid rolling (no gains ship for tyre models)."""
    return ControlGains.from_file(
        default_gains_path(build_vehicle("seed-motorcycle", rider=rider))
    )


def random_states(cl, rng, k: int) -> list[tuple[float, np.ndarray]]:
    """Times over the manoeuvre and states about the initial one: coordinates, speeds and
    tyre forces perturbed, integrals random, activations over and beyond [a_min, 1]."""
    s = cl.sizes
    n, nu, nt, ni = s["n"], s["nu"], s["nt"], s["n_int"]
    out = []
    for _ in range(k):
        z = cl.z0.copy()
        lin = [i for i in range(n) if i not in cl.rd.dep_q]
        z[lin] += 0.05 * rng.normal(size=len(lin))
        z[n : n + nu] += 0.3 * rng.normal(size=nu)
        z[n + nu : n + nu + nt] = 200.0 * rng.normal(size=nt)
        z[n + nu + nt : n + nu + nt + ni] = 0.05 * rng.normal(size=ni)
        z[n + nu + nt + ni :] = rng.uniform(-0.05, 1.05, size=s["n_muscle"])
        out.append((float(rng.uniform(0.0, 3.0)), z))
    return out


@pytest.mark.parametrize("tyre", ["rigid", "linear"])
@pytest.mark.parametrize("rider", ["rigid", "upper_body", "biomechanical"])
def test_compiled_rhs_equals_python_rhs(monkeypatch, rng, rider, tyre):
    """At random states and times of a corner, the compiled closed loop's dz/dt equals the
    Python loop's (controllers, muscles, throttle, reduced dynamics, tyre lags) to 1e-10
    relative to the largest entry."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre=tyre))
    gains = rigid_rolling_gains(rider)
    m = MANEUVERS["corner"](math.radians(41.0))
    rhs, z0 = python_rhs(monkeypatch, rd, m, 20.0, gains)
    cl = closed_loop.build_closed_loop(rd, m, 20.0, gains, neural=True, jit=False)
    np.testing.assert_array_equal(cl.z0, z0)
    assert cl.sizes["n_muscle"] > 0
    for t, z in random_states(cl, rng, 4):
        ref = rhs(t, z)
        got = np.asarray(cl.rhs(t, z, cl.p)).ravel()
        assert np.abs(got - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max()), (t, rider, tyre)
        # The recorded energy is Pinocchio's (kinetic + potential) plus the springs.
        v, *_, energy = cl.outputs(t, z, cl.p)
        q = z[: rd.vehicle.nv]
        e_ref = mechanical_energy(rd.vehicle, q, np.asarray(v).ravel())
        assert abs(float(energy) - e_ref) <= 1e-10 * max(1.0, abs(e_ref))


@pytest.mark.parametrize(
    ("name", "neural"),
    [("pelvis_disturbance", True), ("lane_change", False), ("passive", True)],
)
def test_compiled_rhs_other_maneuvers(monkeypatch, rng, name, neural):
    """Disturbance pulse (traced with a symbolic time), ideal torques, the passive run."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    gains = rigid_rolling_gains("upper_body")
    m = MANEUVERS[name]()
    rhs, z0 = python_rhs(monkeypatch, rd, m, 20.0, gains, neural)
    cl = closed_loop.build_closed_loop(rd, m, 20.0, gains, neural=neural, jit=False)
    np.testing.assert_array_equal(cl.z0, z0)
    states = random_states(cl, rng, 3)
    if name == "pelvis_disturbance":
        states[0] = (1.1, states[0][1])  # the pulse is on
    for t, z in states:
        ref = rhs(t, z)
        got = np.asarray(cl.rhs(t, z, cl.p)).ravel()
        assert np.abs(got - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max()), t


@pytest.mark.parametrize("rider", ["rigid", "upper_body", "biomechanical"])
def test_compiled_rhs_ideal_torques(monkeypatch, rng, rider):
    """``neural=False`` (the CLI's ``--ideal-torque``): every demand an ideal torque at its
    loop's coordinate (the steer joint for steering), the groups' activations frozen."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider))
    gains = rigid_rolling_gains(rider)
    m = MANEUVERS["corner"](math.radians(41.0))
    rhs, z0 = python_rhs(monkeypatch, rd, m, 20.0, gains, neural=False)
    cl = closed_loop.build_closed_loop(rd, m, 20.0, gains, neural=False, jit=False)
    np.testing.assert_array_equal(cl.z0, z0)
    for t, z in random_states(cl, rng, 3):
        ref = rhs(t, z)
        got = np.asarray(cl.rhs(t, z, cl.p)).ravel()
        assert np.abs(got - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max()), t


def test_sparse_schur_complement_equals_dense_algebra(rng):
    """The plant's sparse solves on the biomechanical rider's tree (hand closures): at a
    random configuration, M^-1 b from M = L^T D L, the Schur complement W^T D^-1 W
    (W = L^-T A^T) and its L D L^T solve equal NumPy's dense solves and A M^-1 A^T; W keeps
    the tree's sparsity (a constraint row only reaches its coordinates' ancestors)."""
    import casadi as ca

    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical"))
    n = rd.vehicle.nv
    q = ca.SX.sym("q", n)
    ltl = closed_loop._SparseLTL(*closed_loop._ltl(rd.f_mass(q)))
    A = rd.f_constraint(q, ca.SX.zeros(n))[0]
    b = ca.SX.sym("b", n)
    x = closed_loop._column(ltl.l_solve(ltl.scale(ltl.lt_solve({i: b[i] for i in range(n)}))),
                            n)
    W = [ltl.lt_solve({j: A[r, j] for j in range(n) if A.sparsity().has_nz(r, j)})
         for r in range(A.shape[0])]
    C = ca.vertcat(*[ca.horzcat(*[sum((W[a][k] * W[c][k] / ltl.D[k] for k in W[a]
                                        if k in W[c]), ca.SX(0)) for c in range(len(W))])
                     for a in range(len(W))])
    nc = len(W)
    lam = closed_loop._spd_solve([[C[a, c] for c in range(a + 1)] for a in range(nc)], b[:nc])
    f = ca.Function("f", [q, b], [x, C, rd.f_mass(q), A, lam])
    q0 = rd.vehicle.q0 + 0.1 * rng.normal(size=n)
    b0 = rng.normal(size=n)
    x0, C0, M0, A0, lam0 = (np.asarray(y) for y in f(q0, b0))
    np.testing.assert_allclose(x0.ravel(), np.linalg.solve(M0, b0), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(C0, A0 @ np.linalg.solve(M0, A0.T), rtol=1e-10,
                               atol=1e-12 * np.abs(C0).max())
    exact = np.linalg.solve(C0, b0[:nc])  # the constraint forces' L D L^T solve
    np.testing.assert_allclose(lam0.ravel(), exact, rtol=0, atol=1e-10 * np.abs(exact).max())
    assert sum(len(w) for w in W) < 0.4 * n * len(W)  # 153 of 444 entries


def test_force_map_follows_the_python_actuators():
    """Where the loops' torques act: the biomechanical rider's steer loop on the two elbows
    and the two shoulders' elevations (nothing at the steer joint), the upper-body rider's
    along its arm spring direction."""
    from motorider_pin.control.arms import arm_element

    m = MANEUVERS["corner"]()
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical"))
    veh = rd.vehicle
    loops = closed_loop._loops(rd, m, True)
    B = closed_loop.force_map(rd, loops)
    steer = next(lp for lp in loops if lp.name == "steer")
    assert [ch.coordinate for ch in steer.channels] == ["arms"]
    # 2 elbows, 2 shoulder elevations, lean, lateral, leg
    assert steer.arms is not None and B.shape == (veh.nv, 7)
    assert not B[veh.index("steer")].any()
    assert B[veh.index("elbow_left"), 0] == B[veh.index("elbow_right"), 2] == 1.0
    for k, side in ((1, "left"), (3, "right")):
        np.testing.assert_array_equal(B[veh.indices(steer.arms.shoulders[side]), k],
                                      steer.arms.elevation_coefficients(side))
    leg = next(lp for lp in loops if lp.name == "leg")  # the hip muscles on the pelvis slide
    assert leg.group.name == "leg" and leg.muscle and B[veh.index("pelvis_y"), 6] == 1.0
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    loops = closed_loop._loops(rd, m, True)
    np.testing.assert_array_equal(closed_loop.force_map(rd, loops)[:, 0],
                                  arm_element(rd.vehicle))
    loops = closed_loop._loops(rd, m, False)
    assert closed_loop.force_map(rd, loops)[:, 0].tolist() == [
        float(c == "steer") for c in rd.vehicle.q_names]


def test_compiled_run_is_the_default_and_conserves_energy(benchmark_reduced):
    """The passive, torque-free benchmark on the compiled path keeps its energy."""
    run = simulate(benchmark_reduced, MANEUVERS["passive"](), 5.0, 3.0, rtol=1e-10, atol=1e-12)
    assert run.completed
    assert "rhs_evaluations" in run.signals  # the compiled path ran
    drift = np.abs(run.energy - run.energy[0]).max() / run.energy[0]
    assert drift < 1e-9
    assert run.constraint_residual.max() < 1e-10


@pytest.mark.parametrize("rider", ["rigid", "upper_body"])
def test_compiled_trajectory_equals_python_rigid_rider(rider):
    """A corner's first 1.5 s: the same trajectory and signals as the Python loop, to the
    integrators' tolerance: both run at rtol 1e-7, atol 1e-9, so their *global* errors
    (LSODA restarted every 10 ms, CVODES every 1 s) agree to ~100 rtol of each quantity's
    scale; roll and steer to 1e-6 rad. The upper-body rider's arms turn the bars along
    their spring direction (steer and lean torques)."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider))
    gains = rigid_rolling_gains(rider)
    m = MANEUVERS["corner"](math.radians(41.0))
    a = simulate(rd, m, 20.0, 1.5, gains=gains)
    b = simulate(rd, m, 20.0, 1.5, gains=gains, compiled=False)
    assert a.completed and b.completed
    assert a.q.shape == b.q.shape
    roll = rd.vehicle.index("roll")
    assert np.abs(a.q[-1, roll]) > math.radians(5.0)  # it is cornering
    for name in ("roll", "steer"):
        i = rd.vehicle.index(name)
        np.testing.assert_allclose(a.q[:, i], b.q[:, i], rtol=0, atol=1e-6, err_msg=name)
    scale = np.maximum(1.0, np.abs(b.q).max(axis=0))
    assert (np.abs(a.q - b.q).max(axis=0) <= 1e-5 * scale).all()
    np.testing.assert_allclose(a.v, b.v, rtol=1e-5, atol=1e-5)
    assert set(a.signals) == set(b.signals) | {"rhs_evaluations"}
    for key in b.signals:
        np.testing.assert_allclose(a.signals[key], b.signals[key], rtol=1e-5, atol=1e-4,
                                   err_msg=key)
    assert a.constraint_residual.max() < 1e-8
    assert (a.status, a.outcome, a.end_time) == (b.status, b.outcome, b.end_time)
    np.testing.assert_allclose(a.tau, b.tau, rtol=1e-5, atol=1e-4)


def test_compiled_trajectory_equals_python_biomechanical():
    """The biomechanical rider through its muscles, a roll ramp from t = 0 (0.15 s): the
    steer loop through the elbows and shoulders, every signal of the Python loop (per arm
    joint, per muscle,
    the handlebar torque from the grips' closure reactions), no torque at the steer joint."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical"))
    gains = rigid_rolling_gains("biomechanical")
    m = Maneuver("ramp", lambda t: (0.5 * t, 0.5))
    a = simulate(rd, m, 20.0, 0.15, gains=gains)
    b = simulate(rd, m, 20.0, 0.15, gains=gains, compiled=False)
    assert a.completed and b.completed
    assert "rhs_evaluations" in a.signals  # the compiled path ran
    assert np.abs(b.signals["steer_delivered"]).max() > 1.0  # the muscles work
    assert np.abs(b.signals["handlebar_torque"]).max() > 1.0
    np.testing.assert_allclose(a.q, b.q, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(a.tau, b.tau, rtol=1e-5, atol=1e-4)
    assert np.all(a.tau[:, rd.vehicle.index("steer")] == 0.0)
    assert set(a.signals) == set(b.signals) | {"rhs_evaluations"}
    assert "elbow_left_delivered" in a.signals and "activation_BIClong_r" in a.signals
    assert np.abs(b.signals["shoulder_right_elevation_torque"]).max() > 0.1
    for key in b.signals:
        np.testing.assert_allclose(a.signals[key], b.signals[key], rtol=1e-5, atol=1e-4,
                                   err_msg=key)


def test_compiled_divergence_equals_python():
    """The shipped rigid-rider gains x10 in the corner: both paths end the run as
    diverged, at the same output time, with the same status line and the run kept."""
    from dataclasses import replace

    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))
    # The earlier single-set gains x10 (the shipped schedule's 20 m/s gains hold even x10:
    # the muscles' saturation bounds them; see test_simulate's diverging-loop test).
    g = replace(rigid_rolling_gains("rigid").at(20.0), steer_kp=397.141221035368,
                steer_ki=20.812151384771926, steer_kd=41.06610843031249)
    big = replace(g, **{k: 10 * getattr(g, k) for k in ControlGains.gain_names()
                        if not k.startswith("speed") and not k.endswith("_setpoint_weight")})
    m = MANEUVERS["corner"](math.radians(41.0))
    a = simulate(rd, m, 20.0, 8.0, gains=big)
    b = simulate(rd, m, 20.0, 8.0, gains=big, compiled=False)
    assert "rhs_evaluations" in a.signals
    assert b.outcome == a.outcome == "diverged"
    assert not a.completed and a.status.startswith("diverged at t = ")
    assert a.end_time == b.end_time == a.t[-1] < 8.0
    assert a.status.split(":")[0] == b.status.split(":")[0]
    assert len(a.t) == len(a.q) == len(a.signals["rhs_evaluations"])
    # Passive runs are never checked (an unstable open loop is a result).
    assert closed_loop.run(rd, MANEUVERS["passive"](), 20.0, 0.1, g, True, 0.01, 1.2, 1e-7,
                           1e-9, divergence=sim.DivergenceRule()).outcome == "completed"


def test_compiled_run_checks_the_speed(benchmark_reduced):
    """A controlled manoeuvre standing still is refused on the compiled path too."""
    with pytest.raises(ValueError, match="needs forward motion"):
        closed_loop.run(benchmark_reduced, MANEUVERS["corner"](), 0.0, 1.0, ControlGains(),
                        True, 0.01, 1.2, 1e-7, 1e-9)



def test_untraceable_maneuver_runs_the_python_loop(benchmark_reduced):
    """Python control flow on the time cannot be compiled: the Python loop runs it."""

    def kick(t):
        return {"steer": 1.0} if t < 0.1 else {}

    m = Maneuver("kick", lambda t: (0.0, 0.0), kick, controlled=False)
    with pytest.raises(closed_loop.NotTraceableError):
        closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains())
    run = simulate(benchmark_reduced, m, 5.0, 0.3)
    assert run.completed and "rhs_evaluations" not in run.signals


def test_without_a_compiler_a_note_and_the_virtual_machine(benchmark_reduced, monkeypatch,
                                                           capsys, tmp_path):
    """No C compiler ($CC names none): "auto" says so once (one stderr line) for a run that
    would have paid for compiling (none for a short one) and runs the virtual machine; "on"
    refuses with one line; "off" says nothing; the CLI's --jit on exits 2 with one line."""
    monkeypatch.setenv("CC", "no-such-c-compiler")
    monkeypatch.setattr(closed_loop, "_noted", set())
    assert not closed_loop.compiler_available()
    m = MANEUVERS["passive"]()
    closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains(), jit="auto",
                                  duration=1.0)
    assert capsys.readouterr().err == ""
    for _ in range(2):
        cl = closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains(), jit="auto",
                                           duration=1e6)
        assert not cl.jit
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no C compiler ('no-such-c-compiler')" in err
    run = closed_loop.run(benchmark_reduced, m, 5.0, 0.2, ControlGains(), True, 0.01, 1.2,
                          1e-7, 1e-9, loop=cl)
    assert run.completed
    with pytest.raises(closed_loop.NoCompilerError, match="--jit on: no C compiler"):
        closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains(), jit="on")
    closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains(), jit="off")
    assert capsys.readouterr().err == ""
    out = tmp_path / "run.npz"
    assert main(["simulate", "benchmark", "--maneuver", "passive", "--jit", "on",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--jit on: no C compiler" in err and not out.exists()


def test_auto_compiles_when_cached_or_long(benchmark_reduced, monkeypatch, tmp_path):
    """``jit="auto"`` with a compiler: the virtual machine for a short run of an uncached
    graph, C once the run is long enough (JIT_PAYS_OFF) or the library is cached."""
    monkeypatch.setenv(closed_loop.CACHE_ENV, str(tmp_path))
    monkeypatch.setattr(closed_loop, "compiler_available", lambda: True)
    cl = closed_loop.build_closed_loop(benchmark_reduced, MANEUVERS["passive"](), 5.0,
                                       ControlGains(), jit="off")
    pays = closed_loop.JIT_PAYS_OFF / cl.rhs.n_instructions()
    assert not closed_loop.jit_decision("auto", cl.rhs, 0.5 * pays)
    assert closed_loop.jit_decision("auto", cl.rhs, 1.01 * pays)
    closed_loop._library(cl.rhs, "forward").write_bytes(b"")  # an entry, as is_cached sees it
    assert closed_loop.jit_decision("auto", cl.rhs, 0.5 * pays)
    assert not closed_loop.jit_decision("auto", cl.rhs, 0.5 * pays, "jacobian")


def test_parameters_are_inputs_of_one_graph(benchmark_reduced, monkeypatch, rng):
    """Speed, gains and the manoeuvre's parameters are inputs: a loop built for one case
    and moved to another (for_case) has the right-hand side, initial state and trajectory of
    a loop built for that case; another kind of manoeuvre is refused."""
    rd = benchmark_reduced
    g1 = ControlGains(steer_kp=3.0, steer_ki=0.5, steer_kd=0.4)
    g2 = ControlGains(steer_kp=5.0, steer_ki=0.1, steer_kd=0.9, speed_kp=150.0)
    m1, m2 = MANEUVERS["corner"](0.05), MANEUVERS["corner"](-0.1)
    cl = closed_loop.build_closed_loop(rd, m1, 5.0, g1, jit="off")
    moved, own = cl.for_case(m2, 6.0, g2), closed_loop.build_closed_loop(rd, m2, 6.0, g2,
                                                                         jit="off")
    assert moved.rhs is cl.rhs and moved.parameter_names == own.parameter_names
    np.testing.assert_array_equal(moved.p, own.p)
    np.testing.assert_array_equal(moved.z0, own.z0)
    for t, z in random_states(own, rng, 3):
        np.testing.assert_array_equal(np.asarray(moved.rhs(t, z, moved.p)),
                                      np.asarray(own.rhs(t, z, own.p)))
    a, b = (closed_loop.run(rd, m2, 6.0, 0.5, g2, True, 0.01, 1.2, 1e-7, 1e-9, loop=x)
            for x in (moved, own))
    np.testing.assert_array_equal(a.q, b.q)
    with pytest.raises(ValueError, match="built for manoeuvre 'corner'"):
        cl.for_case(MANEUVERS["lane_change"](), 5.0, g1)


def test_a_second_simulate_reuses_the_built_loop(benchmark_vehicle, monkeypatch):
    """A second simulate() on the same ReducedDynamics (another speed, gains and target roll
    of the same manoeuvre kind) builds no graph: it moves the first's, kept in the model's
    cache with its integrators; its run equals that of a fresh model's build bit for bit.
    Another manoeuvre kind, or ideal torques, builds its own."""
    calls = []
    build = closed_loop._build_graph
    monkeypatch.setattr(closed_loop, "_build_graph", lambda *a: calls.append(a) or build(*a))
    g1 = ControlGains(steer_kp=3.0, steer_ki=0.5, steer_kd=0.4)
    g2 = ControlGains(steer_kp=5.0, steer_ki=0.1, steer_kd=0.9, speed_kp=150.0)
    rd = ReducedDynamics(benchmark_vehicle)
    first = simulate(rd, MANEUVERS["corner"](0.05), 5.0, 0.5, gains=g1)
    again = simulate(rd, MANEUVERS["corner"](-0.1), 6.0, 0.5, gains=g2)
    assert len(calls) == 1 and first.completed and again.completed
    loops = [cl for cl in rd.cache.closed_loops.values() if cl.newton]  # with integrators
    assert len(loops) == 1 and len(loops[0]._integrators) > 0  # integrators kept too
    fresh = simulate(ReducedDynamics(benchmark_vehicle), MANEUVERS["corner"](-0.1), 6.0, 0.5,
                     gains=g2)
    assert len(calls) == 2
    for a, b in ((again.q, fresh.q), (again.v, fresh.v), (again.tau, fresh.tau),
                 (again.energy, fresh.energy)):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(first.q, again.q)
    simulate(rd, MANEUVERS["lane_change"](), 5.0, 0.1, gains=g1)
    simulate(rd, MANEUVERS["corner"](0.05), 5.0, 0.1, gains=g1, neural=False)
    assert len(calls) == 4


@pytest.mark.skipif(not closed_loop.compiler_available(), reason="no C compiler (gcc)")
def test_compiled_c_equals_the_virtual_machine(benchmark_reduced, monkeypatch):
    """jit="on": the right-hand side and its forward derivative as compiled C give the
    virtual machine's trajectory (same graph, same integrator); the library compiled for one
    case (gains, speed, target roll) serves another without compiling again."""
    rd = benchmark_reduced
    g1 = ControlGains(steer_kp=3.0, steer_ki=0.5, steer_kd=0.4)
    g2 = ControlGains(steer_kp=5.0, steer_ki=0.1, steer_kd=0.9, speed_kp=150.0)
    cases = [(MANEUVERS["corner"](0.05), 5.0, g1), (MANEUVERS["corner"](-0.1), 6.0, g2)]
    vm = closed_loop.build_closed_loop(rd, *cases[0], jit="off", newton="gmres")
    c = closed_loop.build_closed_loop(rd, *cases[0], jit="on")
    assert c.jit and not vm.jit and c.newton == "gmres"
    for k, (m, speed, g) in enumerate(cases):
        if k:  # the cached library: a new graph, no compiler run
            import subprocess

            monkeypatch.setattr(subprocess, "run", lambda *a, **kw: pytest.fail("compiled"))
            c = closed_loop.build_closed_loop(rd, m, speed, g, jit="on")
            vm = vm.for_case(m, speed, g)
        runs = [closed_loop.run(rd, m, speed, 0.5, g, True, 0.01, 1.2, 1e-9, 1e-11, loop=x)
                for x in (vm, c)]
        np.testing.assert_allclose(runs[1].q, runs[0].q, rtol=0, atol=1e-12)


def test_a_failing_compiler_falls_back_to_the_virtual_machine(benchmark_reduced, monkeypatch,
                                                              tmp_path, capsys):
    """A compiler that fails ($CC=false): one note, the run completes in the VM and equals
    the VM's; nothing is left in the cache."""
    false = shutil.which("false")
    if false is None:
        pytest.skip("no 'false' command")
    monkeypatch.setenv("CC", false)
    monkeypatch.setenv(closed_loop.CACHE_ENV, str(tmp_path))
    monkeypatch.setattr(closed_loop, "_noted", set())
    # loops (and integrators) built earlier in the session saw a working compiler
    monkeypatch.setattr(benchmark_reduced.cache, "closed_loops", {})
    m = MANEUVERS["passive"]()
    loops = [closed_loop.build_closed_loop(benchmark_reduced, m, 5.0, ControlGains(), jit=jit,
                                           newton="gmres") for jit in ("on", "off")]
    runs = [closed_loop.run(benchmark_reduced, m, 5.0, 0.2, ControlGains(), True, 0.01, 1.2,
                            1e-7, 1e-9, loop=cl) for cl in loops]
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"C compiler '{false}' failed" in err
    assert runs[0].completed and not list(tmp_path.iterdir())
    np.testing.assert_array_equal(runs[0].q, runs[1].q)


@pytest.mark.skipif(not closed_loop.compiler_available(), reason="no C compiler (gcc)")
def test_library_cache_second_process_and_corrupt_entry(monkeypatch, tmp_path, capsys):
    """The cache (a tiny function, milliseconds of gcc): written once; a second process
    loads it without compiling; a corrupt entry is rebuilt with one note."""
    import subprocess
    import sys

    monkeypatch.setenv(closed_loop.CACHE_ENV, str(tmp_path))
    code = ("import casadi as ca; from motorider_pin.simulation import closed_loop as c; "
            "x = ca.SX.sym('x'); f = ca.Function('tiny', [x], [ca.sin(x) * x]); "
            "print(c.is_cached(f, 'forward'), float(c._compiled(f, 'forward')(0.5)))")
    x = ca.SX.sym("x")
    f = ca.Function("tiny", [x], [ca.sin(x) * x])
    assert not closed_loop.is_cached(f, "forward")
    assert float(closed_loop._compiled(f, "forward")(0.5)) == pytest.approx(0.5 * math.sin(0.5))
    lib = closed_loop._library(f, "forward")
    assert lib.parent == tmp_path and not list(tmp_path.glob("*.part"))
    stamp = lib.stat().st_mtime_ns
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] == "True" and float(out[1]) == pytest.approx(0.5 * math.sin(0.5))
    assert lib.stat().st_mtime_ns == stamp  # loaded, not rebuilt
    lib.write_bytes(b"not a shared library")
    monkeypatch.setattr(closed_loop, "_noted", set())
    assert float(closed_loop._compiled(f, "forward")(0.5)) == pytest.approx(0.5 * math.sin(0.5))
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "corrupt cached library" in err and str(lib) in err


def test_integrator_failure_keeps_what_was_computed(benchmark_reduced):
    """A torque that blows up at 0.3 s: CVODES gives up; the run ends there, says why, and
    keeps everything up to that time."""
    ramp = 1e12

    def dist(t):
        return {"steer": ramp * (t - 0.3) * symbolic_window(t, 0.3, 10.0)}

    m = Maneuver("blowup", lambda t: (0.0, 0.0), dist, initial_roll_rate=0.1, controlled=False)
    run = simulate(benchmark_reduced, m, 5.0, 1.0)
    assert not run.completed and run.outcome == "integrator_failure"
    assert run.end_time == run.t[-1]
    assert run.status.startswith("failed at t = 0.3")
    assert "CV_" in run.status  # CVODES's reason
    assert 0.25 <= run.t[-1] <= 0.31
    assert len(run.q) == len(run.t) == len(run.signals["rhs_evaluations"])


def test_massless_tyre_spring_coordinates_run_the_python_loop(monkeypatch, rng):
    """The sport set's radial tyre springs carry no mass (the contact alone decides their
    travel): the mass matrix is singular, the compiled plant refuses it with the reason, and
    simulate() runs the Python loop instead (its QR reduction needs only S^T M S)."""
    rd = ReducedDynamics(build_vehicle("sharp-limebeer2001", rider="rigid", tyre="linear"))
    assert rd.f_aero is not None
    m = MANEUVERS["corner"](math.radians(20.0))
    with pytest.raises(closed_loop.NotCompilableError, match="massless coordinate"):
        closed_loop.build_closed_loop(rd, m, 30.0, rigid_rolling_gains("rigid"), jit=False)


def test_leg_force_through_the_hip_muscles_in_the_pelvis_disturbance():
    """The biomechanical rider's leg loop (Eq. 9) through the leg muscle group: in the
    paper's pelvis disturbance (200 N for 0.2 s at 60 m/s, linear tyres) the generalised
    force on ``pelvis_y`` is the seat pair's plus the hip muscles' ``sum r_i F_T,i``
    (recomputed from the recorded activations), no ideal force; the delivered force
    follows the demand with the activation lag (between OpenSim's 5 ms and 78 ms)."""
    from motorider_pin.control.neural import NeuralCommand
    from motorider_pin.rider.groups import muscle_group

    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical", tyre="linear"))
    gains = ControlGains.from_file(default_gains_path(rd.vehicle)).at(60.0)
    run = simulate(rd, MANEUVERS["pelvis_disturbance"](), 60.0, 1.5, gains=gains)
    assert run.completed, run.status
    s, iy = run.signals, rd.vehicle.index("pelvis_y")
    demand, delivered = s["leg_demand"], s["leg_delivered"]
    np.testing.assert_allclose(run.tau[:, iy], s["pelvis_seat_force"] + delivered,
                               rtol=0, atol=1e-9)
    cmd = NeuralCommand(muscle_group("leg"))
    a = np.array([s[f"activation_{mu}"] for mu in cmd.group.muscle_names]).T
    muscles = [cmd.delivered_torque(a[k], run.q[k, iy], run.v[k, iy]) for k in range(len(a))]
    np.testing.assert_allclose(delivered, muscles, rtol=0, atol=1e-9)
    pulse = (run.t >= 1.0) & (run.t <= 1.2)
    assert np.abs(demand[pulse]).max() > 10.0  # the loop works
    assert np.abs(delivered - demand)[pulse].max() > 0.1 * np.abs(demand[pulse]).max()
    # follows with a lag: the delayed demand best matches the delivered force
    step = run.t[1] - run.t[0]
    corr = [np.corrcoef(demand[: len(demand) - k], delivered[k:])[0, 1] for k in range(1, 12)]
    best = 1 + int(np.argmax(corr))
    assert max(corr) > 0.95 and 0.005 <= best * step <= 0.08
    assert np.corrcoef(demand, delivered)[0, 1] < max(corr)
