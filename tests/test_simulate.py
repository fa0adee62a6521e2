"""Nonlinear simulation: invariants, events, failures, the rider's controllers, the CLI."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motorider_pin.cli.main import main
from motorider_pin.control.gains import ControlGains
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS, Maneuver
from motorider_pin.simulation.reference import simulate
from motorider_pin.studies.tune import closed_loop, tune

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def seed_rigid():
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))


@pytest.fixture(scope="module")
def rigid_gains():
    from motorider_pin.control.gains import default_gains_path

    # The shipped gains are a schedule in speed: the tests here run at 20 m/s.
    return ControlGains.from_file(
        default_gains_path(build_vehicle("seed-motorcycle", rider="rigid"))
    ).at(20.0)


def test_torque_free_rolling_conserves_energy(benchmark_reduced):
    """Rolling constraints do no work: a passive, undamped bicycle keeps its energy."""
    run = simulate(benchmark_reduced, MANEUVERS["passive"](), 5.0, 3.0, rtol=1e-10, atol=1e-12)
    assert run.completed
    drift = np.abs(run.energy - run.energy[0]).max() / run.energy[0]
    assert drift < 1e-9
    assert run.constraint_residual.max() < 1e-10
    # Something happened: the initial roll rate made it weave.
    assert np.ptp(run.q[:, benchmark_reduced.vehicle.index("roll")]) > 1e-3


def test_capsize_event_stops_the_run(benchmark_reduced):
    """At 0.5 m/s the bicycle falls over (the weave roots are real and unstable)."""
    run = simulate(benchmark_reduced, MANEUVERS["passive"](), 0.5, 20.0)
    assert not run.completed
    assert run.status.startswith("capsize at t = ")
    assert run.t[-1] < 3.0
    assert abs(run.q[-1, benchmark_reduced.vehicle.index("roll")]) > 1.2


def test_contact_loss_event(benchmark_reduced):
    """Standing still it topples so fast that the front wheel leaves the ground."""
    run = simulate(benchmark_reduced, MANEUVERS["passive"](), 0.0, 20.0)
    assert run.status.startswith("contact loss (front wheel) at t = ")
    assert run.signals["front_normal_load"][-1] <= 0.0 < run.signals["front_normal_load"][0]


def test_failure_keeps_what_was_computed(benchmark_reduced):
    def boom(t):
        if t > 0.3:
            raise RuntimeError("actuator exploded")
        return {}

    m = Maneuver("boom", lambda t: (0.0, 0.0), boom, initial_roll_rate=0.1, controlled=False)
    run = simulate(benchmark_reduced, m, 5.0, 2.0)
    assert not run.completed
    assert run.status.startswith("failed at t = 0.3")
    assert "actuator exploded" in run.status
    assert 0.25 <= run.t[-1] <= 0.31
    assert len(run.q) == len(run.t)


def test_cornering_with_counter_steer(seed_rigid, rigid_gains):
    target = math.radians(20.0)
    run = simulate(seed_rigid, MANEUVERS["corner"](target), 20.0, 3.0, gains=rigid_gains)
    assert run.completed, run.status
    veh = seed_rigid.vehicle
    roll, steer = run.q[:, veh.index("roll")], run.q[:, veh.index("steer")]
    assert abs(roll[-1] - target) < math.radians(2.0)
    # Counter-steer: the steer first goes against the turn (left, +), then into it (right, -).
    first = steer[np.argmax(np.abs(steer) > 1e-4)]
    assert first > 0 > steer[-1]
    assert run.constraint_residual.max() < 1e-8
    # Speed held by the throttle.
    np.testing.assert_allclose(run.signals["forward_speed"][-1], 20.0, atol=0.05)
    # The muscles deliver what the loop asks once settled (the activation lag is 10-40 ms).
    np.testing.assert_allclose(
        run.signals["steer_delivered"][-1], run.signals["steer_demand"][-1], atol=0.05
    )


def test_neural_command_lags_the_ideal_torque(seed_rigid, rigid_gains):
    m = MANEUVERS["corner"](math.radians(10.0))
    ideal = simulate(seed_rigid, m, 20.0, 1.0, gains=rigid_gains, neural=False)
    muscle = simulate(seed_rigid, m, 20.0, 1.0, gains=rigid_gains, neural=True)
    assert ideal.completed and muscle.completed
    d_i = ideal.signals["steer_delivered"] - ideal.signals["steer_demand"]
    d_m = muscle.signals["steer_delivered"] - muscle.signals["steer_demand"]
    assert np.abs(d_i).max() == 0.0
    assert np.abs(d_m).max() > 1e-3  # activation dynamics: a lag, small but real
    assert "steer_activation_mean" in muscle.signals


def test_tune_is_reproducible_and_stabilises(seed_rigid):
    speeds = np.array([15.0, 30.0])
    a = tune(seed_rigid, speeds, loops=("steer",), seed=3, maxiter=4, popsize=6)
    b = tune(seed_rigid, speeds, loops=("steer",), seed=3, maxiter=4, popsize=6)
    assert a.gains == b.gains
    assert a.stable
    for V, lam in zip(speeds, a.eigenvalues, strict=True):
        A_cl = closed_loop(seed_rigid, V, a.gains, ("steer",))[0]
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A_cl)), np.sort_complex(lam))
        assert lam.real.max() < 0


def test_cli_simulate_writes_the_run(tmp_path, capsys):
    out = tmp_path / "run.npz"
    png = tmp_path / "run.png"
    code = main(
        [
            "simulate",
            "seed-motorcycle",
            "--rider",
            "rigid",
            "--maneuver",
            "pelvis_disturbance",
            "--speed",
            "20",
            "--duration",
            "1.5",
            "--out",
            str(out),
            "--plot",
            str(png),
        ]
    )
    assert code == 0, capsys.readouterr().err
    with np.load(out) as run:
        for key in (
            "t",
            "q",
            "v",
            "q_names",
            "v_names",
            "tau",
            "energy",
            "constraint_residual",
            "urdf",
            "signal_steer_demand",
            "signal_steer_delivered",
            "signal_rear_normal_load",
            "signal_pelvis_seat_force",
        ):
            assert key in run.files, key
        assert run["signal_pelvis_seat_force"].max() == 200.0  # the pulse [N]
        assert run["q"].shape == (len(run["t"]), len(run["q_names"]))
        assert "<robot" in str(run["urdf"])
        assert bool(run["completed"])
    assert png.stat().st_size > 10_000


def test_cli_simulate_without_shipped_gains_is_exit_2(tmp_path, capsys, monkeypatch):
    import motorider_pin.control.gains as cli

    monkeypatch.setattr(cli, "default_gains_path", lambda vehicle: tmp_path / "none.yaml")
    out = tmp_path / "run.npz"
    code = main(["simulate", "seed-motorcycle", "--maneuver", "corner", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "no shipped gains" in err and err.count("\n") == 1
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["--maneuver", "wheelie"], "invalid choice"),
        (["--maneuver", "corner", "--duration", "-1"], "--duration"),
        (["--maneuver", "passive", "--target-roll", "20"], "only for corner"),
        (["--maneuver", "corner", "--gains", "/no/such.yaml"], "--gains"),
        (["--maneuver", "corner", "--speed", "0"], "needs forward motion"),
        (["--maneuver", "lane_change", "--speed", "-5"], "needs forward motion"),
        (["--maneuver", "passive", "--speed", "-5"], "must be >= 0"),
        (
            ["--maneuver", "corner", "--rider", "rigid", "--gains",
             "motorider_pin/data/gains/seed-motorcycle-biomechanical-rigid.yaml"],
            "tuned for rider 'biomechanical'",
        ),
        (
            ["--maneuver", "corner", "--rider", "rigid", "--tyre", "linear", "--gains",
             "motorider_pin/data/gains/seed-motorcycle-rigid-rigid.yaml"],
            "tuned for tyre 'rigid'",
        ),
    ],
)
def test_cli_simulate_bad_input(tmp_path, capsys, monkeypatch, args, pattern):
    from conftest import REPO

    monkeypatch.chdir(REPO)  # gains paths relative to the repository
    out = tmp_path / "run.npz"
    code = main(["simulate", "seed-motorcycle", *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert pattern in err
    assert err.count("\n") == 1
    assert not out.exists()


def test_gains_record_what_they_were_tuned_for(tmp_path, seed_rigid, rigid_gains):
    """The shipped gains name their model, rider and tyre; a round trip keeps them; another
    rider's or tyre's gains, or gains for a loop the model lacks, are refused."""
    from dataclasses import replace

    assert (rigid_gains.model, rigid_gains.rider, rigid_gains.tyre) == (
        "seed-motorcycle", "rigid", "rigid")
    path = tmp_path / "g.yaml"
    path.write_text(rigid_gains.to_yaml())
    assert ControlGains.from_file(path) == rigid_gains
    rigid_gains.check_vehicle(seed_rigid.vehicle)
    with pytest.raises(ValueError, match="tuned for rider 'upper_body'"):
        replace(rigid_gains, rider="upper_body").check_vehicle(seed_rigid.vehicle)
    with pytest.raises(ValueError, match=r"lean loop .*rigid rider lacks"):
        replace(rigid_gains, rider=None, lean_kp=10.0).check_vehicle(seed_rigid.vehicle)
    # Unrecorded gains (older files) pass when their loops fit the model.
    replace(rigid_gains, model=None, rider=None, tyre=None).check_vehicle(seed_rigid.vehicle)


def test_speed_must_suit_the_maneuver(seed_rigid):
    with pytest.raises(ValueError, match="needs forward motion"):
        simulate(seed_rigid, MANEUVERS["corner"](), 0.0, 1.0)
    with pytest.raises(ValueError, match=">= 0"):
        simulate(seed_rigid, MANEUVERS["passive"](), -1.0, 1.0)


def _windows(rule, t, steer_rate, roll_error=None, steady=None):
    """Apply the rule as simulate does: at every complete window of samples."""
    k = round(rule.window / (t[1] - t[0]))
    roll_error = np.zeros_like(t) if roll_error is None else roll_error
    steady = np.ones(t.size, bool) if steady is None else steady
    for j in range(k, t.size, k):
        found = rule.check(k, steer_rate[: j + 1], roll_error[: j + 1], steady[: j + 1])
        if found:
            return t[j], found
    return None, None


def test_divergence_rule_on_analytic_signals():
    """Growing oscillations and drifting errors are caught; decaying, steady and slow
    (period 8 s) oscillations, and growth while the reference moves, are not."""
    from motorider_pin.simulation.maneuvers import DivergenceRule

    rule = DivergenceRule()
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    w = 2 * np.pi * 4.0
    # The corner: a 4 Hz steer oscillation growing ~9x in 5.5 s (0.40 1/s).
    grow = 0.02 * np.exp(0.40 * t) * np.sin(w * t)
    when, what = _windows(rule, t, grow)
    assert what.startswith("growing oscillation: the steer-rate envelope")
    # above the floor from the start: caught as soon as 4 window-to-window growths exist
    assert when == pytest.approx(rule.window * (rule.windows + 1))
    assert _windows(rule, t, 0.5 * np.exp(-0.3 * t) * np.sin(w * t)) == (None, None)
    assert _windows(rule, t, 0.5 * np.sin(w * t)) == (None, None)
    assert _windows(rule, t, 0.5 * np.sin(2 * np.pi * t / 8.0)) == (None, None)
    # Growth below the floor is harmless; above it but while the reference moves, too.
    assert _windows(rule, t, 1e-4 * np.exp(0.4 * t) * np.sin(w * t)) == (None, None)
    assert _windows(rule, t, grow, steady=t > 9.0) == (None, None)
    # A slow, non-oscillating drift of the roll error: an unbounded error.
    when, what = _windows(rule, t, np.zeros_like(t), roll_error=0.01 * np.exp(0.5 * t))
    assert what.startswith("unbounded error: the roll-error envelope")
    with pytest.raises(ValueError, match="growth > 1"):
        DivergenceRule(growth=1.0)


def test_cli_capsize_exits_1_and_keeps_the_run(tmp_path, capsys):
    """The benchmark bicycle at 1 m/s falls: exit 1, one stderr line naming the event and
    its time, and the run file up to then with its status."""
    out = tmp_path / "x.npz"
    code = main(["simulate", "benchmark", "--maneuver", "passive", "--speed", "1",
                 "--duration", "10", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1
    assert err.count("\n") == 1 and " at t = " in err and str(out) in err
    with np.load(out) as run:
        assert str(run["outcome"]) in ("capsize", "contact_loss")
        assert str(run["status"]) in err
        assert not bool(run["completed"])
        assert run["t"][-1] == run["end_time"] < 10.0
        assert run["q"].shape[0] == run["t"].size > 100


def test_cli_diverging_loop_exits_1(tmp_path, capsys, rigid_gains):
    """The rigid rider's earlier single-set gains (kp 397, ki 20.8, kd 41.1) scaled x10: the
    steer loop saturates the arm muscles and its 4 Hz oscillation grows; the run ends as
    diverged, exit 1, data kept. (The shipped schedule's 20 m/s gains, with less
    proportional gain, hold even x10: saturation bounds them.)"""
    from dataclasses import replace

    earlier = replace(rigid_gains, steer_kp=397.141221035368, steer_ki=20.812151384771926,
                      steer_kd=41.06610843031249)
    big = {g: 10 * getattr(earlier, g) for g in ControlGains.gain_names()
           if not g.startswith("speed") and not g.endswith("_setpoint_weight")}
    gains = tmp_path / "g10.yaml"
    gains.write_text(replace(rigid_gains, **big).to_yaml())
    out = tmp_path / "run.npz"
    code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "corner",
                 "--speed", "20", "--duration", "8", "--gains", str(gains), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1, err
    assert err.count("\n") == 1 and err.startswith("error: diverged at t = ")
    with np.load(out) as run:
        assert str(run["outcome"]) == "diverged"
        assert run["t"][-1] < 8.0
        steer_rate = run["v"][:, list(run["q_names"]).index("steer")]
        assert np.abs(steer_rate[run["t"] > run["t"][-1] - 0.5]).max() > 10 * np.abs(
            steer_rate[(run["t"] > 2.0) & (run["t"] < 2.5)]).max()


def test_gains_file_errors(tmp_path):
    bad = tmp_path / "g.yaml"
    bad.write_text("gains: {steer_kp: 1.0, steer_kq: 2.0}\n")
    with pytest.raises(ValueError, match="unknown gain 'steer_kq'"):
        ControlGains.from_file(bad)
    bad.write_text("gains: {steer_kp: .nan}\n")
    with pytest.raises(ValueError, match="finite"):
        ControlGains.from_file(bad)


def test_reproduce_seed_smoke(tmp_path):
    """The seed reproduction writes its page, plots, runs and the comparison table."""
    from motorider_pin.studies.reproduce import reproduce_seed

    index = reproduce_seed(
        tmp_path / "seed", fidelities=("rigid",), quick=True, progress=lambda msg: None
    )
    page = index.read_text()
    assert "Manoeuvres against the paper" in page and "Moreno" in page
    for name in (
        "eigen_biomechanical_linear.png",
        "run_corner_rigid.png",
        "run_pelvis_disturbance_rigid_linear.npz",
        "run_pelvis_disturbance_upper_body_linear.png",
        "summary.json",
    ):
        assert (index.parent / name).stat().st_size > 1000, name
    assert "Pelvis disturbance at 60 m/s, with tyres" in page
    import json

    summary = json.loads((index.parent / "summary.json").read_text())
    corner = next(r for r in summary["maneuvers"] if r["maneuver"] == "corner")
    assert corner["status"] == "completed"
    assert 38.0 < corner["max roll [deg]"] < 46.0  # the 41 deg target, with overshoot
    # The pelvis disturbance with linear tyres: the upper body's lean pulse decays, as its
    # closed-loop spectrum at 60 m/s says; the welded rigid rider does not move.
    rows = {r["rider"]: r for r in summary["pelvis_disturbance"]}
    upper, rigid = rows["upper_body"], rows["rigid"]
    assert upper["tyre"] == "linear" and upper["status"] == "completed"
    assert upper["closed-loop max Re at 60 m/s [1/s]"] < 0
    assert upper["steer growth rate [1/s]"] < 0 and upper["oscillation"] == "decays"
    assert rigid["oscillation"] == "no response" and rigid["max roll [deg]"] < 1e-9
    assert rigid["closed-loop max Re at 60 m/s [1/s]"] > 0  # steer-only loop: unstable
    assert "welded" in rigid["why"] and "unstable" in rigid["why"]


def _write_emg(path, burst_muscles, rng):
    from motorider_pin.rider.groups import muscle_group

    names = muscle_group("steer").muscle_names
    fs = 1000.0
    t = np.arange(0.0, 1.5, 1 / fs)
    env = np.where((t > 0.3) & (t < 0.8), 1.0, 0.05)
    lines = ["time," + ",".join(names)]
    cols = {n: rng.normal(size=t.size) * (env if n in burst_muscles else 0.05) for n in names}
    for i in range(t.size):
        lines.append(",".join([f"{t[i]:.4f}"] + [f"{cols[n][i]:.6f}" for n in names]))
    path.write_text("\n".join(lines) + "\n")


def test_recorded_emg_drives_the_rider_open_loop(tmp_path, capsys, rng):
    """A burst of the right elbow flexors (biceps, brachialis) turns the bars one way; the
    same burst on the left turns them the other way."""
    peaks = {}
    for side in ("r", "l"):
        emg = tmp_path / f"emg_{side}.csv"
        _write_emg(emg, {f"BIClong_{side}", f"BICshort_{side}", f"BRA_{side}"}, rng)
        out = tmp_path / f"run_{side}.npz"
        code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver",
                     "pelvis_disturbance", "--speed", "20", "--duration", "0.8",
                     "--emg", str(emg), "--emg-normalise", "recording-max", "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 0, err
        # Normalised by the recording's own maxima: said once, in one line.
        assert err.count("warning: --emg:") == 1 and "own maximum" in err
        with np.load(out) as run:
            torque = run["signal_steer_delivered"]
            assert run["signal_steer_excitation_max"].max() == pytest.approx(1.0)
        peaks[side] = torque[np.argmax(np.abs(torque))]
    assert abs(peaks["r"]) > 5.0 and abs(peaks["l"]) > 5.0
    assert np.sign(peaks["r"]) == -np.sign(peaks["l"])


def test_bad_emg_file_exit_2(tmp_path, capsys):
    emg = tmp_path / "emg.csv"
    emg.write_text("time,BIClong_r\n0.0,1.0\n0.001,abc\n")
    code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "corner",
                 "--emg", str(emg), "--out", str(tmp_path / "run.npz")])
    err = capsys.readouterr().err
    assert code == 2
    assert "--emg" in err and "emg.csv" in err
    assert err.count("\n") == 1


def test_tyre_model_simulation():
    """Sharp (1971) on linear tyres, passive at 20 m/s: the tyre lags are integrated, the
    constraints held, and the damper and tyre slip take energy out of the weave."""
    rd = ReducedDynamics(build_vehicle("sharp1971"))
    run = simulate(rd, MANEUVERS["passive"](), 20.0, 1.0)
    assert run.completed, run.status
    assert run.constraint_residual.max() < 1e-9
    forces = run.signals["front_lateral_force"]
    assert np.abs(forces).max() > 1.0  # the roll-rate kick loads the tyres
    assert run.energy[-1] < run.energy[0]


def test_run_file_round_trip(tmp_path, benchmark_reduced):
    """One run type: what simulate saves, SimulationResult.load reads back exactly, and the
    animation's reader hands over the same run."""
    from motorider_pin.simulation.result import SimulationResult
    from motorider_pin.viz.animation import load_run

    run = simulate(benchmark_reduced, MANEUVERS["passive"](), 0.5, 5.0)
    assert run.outcome in ("capsize", "contact_loss")
    path = tmp_path / "run.npz"
    run.save(path)
    back = SimulationResult.load(path)
    for name in ("t", "q", "v", "tau", "energy", "constraint_residual"):
        np.testing.assert_array_equal(getattr(back, name), getattr(run, name))
    assert back.signals.keys() == run.signals.keys()
    for k in run.signals:
        np.testing.assert_array_equal(back.signals[k], run.signals[k])
    assert (back.q_names, back.urdf, back.completed, back.status, back.outcome,
            back.end_time) == (run.q_names, run.urdf, run.completed, run.status,
                               run.outcome, run.end_time)
    viz = load_run(path)
    assert viz.result.status == run.status
    np.testing.assert_array_equal(viz.result.q, run.q)


