"""The seed motorcycle with a rider: three fidelities, suspension, loop closures, proofs."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
import yaml
from conftest import DATA, FD_ATOL, FD_RTOL, central_difference
from pinocchio_reference import holonomic_residual

from motorider_pin.cli.main import main
from motorider_pin.description.urdf import description_mapping
from motorider_pin.dynamics.kkt import (
    constrained_forward_dynamics,
    constraint_rows,
    mechanical_energy,
)
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import _closures, build_vehicle
from motorider_pin.params import ParameterError, load_parameter_set, vehicle_parameters
from motorider_pin.params.parse import parse_parameter_text
from motorider_pin.rider.posture import build_rider
from motorider_pin.stability.eigen_sweep import eigen_sweep

FIDELITIES = ("rigid", "upper_body", "biomechanical")


@pytest.fixture(scope="module")
def seed():
    return {r: ReducedDynamics(build_vehicle("seed-motorcycle", rider=r)) for r in FIDELITIES}


def test_structure_and_dof(seed):
    rigid = seed["rigid"].vehicle
    # The paper's 11 degrees of freedom before constraints: rear frame 6, steer, two wheel
    # spins, two suspension travels.
    assert rigid.model.nv == 11
    assert {"rear_suspension", "front_suspension", "steer"} <= set(rigid.q_names)
    ub = seed["upper_body"].vehicle
    assert ub.model.nv == 12 and "rider_lean" in ub.q_names
    bio = seed["biomechanical"].vehicle
    assert len(bio.closures) == 2
    assert all(cl.kind == "spherical" and len(cl.dependent) == 3 for cl in bio.closures)
    # Every rider joint has a torque (or force) input and a passive element.
    rider = [c for c in bio.q_names if c not in rigid.q_names]
    assert len(rider) == 26  # Table 1 joints (see docs/theory/paper_gaps.md)
    for c in rider:
        assert any(joint == c for joint in bio.inputs.values())
        i = bio.index(c)
        assert bio.passive_stiffness[i, i] > 0 and bio.passive_damping[i, i] > 0


def test_mass_and_centre_of_mass_agree(seed):
    coms, masses = [], []
    for rd in seed.values():
        m, d = rd.vehicle.model, rd.vehicle.model.createData()
        coms.append(pin.centerOfMass(m, d, rd.vehicle.q0))
        masses.append(rd.vehicle.total_mass())
    # Rider: Table 2's 23.52 kg upper body, the other de Leva segments (67.71 % of the body
    # mass: 100 % less upper and middle trunk) scaled to 72.84 kg.
    r = build_rider(
        load_parameter_set("seed-motorcycle").values, "biomechanical", "spherical", 0.3
    ).total()
    assert r.mass == pytest.approx(23.52 + (1 - 0.1596 - 0.1633) * 72.84, abs=1e-9)
    np.testing.assert_allclose(masses, 35 + 4 + 2 + 3 + r.mass, rtol=0, atol=1e-10)
    for c in coms[1:]:
        np.testing.assert_allclose(c, coms[0], atol=1e-12)


def test_design_posture_closes_the_hands_and_is_held(seed):
    veh = seed["biomechanical"].vehicle
    np.testing.assert_allclose(holonomic_residual(veh, veh.q0), 0.0, atol=1e-14)
    # Preloads hold the posture: without suspension sag the rider joints do not move.
    rd = seed["biomechanical"]
    x0 = rd.equilibrium(0.0)
    moved = {
        c: x
        for c, x in zip(rd.coordinates, x0[: len(rd.coordinates)], strict=True)
        if abs(x) > 1e-3
    }
    assert set(moved) == {"rear_suspension", "front_suspension"}, moved


def test_suspension_sag_static_balance(seed):
    """The sag makes the springs carry the weight: contact forces sum to m g."""
    rd = seed["rigid"]
    veh = rd.vehicle
    x0 = rd.equilibrium(0.0)
    q = veh.q0.copy()
    q[rd.lin_q] = x0[: len(rd.lin_q)]
    q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
    res = constrained_forward_dynamics(veh, q, np.zeros(veh.nv), np.zeros(veh.nv))
    np.testing.assert_allclose(res.a, 0.0, atol=1e-9)
    total = res.contact_forces.sum(axis=0)
    np.testing.assert_allclose(total, [0, 0, veh.total_mass() * 9.81], atol=1e-8)
    s = veh.vp.suspension
    front_travel = x0[rd.coordinates.index("front_suspension")]
    rear_angle = x0[rd.coordinates.index("rear_suspension")]
    # The fork lower and wheel in balance along the (sagged) steer axis a: spring force
    # k s = (ground force - wheel weight) . a.
    m, d = veh.model, veh.model.createData()
    pin.forwardKinematics(m, d, q)
    a = d.oMi[veh.joint_id("front_suspension")].rotation[:, 2]
    wheel_weight = np.array([0.0, 0.0, -veh.vp.front_wheel.mass * 9.81])
    assert front_travel * s["front_stiffness"] == pytest.approx(
        (res.contact_forces[1] + wheel_weight) @ a, rel=1e-9
    )
    assert rear_angle > 0 and front_travel > 0  # both compressed


@pytest.mark.parametrize("rider", ["upper_body", "biomechanical"])
def test_stiff_rider_converges_to_rigid_rider(rider):
    """Scaling every rider-joint stiffness by s: low-frequency eigenvalues -> rigid's, O(1/s)."""

    def low(r, s):
        rd = ReducedDynamics(
            build_vehicle("seed-motorcycle", {"rider.joint_stiffness_scale": s}, rider=r)
        )
        ev = np.linalg.eigvals(rd.linearise(10.0).A)
        return np.sort_complex(ev[np.abs(ev) < 40.0])

    errs = []
    for s in (1e2, 1e3, 1e4):
        ref, got = low("rigid", s), low(rider, s)
        assert len(got) == len(ref) == 6
        errs.append(np.abs(got - ref).max())
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errs[-1] < 1e-3


