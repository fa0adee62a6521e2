"""Dynamic normal loads in the tyre laws (option ``tyre_load: dynamic``).

The loads are the contact reactions of the current state; checked against Pinocchio's
constrained dynamics at rest, a Newton-Euler balance of the whole machine in a steady turn
(Pinocchio's centroidal momentum), finite differences, mirror symmetry, and the first-order
argument that straight running's eigenvalues do not see them.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
from conftest import DATA, central_difference

from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.contact import contact_offset
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.closed_loop import schur_plant as plant_sx
from motorider_pin.stability.turning import linearise_turn, steady_turn
from motorider_pin.tyres.laws import solve_dynamic_loads

SETS = Path(__file__).resolve().parents[1] / "motorider_pin" / "data"
V = 20.0


def _seed(load: str) -> ReducedDynamics:
    return ReducedDynamics(
        build_vehicle("seed-motorcycle", rider="rigid", tyre="magic_formula", tyre_load=load)
    )


@pytest.fixture(scope="module")
def seed_dynamic():
    return _seed("dynamic")


@pytest.fixture(scope="module")
def seed_static():
    return _seed("static")


@pytest.fixture(scope="module")
def tir_dynamic(tmp_path_factory):
    """Sharp (1971) with the public MF 6.1 file on both wheels: its moment reads the load,
    so the moment -> reaction -> load loop is solved by Newton's method."""
    tmp = tmp_path_factory.mktemp("tir")
    (tmp / "tyre.tir").write_text(
        (DATA / "MagicFormula61_Parameters.tir").read_text(encoding="utf-8"), encoding="utf-8"
    )
    text = (SETS / "sharp1971.yaml").read_text(encoding="utf-8")
    new = text.replace(
        "options:\n  tyre: linear\n",
        "options:\n  tyre: magic_formula\n  tyre_load: dynamic\n"
        "tyre_files:\n  rear: tyre.tir\n  front: tyre.tir\n",
    )
    assert new != text
    (tmp / "sharp-tir.yaml").write_text(new, encoding="utf-8")
    rd = ReducedDynamics(build_vehicle(tmp / "sharp-tir.yaml"))
    assert rd.dynamic_loads and all(t.uses_file for t in rd.tyres.values())
    return rd


def _perturbed(rd: ReducedDynamics, rng, forces=(900.0, -600.0)) -> np.ndarray:
    """A state off equilibrium: coordinates and rates perturbed, tyre forces given [N]."""
    x = rd.equilibrium(V).copy()
    nt = len(rd.tyres)
    x[:-nt] += 0.05 * rng.standard_normal(x.size - nt)
    x[-nt:] = forces
    return x


def _loads(rd: ReducedDynamics, x: np.ndarray, tau=None) -> np.ndarray:
    q, u = rd.configuration(x, V)
    tau = np.zeros(rd.vehicle.nv) if tau is None else tau
    return np.asarray(rd.udot(q, u, tau, x[-len(rd.tyres) :])[4]).ravel()


# ------------------------------------------------------------------------------- at rest
def test_dynamic_load_at_rest_is_the_static_load(seed_dynamic):
    """At rest in the equilibrium posture the reactions are the static loads, which
    Pinocchio's constrained dynamics computes independently (normal_loads)."""
    rd = seed_dynamic
    q, _ = rd.configuration(rd.equilibrium(1.0))
    nt = len(rd.tyres)
    Fz = np.asarray(
        rd.udot(q, np.zeros(len(rd.ind_v)), np.zeros(rd.vehicle.nv), np.zeros(nt))[4]
    ).ravel()
    static = rd.normal_loads
    assert static.min() > 100.0
    np.testing.assert_allclose(Fz, static, rtol=1e-12)


# ------------------------------------------------------------------------ the algebraic loop
def test_loop_is_solved_to_rounding(tir_dynamic, rng):
    """With .tir moments the loads the laws read are the reactions those moments produce:
    the reactions graph (one linear solve at the final moments) returns the same loads."""
    rd = tir_dynamic
    for forces in ((900.0, -600.0), (2500.0, -2000.0), (-2500.0, 2000.0)):
        x = _perturbed(rd, rng, forces)
        x[0] = np.sign(forces[0]) * 0.6  # leaned, as in a hard turn
        q, u = rd.configuration(x, V)
        tau, F = np.zeros(rd.vehicle.nv), x[-2:]
        Fz = _loads(rd, x)
        lam = np.asarray(rd.reactions(q, u, tau, F)).ravel()
        np.testing.assert_allclose(Fz, lam[[0, 2]], rtol=1e-13)