def test_simulation_and_control_modules_form_no_import_cycle():
    """simulate, the run file and control/* import each other one way only (the loop table
    is control/loops.py, read by both simulate and tune)."""
    import ast
    from pathlib import Path

    import motorider_pin

    root = Path(motorider_pin.__file__).parent
    graph = {}
    for file in root.rglob("*.py"):
        mod = ".".join(("motorider_pin", *file.relative_to(root).with_suffix("").parts))
        mod = mod.removesuffix(".__init__")
        pkg = mod if file.name == "__init__.py" else mod.rsplit(".", 1)[0]
        deps = set()
        for node in ast.walk(ast.parse(file.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                base = pkg.rsplit(".", node.level - 1)[0] if node.level > 1 else pkg
                deps.add(f"{base}.{node.module}" if node.module else base)
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith(
                    "motorider_pin"):
                deps.add(node.module)
        graph[mod] = deps
    watched = {m for m in graph if m.startswith(("motorider_pin.control",))} | {
        "motorider_pin.simulation.reference", "motorider_pin.simulation.result"}

    def reaches(start, goal, seen):
        for d in graph.get(start, ()):
            if d == goal:
                return True
            if d in graph and d not in seen:
                seen.add(d)
                if reaches(d, goal, seen):
                    return True
        return False

    cyclic = sorted(m for m in watched if reaches(m, m, set()))
    assert not cyclic, cyclic


def test_cli_tune_records_what_the_gains_are_for(tmp_path, capsys, seed_rigid):
    out = tmp_path / "gains.yaml"
    code = main(["tune", "seed-motorcycle", "--rider", "rigid", "--speeds", "15:30:2",
                 "--loops", "steer", "--maxiter", "3", "--seed", "2", "--out", str(out)])
    captured = capsys.readouterr()
    gains = ControlGains.from_file(out)
    assert (gains.model, gains.rider, gains.tyre) == ("seed-motorcycle", "rigid", "rigid")
    gains.check_vehicle(seed_rigid.vehicle)
    if code == 1:  # an unstable search result says so on stderr
        assert captured.err.count("\n") == 1 and "unstable" in captured.err
    else:
        assert code == 0 and "wrote" in captured.out


@pytest.mark.slow
def test_biomechanical_corner_holds_41_deg_within_1_deg():
    """The paper's corner (41 deg at 20 m/s, biomechanical rider through its muscles, the
    shipped gains, rigid rolling): after the transient the roll is within 1 deg of the
    reference, no ideal torque acts at the steer joint, and the exact linearisation of the
    closed loop (muscle activation lag included) predicts the nonlinear roll to 1 deg: the
    overshoot and the slow return are the closed loop's poles (slowest -0.27 1/s), not a
    saturating muscle group or a mis-defined error."""
    from scipy.linalg import expm

    from motorider_pin.control.gains import default_gains_path
    from motorider_pin.studies.tune import activation_lags

    veh = build_vehicle("seed-motorcycle", rider="biomechanical")
    rd = ReducedDynamics(veh)
    gains = ControlGains.from_file(default_gains_path(veh))
    target = math.radians(41.0)
    maneuver = MANEUVERS["corner"](target)
    run = simulate(rd, maneuver, 20.0, 6.0, gains=gains)
    assert run.completed, run.status
    roll = run.q[:, veh.index("roll")]
    tail = run.t >= 5.0
    assert np.abs(roll[tail] - target).max() < math.radians(1.0)
    assert np.all(run.tau[:, veh.index("steer")] == 0.0)  # steering through the arms
    assert run.signals["steer_excitation_max"].max() < 1.0  # no group saturates
    # The linearised closed loop about the turn, driven by the same reference.
    A, b, c, _ = closed_loop(rd, 20.0, gains.at(20.0), ("steer", "lean", "lateral", "leg"),
                             True, activation_lags()[1], target)
    dt = run.t[1] - run.t[0]
    n = A.shape[0]
    E = expm(np.block([[A * dt, b[:, None] * dt], [np.zeros((1, n + 1))]]))
    x, lin = np.zeros(n), []
    for t in run.t:
        lin.append(c @ x)
        x = E[:n, :n] @ x + E[:n, n] * maneuver.roll_reference(t)[0]
    assert np.abs(np.array(lin) - roll).max() < math.radians(1.0)


@pytest.mark.parametrize("rider", ["rigid", "upper_body"])
def test_corner_with_linear_tyres_holds_41_deg(rider):
    """The paper's corner (41 deg at 20 m/s) with linear tyres and the shipped gains (tuned
    about the steady turn as well as straight running): no contact loss or growing
    oscillation, the roll within 1 deg of the reference after the transient, and the exact
    closed-loop linearisation about the turn (speed free, speed controller, activation
    lags) stable. With the earlier straight-running gains it was not (+0.76 1/s at 1.3 Hz:
    the front wheel left the road at 5.2 s, rigid rider)."""
    from motorider_pin.control.gains import default_gains_path
    from motorider_pin.studies.tune import spectrum

    veh = build_vehicle("seed-motorcycle", rider=rider, tyre="linear")
    rd = ReducedDynamics(veh)
    gains = ControlGains.from_file(default_gains_path(veh))
    target = math.radians(41.0)
    assert spectrum(rd, 20.0, gains, ("steer", "lean"), (0.0, target)) < 0.0
    run = simulate(rd, MANEUVERS["corner"](target), 20.0, 8.0, gains=gains)
    assert run.completed, run.status
    assert run.signals["front_normal_load"].min() > 0.0
    roll = run.q[:, veh.index("roll")]
    tail = run.t >= 6.0  # the overshoot (to 50-57 deg) and its return are over by then
    assert np.abs(roll[tail] - target).max() < math.radians(1.0)


def _emg_run(tmp_path, capsys, columns, *extra):
    from motorider_pin.rider.groups import muscle_group

    names = muscle_group("steer").muscle_names if columns is None else columns
    emg = tmp_path / "emg.csv"
    t = np.arange(0.0, 1.0, 1e-3)
    rows = [f"{ti:.4f}," + ",".join(f"{np.sin(50 * ti + k):.6f}" for k in range(len(names)))
            for ti in t]
    emg.write_text("time," + ",".join(names) + "\n" + "\n".join(rows) + "\n")
    args = ["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "straight",
            "--speed", "20", "--duration", "0.2", "--emg", str(emg), *extra,
            "--out", str(tmp_path / "run.npz")]
    code = main(args)
    return code, capsys.readouterr().err, names


def test_emg_without_mvc_is_refused_naming_the_channels(tmp_path, capsys):
    code, err, names = _emg_run(tmp_path, capsys, None)
    assert code == 2 and err.count("\n") == 1 and "no MVC value for" in err
    assert all(n in err for n in names) and not (tmp_path / "run.npz").exists()
    mvc = [a for n in names for a in ("--emg-mvc", f"{n}=1.0")]
    code, err, _ = _emg_run(tmp_path, capsys, None, *mvc)  # every channel's MVC: it runs
    assert code == 0 and "warning" not in err, err


def test_emg_that_records_part_of_a_group_is_refused(tmp_path, capsys):
    from motorider_pin.rider.groups import muscle_group

    names = muscle_group("steer").muscle_names
    code, err, _ = _emg_run(tmp_path, capsys, names[:3], "--emg-normalise", "recording-max")
    assert code == 2 and err.count("\n") == 1, err
    assert "only partly recorded (3 of" in err and all(n in err for n in names[3:])
    code, err, _ = _emg_run(tmp_path, capsys, ["deltoid_r"], "--emg-normalise", "recording-max")
    assert code == 2 and "no muscle of the model's groups: deltoid_r" in err, err


def test_emg_options_need_a_recording(capsys, tmp_path):
    for extra in (["--emg-mvc", "BIClong_r=1"], ["--emg-normalise", "recording-max"]):
        code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "straight",
                     "--speed", "20", "--duration", "0.2", *extra,
                     "--out", str(tmp_path / "run.npz")])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and "give --emg" in err, err
