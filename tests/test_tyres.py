"""Tyres: linear and magic-formula lateral forces with relaxation; Sharp (1971); proofs."""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
import yaml
from conftest import DATA, FD_ATOL, FD_RTOL, central_difference

from motorider_pin.cli.main import main
from motorider_pin.description.urdf import description_mapping
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set, vehicle_parameters
from motorider_pin.params.parse import parse_parameter_text
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.tyres.laws import TyreModel

TYRES = {
    "rear_cornering_stiffness": 15000.0,
    "rear_camber_stiffness": 1000.0,
    "rear_relaxation_length": 0.2,
    "rear_pneumatic_trail": 0.0,
    "rear_twist_stiffness": 0.0,
    "front_cornering_stiffness": 10000.0,
    "front_camber_stiffness": 700.0,
    "front_relaxation_length": 0.2,
    "front_pneumatic_trail": 0.0,
    "front_twist_stiffness": 0.0,
    "mf_shape": 1.4,
    "mf_curvature": 0.0,
    "mf_camber_shape": 0.6,
    "mf_camber_curvature": 0.0,
    "mf_friction": 1.1,
}


def benchmark_with_tyres(scale: float, kind: str = "linear"):
    """The benchmark bicycle on tyres whose cornering stiffness is scaled by ``scale`` and
    relaxation length divided by it (camber stiffness kept)."""
    tree = description_mapping(vehicle_parameters(load_parameter_set("benchmark")))
    tree.pop("name")
    tyres = dict(TYRES)
    for end in ("rear", "front"):
        tyres[f"{end}_cornering_stiffness"] *= scale
        tyres[f"{end}_relaxation_length"] /= scale
    tree["tyres"] = tyres
    text = yaml.safe_dump({"convention": "vehicle", "options": {"tyre": kind}, "parameters": tree})
    return build_vehicle(parse_parameter_text(text, "bench-tyres.yaml", "bench-tyres"))


def test_states_name_the_tyre_lags():
    rd = ReducedDynamics(benchmark_with_tyres(1.0))
    assert rd.states == (
        "roll",
        "steer",
        "roll_rate",
        "steer_rate",
        "lateral_velocity",
        "yaw_rate",
        "rear_lateral_force",
        "front_lateral_force",
    )


def test_stiff_tyres_converge_to_rolling_contact(reference_data):
    """C_alpha -> inf, sigma -> 0: the benchmark's eigenvalues, first order in 1/scale."""
    ref = json.loads((reference_data / "meijaard2007_benchmark.json").read_text())
    row = next(r for r in ref["eigenvalues"] if r["v"] == 5)
    want = [
        complex(*row["weave"][0]),
        complex(*row["weave"][0]).conjugate(),
        row["capsize"],
        row["castor"],
    ]
    errs = []
    for s in (10.0, 100.0, 1000.0):
        lam = np.linalg.eigvals(ReducedDynamics(benchmark_with_tyres(s)).linearise(5.0).A)
        errs.append(max(np.abs(lam - w).min() for w in want))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errs[-1] < 1e-3


def test_magic_formula_linearises_to_the_linear_tyre():
    lin = ReducedDynamics(build_vehicle("sharp1971", tyre="linear")).linearise(20.0).A
    mf = ReducedDynamics(build_vehicle("sharp1971", tyre="magic_formula")).linearise(20.0).A
    np.testing.assert_allclose(mf, lin, rtol=0, atol=1e-10 * np.abs(lin).max())


