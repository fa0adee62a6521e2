"""Mode names against the literature, stability crossings, grid independence (issue 11).

Sharp (1971), linear tyres: one wobble (about 9 Hz, unstable above about 58 m/s) and one
weave (0.3-3.5 Hz); the benchmark's weave/capsize/castor are in test_benchmark.py.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from motorider_pin import build_vehicle
from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.stability.modes import LATERAL_GROUPS, STEER_DOMINATED

FIDELITIES = ("rigid", "upper_body", "biomechanical")


def _distinct(labels) -> list[str]:
    return list(dict.fromkeys(labels))


@pytest.fixture(scope="module")
def seed_linear():
    """The seed motorcycle on linear tyres, each rider fidelity, 5-80 m/s."""
    out = {}
    for rider in FIDELITIES:
        rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre="linear"))
        out[rider] = eigen_sweep(rd, np.linspace(5.0, 80.0, 76))
    return out


def test_sharp1971_one_wobble_one_weave(tmp_path):
    out = tmp_path / "sharp.json"
    args = ["eigen", "sharp1971", "--tyre", "linear", "--speeds", "5:60:56", "--json", str(out)]
    assert main(args) == 0
    res = json.loads(out.read_text())
    labels = res["modes"][0]
    assert all(row == labels for row in res["modes"])  # one name per branch, every speed
    f = np.array(res["frequencies_hz"])
    for name, lo, hi in (("wobble", 8.5, 9.7), ("weave", 0.3, 3.5)):
        cols = [j for j, lab in enumerate(labels) if lab == name]
        assert len(cols) == 2  # exactly one mode (a complex pair) with that name
        assert np.all((f[:, cols] > lo) & (f[:, cols] < hi)), name  # at every speed 5-60 m/s
    assert not any(lab.startswith(("wobble ", "weave ")) for lab in labels)
    onset = [c for c in res["stability_crossings"] if c["mode"] == "wobble"]
    assert [c["to"] for c in onset] == ["unstable"]
    assert onset[0]["speed"] == pytest.approx(58.4, abs=0.1)  # measured 58.445
    assert res["critical_speeds"]["wobble"] == onset[0]["speed"]
    # Energy shares: per speed and mode, by group, summing to one.
    shares = res["mode_shares"]
    assert len(shares) == 56 and len(shares[0]) == len(labels)
    assert set(shares[0][0]) == {"roll", "steer", "yaw/lateral", "tyres"}
    assert all(abs(sum(m.values()) - 1.0) < 1e-3 for row in shares for m in row)


@pytest.mark.parametrize("rider", FIDELITIES)
def test_seed_weave_is_roll_steer_yaw(seed_linear, rider):
    """The branch named weave is the vehicle's lateral oscillation: roll, steer and
    yaw/lateral hold most of its energy and are its two largest groups."""
    sweep = seed_linear[rider]
    j = sweep.column("weave")
    mean = dict(zip(sweep.groups, sweep.shares[:, :, j].mean(axis=0), strict=True))
    vehicle = mean["roll"] + mean["steer"] + mean["yaw/lateral"]
    assert vehicle > 0.75  # measured 0.985 (rigid), 0.875, 0.845 (biomechanical)
    top = sorted(mean, key=mean.get, reverse=True)[:2]
    assert set(top) <= {"roll", "steer", "yaw/lateral"}
    # An oscillation from 15 m/s (below, with the rigid and upper-body riders, the branch is
    # two real roots, like the benchmark's weave below 0.68 m/s).
    assert (np.abs(sweep.eigenvalues[sweep.speeds >= 15.0, j].imag) > 0).all()


def test_seed_weave_onsets(seed_linear):
    """Every stability crossing is listed: the weave becomes unstable at 29.66 m/s with the
    rigid rider, at 65.75 m/s with the upper body (stable again at 79.24 m/s)."""

    def crossings(rider):
        return [
            (c["speed"], c["to"])
            for c in seed_linear[rider].stability_crossings
            if c["mode"] == "weave"
        ]

    ((v, to),) = crossings("rigid")
    assert to == "unstable" and v == pytest.approx(29.66, abs=0.02)
    (v1, to1), (v2, to2) = crossings("upper_body")
    assert (to1, to2) == ("unstable", "stable")
    assert v1 == pytest.approx(65.75, abs=0.02) and v2 == pytest.approx(79.24, abs=0.02)
    # Benchmark definition of the weave speed (becomes stable), as before.
    assert seed_linear["upper_body"].critical_speeds["weave"] == v2
    assert "weave" not in seed_linear["rigid"].critical_speeds
    # The biomechanical rider does not stabilise the weave.
    ((v, to),) = crossings("biomechanical")
    assert to == "unstable" and 20.0 < v < 35.0  # measured 26.52
    assert seed_linear["biomechanical"].mode("weave").real.max() > 2.0  # +2.9 1/s


def test_no_hop_and_rigid_rolling_wobble_is_a_steer_oscillation():
    for rider in FIDELITIES:
        rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider))
        sweep = eigen_sweep(rd, np.linspace(0.0, 80.0, 81))
        # (The biomechanical rider's steer root is shared with the head: rider head/castor.)
        want = {"capsize", "weave", "bounce", "pitch"} | (
            {"castor"} if rider != "biomechanical" else set()
        )
        assert want <= set(sweep.labels)
        assert not any("hop" in lab for lab in sweep.labels)
        coords = list(rd.coordinates)
        ir, ist = coords.index("roll"), coords.index("steer")
        for j, lab in enumerate(sweep.labels):
            if "wobble" in lab:
                lam, x = sweep.eigenvalues[:, j], sweep.eigenvectors[:, :, j]
                assert (np.abs(lam.imag) > 0).mean() >= 0.5
                ratio = np.abs(x[:, ir]) / np.abs(x[:, ist])
                assert np.exp(np.log(ratio).mean()) < STEER_DOMINATED
        # The steer root falling to about -270 1/s is castor, not wobble.
        if rider != "biomechanical":
            castor = sweep.mode("castor")
            assert castor.real.min() < -200.0 and np.abs(castor.imag).max() < 20.0


def test_names_do_not_depend_on_the_grid():
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body"))
    coarse = eigen_sweep(rd, np.linspace(10.0, 60.0, 6))
    fine = eigen_sweep(rd, np.linspace(0.0, 80.0, 161))
    assert coarse.labels == fine.labels
    shared = [int(np.argmin(np.abs(fine.speeds - v))) for v in coarse.speeds]
    np.testing.assert_allclose(fine.eigenvalues[shared], coarse.eigenvalues, atol=1e-9)
    # Tyres: 2-80 m/s against 10-60 m/s, crossings inside the shared range agree.
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid", tyre="linear"))
    a = eigen_sweep(rd, np.linspace(2.0, 80.0, 40))
    b = eigen_sweep(rd, np.linspace(10.0, 60.0, 6))
    assert a.labels == b.labels
    shared = [int(np.argmin(np.abs(a.speeds - v))) for v in b.speeds if v in a.speeds]
    assert shared
    np.testing.assert_allclose(
        a.eigenvalues[shared],
        b.eigenvalues[[list(b.speeds).index(a.speeds[k]) for k in shared]],
        atol=1e-9,
    )
    inside = [c for c in a.stability_crossings if 10.0 <= c["speed"] <= 60.0]
    assert inside == list(b.stability_crossings)


def test_crossings_stay_in_the_requested_range(benchmark_reduced):
    rd = benchmark_reduced
    low = eigen_sweep(rd, np.linspace(0.0, 4.0, 41))  # below the weave speed 4.29 m/s
    assert low.critical_speeds == {} and low.stability_crossings == ()
    mid = eigen_sweep(rd, np.linspace(5.0, 10.0, 11))
    assert list(mid.critical_speeds) == ["capsize"]
    assert [c["mode"] for c in mid.stability_crossings] == ["capsize"]
    # Undamped suspension: bounce and pitch are neutral at every speed, their real parts
    # flipping sign at rounding level (|Re| ~ 4e-15 1/s): no crossing, no critical speed.
    # (The case, a trail of 2 m, is now refused as bad input.)
    undamped = {"suspension.front_damping": 0.0, "suspension.rear_damping": 0.0}
    rd2 = ReducedDynamics(build_vehicle("seed-motorcycle", undamped, rider="rigid"))
    sw = eigen_sweep(rd2, np.linspace(0.0, 10.0, 101))
    in_plane = [j for j, name in enumerate(sw.labels) if name in ("bounce", "pitch")]
    assert len(in_plane) == 4
    assert np.abs(sw.eigenvalues[:, in_plane].real).max() < 1e-12
    assert sw.stability_crossings == () and sw.critical_speeds == {}


def test_negative_speeds_refused(benchmark_reduced, capsys):
    with pytest.raises(ValueError, match="running backwards"):
        eigen_sweep(benchmark_reduced, np.linspace(-5.0, 5.0, 11))
    assert main(["eigen", "benchmark", "--speeds=-10:10:41"]) == 2
    err = capsys.readouterr().err
    assert "negative speeds" in err and err.count("\n") == 1


def test_lateral_group_names_are_the_shares_groups(seed_linear):
    assert set(LATERAL_GROUPS) <= set(seed_linear["rigid"].groups)
    bio = seed_linear["biomechanical"]
    assert {"rider lean", "rider legs", "rider head"} <= set(bio.groups)
    np.testing.assert_allclose(bio.shares.sum(axis=1), 1.0, atol=1e-12)


def test_exceptional_points_tracked_by_order_not_rounding():
    """Where a complex pair becomes two real roots (or two real roots a pair), a real root
    is exactly as close to a member as to its conjugate: the tie goes by order (the member
    with negative imaginary part to the smaller real root), whatever the rounding."""
    from motorider_pin.stability.modes import track_modes

    speeds = np.linspace(0.0, 3.0, 31) + 0.013

    def A(x: float) -> np.ndarray:
        a = np.zeros((4, 4))
        a[:2, :2] = [[-1.0, 1.0], [x - 1.0, -1.0]]  # -1 +- sqrt(x - 1): splits at x = 1
        a[2:, 2:] = [[-3.0, 1.0], [2.0 - x, -3.0]]  # -3 +- sqrt(2 - x): joins at x = 2
        return a

    mats = np.array([A(x) for x in speeds])
    rng = np.random.default_rng(3)
    for noise in (0.0, 1e-13, 1e-12):
        lam, _ = track_modes(*np.linalg.eig(mats * (1 + noise * rng.uniform(-1, 1, mats.shape))))
        k = int(np.searchsorted(speeds, 1.0))  # the first speed past the split
        split = [j for j in range(4) if abs(lam[k, j].real + 1.0) < 0.5]
        lower = min(split, key=lambda j: lam[k, j].real)
        assert lam[k - 1, lower].imag < 0  # the member with Im < 0 took the smaller root
        k = int(np.searchsorted(speeds, 2.0))  # the first speed past the join
        minus = [j for j in range(4) if lam[k, j].imag < -1e-9]
        assert len(minus) == 1  # ... and the smaller root took the member with Im < 0
        assert lam[k - 1, minus[0]].real == pytest.approx(-3.0 - np.sqrt(2.0 - speeds[k - 1]))


def test_names_survive_rounding_of_a_parameter():
    """The biomechanical rider on linear tyres (48 states, many real rider roots meeting and
    parting): a relative change of 1e-12 or 1e-13 in one parameter changes no name, and every
    name stays on the same eigenvalues."""
    from motorider_pin.params import load_parameter_set

    base = load_parameter_set("seed-motorcycle").with_options(
        rider="biomechanical", tyre="linear", hand_closure="spherical"
    )
    over = {
        "trail": 0.0861000584749076,
        "rider.mass": 77.1191118460474,
        "suspension.front_stiffness": 20061.302244168568,
    }
    speeds = np.linspace(1.0, 10.0, 11)

    def sweep(trail_scale: float):
        pset = base.with_overrides({**over, "trail": over["trail"] * trail_scale})
        return eigen_sweep(ReducedDynamics(build_vehicle(pset)), speeds)

    ref = sweep(1.0)
    for eps in (1e-12, 1e-13):
        other = sweep(1.0 + eps)
        assert sorted(other.labels) == sorted(ref.labels), eps
        for name in set(ref.labels):
            a, b = _named(ref, name), _named(other, name)
            tol = 1e-6 * max(1.0, np.abs(a).max())
            np.testing.assert_allclose(a, b, rtol=0, atol=tol, err_msg=name)


def _named(sweep, name: str) -> np.ndarray:
    """The eigenvalues of the columns named ``name``, sorted per speed."""
    cols = [j for j, label in enumerate(sweep.labels) if label == name]
    return np.sort_complex(sweep.eigenvalues[:, cols])