def test_stiff_lean_is_the_rigid_rider_with_arms():
    """K_phi -> inf with the arms kept: upper_body -> rigid, whole spectrum below 40 1/s."""
    ref = np.linalg.eigvals(
        ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid")).linearise(8.0).A
    )
    errs = []
    for k in (1e6, 1e7, 1e8):
        ev = np.linalg.eigvals(
            ReducedDynamics(
                build_vehicle("seed-motorcycle", {"rider.lean_stiffness": k}, rider="upper_body")
            )
            .linearise(8.0)
            .A
        )
        ev = np.sort_complex(ev[np.abs(ev) < 200])
        errs.append(np.abs(ev - np.sort_complex(ref[np.abs(ref) < 200])).max())
    # First order in 1/K_phi: each tenfold stiffer lean divides the difference by ten.
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errs[-1] < 2e-4


def _rider_on_benchmark(mass: float = 10.0) -> str:
    """A vehicle-convention set whose rigid-rider lumping is exactly the benchmark bicycle.

    The chassis is the benchmark's rear body minus a small rider (so that it stays a valid
    body); arms hands-off (K_a = C_a = 0); no suspension.
    """
    seed = load_parameter_set("seed-motorcycle")
    bench = vehicle_parameters(load_parameter_set("benchmark"))
    v = {k: x for k, x in seed.values.items() if k.startswith(("rider.", "handlebar."))}
    f = mass / v["rider.mass"]
    v["rider.mass"] = mass
    v["rider.upper_body_mass"] *= f
    for k in ("ixx", "iyy", "izz", "ixz"):
        v[f"rider.upper_body_{k}"] *= f
    v["rider.arm_stiffness"] = v["rider.arm_damping"] = 0.0
    r = build_rider(v, "rigid", "spherical", bench.steer_axis_tilt).total()
    B = bench.rear_frame
    mc = B.mass - r.mass
    cc = (B.mass * B.com - r.mass * r.com) / mc
    d = cc - B.com
    Ic = B.inertia - r.shifted_inertia(B.com) - mc * (d @ d * np.eye(3) - np.outer(d, d))
    tree = description_mapping(bench)
    tree.pop("name")
    tree["rear_frame"] = {
        k: float(x)
        for k, x in (
            ("mass", mc),
            ("com_x", cc[0]),
            ("com_z", cc[2]),
            ("ixx", Ic[0, 0]),
            ("iyy", Ic[1, 1]),
            ("izz", Ic[2, 2]),
            ("ixz", Ic[0, 2]),
        )
    }
    for k, x in v.items():
        group, name = k.split(".")
        tree.setdefault(group, {})[name] = float(x)
    return yaml.safe_dump(
        {
            "name": "bench-rider",
            "convention": "vehicle",
            "options": {"rider": "rigid"},
            "parameters": tree,
        }
    )


def test_rigid_rider_with_benchmark_lumping_gives_benchmark_eigenvalues():
    pset = parse_parameter_text(_rider_on_benchmark(), "bench-rider.yaml", "bench-rider")
    rd = ReducedDynamics(build_vehicle(pset))
    ref = json.loads((DATA / "meijaard2007_benchmark.json").read_text())
    for row in ref["eigenvalues"]:
        lam = np.linalg.eigvals(rd.linearise(float(row["v"])).A)
        want = [complex(*w) for w in row["weave"]] + [row["capsize"], row["castor"]]
        for w in want:
            assert np.abs(lam - w).min() <= 1e-9, (row["v"], w)
    sweep = eigen_sweep(rd, np.linspace(0, 10, 101))
    assert abs(sweep.critical_speeds["weave"] - ref["critical_speeds"]["v_w"]) <= 1e-8
    assert abs(sweep.critical_speeds["capsize"] - ref["critical_speeds"]["v_c"]) <= 1e-8


