"""Steady turning: equilibria at a roll angle or radius, and the eigenvalues about them.

Sign conventions (the model's): roll positive to the right, steer and yaw positive to the left,
so a turn at positive roll is a right turn with negative yaw rate and radius.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import central_difference
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.stability.turning import (
    SteadyTurn,
    TurnEquations,
    linearise_turn,
    steady_turn,
    turn_eigenvalues,
)

V_BENCH = 5.0  # between the benchmark's weave (4.29 m/s) and capsize (6.02 m/s) speeds
V_SHARP = 40.0


@pytest.fixture(scope="module")
def sharp():
    """Sharp (1971) motorcycle with linear tyres (lateral velocity, yaw rate, forces)."""
    return ReducedDynamics(build_vehicle("sharp1971", tyre="linear"))


@pytest.fixture(scope="module")
def seed_tyre():
    """Seed motorcycle, rigid rider, suspension and linear tyres."""
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid", tyre="linear"))


def _sorted_eigvals(A: np.ndarray) -> np.ndarray:
    lam = np.linalg.eigvals(A)
    return lam[np.lexsort((lam.imag, lam.real))]


def _rates(rd: ReducedDynamics, turn: SteadyTurn) -> np.ndarray:
    """Independent speeds u of a turn (the forward speed through the rear wheel)."""
    nl, nr = len(rd.lin_q), len(rd.lin_u)
    u = np.zeros(len(rd.ind_v))
    u[rd.fwd_u] = turn.speed * rd.vehicle.forward_speed_scale
    u[rd.lin_u] = turn.x[nl : nl + nr]
    return u


# ---------------------------------------------------------------------------- straight limit
@pytest.mark.parametrize("model", ["benchmark", "sharp"])
def test_zero_roll_is_straight_running(model, benchmark_reduced, sharp):
    rd, V = (benchmark_reduced, V_BENCH) if model == "benchmark" else (sharp, V_SHARP)
    turn = steady_turn(rd, V, roll=0.0)
    assert turn.steer == 0.0 and turn.steer_torque == 0.0
    assert turn.radius == np.inf and abs(turn.yaw_rate) < 1e-14
    np.testing.assert_array_equal(turn.x, rd.equilibrium(V))
    lam_turn = _sorted_eigvals(linearise_turn(rd, turn).A)
    lam_straight = _sorted_eigvals(rd.linearise(V).A)
    np.testing.assert_allclose(lam_turn, lam_straight, rtol=0, atol=1e-10)
    # roll -> 0: steer and torque vanish linearly, the eigenvalues (even in roll) to O(roll^2).
    small = steady_turn(rd, V, roll=1e-7)
    assert 0 < abs(small.steer) < 1e-5 and 0 < abs(small.steer_torque) < 1e-4
    lam_small = _sorted_eigvals(linearise_turn(rd, small).A)
    np.testing.assert_allclose(lam_small, lam_straight, rtol=1e-10, atol=1e-10)


# ---------------------------------------------------------------------------- mirror symmetry
@pytest.mark.parametrize("model", ["benchmark", "sharp"])
def test_mirror_symmetry(model, benchmark_reduced, sharp):
    rd, V, roll = (benchmark_reduced, V_BENCH, 0.2) if model == "benchmark" else (sharp, 40.0, 0.4)
    right, left = steady_turn(rd, V, roll=roll), steady_turn(rd, V, roll=-roll)
    assert right.yaw_rate < 0 < left.yaw_rate and right.radius < 0 < left.radius
    for name in ("steer", "steer_torque", "yaw_rate", "radius"):
        a, b = getattr(right, name), getattr(left, name)
        assert abs(a + b) <= 1e-10 * abs(a), name
    # Every lateral state changes sign; the in-plane ones (none here) and the drive would not.
    np.testing.assert_allclose(right.x, -left.x, rtol=1e-9, atol=1e-12)
    assert abs(right.drive_torque - left.drive_torque) <= 1e-9 * (1 + abs(right.drive_torque))
    lam_r = _sorted_eigvals(linearise_turn(rd, right).A)
    lam_l = _sorted_eigvals(linearise_turn(rd, left).A)
    np.testing.assert_allclose(lam_r, lam_l, rtol=1e-10, atol=1e-10)


def test_mirror_symmetry_with_suspension(seed_tyre):
    right, left = steady_turn(seed_tyre, 60.0, roll=0.3), steady_turn(seed_tyre, 60.0, roll=-0.3)
    for c, value in right.coordinates.items():
        sign = 1.0 if "suspension" in c else -1.0  # sag is in-plane: it does not flip
        assert abs(value - sign * left.coordinates[c]) <= 1e-9 * (1 + abs(value)), c
    # The turn compresses the suspension (more load: centrifugal + gravity along the wheel).
    straight = seed_tyre.equilibrium(60.0)
    for c in ("rear_suspension", "front_suspension"):
        assert right.coordinates[c] > straight[seed_tyre.coordinates.index(c)]


# ---------------------------------------------------------------------------- equilibrium
def test_turn_is_an_equilibrium_and_stays_one(benchmark_reduced):
    rd, V = benchmark_reduced, V_BENCH
    turn = steady_turn(rd, V, roll=0.1)
    xdot, _ = rd.state_derivative(turn.x, V, turn.inputs)
    assert np.abs(xdot).max() <= 1e-9  # measured 1.3e-14
    lm = linearise_turn(rd, turn)
    assert np.linalg.eigvals(lm.A).real.max() < -0.2  # stable turn (measured -0.263 1/s)

    def rhs(_t, x):
        return rd.state_derivative(x, V, turn.inputs)[0]

    sol = solve_ivp(rhs, (0.0, 2.0), turn.x, method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success
    assert np.abs(sol.y - turn.x[:, None]).max() <= 1e-6  # measured 3e-13
    # A small disturbance follows the linearisation about the turn, to second order.
    dx = 1e-6 * np.array([1.0, -0.5, 0.3, 0.2])
    sol = solve_ivp(
        rhs, (0.0, 2.0), turn.x + dx, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True
    )
    for t in (0.5, 1.0, 2.0):
        lin = expm(lm.A * t) @ dx
        assert np.abs(sol.sol(t) - turn.x - lin).max() <= 1e-4 * np.abs(dx).max()


def test_tyre_turn_is_an_equilibrium_and_grows_like_its_eigenvalues(sharp):
    rd, V = sharp, V_SHARP
    turn = steady_turn(rd, V, roll=0.3)
    xdot, _ = rd.state_derivative(turn.x, V, turn.inputs)
    nl, nr = len(rd.lin_q), len(rd.lin_u)
    assert np.abs(xdot[: nl + nr]).max() <= 1e-9  # accelerations, measured 5e-15
    assert np.abs(xdot[nl + nr :]).max() <= 1e-9 * V / 0.2438 * 1e3  # force lag [N/s], 3e-11
    lm = linearise_turn(rd, turn)
    lam = np.linalg.eigvals(lm.A)
    # Unstable at 40 m/s (straight too): a slow capsize and, in the turn, the wobble.
    assert lam.real.max() > 0
    dx = np.zeros(lm.A.shape[0])
    dx[0] = 1e-6

    def rhs(_t, x):
        return rd.state_derivative(x, V, turn.inputs)[0]

    sol = solve_ivp(
        rhs, (0.0, 1.0), turn.x + dx, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True
    )
    for t in (0.25, 0.5, 1.0):
        lin = expm(lm.A * t) @ dx
        assert np.abs(sol.sol(t) - turn.x - lin).max() <= 1e-4 * np.abs(lin).max()


def test_reconstruction_matches_the_model(benchmark_reduced, sharp):
    """The configuration and yaw rate of a turn are those of the model's own reduction."""
    for rd, V in ((benchmark_reduced, V_BENCH), (sharp, V_SHARP)):
        turn = steady_turn(rd, V, roll=0.25)
        u = _rates(rd, turn)
        F = [turn.x[len(rd.lin_q) + len(rd.lin_u) :]] if rd.tyres else []
        ud, v, *_ = rd.udot(turn.q, u, np.zeros(rd.vehicle.nv), *F)
        _, ud_free = rd.state_derivative(turn.x, V, np.zeros_like(turn.inputs))
        # Same free accelerations without the steer torque <=> same q and u.
        np.testing.assert_allclose(np.asarray(ud).ravel(), ud_free, rtol=1e-12, atol=1e-12)
        v = np.asarray(v).ravel()
        assert v[rd.vehicle.index("yaw")] == pytest.approx(turn.yaw_rate, rel=1e-14)
        A, _ = rd.f_constraint(turn.q, v)
        np.testing.assert_allclose(np.asarray(A) @ v, 0.0, atol=1e-12)
        np.testing.assert_allclose(np.asarray(rd.f_holonomic(turn.q)).ravel(), 0.0, atol=1e-12)


