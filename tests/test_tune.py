"""Gain scheduling and the shipped gain schedules: interpolation in speed, old single-gain
files, the tune's reproducibility, and every shipped rider x tyre schedule holding the
closed loop (linearisation at each scheduled speed; short simulations at two speeds)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import yaml
from scipy.linalg import expm

from motorider_pin.cli.main import main
from motorider_pin.control.gains import ControlGains, default_gains_path, shipped_gains_dir
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate
from motorider_pin.studies.tune import (
    activation_lags,
    closed_loop,
    loop_capacity,
    point_rolls,
    spectrum,
    tune_schedule,
)

RIDERS = ("rigid", "upper_body", "biomechanical")
TYRES = ("rigid", "linear", "magic_formula")
#: The loops each rider's schedule tunes.
LOOPS = {"rigid": ("steer",), "upper_body": ("steer", "lean"),
         "biomechanical": ("steer", "lean", "lateral", "leg")}

#: A gains file in the format before gain scheduling (one set of gains for every speed).
OLD_FILE = """\
# motorider tune seed-motorcycle --rider rigid --tyre rigid --speeds 10:40:4 --loops steer
source: motorider tune (differential evolution, seed 1)
tuned_for:
  model: seed-motorcycle
  rider: rigid
  tyre: rigid
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*, N m s/m for speed_*)
gains:
  steer_kp: 397.141221035368
  steer_ki: 20.812151384771926
  steer_kd: 41.06610843031249
  lean_kp: 0.0
  speed_kp: 200.0
  speed_ki: 50.0