def _mirror(rd: ReducedDynamics) -> np.ndarray:
    """The left-right mirror map on the linear states, built from the joint axes at design.

    Under y -> -y a rotation about axis a becomes one about -M a (a pseudo-vector), a
    translation along a one along M a (M = diag(1, -1, 1)); left and right joints swap.
    """
    veh = rd.vehicle
    m, d = veh.model, veh.model.createData()
    J = pin.computeJointJacobians(m, d, veh.q0)  # world frame: (linear, angular) per speed
    Mr = np.diag([1.0, -1.0, 1.0])

    def axis(name):
        return J[:, veh.index(name)]

    coords = rd.coordinates
    P = np.zeros((len(coords), len(coords)))
    for i, c in enumerate(coords):
        mate = c.replace("left", "@").replace("right", "left").replace("@", "right")
        j = coords.index(mate)
        a, b = axis(c), axis(mate)
        # Rotation part decides for revolute joints, translation part for prismatic ones.
        if np.linalg.norm(a[3:]) > 0.5:
            sign = float(b[3:] @ (-Mr @ a[3:]))
        else:
            sign = float(b[:3] @ (Mr @ a[:3]))
        assert abs(abs(sign) - 1.0) < 1e-9, c
        P[j, i] = sign
    return np.kron(np.eye(2), P)


@pytest.mark.parametrize("rider", FIDELITIES)
def test_mirror_symmetry(seed, rider):
    rd = seed[rider]
    P = _mirror(rd)
    for V in (5.0, 30.0):
        A = rd.linearise(V).A
        np.testing.assert_allclose(P @ A @ P.T, A, atol=1e-9 * np.abs(A).max())


@pytest.mark.parametrize("rider", FIDELITIES)
def test_ad_linearisation_equals_finite_differences(seed, rider):
    rd = seed[rider]
    x0 = rd.equilibrium(10.0)
    lm = rd.linearise(10.0)
    fd = central_difference(lambda x: rd.state_derivative(x, 10.0)[0], x0)
    np.testing.assert_allclose(lm.A, fd, rtol=FD_RTOL, atol=FD_ATOL * np.abs(lm.A).max())


@pytest.mark.parametrize("closure", ["spherical", "revolute"])
def test_closures_numeric_equal_twin_and_kkt(closure, rng):
    veh = build_vehicle("seed-motorcycle", hand_closure=closure)
    rd = ReducedDynamics(veh)
    q = rng.uniform(-0.3, 0.3, veh.nv)
    v = rng.normal(size=veh.nv)
    A, drift = constraint_rows(veh, q, v)
    A2, drift2 = rd.f_constraint(q, v)
    np.testing.assert_allclose(A, np.asarray(A2), atol=1e-12)
    np.testing.assert_allclose(drift, np.asarray(drift2).ravel(), atol=1e-11)
    # On the constraint manifold: Pinocchio KKT accelerations = reduced accelerations.
    q = veh.q0.copy()
    for name, val in (("roll", 0.2), ("steer", 0.1), ("waist_lean", 0.1), ("pelvis_y", 0.01)):
        q[veh.index(name)] = val
    q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
    # Newton's residual: rounding of 1 m positions amplified by the closure conditioning.
    np.testing.assert_allclose(holonomic_residual(veh, q), 0.0, atol=1e-12)
    u = rng.normal(size=len(rd.ind_v)) * 0.3
    tau = rng.normal(size=veh.nv)
    out = rd.udot(q, u, tau)
    v = np.asarray(out[1]).ravel()
    res = constrained_forward_dynamics(veh, q, v, tau)
    np.testing.assert_allclose(res.a[rd.ind_v], np.asarray(out[0]).ravel(), atol=1e-9)
    # Workless constraints: dE/dt = v^T (tau - C v), springs and gravity in E.
    dE = central_difference(
        lambda s: mechanical_energy(veh, q + s[0] * v, v + s[0] * res.a), np.zeros(1), h=1e-5
    )[0, 0]
    assert dE == pytest.approx(v @ tau - v @ veh.passive_damping @ v, rel=1e-6, abs=1e-6)


def test_revolute_closure_locks_trunk_coordinates():
    veh = build_vehicle("seed-motorcycle", hand_closure="revolute")
    deps = [c for cl in veh.closures for c in cl.dependent]
    assert len(deps) == 10
    assert sum(not c.startswith(("shoulder", "elbow")) for c in deps) == 2


