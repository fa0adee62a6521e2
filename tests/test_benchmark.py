"""The Meijaard et al. (2007) benchmark reproduced from the nonlinear Pinocchio model.

Reference values: tests/data/meijaard2007_benchmark.json (published, 14 decimals).
The model's steer angle is positive to the left (REP-103, z up); the benchmark's is positive
to the right (z down). Roll is positive to the right in both. Matrices are compared after
that one change of sign, T = diag(1, -1).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.stability.eigen_sweep import eigen_sweep

T = np.diag([1.0, -1.0])


@pytest.fixture(scope="module")
def ref(reference_data):
    return json.loads((reference_data / "meijaard2007_benchmark.json").read_text())


def test_states_are_exactly_roll_and_steer(benchmark_reduced):
    assert benchmark_reduced.states == ("roll", "steer", "roll_rate", "steer_rate")
    lm = benchmark_reduced.linearise(5.0)
    assert lm.A.shape == (4, 4)
    assert lm.inputs == ("roll_torque", "steer_torque")


def test_straight_running_is_an_equilibrium(benchmark_reduced):
    for V in (0.0, 3.0, 10.0):
        np.testing.assert_allclose(benchmark_reduced.equilibrium_residual(V), 0.0, atol=1e-12)


def test_canonical_matrices_match_published(benchmark_reduced, ref):
    cm = benchmark_reduced.canonical()
    for name in ("M", "C1", "K0", "K2"):
        np.testing.assert_allclose(
            T @ getattr(cm, name) @ T, ref[name], rtol=0, atol=1e-10, err_msg=name
        )
    # Rigid rolling contact: no speed-independent damping, no stiffness linear in speed.
    np.testing.assert_allclose(cm.C0, 0.0, atol=1e-12)
    np.testing.assert_allclose(cm.K1, 0.0, atol=1e-12)


def test_eigenvalue_table_to_1e9(benchmark_reduced, ref):
    rows = ref["eigenvalues"]
    speeds = np.array([r["v"] for r in rows], dtype=float)
    sweep = eigen_sweep(benchmark_reduced, speeds)
    weave = [j for j, lab in enumerate(sweep.labels) if lab == "weave"]
    assert sorted(sweep.labels) == ["capsize", "castor", "weave", "weave"]
    for k, row in enumerate(rows):
        lam = sweep.eigenvalues[k]
        assert abs(lam[sweep.labels.index("capsize")] - row["capsize"]) <= 1e-9
        assert abs(lam[sweep.labels.index("castor")] - row["castor"]) <= 1e-9
        got = sorted(lam[weave], key=lambda z: (z.real, z.imag))
        want = [complex(*w) for w in row["weave"]]
        if len(want) == 1:  # a complex pair, published as its upper member
            want = [want[0].conjugate(), want[0]]
        want = sorted(want, key=lambda z: (z.real, z.imag))
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9, err_msg=f"v = {row['v']}")
    # The same, straight from the exact per-speed linearisation (no canonical fit).
    for row in rows:
        lam = np.linalg.eigvals(benchmark_reduced.linearise(row["v"]).A)
        assert abs(lam - row["castor"]).min() <= 1e-9


def test_critical_speeds_to_1e8(benchmark_reduced, ref):
    sweep = eigen_sweep(benchmark_reduced, np.linspace(0.0, 10.0, 101))
    crit = ref["critical_speeds"]
    assert abs(sweep.critical_speeds["weave"] - crit["v_w"]) <= 1e-8
    assert abs(sweep.critical_speeds["capsize"] - crit["v_c"]) <= 1e-8
    ((lo, hi),) = sweep.stable_speed_ranges
    assert abs(lo - crit["v_w"]) <= 1e-8 and abs(hi - crit["v_c"]) <= 1e-8


def test_modes_tracked_not_sorted(benchmark_reduced):
    """Weave stays one conjugate pair; capsize and castor stay real, over a fine sweep."""
    speeds = np.linspace(0.0, 10.0, 401)
    sweep = eigen_sweep(benchmark_reduced, speeds)
    w = [j for j, lab in enumerate(sweep.labels) if lab == "weave"]
    above = speeds > 0.7
    np.testing.assert_allclose(
        sweep.eigenvalues[above, w[0]], sweep.eigenvalues[above, w[1]].conj(), atol=1e-10
    )
    for lab in ("capsize", "castor"):
        assert np.all(sweep.mode(lab).imag == 0.0)
    # The castor root decreases monotonically: tracking never swapped it with another mode.
    assert np.all(np.diff(sweep.mode("castor").real) < 0)


def _random_bicycle(rng):
    """A benchmark-like bicycle with every parameter perturbed, physically valid."""
    from motorider_pin.params import load_parameter_set

    base = dict(load_parameter_set("benchmark").values)
    for _ in range(100):
        p = {k: v * rng.uniform(0.7, 1.3) for k, v in base.items()}
        p["g"] = 9.81
        try:
            return load_parameter_set("benchmark").with_overrides(p)
        except ValueError:
            continue
    raise RuntimeError("no valid random bicycle")


@pytest.mark.parametrize("seed", range(4))
def test_other_bicycles_against_bicycleparameters(seed):
    """Independent oracle: BicycleParameters' closed-form Meijaard (2007) model."""
    rng = np.random.default_rng(1000 + seed)
    pset = _random_bicycle(rng)
    rd = ReducedDynamics(build_vehicle(pset))
    cm = rd.canonical()
    oracle = Meijaard2007Model(Meijaard2007ParameterSet({**pset.values, "v": 0.0}, True))
    M, C1, K0, K2 = oracle.form_reduced_canonical_matrices()
    for name, want in zip(("M", "C1", "K0", "K2"), (M, C1, K0, K2), strict=True):
        np.testing.assert_allclose(
            T @ getattr(cm, name) @ T, want, rtol=1e-12, atol=1e-10, err_msg=name
        )
    speeds = np.linspace(0.0, 10.0, 21)
    want, _ = oracle.calc_eigen(v=speeds)
    sweep = eigen_sweep(rd, speeds)
    for k in range(len(speeds)):
        got = np.sort_complex(sweep.eigenvalues[k])
        np.testing.assert_allclose(got, np.sort_complex(want[k]), rtol=0, atol=1e-9)