def test_newton_converges_where_the_coupling_is_strong():
    """solve_dynamic_loads on a law with a load-dependent moment and a coupling J far
    stronger than a machine's: the residual is rounding."""
    from motorider_pin.tyres.laws import TyreModel
    from motorider_pin.tyres.magic_formula import load_magic_formula

    mf = load_magic_formula(DATA / "MagicFormula61_Parameters.tir")
    law = TyreModel("magic_formula", 1.0, 1.0, 0.1, 0.0, 0.0, mf=mf)
    lam0 = ca.DM([3000.0, 2500.0])
    J = ca.DM([[0.8, -0.5], [0.3, 1.2]])  # [N / N m]
    F, gamma = ca.DM([2500.0, -2000.0]), [0.3, -0.2]
    Fz, _ = solve_dynamic_loads(lam0, J, [law, law], F, gamma)
    m_at = ca.vertcat(*(law.moment(F[k], gamma[k], Fz[k]) for k in range(2)))
    np.testing.assert_allclose(np.asarray(Fz), np.asarray(lam0 + J @ m_at), rtol=1e-14)
    assert float(ca.norm_inf(Fz - lam0)) > 10.0  # the moments move the loads


# ------------------------------------------------------------------------ derivatives, mirror
def test_load_jacobian_matches_finite_differences(tir_dynamic, rng):
    """The exact Jacobian of the loads in the linear state (through the reduced dynamics,
    the rootfinder of the dependent coordinates and the unrolled Newton steps)."""
    rd = tir_dynamic
    x0 = _perturbed(rd, rng)
    xs = ca.MX.sym("x", x0.size)
    q, u = rd.configuration(xs, V)
    Fz = rd.udot(q, u, ca.DM.zeros(rd.vehicle.nv), xs[-2:])[4]
    f = ca.Function("Fz", [xs], [Fz])
    jac = np.asarray(ca.Function("J", [xs], [ca.jacobian(Fz, xs)])(x0))
    fd = central_difference(lambda x: np.asarray(f(x)).ravel(), x0, h=1e-5)
    scale = np.abs(jac).max()
    assert scale > 1.0
    np.testing.assert_allclose(jac, fd, rtol=1e-6, atol=1e-7 * scale)


def test_loads_are_mirror_symmetric(tir_dynamic, rng):
    """Mirroring a state (all of Sharp's states are lateral: they change sign) leaves the
    normal loads unchanged."""
    rd = tir_dynamic
    x = _perturbed(rd, rng)
    np.testing.assert_allclose(_loads(rd, -x), _loads(rd, x), rtol=1e-12)


# --------------------------------------------------------------------------- straight running
def test_straight_running_eigenvalues_do_not_see_dynamic_loads(seed_static, seed_dynamic):
    """First order: the loads are even in the lateral states (mirror symmetry), so their
    derivatives in them vanish, and the lateral force's derivative in the load vanishes at
    zero slip and camber; at constant speed without aerodynamics the loads equal the static
    ones. So the seed motorcycle's straight-running eigenvalues are unchanged."""
    for speed in (5.0, 20.0, 50.0):
        a = np.sort_complex(np.linalg.eigvals(seed_static.linearise(speed).A))
        b = np.sort_complex(np.linalg.eigvals(seed_dynamic.linearise(speed).A))
        np.testing.assert_allclose(b, a, rtol=1e-10, atol=1e-10 * np.abs(a).max())


def test_load_derivatives_in_lateral_states_vanish_straight_not_in_a_turn(tir_dynamic):
    rd = tir_dynamic
    xs = ca.MX.sym("x", len(rd.states))
    q, u = rd.configuration(xs, V)
    Fz = rd.udot(q, u, ca.DM.zeros(rd.vehicle.nv), xs[-2:])[4]
    jac = ca.Function("J", [xs], [ca.jacobian(Fz, xs)])
    straight = np.asarray(jac(rd.equilibrium(V)))
    turn = steady_turn(rd, V, roll=0.5)
    leaned = np.asarray(jac(turn.x))
    assert np.abs(leaned).max() > 1.0  # [N per rad, m/s, N]
    assert np.abs(straight).max() <= 1e-9 * np.abs(leaned).max()


