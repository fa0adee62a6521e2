"""The parametric twin: the graphs built once equal the full pipeline at every point.

These are the checks that used to run before each parametric sweep and per chunk (the
description against the built Pinocchio model, the linearisation, the whole eigen-sweep),
for every model: the benchmark, Sharp's tyre model, and the seed motorcycle with each rider
fidelity, hand closure and tyre model.
"""

from __future__ import annotations

import re

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import linear_sum_assignment

from motorider_pin import build_vehicle
from motorider_pin.description.geometry import derived_geometry
from motorider_pin.description.urdf import urdf_fields, xacro_mapping
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.parametric import ParametricModel
from motorider_pin.params import ParameterError, load_parameter_set

SEED = [
    (rider, tyre)
    for rider in ("rigid", "upper_body", "biomechanical")
    for tyre in ("rigid", "linear", "magic_formula")
]


def _base(name: str, rider: str | None = None, tyre: str | None = None, closure=None):
    return load_parameter_set(name).with_options(rider=rider, tyre=tyre, hand_closure=closure)


def _perturbed(pset, rng, scale: float = 0.03):
    """The set with every nonzero parameter scaled by 1 +- scale (a valid draw)."""
    for _ in range(50):
        over = {
            k: v * (1.0 + scale * rng.uniform(-1.0, 1.0))
            for k, v in pset.values.items()
            if v != 0.0 and k not in ("g", "gravity")
        }
        try:
            return pset.with_overrides(over)
        except ParameterError:
            continue
    raise AssertionError("no valid perturbed draw")


MODELS = [
    ("benchmark", None, None, None),
    ("sharp1971", None, "linear", None),
    ("seed-motorcycle", "rigid", "rigid", None),
    ("seed-motorcycle", "upper_body", "magic_formula", None),
    ("seed-motorcycle", "biomechanical", "rigid", "spherical"),
    ("seed-motorcycle", "biomechanical", "linear", "revolute"),
]


@pytest.mark.parametrize(("name", "rider", "tyre", "closure"), MODELS)
def test_twin_parameters_are_the_pinocchio_model(name, rider, tyre, closure, rng):
    """Placements, inertias, axes and gravity of the parametric twin at a perturbed point
    equal those Pinocchio reads from the URDF rendered there (1e-12 relative)."""
    template = build_vehicle(_base(name, rider, tyre, closure))
    par = ParametricModel(template)
    tp = par.twin_parameters()
    point = _perturbed(template.parameters, rng)
    built = build_vehicle(point)
    model = built.model
    value = par.values(point)

    def num(expr):
        return np.asarray(ca.Function("f", [tp.symbols], [expr])(value))

    def close(got, want, what):
        want = np.asarray(want, dtype=float)
        scale = max(1.0, np.abs(want).max())
        np.testing.assert_allclose(got, want.reshape(got.shape), rtol=0, atol=1e-12 * scale,
                                   err_msg=what)

    assert tp.placements and tp.inertias
    for joint, (R, t) in tp.placements.items():
        M = model.jointPlacements[model.getJointId(joint)]
        close(num(R), M.rotation, f"{joint} rotation")
        close(num(t).ravel(), M.translation, f"{joint} translation")
    def about_origin(m, c, I):
        # (mass, first moment, inertia about the joint origin): what the dynamics sees (a
        # massless body's lever is immaterial).
        m, c, I = float(np.asarray(m).ravel()[0]), np.asarray(c).ravel(), np.asarray(I)
        S = pin.skew(c)
        return m, m * c, I - m * S @ S

    for joint, (m, c, I) in tp.inertias.items():
        Y = model.inertias[model.getJointId(joint)]
        got, want = about_origin(num(m), num(c), num(I)), about_origin(Y.mass, Y.lever, Y.inertia)
        for k, what in enumerate(("mass", "first moment", "inertia")):
            close(np.atleast_1d(got[k]), np.atleast_1d(want[k]), f"{joint} {what}")
    for joint, a in tp.axes.items():
        close(num(a).ravel(), model.joints[model.getJointId(joint)].extract().axis, joint)
    close(num(tp.gravity).ravel(), model.gravity.linear, "gravity")
    # Every massive body and every moving joint origin that a parameter moves is covered:
    # the ones left to the model's constants are the same at the template and the point.
    for jid in range(1, model.njoints):
        joint = str(model.names[jid])
        if joint not in tp.placements:
            assert template.model.jointPlacements[jid] == model.jointPlacements[jid], joint
        if joint not in tp.inertias:
            assert template.model.inertias[jid] == model.inertias[jid], joint