@pytest.mark.parametrize("point", [(0.0, 0.0), (0.04, 0.1), (-0.12, 0.5), (0.3, -0.2)])
def test_magic_formula_slope_equals_finite_differences(point):
    tyre = TyreModel(
        "magic_formula",
        15831.0,
        1325.6,
        0.24,
        0.0,
        0.0,
        shape=1.4,
        curvature=-0.5,
        camber_shape=0.6,
        camber_curvature=0.3,
        friction=1.1,
    )
    a, g = ca.SX.sym("a"), ca.SX.sym("g")
    F = tyre.steady_force(a, g, 1400.0)
    J = ca.Function("J", [a, g], [ca.jacobian(F, ca.vertcat(a, g))])
    exact = np.asarray(J(*point)).ravel()
    fd = central_difference(
        lambda x: float(tyre.steady_force(x[0], x[1], 1400.0)), np.array(point)
    )[0]
    np.testing.assert_allclose(fd, exact, rtol=FD_RTOL, atol=FD_ATOL * 1e4)
    if point == (0.0, 0.0):  # the two laws share their slopes at the origin
        np.testing.assert_allclose(exact, [15831.0, 1325.6], rtol=1e-14)
    # The force saturates at D = mu F_z.
    assert abs(float(tyre.steady_force(1.5, 0.0, 1400.0))) <= 1.1 * 1400.0 + 1e-9


def test_mirror_symmetry_with_tyres_and_suspension():
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid", tyre="linear"))
    in_plane = {
        "rear_suspension",
        "front_suspension",
        "rear_suspension_rate",
        "front_suspension_rate",
    }
    P = np.diag([1.0 if s in in_plane else -1.0 for s in rd.states])
    for V in (10.0, 50.0):
        A = rd.linearise(V).A
        np.testing.assert_allclose(P @ A @ P, A, atol=1e-10 * np.abs(A).max())


def test_ad_linearisation_with_tyres_equals_finite_differences():
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider="upper_body", tyre="magic_formula"))
    x0 = rd.equilibrium(30.0)
    A = rd.linearise(30.0).A
    fd = central_difference(lambda x: rd.state_derivative(x, 30.0)[0], x0)
    np.testing.assert_allclose(A, fd, rtol=FD_RTOL, atol=FD_ATOL * np.abs(A).max())


def test_state_matrix_is_an_exact_speed_polynomial():
    rd = ReducedDynamics(build_vehicle("sharp1971"))
    A0, A1, A2 = rd.speed_polynomial()
    for V in (4.0, 33.0):
        A = rd.linearise(V).A
        np.testing.assert_allclose(A0 + V * A1 + V**2 * A2, A, rtol=0, atol=1e-9 * np.abs(A).max())


def test_sharp1971_conversion_from_the_published_values():
    """The shipped set is Sharp's table converted as its comments say; frames + wheels are
    Sharp's frames (mass, mass centre, inertia about it, world axes)."""
    P = json.loads((DATA / "sharp1971.json").read_text())["parameters"]
    pset = load_parameter_set("sharp1971")
    v = pset.values
    eps, an, a, b = P["epsilon"], P["an"], P["a"], P["b"]
    assert v["steer_axis_tilt"] == eps
    assert v["trail"] == pytest.approx(an / np.cos(eps), rel=1e-15)
    assert v["wheelbase"] == pytest.approx(b + (a - an) / np.cos(eps), rel=1e-15)
    assert v["steering.damper"] == P["Cdelta"]
    assert v["tyres.front_cornering_stiffness"] == P["Cf1"]
    assert v["tyres.rear_camber_stiffness"] == P["Cr2"]
    assert v["tyres.rear_relaxation_length"] == P["sigma"]
    veh = build_vehicle(pset)
    m, d = veh.model, veh.model.createData()
    pin.forwardKinematics(m, d, veh.q0)

    def composite(joints):
        total = pin.Inertia.Zero()
        for name in joints:
            jid = m.getJointId(name)
            total += d.oMi[jid].act(m.inertias[jid])
        return total

    c, s = np.cos(eps), np.sin(eps)
    k = (a + P["e"]) * c + P["f"] * s
    j = (a + P["e"]) * s - P["f"] * c
    rear = composite(["pitch", "rear_wheel"])
    front = composite(["steer", "front_wheel"])
    assert rear.mass == pytest.approx(P["mr"], rel=1e-14)
    assert front.mass == pytest.approx(P["mf"], rel=1e-14)
    np.testing.assert_allclose(rear.lever, [b, 0, P["h"]], atol=1e-14)
    np.testing.assert_allclose(front.lever, [b + k, 0, j], atol=1e-14)
    Ir, If = rear.inertia, front.inertia
    assert Ir[0, 0] == pytest.approx(P["Irx"], rel=1e-13)
    assert Ir[2, 2] == pytest.approx(P["Irz"], rel=1e-13)
    assert Ir[0, 2] == pytest.approx(-P["Crxz"], rel=1e-12)  # SAE z down -> z up
    # Front frame principal inertias about the steer axis and perpendicular to it.
    axis = np.array([-s, 0.0, c])
    perp = np.array([c, 0.0, s])
    assert axis @ If @ axis == pytest.approx(P["Ifz"], rel=1e-12)
    assert perp @ If @ perp == pytest.approx(P["Ifx"], rel=1e-12)
    assert axis @ If @ perp == pytest.approx(0.0, abs=1e-13)
    # Static front load from the geometry vs Sharp's tabulated Zf (1005.3 N): 0.7 %, the
    # misfit of the published geometry itself.
    loads = ReducedDynamics(veh).normal_loads
    assert loads.sum() == pytest.approx((P["mr"] + P["mf"]) * P["g"], rel=1e-12)
    assert loads[1] == pytest.approx(-P["Zf"], rel=0.01)