# ------------------------------------------------------------------------------ steady turn
def test_steady_turn_loads_balance_the_machine(seed_dynamic, seed_static):
    """In a steady turn the loads (the model's reactions) satisfy the Newton-Euler
    equations of the whole machine, built independently with Pinocchio: the external
    forces (gravity, ground reactions, lateral forces, moments about the contact normals)
    equal the rates of the centroidal momentum, which turns with the yaw rate Omega:
    dP/dt = Omega e_z x P, dH_G/dt = Omega e_z x H_G. The six equations are solved for the
    four normal and longitudinal reactions by least squares: residual at rounding."""
    rd = seed_dynamic
    turn = steady_turn(rd, V, roll=0.6)
    veh, model = rd.vehicle, rd.vehicle.model
    nl, nr = len(rd.lin_q), len(rd.lin_u)
    F = turn.x[nl + nr :]
    u = np.zeros(len(rd.ind_v))
    u[rd.fwd_u] = V * veh.forward_speed_scale
    u[rd.lin_u] = turn.x[nl : nl + nr]
    # the turn's joint torques: the rider's steer torque, the drive that holds the speed
    tau = np.zeros(veh.nv)
    tau[rd.input_idx] = turn.inputs
    tau[veh.index(veh.forward_speed_joint)] = turn.drive_torque
    ud, v, *_, Fz = (np.asarray(a).ravel() for a in rd.udot(turn.q, u, tau, F))
    assert abs(ud[rd.fwd_u]) <= 1e-9  # the drive holds the wheel's spin
    kin = np.asarray(rd.f_tyre(turn.q, v)[0]).ravel()

    data = model.createData()
    hg = pin.computeCentroidalMomentum(model, data, turn.q, v)
    G = data.com[0].copy()
    mass = pin.computeTotalMass(model)
    Om = np.array([0.0, 0.0, turn.yaw_rate])
    pin.forwardKinematics(model, data, turn.q)
    cols, known = [[], [], [], []], np.zeros(6)
    known[:3] -= mass * np.asarray(model.gravity.linear)  # what the ground must supply...
    known[:3] += np.cross(Om, hg.linear)  # ...plus the momentum's rate
    known[3:] += np.cross(Om, hg.angular)
    ez = np.array([0.0, 0.0, 1.0])
    for k, (wc, tyre) in enumerate(zip(veh.contacts, rd.tyres.values(), strict=True)):
        M = data.oMi[veh.joint_id(wc.joint)]
        R = M.rotation
        p = M.translation + np.array(contact_offset(R, wc), dtype=float)
        a = R[:, 1]
        t = np.array([a[1], -a[0], 0.0]) / np.hypot(a[0], a[1])
        lat = np.array([-t[1], t[0], 0.0])
        moment = float(tyre.moment(F[k], kin[3 * k + 2]))  # the fitted law reads no load
        known[:3] -= F[k] * lat
        known[3:] -= np.cross(p - G, F[k] * lat) + moment * ez
        cols[k] = np.concatenate([ez, np.cross(p - G, ez)])
        cols[2 + k] = np.concatenate([t, np.cross(p - G, t)])
    B = np.array(cols).T
    y, *_ = np.linalg.lstsq(B, known, rcond=None)
    assert np.abs(B @ y - known).max() <= 1e-10 * mass * 9.81
    np.testing.assert_allclose(Fz, y[:2], rtol=1e-9)
    # load transfer is there: the turn's loads are not the static ones
    assert np.abs(Fz - seed_static.normal_loads).max() > 1.0


def test_turn_linearisation_sees_the_load_transfer(seed_dynamic, seed_static):
    """About a steady turn the lateral force's load derivative is not zero (the peak
    D = mu F_z matters off zero slip): the eigenvalues move."""
    lam = {}
    for name, rd in (("static", seed_static), ("dynamic", seed_dynamic)):
        lam[name] = np.sort_complex(
            np.linalg.eigvals(linearise_turn(rd, steady_turn(rd, V, roll=0.6)).A)
        )
    assert np.abs(lam["dynamic"] - lam["static"]).max() > 1e-4