"""


def _schedule() -> ControlGains:
    per = [ControlGains(steer_kp=100.0, steer_kd=10.0, lean_kp=-5.0),
           ControlGains(steer_kp=300.0, steer_kd=30.0, lean_kp=-5.0),
           ControlGains(steer_kp=200.0, steer_kd=0.0, lean_kp=-5.0)]
    return ControlGains.scheduled_from([10.0, 20.0, 40.0], per, rider="upper_body")


def test_scheduled_gains_interpolate_linearly_in_speed():
    g = _schedule()
    assert g.scheduled and np.array_equal(g.schedule_speeds, [10.0, 20.0, 40.0])
    # Only the gains that change with speed are scheduled; the rest stay scalar.
    assert {name for name, _ in g.schedule[1]} == {"steer_kp", "steer_kd"}
    assert g.at(12.5).lean_kp == -5.0
    assert g.at(15.0).steer_kp == pytest.approx(200.0)
    assert g.at(30.0).steer_kp == pytest.approx(250.0)
    assert g.at(25.0).steer_kd == pytest.approx(22.5)
    assert g.at(20.0).steer_kp == 300.0  # the scheduled values themselves
    # Held at the end values outside the scheduled speeds.
    assert g.at(2.0).steer_kp == 100.0 and g.at(80.0).steer_kp == 200.0
    at = g.at(30.0)
    assert not at.scheduled and at.at(99.0) == at  # resolved gains no longer depend on speed
    assert (at.rider, at.source) == (g.rider, g.source)


def test_schedule_round_trips_through_its_file(tmp_path):
    g = _schedule()
    path = tmp_path / "g.yaml"
    path.write_text(g.to_yaml({"spectrum": {"speeds": [10.0, 20.0, 40.0],
                                            "max_real_part": [-1.0, -2.0, -3.0]}}))
    doc = yaml.safe_load(path.read_text())
    assert doc["schedule"]["speeds"] == [10.0, 20.0, 40.0]
    assert doc["schedule"]["steer_kp"] == [100.0, 300.0, 200.0]
    assert "steer_kp" not in doc["gains"] and doc["gains"]["lean_kp"] == -5.0
    assert ControlGains.from_file(path) == g


@pytest.mark.parametrize(
    ("schedule", "pattern"),
    [
        ({"speeds": [10, 20], "steer_kp": [1.0]}, "needs 2 finite values"),
        ({"speeds": [20, 10], "steer_kp": [1.0, 2.0]}, "strictly increasing"),
        ({"speeds": [10, 20], "steer_kq": [1.0, 2.0]}, "unknown gain 'steer_kq'"),
        ({"speeds": [10, 20], "steer_kp": "fast"}, "list of numbers"),
        ({"steer_kp": [1.0, 2.0]}, "'speeds'"),
        ({"speeds": [10, 20], "lean_setpoint_weight": [0.5, 1.5]}, r"must lie in \[0, 1\]"),
    ],
)
def test_bad_schedule_is_refused(tmp_path, schedule, pattern):
    path = tmp_path / "g.yaml"
    path.write_text(yaml.safe_dump({"gains": {"speed_kp": 200.0}, "schedule": schedule}))
    with pytest.raises(ValueError, match=pattern):
        ControlGains.from_file(path)


def test_setpoint_weight_out_of_range_is_refused(tmp_path):
    path = tmp_path / "g.yaml"
    path.write_text(yaml.safe_dump({"gains": {"steer_setpoint_weight": -0.1}}))
    with pytest.raises(ValueError, match=r"steer_setpoint_weight -0\.1: a set-point weight"):
        ControlGains.from_file(path)


def test_old_single_gain_files_still_read(tmp_path):
    path = tmp_path / "old.yaml"
    path.write_text(OLD_FILE)
    g = ControlGains.from_file(path)
    assert not g.scheduled
    assert g.steer_kp == 397.141221035368 and g.speed_ki == 50.0
    assert g.at(10.0) == g.at(70.0) == g  # one set of gains for every speed
    assert (g.model, g.rider, g.tyre) == ("seed-motorcycle", "rigid", "rigid")
    g.check_vehicle(build_vehicle("seed-motorcycle", rider="rigid"))


def test_check_vehicle_sees_scheduled_gains_of_a_loop_the_model_lacks():
    g = replace(_schedule(), rider=None)
    with pytest.raises(ValueError, match="lean loop"):
        g.check_vehicle(build_vehicle("seed-motorcycle", rider="rigid"))


def test_activation_lags_follow_the_activation_dynamics():
    fast, slow = activation_lags()
    assert fast == pytest.approx(0.010 * (0.5 + 1.5 * 0.01))
    assert slow == pytest.approx(0.040 / (0.5 + 1.5 * 0.01))


@pytest.mark.slow
def test_closed_loop_with_activation_lag_is_the_lag_free_one_in_the_limit():
    """A first-order lag per muscle loop adds one state each; as its time constant goes to
    zero the spectrum tends to the ideal-torque one (plus fast poles near -1/tau)."""
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    g = ControlGains(steer_kp=300.0, steer_ki=50.0, steer_kd=30.0, lean_kp=-20.0)
    A0 = closed_loop(rd, 30.0, g, ("steer", "lean"), activation=False)[0]
    A1 = closed_loop(rd, 30.0, g, ("steer", "lean"), activation=1e-6)[0]
    assert A1.shape[0] == A0.shape[0] + 2
    lam0 = np.sort_complex(np.linalg.eigvals(A0))
    lam1 = np.linalg.eigvals(A1)
    lam1 = np.sort_complex(lam1[np.abs(lam1) < 1e4])
    np.testing.assert_allclose(lam1, lam0, rtol=1e-3, atol=1e-3)


@pytest.mark.slow
def test_loop_capacity_is_the_muscle_groups():
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    lo, hi = loop_capacity(rd, "steer", "steer")
    assert lo < 0 < hi and 10.0 < hi < 1000.0
    lo, hi = loop_capacity(rd, "leg", "pelvis_y")  # the hip muscles on the pelvis slide [N]
    assert lo == pytest.approx(-hi, rel=1e-12) and 100.0 < hi < 1000.0  # mirror symmetric


@pytest.mark.slow
def test_tune_schedule_is_reproducible_with_a_seed():
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))
    kw = {"loops": ("steer",), "seed": 4, "maxiter": 3, "popsize": 4}
    a = tune_schedule(rd, [15.0, 30.0], **kw)
    b = tune_schedule(rd, [15.0, 30.0], **kw)
    assert a.gains == b.gains and a.gains.scheduled
    np.testing.assert_array_equal(a.costs, b.costs)
    np.testing.assert_array_equal(a.max_real_part, b.max_real_part)
    c = tune_schedule(rd, [15.0, 30.0], **{**kw, "seed": 5})
    assert c.gains != a.gains
    for V, w in zip(a.speeds, a.max_real_part, strict=True):
        assert spectrum(rd, V, a.gains, ("steer",)) == w


@pytest.mark.slow
def test_cli_tune_schedule_writes_the_schedule_and_its_spectrum(tmp_path, capsys):
    out = tmp_path / "g.yaml"
    code = main(["tune", "seed-motorcycle", "--rider", "rigid", "--schedule", "15:30:2",
                 "--maxiter", "3", "--popsize", "4", "--seed", "2", "--out", str(out)])
    captured = capsys.readouterr()
    assert code in (0, 1), captured.err
    assert "tune 15 m/s: cost" in captured.err and "tune 30 m/s: cost" in captured.err
    doc = yaml.safe_load(out.read_text())
    assert doc["schedule"]["speeds"] == [15.0, 30.0]
    assert len(doc["spectrum"]["max_real_part"]) == 2
    g = ControlGains.from_file(out)
    assert g.scheduled and g.rider == "rigid"
    assert (code == 0) == (max(doc["spectrum"]["max_real_part"]) < 0)


# ------------------------------------------------------------------ the shipped schedules
CASES = [(r, t) for r in RIDERS for t in TYRES]


def _shipped(rider: str, tyre: str):
    veh = build_vehicle("seed-motorcycle", rider=rider, tyre=tyre)
    path = default_gains_path(veh)
    if not path.is_file():
        pytest.fail(f"no shipped gains {path.name}")
    return veh, path, ControlGains.from_file(path), yaml.safe_load(path.read_text())


@pytest.fixture(scope="module")
def models():
    cache: dict = {}

    def get(rider: str, tyre: str) -> ReducedDynamics:
        if (rider, tyre) not in cache:
            cache[rider, tyre] = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider,
                                                               tyre=tyre))
        return cache[rider, tyre]

    return get


def test_every_rider_and_tyre_has_a_shipped_schedule():
    names = {p.name for p in shipped_gains_dir().glob("*.yaml")}
    for rider, tyre in CASES:
        assert f"seed-motorcycle-{rider}-{tyre}.yaml" in names


@pytest.mark.slow
@pytest.mark.parametrize(("rider", "tyre"), CASES)
def test_shipped_schedule_is_stable_at_each_scheduled_speed(models, rider, tyre):
    """From the linearisation: at every scheduled speed and operating point, with ideal
    torques and either activation lag, every closed-loop eigenvalue has a negative real
    part, as the file's spectrum block says (and to its rounding)."""
    veh, path, g, doc = _shipped(rider, tyre)
    g.check_vehicle(veh)
    assert g.scheduled
    speeds = g.schedule_speeds
    # 10-80 m/s, but the rigid rider with tyres only to 40 m/s (its file's note says why).
    top = 40.0 if (rider == "rigid" and tyre != "rigid") else 80.0
    assert speeds[0] <= 10.0 and speeds[-1] >= top
    if speeds[-1] < 80.0:
        assert "cannot be stabilised" in doc["note"]
    np.testing.assert_array_equal(doc["spectrum"]["speeds"], speeds)
    written = np.array(doc["spectrum"]["max_real_part"])
    assert np.all(written < 0), f"{path.name}: {written}"
    rd = models(rider, tyre)
    rolls = tuple(doc["operating_points"]["rolls_rad"])
    turns_to = doc["operating_points"].get("turns_up_to_speed", math.inf)
    for V, w in zip(speeds, written, strict=True):
        worst = spectrum(rd, V, g, LOOPS[rider], point_rolls(rolls, V, turns_to))
        assert worst < 0, f"{path.name} at {V:g} m/s: {worst}"
        assert worst == pytest.approx(w, abs=2e-6)
    # Half-way between scheduled speeds (interpolated gains), where the file records it.
    for V, w in zip(doc["spectrum"].get("midpoints", []),
                    doc["spectrum"].get("midpoint_max_real_part", []), strict=True):
        assert w < 0, f"{path.name} at {V:g} m/s (interpolated): {w}"