def test_power_balance(benchmark_reduced, sharp, seed_tyre):
    """Energy is constant in a steady turn: the drive supplies what the tyres dissipate."""
    bench = steady_turn(benchmark_reduced, V_BENCH, roll=0.3)
    assert abs(bench.drive_torque) <= 1e-9  # rolling without slip dissipates nothing
    for rd, V in ((sharp, V_SHARP), (seed_tyre, 60.0)):
        turn = steady_turn(rd, V, roll=0.4)
        F = turn.x[len(rd.lin_q) + len(rd.lin_u) :]
        v = np.asarray(rd.udot(turn.q, _rates(rd, turn), np.zeros(rd.vehicle.nv), F)[1]).ravel()
        kin, maps = (np.asarray(a) for a in rd.f_tyre(turn.q, v))
        tyre_power = 0.0
        for k, tyre in enumerate(rd.tyres.values()):
            moment = float(tyre.moment(F[k], kin[3 * k + 2].item()))
            tyre_power += F[k] * kin[3 * k].item() + moment * (maps[2 * k + 1] @ v).item()
        drive_power = turn.drive_torque * V * rd.vehicle.forward_speed_scale
        assert tyre_power < 0  # side slip dissipates
        assert abs(drive_power + tyre_power) <= 1e-8 * abs(tyre_power)  # measured 1e-10


