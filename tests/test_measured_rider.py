"""A rider given by its measured bodies (rider.bodies): Moore (2012)'s leaning rider.

The shipped set moore2012-browser-jason gives the rear frame as measured (with the rider's
legs) and the upper body on a lean hinge; nothing is added from de Leva's tables. Checks:
the model holds exactly those bodies; every value is the published data converted as the
file says; the eigenvalues are those of Moore's own (Autolev) model; a stiff hinge tends to
the rigid rider at first order; bad bodies are refused as measured and as built, never as
the leftover of a subtraction; one validation and one rider build per build_vehicle call.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path
from unittest import mock

import numpy as np
import pinocchio as pin
import pytest
import yaml

import motorider_pin
import motorider_pin.params.validate as params
import motorider_pin.rider.posture as posture
from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import ParameterError, load_parameter_set
from motorider_pin.params.parse import parse_parameter_text
from motorider_pin.params.schema import OPTIONAL_GROUPS
from motorider_pin.rider.anthropometry import DE_LEVA_MALE

NAME = "moore2012-browser-jason"
FILE = Path(motorider_pin.__file__).parent / "data" / f"{NAME}.yaml"
TEXT = FILE.read_text()
P = yaml.safe_load(TEXT)["parameters"]
UB = P["rider"]["bodies"]["upper_body"]


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_file_loads_on_the_command_line(tmp_path, capsys):
    """`motorider info FILE` and `motorider eigen FILE --speeds 0:10:21`, exit 0."""
    code, out, err = run(["info", str(FILE)], capsys)
    assert code == 0, err
    assert "upper_body   48.816" in out and "rider_lean" in out
    out_json = tmp_path / "eigen.json"
    code, out, err = run(
        ["eigen", str(FILE), "--speeds", "0:10:21", "--json", str(out_json)], capsys
    )
    assert code == 0, err
    doc = json.loads(out_json.read_text())
    assert len(doc["speeds"]) == 21 and doc["rider"] == "upper_body"
    assert doc["states"][:3] == ["roll", "rider_lean", "steer"] and len(doc["states"]) == 6
    assert doc["inputs"] == ["roll_torque", "steer_torque", "rider_lean_torque"]
    assert doc["parameters"]["rider.bodies.upper_body.mass"] == UB["mass"]


def _matrix(b):
    return np.array([[b["ixx"], 0, b["ixz"]], [0, b["iyy"], 0], [b["ixz"], 0, b["izz"]]])


def _world(vehicle, joint):
    """Mass, mass centre and inertia (world axes, design configuration) of a joint's body."""
    m = vehicle.model
    d = m.createData()
    pin.forwardKinematics(m, d, vehicle.q0)
    j = m.getJointId(joint)
    inertia, M = m.inertias[j], d.oMi[j]
    return inertia.mass, M.act(inertia.lever), M.rotation @ inertia.inertia @ M.rotation.T


def _assert_body(vehicle, joint, mass, com, inertia):
    got_m, got_c, got_I = _world(vehicle, joint)
    assert abs(got_m - mass) <= 1e-12, joint
    np.testing.assert_allclose(got_c, com, rtol=0, atol=1e-12, err_msg=joint)
    np.testing.assert_allclose(got_I, inertia, rtol=0, atol=1e-12, err_msg=joint)


def _common(vehicle):
    for part, joint in (("rear_wheel", "rear_wheel"), ("front_wheel", "front_wheel")):
        w = P[part]
        _assert_body(
            vehicle,
            joint,
            w["mass"],
            [0.0 if part == "rear_wheel" else P["wheelbase"], 0.0, w["radius"]],
            np.diag([w["i_diametral"], w["i_spin"], w["i_diametral"]]),
        )
    f = P["front_frame"]
    _assert_body(vehicle, "steer", f["mass"], [f["com_x"], 0.0, f["com_z"]], _matrix(f))


def test_links_are_exactly_the_files_bodies():
    """upper_body fidelity: the rear frame as measured, the upper body on the hinge."""
    veh = build_vehicle(FILE)
    assert veh.fidelity == "upper_body"
    r = P["rear_frame"]
    _assert_body(veh, "pitch", r["mass"], [r["com_x"], 0.0, r["com_z"]], _matrix(r))
    _assert_body(veh, "rider_lean", UB["mass"], [UB["com_x"], 0.0, UB["com_z"]], _matrix(UB))
    _common(veh)
    # Nothing else has mass: no de Leva segment was added.
    total = sum(P[k]["mass"] for k in ("rear_wheel", "front_wheel", "rear_frame", "front_frame"))
    assert veh.total_mass() == pytest.approx(total + UB["mass"], abs=1e-12)
    # The hinge: at (lean_x, 0, lean_z), axis horizontal and forward.
    m, d = veh.model, veh.model.createData()
    pin.forwardKinematics(m, d, veh.q0)
    M = d.oMi[m.getJointId("rider_lean")]
    hinge = P["rider"]["bodies"]
    np.testing.assert_allclose(M.translation, [hinge["lean_x"], 0, hinge["lean_z"]], atol=1e-15)
    J = pin.computeJointJacobians(m, d, veh.q0)[:, veh.index("rider_lean")]
    np.testing.assert_allclose(J[3:], [1.0, 0.0, 0.0], atol=1e-15)