# ------------------------------------------------------------------------ compiled loop, CLI
def test_compiled_plant_matches_the_reduced_graphs(tir_dynamic, rng):
    """closed_loop.plant_sx (sparse Schur complement, SX) solves the same loop."""
    rd = tir_dynamic
    x = _perturbed(rd, rng)
    q, u = rd.configuration(x, V)
    n, nu = rd.vehicle.nv, len(rd.ind_v)
    qs, us, ts, Fs = ca.SX.sym("q", n), ca.SX.sym("u", nu), ca.SX.sym("t", n), ca.SX.sym("F", 2)
    out = plant_sx(rd, qs, us, ts, Fs)
    f = ca.Function("p", [qs, us, ts, Fs], [out["udot"], out["Fdot"], out["reactions"]])
    tau = np.zeros(n)
    udot, Fdot, lam = (np.asarray(a).ravel() for a in f(q, u, tau, x[-2:]))
    _, ud, dF = (np.asarray(a).ravel() for a in rd.ode(q, u, tau, x[-2:], rd.tyre_loads()))
    np.testing.assert_allclose(udot, ud, rtol=1e-9, atol=1e-9 * np.abs(ud).max())
    np.testing.assert_allclose(Fdot, dF, rtol=1e-9, atol=1e-9 * np.abs(dF).max())
    np.testing.assert_allclose(lam[[0, 2]], _loads(rd, x), rtol=1e-10)


def test_eigen_cli_runs_with_dynamic_loads(tmp_path, capsys):
    out = tmp_path / "e.json"
    code = main(
        [
            "eigen",
            "sharp-limebeer2001",
            "--tyre",
            "magic_formula",
            "--tyre-load",
            "dynamic",
            "--speeds",
            "20:40:3",
            "--json",
            str(out),
        ]
    )
    assert code == 0, capsys.readouterr().err
    assert '"tyre_load": "dynamic"' in out.read_text(encoding="utf-8")


# ============================================================================ longitudinal slip
def _slip_set(tmp_path, stiffness: float) -> Path:
    """The seed motorcycle with a longitudinal law (C_kappa about 14.5 F_z per unit slip at
    the rear for stiffness 1e4 N; sigma_kappa 0.1 m)."""
    text = (SETS / "seed-motorcycle.yaml").read_text(encoding="utf-8")
    group = (
        "  tyres_longitudinal:\n"
        f"    rear_stiffness: {stiffness}\n"
        f"    front_stiffness: {stiffness * 458.0 / 688.0}\n"
        "    rear_relaxation_length: 0.1\n"
        "    front_relaxation_length: 0.1\n"
        "    shape: 1.6\n"
    )
    new = text.replace("  handlebar:  ", group + "  handlebar:  ", 1)
    assert new != text
    path = tmp_path / f"slip-{stiffness:g}.yaml"
    path.write_text(new, encoding="utf-8")
    return path


def _fitted_law(kind: str = "magic_formula"):
    from motorider_pin.tyres.laws import TyreModel

    return TyreModel(
        kind,
        9800.0,
        630.0,
        0.2,
        0.0,
        0.0,
        1.4,
        0.0,
        0.6,
        0.0,
        1.1,
        longitudinal_stiffness=1e4,
        longitudinal_relaxation_length=0.1,
        longitudinal_shape=1.6,
    )


def _tir_law():
    from motorider_pin.tyres.laws import TyreModel
    from motorider_pin.tyres.magic_formula import load_magic_formula

    mf = load_magic_formula(DATA / "MagicFormula61_Parameters.tir")
    return TyreModel("magic_formula", 1.0, 1.0, 0.1, 0.0, 0.0, mf=mf)