def test_over_constrained_closure_is_rejected():
    """A closure that the rider's joints cannot satisfy is an error, not a singular model."""
    from dataclasses import replace

    pset = load_parameter_set("seed-motorcycle")
    vp = vehicle_parameters(pset)
    veh = build_vehicle(pset)
    idx = {n: i for i, n in enumerate(veh.q_names)}
    spec = vp.rider.closures[0]
    weld = replace(spec, kind="revolute", candidates=("elbow_left",))
    only_arm = {k: v for k, v in idx.items() if not k.startswith(("lower_body", "waist", "pelvis"))}
    with pytest.raises(ParameterError, match="over-constrained loop closure hand_left"):
        _closures(pset, veh.model, veh.q0, (weld,), only_arm)


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("rider", FIDELITIES)
def test_cli_eigen_sweep_0_to_80(tmp_path, capsys, rider):
    out = tmp_path / f"{rider}.json"
    png = tmp_path / f"{rider}.png"
    code, _, err = run(
        [
            "eigen",
            "seed-motorcycle",
            "--rider",
            rider,
            "--speeds",
            "0:80:161",
            "--json",
            str(out),
            "--plot",
            str(png),
        ],
        capsys,
    )
    assert code == 0, err
    res = json.loads(out.read_text())
    assert res["rider"] == rider
    assert len(res["speeds"]) == 161
    labels = res["modes"][0]
    assert "capsize" in labels and "weave" in labels
    # Issue 11: the two suspension modes are the sprung mass's bounce and pitch; no wheel
    # hop without an unsprung mass on a tyre spring (the tyres are rigid vertically).
    assert {"bounce", "pitch"} <= set(labels)
    assert not any("hop" in lab for lab in labels)
    if rider != "rigid":
        assert any(lab.startswith("rider") for lab in labels)
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["--rider", "gorilla"], "invalid choice: 'gorilla'"),
        (["--set", "rider.shoe_size=44"], "unknown parameter"),
        (["--set", "rider.mass=-70"], "'rider.mass' must be positive"),
        (["--set", "rider.lean_stiffness=-1"], "'rider.lean_stiffness' must be >= 0"),
        (["--set", "suspension.front_stiffness=0"], "must be a positive stiffness"),
        (["--set", "rider.upper_body_ixz=9"], "not positive definite"),
        (["--set", "handlebar.x=1.6"], "out of reach"),
        (["--set", "rider.upper_body_mass=80"], "less than rider.mass"),
    ],
)
def test_bad_rider_input_exit_2(tmp_path, capsys, args, pattern):
    out = tmp_path / "x.json"
    code, _, err = run(["eigen", "seed-motorcycle", *args, "--json", str(out)], capsys)
    assert code == 2, err
    assert pattern in err
    assert err.count("\n") == 1
    assert not out.exists()


def test_rider_option_on_bicycle_without_rider(capsys):
    code, _, err = run(["eigen", "benchmark", "--rider", "upper_body"], capsys)
    assert code == 2
    assert "has no rider parameters" in err


@pytest.mark.parametrize("scale", ["1e4", "1e6"])
def test_stiff_rider_equilibrium_found_at_low_speed(scale, capsys):
    """The equilibrium's tolerance follows the model's round-off floor (eps |J| |x|): a rider
    10^4-10^6 times stiffer is solved at 3-8 m/s (it ended 'residual 1.4e-08' in December),
    and its low modes are the rigid rider's to O(1/s)."""
    args = ["eigen", "seed-motorcycle", "--speeds", "3:8:6", "--rider", "biomechanical",
            "--set", f"rider.joint_stiffness_scale={scale}"]
    assert main(args) == 0, capsys.readouterr().err
    low = {}
    for rider in ("rigid", "biomechanical"):
        rd = ReducedDynamics(build_vehicle(
            "seed-motorcycle", {"rider.joint_stiffness_scale": float(scale)}, rider=rider))
        ev = np.linalg.eigvals(rd.linearise(10.0).A)
        low[rider] = np.sort_complex(ev[np.abs(ev) < 40.0])
    assert len(low["biomechanical"]) == len(low["rigid"]) == 6
    # test_stiff_rider_converges_to_rigid_rider: the difference is ~3 / s (1e-4 m/s at 1e4).
    assert np.abs(low["biomechanical"] - low["rigid"]).max() < 30.0 / float(scale)


def test_unsolvable_equilibrium_is_one_line_exit_1(capsys):
    """A rider too soft to sit up (joint stiffness x 1e-6) has no static equilibrium with the
    wheels on the ground: one line naming the model, exit 1 (was 'internal error')."""
    args = ["eigen", "seed-motorcycle", "--speeds", "3:8:2", "--rider", "biomechanical",
            "--set", "rider.joint_stiffness_scale=1e-6"]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: seed-motorcycle: static equilibrium")
    assert "internal error" not in err