def test_rigid_rider_is_the_union_of_the_two_bodies():
    """rigid fidelity: one rear link, the rigid union of rear frame and upper body (computed
    here by hand from the file's values, not with motorider_pin's compose)."""
    veh = build_vehicle(FILE, rider="rigid")
    assert "rider_lean" not in veh.q_names
    r = P["rear_frame"]
    m1, m2 = r["mass"], UB["mass"]
    c1, c2 = np.array([r["com_x"], 0, r["com_z"]]), np.array([UB["com_x"], 0, UB["com_z"]])
    mass = m1 + m2
    com = (m1 * c1 + m2 * c2) / mass

    def steiner(m, c):
        d = c - com
        return m * (d @ d * np.eye(3) - np.outer(d, d))

    inertia = _matrix(r) + steiner(m1, c1) + _matrix(UB) + steiner(m2, c2)
    _assert_body(veh, "pitch", mass, com, inertia)
    _common(veh)


def _bicycleparameters():
    pytest.importorskip("dtk")
    dicts = pytest.importorskip("bicycleparameters.parameter_dicts")
    return dicts.meijaard2007_browser_jasonlegs, dicts.mooreriderlean2012_browser_jason


def test_values_are_the_published_data_converted_as_stated():
    """Every value of the file is bicycleparameters' data, converted as its comments say."""
    J, L = _bicycleparameters()
    r, f, b = P["rear_frame"], P["front_frame"], P["rider"]["bodies"]
    assert (P["gravity"], P["wheelbase"], P["trail"], P["steer_axis_tilt"]) == (
        J["g"],
        J["w"],
        J["c"],
        J["lam"],
    )
    for part, k in (("rear_wheel", "R"), ("front_wheel", "F")):
        w = P[part]
        assert (w["radius"], w["mass"], w["i_diametral"], w["i_spin"]) == (
            J[f"r{k}"],
            J[f"m{k}"],
            J[f"I{k}xx"],
            J[f"I{k}yy"],
        )
    for body, k in ((r, "B"), (f, "H")):
        assert (body["mass"], body["com_x"], body["com_z"]) == (J[f"m{k}"], J[f"x{k}"], -J[f"z{k}"])
        assert (body["ixx"], body["iyy"], body["izz"], body["ixz"]) == (
            J[f"I{k}xx"],
            J[f"I{k}yy"],
            J[f"I{k}zz"],
            -J[f"I{k}xz"],
        )
    rr = L["rr"]
    assert rr == J["rR"] and L["mc"] == r["mass"] and L["mg"] == UB["mass"]
    assert b["lean_x"] == 0.0 and b["lean_axis_pitch"] == 0.0
    assert b["lean_z"] == pytest.approx(rr - L["d4"], abs=1e-15)
    assert UB["com_x"] == L["l5"]
    assert UB["com_z"] == pytest.approx(rr - L["d4"] - L["l6"], abs=1e-15)
    assert (UB["ixx"], UB["iyy"], UB["izz"], UB["ixz"]) == (
        L["ig11"],
        L["ig22"],
        L["ig33"],
        -L["ig31"],
    )


@pytest.mark.parametrize("stiffness", [128.0, 0.0])
def test_eigenvalues_are_moores_leaning_rider_model(stiffness):
    """Our Pinocchio model of the file against bicycleparameters' MooreRiderLean2012Model
    (the linear equations of Moore's Autolev derivation), 0.5-9 m/s, to 1e-10."""
    _, L = _bicycleparameters()
    from bicycleparameters.models import MooreRiderLean2012Model
    from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet

    theirs = MooreRiderLean2012Model(MooreRiderLean2012ParameterSet(L))
    damping = P["rider"]["bodies"]["lean_damping"] if stiffness else 0.0
    rd = ReducedDynamics(
        build_vehicle(
            FILE,
            {"rider.bodies.lean_stiffness": stiffness, "rider.bodies.lean_damping": damping},
        )
    )
    for v in (0.5, 2.0, 4.0, 6.0, 9.0):
        ref, _ = theirs.calc_eigen(v=v, k9=stiffness, c9=damping)
        ref = ref[np.abs(ref) > 1e-9]  # their cyclic coordinates' zero eigenvalues
        ours = np.linalg.eigvals(rd.linearise(v).A)
        assert len(ours) == len(ref) == 6
        for lam in ref:
            assert np.abs(ours - lam).min() <= 1e-10 * max(1.0, abs(lam)), (v, lam)