# ---------------------------------------------------------------------------- small angles
def test_small_roll_agrees_with_the_canonical_form(benchmark_reduced):
    """(g K0 + V^2 K2) [phi, delta] = [0, T_delta] at first order (model signs: steer left).

    In the benchmark's own convention (steer right, ``T = diag(1, -1)``) delta and T_delta
    change sign together, so the relation reads the same.
    """
    rd, V = benchmark_reduced, V_BENCH
    cm = rd.canonical()
    K = cm.gravity * cm.K0 + V**2 * cm.K2
    errors = []
    for phi in (2e-3, 4e-3):
        turn = steady_turn(rd, V, roll=phi)
        delta = -K[0, 0] / K[0, 1] * phi
        torque = K[1, 0] * phi + K[1, 1] * delta
        assert turn.steer < 0  # a right turn (positive roll) steers right: negative here
        errors.append((turn.steer / delta - 1, turn.steer_torque / torque - 1))
    errors = np.array(errors)
    # Second order in roll: relative errors 0.146 phi^2 (steer), -5.75 phi^2 (torque).
    assert np.abs(errors[0]).max() <= 1e-4
    np.testing.assert_allclose(errors[1] / errors[0], 4.0, rtol=2e-3)


def test_kinematic_radius(benchmark_reduced):
    """Knife-edge wheels rolling without slip: 1/R = delta cos(lam) / w (1 + O(angle^2))."""
    rd = benchmark_reduced
    w, lam = rd.vehicle.parameters.values["w"], rd.vehicle.parameters.values["lam"]
    for V in (2.0, V_BENCH, 8.0):
        errs = []
        for phi in (5e-3, 1e-2):
            turn = steady_turn(rd, V, roll=phi)
            err = turn.radius * turn.steer * np.cos(lam) / w - 1.0
            # Stated tolerance: |err| <= (phi^2 + delta^2); measured 0.34 to 0.47 times that.
            assert abs(err) <= phi**2 + turn.steer**2, (V, phi)
            errs.append(err)
        assert errs[1] / errs[0] == pytest.approx(4.0, rel=2e-3)  # second order


# ---------------------------------------------------------------------------- radius imposed
@pytest.mark.parametrize("model", ["benchmark", "sharp"])
def test_radius_imposed_finds_the_same_turn(model, benchmark_reduced, sharp):
    rd, V, roll = (benchmark_reduced, V_BENCH, 0.3) if model == "benchmark" else (sharp, 40.0, 0.5)
    by_roll = steady_turn(rd, V, roll=roll)
    by_radius = steady_turn(rd, V, radius=by_roll.radius)
    assert by_radius.radius == pytest.approx(by_roll.radius, rel=1e-12)
    np.testing.assert_allclose(by_radius.x, by_roll.x, rtol=1e-9, atol=1e-11)
    assert by_radius.steer_torque == pytest.approx(by_roll.steer_torque, rel=1e-9)
    left = steady_turn(rd, V, radius=-by_roll.radius)
    assert left.roll == pytest.approx(-roll, rel=1e-10)
    straight = steady_turn(rd, V, radius=np.inf)
    assert straight.roll == 0.0 and straight.radius == np.inf