@pytest.mark.parametrize("law", ["fitted", "linear", "tir"])
def test_combined_slip_reduces_to_pure_slip_exactly(law):
    tyre = {"fitted": _fitted_law, "linear": lambda: _fitted_law("linear"), "tir": _tir_law}[law]()
    Fz = 3000.0
    for alpha, gamma in ((0.05, 0.0), (-0.1, 0.3), (0.0, 0.4)):
        Fx, Fy = (float(f) for f in tyre.combined_forces(0.0, alpha, gamma, Fz))
        assert Fx == 0.0 and Fy == float(tyre.steady_force(alpha, gamma, Fz))
    for kappa in (0.02, -0.1, 0.3):
        Fx, Fy = (float(f) for f in tyre.combined_forces(kappa, 0.0, 0.0, Fz))
        if law == "tir":  # the file's pure Fx0, odd part in kappa
            pure = 0.5 * (
                tyre.mf.longitudinal_force(kappa, 0.0, Fz)
                - tyre.mf.longitudinal_force(-kappa, 0.0, Fz)
            )
        else:
            pure = float(tyre.longitudinal_force(kappa, 0.0, Fz))
        assert Fx == pure and Fy == 0.0
        assert abs(Fx) > 0.0
    # combined slip takes lateral grip away (friction ellipse / MF's G_yk <= 1)
    if law != "linear":
        Fy0 = float(tyre.steady_force(0.08, 0.2, Fz))
        Fy = [float(tyre.combined_forces(k, 0.08, 0.2, Fz)[1]) for k in (0.05, 0.1, 0.2)]
        assert abs(Fy0) > abs(Fy[0]) > abs(Fy[1]) > abs(Fy[2]) > 0.0


def test_combined_slip_slope_is_the_longitudinal_stiffness():
    """AD slope of the fitted law at zero slip vs its parameter, and vs finite differences."""
    tyre = _fitted_law()
    k = ca.SX.sym("k")
    Fx = tyre.combined_forces(k, 0.0, 0.0, 700.0)[0]
    slope = float(ca.Function("s", [k], [ca.jacobian(Fx, k)])(0.0))
    assert slope == pytest.approx(1e4, rel=1e-14)
    fd = (
        float(tyre.longitudinal_force(1e-7, 0.0, 700.0))
        - float(tyre.longitudinal_force(-1e-7, 0.0, 700.0))
    ) / 2e-7
    assert fd == pytest.approx(slope, rel=1e-7)


def test_stiff_longitudinal_tyre_tends_to_rolling_at_first_order(tmp_path):
    """The slip model's straight-running eigenvalues approach the rolling model's as the
    longitudinal stiffness grows: the error falls tenfold per decade (first order)."""
    V = 20.0
    rolling = _seed("static")
    ref = np.linalg.eigvals(rolling.linearise(V).A)
    errors = []
    for C in (1e5, 1e6, 1e7):
        rd = ReducedDynamics(
            build_vehicle(
                _slip_set(tmp_path, C), rider="rigid", tyre="magic_formula", tyre_slip="combined"
            )
        )
        lam = np.linalg.eigvals(rd.linearise(V).A)
        errors.append(max(np.min(np.abs(lam - r)) for r in ref))
    assert errors[2] < 0.02 * np.abs(ref).max()
    for coarse, fine in itertools.pairwise(errors):
        assert 8.0 < coarse / fine < 12.0, errors  # measured 9.9, 10.0


def test_slip_model_states_and_straight_running(tmp_path):
    rd = ReducedDynamics(
        build_vehicle(
            _slip_set(tmp_path, 1e4), rider="rigid", tyre="magic_formula", tyre_slip="combined"
        )
    )
    assert rd.slip and rd.n_forces == 4
    for name in (
        "forward_velocity",
        "front_wheel_rate",
        "rear_longitudinal_force",
        "front_longitudinal_force",
    ):
        assert name in rd.states
    x = rd.equilibrium(V)
    assert np.abs(x[-4:]).max() == 0.0  # no slip, no force when running free
    out = rd.linear_function(
        x=x, V=V, f=np.zeros(len(rd.input_idx)), fq=np.zeros(len(rd.lin_q)), Fz=rd.tyre_loads()
    )
    assert abs(float(out["drive"])) <= 1e-9
    # the loads are the rolling model's at rest
    np.testing.assert_allclose(rd.normal_loads, _seed("static").normal_loads, rtol=1e-12)
    # the sweep names the lateral modes as rolling does (energy shares with F_x states)
    from motorider_pin.stability.eigen_sweep import eigen_sweep

    labels = set(eigen_sweep(rd, np.array([10.0, 30.0])).labels)
    assert {"weave", "wobble", "capsize"} <= labels