def test_stiff_lean_hinge_converges_to_the_rigid_rider_with_the_combined_body():
    """K_phi -> inf: upper_body -> rigid (rear frame + upper body as one link), O(1/K_phi)."""
    for speed in (2.0, 5.0):
        ref = np.linalg.eigvals(
            ReducedDynamics(build_vehicle(FILE, rider="rigid")).linearise(speed).A
        )
        ref = np.sort_complex(ref)
        errs = []
        for k in (1e6, 1e7, 1e8):
            rd = ReducedDynamics(build_vehicle(FILE, {"rider.bodies.lean_stiffness": k}))
            ev = np.linalg.eigvals(rd.linearise(speed).A)
            ev = np.sort_complex(ev[np.abs(ev) < 200.0])  # drop the stiff lean mode
            assert len(ev) == len(ref) == 4
            errs.append(np.abs(ev - ref).max())
        ratios = np.array(errs[:-1]) / np.array(errs[1:])
        np.testing.assert_allclose(ratios, 10.0, rtol=0.01)
        assert errs[-1] < 1e-5


def _write(tmp_path, old, new):
    """The shipped file with one line changed; returns (path, that line's number)."""
    lines = TEXT.splitlines()
    (n,) = [i for i, ln in enumerate(lines) if ln.startswith(old)]
    lines[n] = new
    path = tmp_path / "bodies.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path, n + 1


@pytest.mark.parametrize(
    ("old", "new", "key", "rule"),
    [
        ("        izz: 1.10", "        izz: 4.0", "izz", "breaks the triangle inequality"),
        ("        ixx: 2.03", "        ixx: 3.0", "ixx", "breaks the triangle inequality"),
        ("        ixz: -0.00", "        ixz: -2.5", "ixz", "not positive definite"),
        ("        iyy: 1.69", "        iyy: -0.1", "iyy", "not positive definite"),
        ("        mass: 48.8", "        mass: 0.0", "mass", "must be a positive mass"),
        ("        com_z: 1.28", "        com_z: -0.2", "com_z", "above the ground"),
    ],
)
def test_bad_upper_body_is_refused_naming_parameter_and_line(tmp_path, capsys, old, new, key, rule):
    path, line = _write(tmp_path, old, new)
    with pytest.raises(ParameterError) as err:
        load_parameter_set(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}:{line}: parameter 'rider.bodies.upper_body.{key}'"), msg
    assert rule in msg and "\n" not in msg
    # The same through the command line: exit 2, one line, for either fidelity.
    for rider in ("rigid", "upper_body"):
        code, _, stderr = run(["eigen", str(path), "--rider", rider, "--speeds", "1:2:2"], capsys)
        assert code == 2 and stderr.count("\n") == 1 and f":{line}: " in stderr


def test_bad_rear_frame_as_measured_is_refused(tmp_path):
    path, _ = _write(tmp_path, "    izz: 1.617", "    izz: 6.0")
    with pytest.raises(ParameterError, match=rf"{path}:\d+: parameter 'rear_frame.ixz'.*triangle"):
        load_parameter_set(path)


def test_measured_upper_body_with_a_negative_leftover_is_accepted():
    """Moore's upper body is heavier than the rear frame that carries it, and "rear frame minus
    upper body" breaks the triangle inequality; the anthropometric route would have to give
    the rear frame as "measured rear frame minus de Leva's lower trunk and legs", 9 kg of
    negative mass. Neither subtraction is ever made: each body is checked as built, and the
    set is valid."""
    r = P["rear_frame"]
    assert UB["mass"] > r["mass"]
    eig = np.linalg.eigvalsh(_matrix(r) - _matrix(UB))
    assert eig[2] > eig[0] + eig[1]  # the leftover is no rigid body
    fractions = DE_LEVA_MALE["lower_trunk"].mass + 2 * sum(
        DE_LEVA_MALE[s].mass for s in ("thigh", "shank", "foot")
    )
    rider_mass = 83.5  # Jason (bicycleparameters' principal-browserjason mP)
    assert r["mass"] - fractions * rider_mass < -9.0
    for rider in ("rigid", "upper_body"):
        veh = build_vehicle(NAME, rider=rider)
        assert veh.total_mass() == pytest.approx(90.21, abs=1e-12)


def test_fidelities_of_a_measured_rider(tmp_path, capsys):
    pset = load_parameter_set(NAME)
    assert pset.has_rider and pset.rider_given_by_bodies
    assert pset.rider_fidelities == ("rigid", "upper_body")
    code, _, err = run(["eigen", NAME, "--rider", "biomechanical"], capsys)
    assert code == 2 and err.count("\n") == 1 and "measured bodies" in err
    path, line = _write(tmp_path, "  rider: upper_body", "  rider: biomechanical")
    with pytest.raises(ParameterError, match=rf"{path}:{line}: option rider: biomechanical"):
        load_parameter_set(path)