def test_sharp1971_wobble_and_weave(tmp_path, capsys):
    out = tmp_path / "sharp.json"
    assert (
        main(["eigen", "sharp1971", "--tyre", "linear", "--speeds", "5:60:56", "--json", str(out)])
        == 0
    )
    res = json.loads(out.read_text())
    assert res["tyre"] == "linear"
    labels = res["modes"][0]
    assert "wobble" in labels and "weave" in labels
    f = np.array(res["frequencies_hz"])
    zeta = np.array(res["damping_ratios"], dtype=float)
    wob = labels.index("wobble")
    wea = labels.index("weave")
    assert np.all((f[:, wob] > 6.0) & (f[:, wob] < 10.0))  # wobble 6-10 Hz at all speeds
    assert 2.0 < f[-1, wea] < 4.0  # weave at 60 m/s
    # Weave loses damping with speed at high speed, the classic motorcycle result.
    assert zeta[-1, wea] < zeta[20, wea]
    assert "wobble" in res["critical_speeds"]


def test_steering_damper_damps_wobble():
    zetas = []
    for c in (2.0, 6.77, 15.0):
        rd = ReducedDynamics(build_vehicle("sharp1971", {"steering.damper": c}))
        sw = eigen_sweep(rd, np.array([40.0, 45.0]))
        zetas.append(sw.damping_ratios[0, sw.labels.index("wobble")])
    assert zetas[0] < zetas[1] < zetas[2]


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["sharp1971", "--set", "tyres.front_relaxation_length=0"], "must be positive"),
        (["sharp1971", "--set", "tyres.rear_cornering_stiffness=-5"], "must be positive"),
        (["sharp1971", "--set", "tyres.mf_curvature=2"], "must be <= 1"),
        (["sharp1971", "--set", "tyres.rear_camber_stiffness=-1"], "must be >= 0"),
        (["sharp1971", "--set", "steering.damper=-1"], "must be >= 0"),
        (["sharp1971", "--speeds", "0:10:11"], "needs speeds > 0"),
        (["benchmark", "--tyre", "linear"], "has no tyre data"),
        (["sharp1971", "--tyre", "pneumatic"], "invalid choice"),
    ],
)
def test_bad_tyre_input_exit_2(tmp_path, capsys, args, pattern):
    out = tmp_path / "x.json"
    code = main(["eigen", *args, "--json", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert pattern in err
    assert err.count("\n") == 1
    assert not out.exists()