# ---------------------------------------------------------------------------- Jacobian
@pytest.mark.parametrize("imposed", ["roll", "radius"])
def test_newton_jacobian_against_finite_differences(imposed, benchmark_reduced, seed_tyre, rng):
    for rd, V, roll in ((benchmark_reduced, V_BENCH, 0.2), (seed_tyre, 60.0, 0.4)):
        eq = TurnEquations(rd, imposed)
        turn = steady_turn(rd, V, roll=roll)
        p = roll if imposed == "roll" else 1.0 / turn.radius
        names = list(turn.states)
        z = np.array(
            [
                turn.steer_torque if u == "steer_torque" else turn.x[names.index(u)]
                for u in eq.unknowns
            ]
        )
        z *= 1.0 + 0.01 * rng.standard_normal(z.size)  # off the solution
        D = 1.0 + np.abs(z)  # unknowns of very different sizes (angles, forces in N)
        J = eq.jacobian(z, p, V) * D
        J_fd = central_difference(
            lambda s, eq=eq, p=p, V=V, D=D: eq.residual(s * D, p, V), z / D, h=1e-5
        )
        scale = np.abs(J).max(axis=1, keepdims=True)  # rows in their own units
        assert (np.abs(J - J_fd) / scale).max() <= 1e-6  # measured <= 4e-10


# ---------------------------------------------------------------------------- sweep
def test_turn_sweep(benchmark_reduced):
    rd, V = benchmark_reduced, V_BENCH
    rolls = np.linspace(-0.2, 0.2, 9)
    sweep = turn_eigenvalues(rd, V, rolls)
    assert sweep.eigenvalues.shape == (9, 4) and sweep.states == rd.states
    # Labels are those of the straight-running sweep at this speed.
    assert sorted(sweep.labels) == ["capsize", "castor", "weave", "weave"]
    straight = eigen_sweep(rd, np.array([0.0, V]))
    k0 = 4  # roll 0
    for j, label in enumerate(sweep.labels):
        ref = straight.eigenvalues[-1][[i for i, lab in enumerate(straight.labels) if lab == label]]
        assert np.abs(ref - sweep.eigenvalues[k0, j]).min() <= 1e-10
    for k, turn in enumerate(sweep.turns):
        assert turn.roll == rolls[k]
        np.testing.assert_allclose(
            np.sort_complex(sweep.eigenvalues[k]),
            np.sort_complex(np.linalg.eigvals(linearise_turn(rd, turn).A)),
            atol=1e-10,
        )
    # Mirror symmetry: the same eigenvalues at -phi, tracked into the same columns.
    np.testing.assert_allclose(sweep.eigenvalues, sweep.eigenvalues[::-1], atol=1e-9)
    np.testing.assert_allclose(sweep.steer, -sweep.steer[::-1], atol=1e-12)
    weave = sweep.mode("weave")
    assert (weave.imag != 0).all()
    assert sweep.frequencies_hz.shape == sweep.damping_ratios.shape == (9, 4)
    with pytest.raises(KeyError, match="wobble"):
        sweep.mode("wobble")


# ---------------------------------------------------------------------------- bad input
def test_bad_inputs_are_one_line_errors(benchmark_reduced):
    rd = benchmark_reduced
    cases = [
        ({"speed": 5.0}, "exactly one of roll"),
        ({"speed": 5.0, "roll": 0.1, "radius": 10.0}, "exactly one of roll"),
        ({"speed": 0.0, "roll": 0.1}, "speed > 0"),
        ({"speed": 5.0, "roll": 1.6}, "not in"),
        ({"speed": 5.0, "radius": 0.0}, "non-zero"),
        # The benchmark's steady turns at 5 m/s fold near 0.79 rad of roll.
        ({"speed": 5.0, "roll": 1.0}, "steady turn not found at roll"),
    ]
    for kwargs, match in cases:
        with pytest.raises(ValueError, match=match) as info:
            steady_turn(rd, **kwargs)
        assert "\n" not in str(info.value)
    with pytest.raises(ValueError, match="at least two"):
        turn_eigenvalues(rd, 5.0, [0.1])


# ---------------------------------------------------------------------------- analysis script
def test_turning_damping_script(tmp_path, capsys):
    import importlib.util

    from conftest import REPO

    spec = importlib.util.spec_from_file_location(
        "turning_damping", REPO / "analysis" / "turning_damping.py"
    )
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    out = tmp_path / "turn.png"
    argv = ["--model", "benchmark", "--speed", "5", "--rolls", "0:10:3", "--degrees"]
    assert script.main([*argv, "--out", str(out)]) == 0
    assert out.stat().st_size > 0
    text = capsys.readouterr().out
    assert "weave" in text and "10.0" in text
    assert script.main(["--speed", "5", "--rolls", "0:1"]) == 2
    assert "--rolls 0:1" in capsys.readouterr().err