def test_anthropometric_and_measured_rider_together_are_refused():
    seed = yaml.safe_load((FILE.parent / "seed-motorcycle.yaml").read_text())
    seed["parameters"]["rider"]["bodies"] = P["rider"]["bodies"]
    with pytest.raises(ParameterError, match="not both"):
        parse_parameter_text(yaml.safe_dump(seed), "both.yaml", "both")


def test_tilted_hinge_axis_and_arm_coupling():
    """A hinge axis pitched by p: the joint turns about (cos p, 0, -sin p); the arms act on
    delta + sin(lam + p) phi_r (the upper_body fidelity's delta + sin(lam) phi_r at p = 0)."""
    p, K = 0.3, 40.0
    veh = build_vehicle(NAME, {"rider.bodies.lean_axis_pitch": p, "rider.bodies.arm_stiffness": K})
    m, d = veh.model, veh.model.createData()
    J = pin.computeJointJacobians(m, d, veh.q0)[:, veh.index("rider_lean")]
    np.testing.assert_allclose(J[3:], [np.cos(p), 0.0, -np.sin(p)], atol=1e-15)
    s, lam = veh.index("steer"), P["steer_axis_tilt"]
    i = veh.index("rider_lean")
    K_lean = P["rider"]["bodies"]["lean_stiffness"]
    assert veh.passive_stiffness[s, s] == pytest.approx(K, rel=1e-14)
    assert veh.passive_stiffness[s, i] == pytest.approx(K * np.sin(lam + p), rel=1e-14)
    assert veh.passive_stiffness[i, i] == pytest.approx(K_lean + K * np.sin(lam + p) ** 2)


def test_schema_of_the_measured_rider_is_documented():
    specs = OPTIONAL_GROUPS["rider.bodies"]
    assert len(specs) == 14
    for name, spec in specs.items():
        assert name.startswith("rider.bodies.") and spec.unit and len(spec.description) > 5


@pytest.mark.parametrize(
    ("model", "kwargs"),
    [
        ("seed-motorcycle", {"rider": "upper_body", "overrides": {"rider.lean_stiffness": 9e2}}),
        ("seed-motorcycle", {"rider": "biomechanical"}),
        (NAME, {"rider": "rigid", "overrides": {"rider.bodies.lean_stiffness": 1e3}}),
        ("benchmark", {}),
    ],
)
def test_one_validation_and_one_rider_build_per_build_vehicle(model, kwargs):
    """The issue measured 3 validations and 4 rider builds per call (options + overrides)."""
    calls = {"validate": 0, "rider": 0}

    def counting(name, f):
        def wrapped(*a, **k):
            calls[name] += 1
            return f(*a, **k)

        return wrapped

    with (
        mock.patch.object(params, "validate", counting("validate", params.validate)),
        mock.patch.object(params, "build_rider", counting("rider", posture.build_rider)),
        mock.patch.object(params, "measured_rider", counting("rider", params.measured_rider)),
    ):
        build_vehicle(model, **kwargs)
    assert calls == {"validate": 1, "rider": 0 if model == "benchmark" else 1}


def test_rider_package_is_a_leaf():
    """motorider_pin.rider imports nothing of the package outside itself (plain data in),
    and params imports the rider's builders once, at module level."""
    pkg = Path(motorider_pin.__file__).parent
    for path in (pkg / "rider").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                module = node.module or ""
                inside = module.startswith("motorider_pin.rider")
                assert inside or not module.startswith("motorider_pin"), (path.name, module)
    trees = [ast.parse(path.read_text()) for path in (pkg / "params").glob("*.py")]
    for fn in (n for tree in trees for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)):
        for node in ast.walk(fn):
            own = isinstance(node, ast.ImportFrom) and (
                node.level >= 1 or (node.module or "").startswith("motorider_pin")
            )
            assert not own, fn.name


@pytest.mark.parametrize(
    ("setting", "pattern"),
    [
        ("rider.mass=70", "gives its rider by its measured bodies"),
        ("rider.bodies.upper_body.izz=4", "--set rider.bodies.upper_body.izz: parameter"),
        ("rider.bodies.upper_body.mas=4", "did you mean 'rider.bodies.upper_body.mass'"),
        ("rider.bodies.lean_axis_pitch=1.6", "must lie in (-pi/2, pi/2) rad"),
        ("rider.bodies.lean_damping=-1", "must be >= 0"),
    ],
)
def test_bad_overrides_of_a_measured_rider_exit_2(capsys, setting, pattern):
    code, _, err = run(["eigen", NAME, "--set", setting, "--speeds", "1:2:2"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert pattern in err, err