def test_slip_leaves_the_lateral_modes_unchanged(tmp_path):
    """Longitudinal slip is in-plane: by mirror symmetry the lateral modes of straight running
    (eigenvectors without in-plane components) are the rolling model's, at any stiffness,
    while the in-plane ones (suspension, now with the forward speed) move."""
    rolling = _seed("static")
    slip = ReducedDynamics(
        build_vehicle(
            _slip_set(tmp_path, 1e4), rider="rigid", tyre="magic_formula", tyre_slip="combined"
        )
    )
    lam_r, vec_r = np.linalg.eig(rolling.linearise(V).A)
    lam_s = np.linalg.eigvals(slip.linearise(V).A)
    in_plane = [k for k, s in enumerate(rolling.states) if "suspension" in s]
    lateral = np.abs(vec_r[in_plane]).max(axis=0) <= 1e-9 * np.abs(vec_r).max(axis=0)
    assert 0 < lateral.sum() < len(lam_r)
    scale = np.abs(lam_r).max()
    for lam, is_lateral in zip(lam_r, lateral, strict=True):
        gap = np.min(np.abs(lam_s - lam))
        assert gap <= 1e-9 * scale if is_lateral else gap > 1e-3 * scale


def test_compiled_plant_with_slip_matches_the_reduced_graphs(tmp_path, rng):
    rd = ReducedDynamics(
        build_vehicle(
            _slip_set(tmp_path, 1e4), rider="rigid", tyre="magic_formula", tyre_slip="combined"
        )
    )
    x = rd.equilibrium(V).copy()
    x[:-4] += 0.02 * rng.standard_normal(x.size - 4)
    x[-4:] = [300.0, -200.0, 150.0, -250.0]
    q, u = rd.configuration(x, V)
    n, nu = rd.vehicle.nv, len(rd.ind_v)
    qs, us, ts, Fs = ca.SX.sym("q", n), ca.SX.sym("u", nu), ca.SX.sym("t", n), ca.SX.sym("F", 4)
    out = plant_sx(rd, qs, us, ts, Fs)
    f = ca.Function("p", [qs, us, ts, Fs], [out["udot"], out["Fdot"]])
    tau = np.zeros(n)
    tau[rd.vehicle.index("front_wheel")] = -80.0  # a brake torque acts through the tyre
    udot, Fdot = (np.asarray(a).ravel() for a in f(q, u, tau, x[-4:]))
    _, ud, dF = (np.asarray(a).ravel() for a in rd.ode(q, u, tau, x[-4:], rd.tyre_loads()))
    np.testing.assert_allclose(udot, ud, rtol=1e-9, atol=1e-9 * np.abs(ud).max())
    np.testing.assert_allclose(Fdot, dF, rtol=1e-9, atol=1e-9 * np.abs(dF).max())


def test_braking_run_tends_to_rolling_at_first_order(tmp_path):
    """A front brake torque of 100 N m (a joint torque on the wheel's spin joint, the same
    input in both contact models) with a roll perturbation, 1 s at 20 m/s, linear laws:
    the slip model's roll history approaches the rolling model's, tenfold per decade of
    longitudinal stiffness. (With the magic formula the friction ellipse takes lateral grip
    away under braking, which rolling does not model: no such limit.)"""
    from motorider_pin.simulation.maneuvers import Maneuver
    from motorider_pin.simulation.reference import simulate

    brake = Maneuver(
        "brake",
        lambda t: (0.0, 0.0),
        disturbance=lambda t: {"front_wheel": -100.0},
        initial_roll_rate=0.1,
        controlled=False,
    )
    ref = simulate(_seed_linear(None), brake, V, 1.0)
    roll = ref.q[:, ref.q_names.index("roll")]
    assert ref.completed and ref.signals["forward_speed"][-1] < V - 1.0  # it brakes
    errors = []
    for C in (1e5, 1e6):
        run = simulate(_seed_linear(_slip_set(tmp_path, C)), brake, V, 1.0)
        assert run.completed
        errors.append(np.abs(run.q[:, ref.q_names.index("roll")] - roll).max())
    assert errors[1] < 1e-3 * np.abs(roll).max()
    assert 8.0 < errors[0] / errors[1] < 12.0, errors  # measured 10.0