@pytest.mark.slow
@pytest.mark.parametrize(("rider", "tyre"),
                         [(r, t) for r in ("rigid", "upper_body") for t in TYRES])
@pytest.mark.parametrize("fast", [False, True])
def test_shipped_schedule_holds_a_corner_in_simulation(models, rider, tyre, fast):
    """A short corner to 10 deg (muscles, activation lag) at 20 m/s and at 60 m/s (40 m/s
    for the rigid rider with tyres, whose schedule ends there): completes, no
    divergence, and the roll heads for the reference."""
    speed = (40.0 if rider == "rigid" and tyre != "rigid" else 60.0) if fast else 20.0
    _, _, g, _ = _shipped(rider, tyre)
    rd = models(rider, tyre)
    target = math.radians(10.0)
    run = simulate(rd, MANEUVERS["corner"](target), speed, 3.0, gains=g.at(speed))
    assert run.completed, run.status
    roll = run.q[:, rd.vehicle.index("roll")]
    assert np.abs(roll).max() < 2 * target
    assert roll[-1] > 0.5 * target


@pytest.mark.slow
@pytest.mark.parametrize("tyre", TYRES)
def test_shipped_biomechanical_schedule_in_simulation(models, tyre):
    """The biomechanical schedules in simulation at two speeds (short runs: the muscles make
    them slow): the pelvis disturbance at 60 m/s completes without divergence and stays
    near upright, and a 10 deg corner at 20 m/s heads for the reference."""
    _, _, g, _ = _shipped("biomechanical", tyre)
    rd = models("biomechanical", tyre)
    roll_of = rd.vehicle.index("roll")
    run = simulate(rd, MANEUVERS["pelvis_disturbance"](), 60.0, 1.5, gains=g.at(60.0))
    assert run.completed, run.status
    assert np.abs(run.q[:, roll_of]).max() < math.radians(5.0)
    target = math.radians(10.0)
    run = simulate(rd, MANEUVERS["corner"](target), 20.0, 3.0, gains=g.at(20.0))
    assert run.completed, run.status
    roll = run.q[:, roll_of]
    assert np.abs(roll).max() < 1.5 * target and roll[-1] > 0.7 * target