def _set_deviation(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between two eigenvalue sets per speed, matched one to one (tracked
    columns of degenerate modes may be assigned either way by rounding)."""
    worst = 0.0
    for x, y in zip(a, b, strict=True):
        cost = np.abs(x[:, None] - y[None, :])
        rows, cols = linear_sum_assignment(cost)
        worst = max(worst, float(cost[rows, cols].max()))
    return worst


@pytest.mark.parametrize(("name", "rider", "tyre", "closure"), MODELS)
def test_linearisation_matches_exact(name, rider, tyre, closure, rng):
    """A and B at several speeds, and the canonical matrices, equal the exact path's."""
    template = build_vehicle(_base(name, rider, tyre, closure))
    fast = ReducedDynamics(template, ParametricModel(template))
    point = _perturbed(template.parameters, rng)
    exact = ReducedDynamics(build_vehicle(point))
    here = fast.at(point)
    assert here.states == exact.states and here.vehicle.parameters is point
    for V in (1.0, 2.5, 7.0):
        a, b = here.linearise(V), exact.linearise(V)
        for k in ("A", "B"):
            x, y = getattr(a, k), getattr(b, k)
            assert np.abs(x - y).max() <= 1e-10 * max(1.0, np.abs(y).max()), (k, V)
    if tyre in (None, "rigid"):
        cm, ce = here.canonical(), exact.canonical()
        for k in ("M", "C1", "K0", "K2"):
            x, y = getattr(cm, k), getattr(ce, k)
            assert np.abs(x - y).max() <= 1e-10 * max(1.0, np.abs(y).max()), k
    else:
        np.testing.assert_allclose(here.normal_loads, exact.normal_loads, rtol=1e-12)


def test_derivatives_through_the_derived_geometry_match_finite_differences():
    """The derived geometry is array-generic: with trail a CasADi symbol it gives the
    parameter vector as an expression, and AD of the state matrix through the parametric
    graph equals central differences of full builds (benchmark, V = 3 m/s)."""
    veh = build_vehicle("benchmark")
    par = ParametricModel(veh)
    rd = ReducedDynamics(veh, par)
    c = ca.SX.sym("c")
    tree = xacro_mapping(veh.vp)
    tree["trail"] = c
    tree["derived"] = derived_geometry(tree)
    fields = urdf_fields(tree)
    p0 = par.values(veh.parameters)
    entries = []
    for i, name in enumerate(par.names):
        kind, joint, k = re.fullmatch(r"(\w+)\.?([\w.]*)\[(\d+)\]", name).groups()
        table = fields.get(kind, {})
        entries.append(table[joint][int(k)] if joint in table else p0[i])
    p_of_c = ca.Function("p", [c], [ca.vertcat(*entries)])
    np.testing.assert_allclose(np.asarray(p_of_c(0.08)).ravel(), p0, rtol=1e-15, atol=1e-15)
    cm = ca.MX.sym("c")
    nl = len(rd.lin_q)
    x0 = np.zeros(2 * nl)
    A = rd._core(x0, 3.0, np.zeros(len(rd.input_idx)), np.zeros(nl), np.zeros(0))  # warm
    graph = rd._graphs["linear_core"]
    A = graph(x0, 3.0, np.zeros(len(rd.input_idx)), np.zeros(nl), np.zeros(0), p_of_c(cm))[0]
    dA = np.asarray(ca.Function("dA", [cm], [ca.jacobian(ca.vec(A), cm)])(0.08)).reshape(
        A.shape, order="F"
    )

    def A_exact(trail: float) -> np.ndarray:
        return ReducedDynamics(build_vehicle("benchmark", {"c": trail})).linearise(3.0).A

    h = 1e-5
    fd = (A_exact(0.08 + h) - A_exact(0.08 - h)) / (2 * h)
    assert np.abs(dA).max() > 1.0  # trail matters
    np.testing.assert_allclose(dA, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


def test_a_point_of_another_structure_is_refused():
    par = ParametricModel(build_vehicle(_base("seed-motorcycle", "rigid", "rigid")))
    with pytest.raises(ValueError, match="another structure"):
        par.values(_base("seed-motorcycle", "rigid", "linear"))
    with pytest.raises(ValueError, match="needs parameters"):
        ReducedDynamics(build_vehicle("benchmark")).at(load_parameter_set("benchmark"))


def _grid(rider: str, tyre: str) -> str:
    return (
        "model: seed-motorcycle\n"
        f"rider: {rider}\ntyre: {tyre}\nhand_closure: spherical\n"
        "speeds: 1:10:11\nmethod: parametric\n"
        "sample:\n  n: 2\n  seed: 5\n  parameters:\n"
        "    trail: [0.07, 0.09]\n    rider.mass: [65.0, 80.0]\n"
        "    suspension.front_stiffness: [18000.0, 22000.0]\n"
    )


@pytest.mark.parametrize(("rider", "tyre"), SEED)
def test_motorider_sweep_parametric_matches_exact(rider, tyre, tmp_path, capsys, monkeypatch):
    """``motorider sweep`` with ``method: parametric`` on the seed motorcycle, for every
    rider fidelity and tyre model, equals the exact path at the sampled points to 1e-10."""
    pytest.importorskip("zarr")
    import motorider_pin.cli.main as cli
    from motorider_pin.sweep import compute_points, load_grid, open_sweep

    base = load_parameter_set("seed-motorcycle")
    if "suspension.front_stiffness" not in base.values:
        pytest.skip("the seed set has no front suspension")
    path = tmp_path / "grid.yaml"
    path.write_text(_grid(rider, tyre))
    store = tmp_path / "s.zarr"
    code = cli.main(["sweep", str(path), "--out", str(store), "--workers", "0", "--quiet"])
    out = capsys.readouterr()
    assert code == 0, out.err
    ds = open_sweep(store)
    assert ds.attrs["method"] == "parametric"
    grid = load_grid(path)
    assert grid.parameters.option("rider") == rider and grid.parameters.option("tyre") == tyre
    exact = compute_points(grid.parameters, grid.names, grid.values(), grid.speed_array)
    assert list(exact.status) == ["ok", "ok"] == list(ds["status"].values)
    lam = ds["eigenvalue_real"].values + 1j * ds["eigenvalue_imag"].values
    scale = max(1.0, np.abs(exact.eigenvalues).max())
    for k in range(2):
        assert _set_deviation(lam[k], exact.eigenvalues[k]) <= 1e-10 * scale
        assert sorted(ds["mode_label"].values[k]) == sorted(exact.labels[k])
    np.testing.assert_allclose(
        ds["critical_speed"].values, exact.critical_speeds, rtol=0, atol=1e-10
    )
    np.testing.assert_allclose(
        ds["stable_speed_range"].values, exact.stable_ranges, rtol=0, atol=1e-10
    )


def test_grid_options_reach_the_model(tmp_path):
    from motorider_pin.sweep import GridError, parse_grid

    grid = parse_grid(_grid("upper_body", "linear"), "grid.yaml")
    assert grid.parameters.option("rider") == "upper_body"
    assert grid.definition()["model"]["options"]["tyre"] == "linear"
    other = parse_grid(_grid("rigid", "linear"), "grid.yaml")
    assert other.fingerprint != grid.fingerprint
    with pytest.raises(GridError, match=r"grid.yaml:3: tyre must be one of"):
        parse_grid(_grid("rigid", "soft"), "grid.yaml")
    with pytest.raises(GridError, match=r"grid.yaml:2: rider: .*no rider parameters"):
        parse_grid("model: benchmark\nrider: rigid\nspeeds: 0:1:2\nparameters: {c: [1]}\n",
                   "grid.yaml")


def test_bench_script_reports_the_seed_per_point_cost(tmp_path, capsys):
    import importlib.util
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "analysis" / "bench_sweep.py"
    spec = importlib.util.spec_from_file_location("bench_sweep", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = tmp_path / "bench.json"
    args = ["--json", str(out), "--points", "2", "--workers", "1", "--methods", "parametric",
            "--chunk-size", "2", "--seed-points", "2", "--exact-points", "1",
            "--riders", "rigid", "--tyres", "rigid"]  # fmt: skip
    assert module.main(args) == 0
    (row,) = json.loads(out.read_text())["seed_per_point"]
    assert row["rider"] == "rigid" and row["ok"] == 2 and row["ms_per_point"] > 0
    assert row["max_relative_eigenvalue_deviation"] <= 1e-10
    assert "ms/point" in capsys.readouterr().out


def test_twin_constructor_with_parameters_and_its_derivatives(rng):
    """``CasadiTwin(model, parameters=...)``: at the model's own values it equals the
    constant twin; AD of the mass matrix and of RNEA with respect to a placement, a mass and
    gravity equals central differences of Pinocchio on edited models."""
    from conftest import central_difference

    from motorider_pin.model.twin import CasadiTwin, TwinParameters

    model = build_vehicle("benchmark").model
    steer, wheel = model.getJointId("steer"), model.getJointId("front_wheel")
    M0, Y0 = model.jointPlacements[steer], model.inertias[wheel]
    p = ca.SX.sym("p", 3)  # steer joint x [m], front wheel mass [kg], g [m/s^2]
    t = ca.vertcat(p[0], M0.translation[1], M0.translation[2])
    tp = TwinParameters(
        p,
        placements={"steer": (M0.rotation, t)},
        inertias={"front_wheel": (p[1], Y0.lever, Y0.inertia)},
        gravity=ca.vertcat(0, 0, -p[2]),
    )
    twin = CasadiTwin(model, parameters=tp)
    p0 = np.array([M0.translation[0], Y0.mass, -model.gravity.linear[2]])
    q, v, a = (rng.uniform(-0.3, 0.3, model.nv) for _ in range(3))
    plain = CasadiTwin(model)
    crba, rnea = twin.function("crba"), twin.function("rnea")
    np.testing.assert_allclose(np.asarray(crba(q, p0)), np.asarray(plain.function("crba")(q)),
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(np.asarray(rnea(q, v, a, p0)).ravel(),
                               pin.rnea(model, model.createData(), q, v, a), rtol=0, atol=1e-12)

    def pinocchio(pv: np.ndarray) -> np.ndarray:
        m = model.copy()
        m.jointPlacements[steer] = pin.SE3(M0.rotation, np.array([pv[0], *M0.translation[1:]]))
        m.inertias[wheel] = pin.Inertia(pv[1], Y0.lever, Y0.inertia)
        m.gravity = pin.Motion(np.array([0.0, 0.0, -pv[2]]), np.zeros(3))
        d = m.createData()
        return np.concatenate([pin.crba(m, d, q).ravel(), pin.rnea(m, d, q, v, a)])

    ps = ca.SX.sym("ps", 3)
    out = ca.vertcat(ca.vec(crba(q, ps).T), rnea(q, v, a, ps))
    ad = np.asarray(ca.Function("j", [ps], [ca.jacobian(out, ps)])(p0))
    fd = central_difference(pinocchio, p0, h=1e-6)
    np.testing.assert_allclose(ad, fd, rtol=0, atol=1e-6 * max(1.0, np.abs(fd).max()))
    with pytest.raises(ValueError, match="does not have"):
        CasadiTwin(model, parameters=TwinParameters(p, placements={"nope": (M0.rotation, t)}))