def _seed_linear(path) -> ReducedDynamics:
    if path is None:
        return ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid", tyre="linear"))
    return ReducedDynamics(build_vehicle(path, rider="rigid", tyre="linear", tyre_slip="combined"))


def test_slip_option_errors(tmp_path, capsys):
    from motorider_pin.params import ParameterError

    with pytest.raises(ParameterError, match="tyre_slip: combined needs the longitudinal"):
        build_vehicle("seed-motorcycle", tyre="magic_formula", tyre_slip="combined")
    with pytest.raises(ParameterError, match="tyre_slip: combined needs a tyre model"):
        build_vehicle(_slip_set(tmp_path, 1e4), tyre="rigid", tyre_slip="combined")
    args = "eigen seed-motorcycle --rider rigid --tyre linear --tyre-slip combined"
    assert main([*args.split(), "--speeds", "5:10:2"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "tyre_slip: combined needs the longitudinal" in err, err


def test_steady_turn_with_slip_tends_to_rolling_at_first_order(tmp_path):
    """A steady turn (20 m/s, 0.5 rad, linear laws): the slip model's steer torque tends to
    the rolling model's, tenfold per decade of stiffness; the rear tyre drives (F_x > 0)."""
    ref = steady_turn(_seed_linear(None), V, roll=0.5)
    errors = []
    for C in (1e4, 1e5):
        turn = steady_turn(_seed_linear(_slip_set(tmp_path, C)), V, roll=0.5)
        assert turn.state("rear_longitudinal_force") > 1.0  # against the cornering drag
        errors.append(abs(turn.steer_torque - ref.steer_torque))
    assert errors[1] < 1e-4 * abs(ref.steer_torque)
    assert 9.0 < errors[0] / errors[1] < 11.0, errors  # measured 10.0


def test_parametric_slip_model_matches_an_exact_build(tmp_path):
    """Graphs built once (ParametricModel) at another longitudinal stiffness: the same
    linearisation as a model built at that point."""
    from motorider_pin.model.parametric import ParametricModel

    def build(C):
        return build_vehicle(
            _slip_set(tmp_path, C), rider="rigid", tyre="magic_formula", tyre_slip="combined"
        )

    template = build(1e4)
    fast = ReducedDynamics(template, ParametricModel(template))
    point = build(3e4).parameters
    A_fast = fast.at(point).linearise(V).A
    A_exact = ReducedDynamics(build(3e4)).linearise(V).A
    np.testing.assert_allclose(A_fast, A_exact, rtol=1e-9, atol=1e-9 * np.abs(A_exact).max())
    assert np.abs(A_fast - fast.linearise(V).A).max() > 1.0  # the stiffness is a parameter


def test_radial_tyre_load_is_the_tyre_spring_force(rng):
    """With radial compliance (Sharp & Limebeer 2001: tyre springs) the dynamic load is the
    massless tread's balance: the spring-damper force over the cosine of the camber."""
    rd = ReducedDynamics(
        build_vehicle("sharp-limebeer2001", tyre="magic_formula", tyre_load="dynamic")
    )
    veh = rd.vehicle
    x = rd.equilibrium(30.0).copy()
    x[:-2] += 0.003 * rng.standard_normal(x.size - 2)
    x[-2:] = [700.0, -400.0]
    q, u = rd.configuration(x, 30.0)
    v = np.asarray(rd.velocity(q, u)).ravel()
    Fz = np.asarray(rd.udot(q, u, np.zeros(veh.nv), x[-2:])[4]).ravel()
    data = veh.model.createData()
    pin.forwardKinematics(veh.model, data, q)
    passive = veh.passive_forces(q, v)
    for k, wc in enumerate(veh.contacts):
        spring = -passive[veh.index(wc.tread)]  # K delta + C delta_dot [N]
        a_z = data.oMi[veh.joint_id(wc.joint)].rotation[2, 1]
        assert Fz[k] > 100.0
        assert Fz[k] == pytest.approx(spring / np.sqrt(1.0 - a_z**2), rel=1e-12)