def test_settle_and_overshoot_terms(models):
    """The manoeuvre-tolerance terms of the cost add nothing within their tolerance and
    ``limit_weight * excess^2`` beyond it: just after the step nearly the whole step is
    the error, about 100 times a 1 % tolerance; the turns are operating points only up to
    ``turn_up_to``."""
    from motorider_pin.studies.tune import _limits, _loops, _point_cost

    rd = models("rigid", "rigid")
    _, _, g, _ = _shipped("rigid", "rigid")
    args = (rd, g.at(20.0), 20.0, 0.0, ("steer",), 0.2, 8.0, 1e-5, 0.0, True,
            _limits(rd, _loops(rd, ("steer",))), 10.0)
    base = _point_cost(*args)
    assert base < 1e3  # stable: the step response is scored
    assert _point_cost(*args, settle=(7.0, 1.0), overshoot=10.0) == base
    assert base + 10.0 * 98.0**2 < _point_cost(*args, settle=(0.0, 0.01)) <= base + 10.0 * 99.0**2
    assert _point_cost(*args, overshoot=1e-9) > base  # the rigid-rolling step overshoots
    assert point_rolls((0.0, 0.7), 20.0, 30.0) == (0.0, 0.7)
    assert point_rolls((0.0, 0.7), 40.0, 30.0) == (0.0,)


def test_setpoint_weight_shapes_the_reference_answer_only(models):
    """``b`` in ``kp (b r - y)``: the closed-loop eigenvalues do not move with it; the
    tune's linear closed loop driven by the corner's smooth roll reference predicts the
    compiled simulation (ideal torques, a 0.5 deg corner: nonlinear terms of second order;
    the reference held at its midpoint value over each 10 ms step) for ``b = 1`` and
    ``b = 0.3`` alike, and the two answers differ."""
    rd = models("rigid", "rigid")
    _, _, g, _ = _shipped("rigid", "rigid")
    V, target = 20.0, math.radians(0.5)
    m = MANEUVERS["corner"](target)
    rolls = {}
    for b in (1.0, 0.3):
        gb = replace(g.at(V), steer_setpoint_weight=b)
        A, B_r, C, _ = closed_loop(rd, V, gb, ("steer",), activation=False)
        rolls[b] = A, B_r, C
        run = simulate(rd, m, V, 4.0, gains=gb, neural=False)
        assert run.completed, run.status
        # The linear answer to r(t) = m's reference, by the same exact discretisation on
        # the run's output grid (the reference held over each 10 ms step, midpoint value).
        t = run.t
        dt = t[1] - t[0]
        n = A.shape[0]
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n] = A * dt, B_r * dt
        E = expm(M)
        x, lin = np.zeros(n), [0.0]
        for k in range(len(t) - 1):
            x = E[:n, :n] @ x + E[:n, n] * m.roll_reference(t[k] + 0.5 * dt)[0]
            lin.append(C @ x)
        roll = run.q[:, rd.vehicle.index("roll")]
        assert np.abs(roll - np.array(lin)).max() < 5e-5 * target, b  # 8e-6, 2e-6 measured
        rolls[b] = rolls[b] + (roll,)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(rolls[1.0][0])),
                               np.sort_complex(np.linalg.eigvals(rolls[0.3][0])), rtol=1e-12)
    assert np.abs(rolls[1.0][3] - rolls[0.3][3]).max() > 0.05 * target
