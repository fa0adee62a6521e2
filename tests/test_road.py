"""Roads (motorider_pin.model.road, contact.surface_contact): file checks, flat-road results
unchanged, slope and bank as rotated gravity, banked turns, the contact on a profile (exact
derivatives, on-surface contact), energy over a bump, the ISO 8608 spectrum, the CLI."""

from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest
from conftest import FD_ATOL, FD_RTOL, REPO, central_difference

from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.contact import surface_contact
from motorider_pin.model.road import ISO8608_CLASSES, Road, load_road, parse_road_text
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import ParameterError
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate
from motorider_pin.simulation.result import SimulationResult
from motorider_pin.stability.turning import steady_turn

ROADS = REPO / "examples" / "roads"
# A 5 mm bump close to the start: the wheels reach it before the passive capsize grows.
NEAR_BUMP = """profile:
  station: [-10.0, 2.0, 3.0, 4.0, 40.0]
  height:  [0.0, 0.0, 0.005, 0.0, 0.0]
source: test
"""


def _eig(rd: ReducedDynamics, speed: float) -> np.ndarray:
    return np.sort_complex(np.linalg.eigvals(rd.linearise(speed).A))


# ----------------------------------------------------------------------------- the file
@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("slpoe: 0.1\nsource: s\n", ":1: unknown road key 'slpoe' (did you mean 'slope'?)"),
        ("source: s\nprofile:\n  station: [0, 2, 1]\n  height: [0, 0, 0]\n",
         ":3: 'profile.station' must be strictly increasing: station 3 (1 m) does not come "
         "after station 2 (2 m)"),
        ("source: s\nprofile:\n  station: [0, 1]\n  height: [0, .nan]\n",
         ":4: road key 'profile.height' must be finite"),
        ("source: s\nbank: steep\n", ":2: road key 'bank' must be a number"),
        ("source: s\nprofile:\n  station: [0, 1]\n  hieght: [0, 0]\n",
         ":4: unknown road key 'profile.hieght' (did you mean 'height'?)"),
        ("slope: 0.1\n", "needs 'source'"),
        ("source: s\nbank: 2.0\n", ":2: road key 'bank' must lie in (-pi/2, pi/2)"),
        ("source: s\nrandom: {class: Z, seed: 1, length: 10, spacing: 0.1}\n",
         "'random.class' must be an ISO 8608 class A..H"),
        ("source: s\nprofile:\n  station: [0, 1, 2]\n  height: [0, 0]\n",
         ":4: 'profile.height' has 2 values for 3 stations"),
    ],
)
def test_bad_road_files_exit_2_with_file_and_line(tmp_path, capsys, text, pattern):
    path = tmp_path / "road.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=None) as exc:
        load_road(path)
    assert str(path) in str(exc.value) and pattern in str(exc.value)
    # The CLI: exit 2, one line, before building anything.
    assert main(["eigen", "benchmark", "--road", str(path), "--speeds", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and pattern in err and "Traceback" not in err


def test_shipped_roads_read():
    for name in ("slope5", "bank20", "bump", "iso8608_b"):
        road = load_road(ROADS / f"{name}.yaml")
        assert road.source
    assert load_road(ROADS / "slope5.yaml").slope == 0.05
    assert math.isclose(load_road(ROADS / "bank20.yaml").bank, math.radians(20.0))


def test_profile_interpolates_smoothly_with_exact_derivatives():
    road = load_road(ROADS / "bump.yaml")
    st, h = road.station, road.height
    assert np.allclose(road.surface(st, 0 * st), h, atol=1e-15)
    # C2 at the stations (zero curvature there by construction), and no overshoot.
    x = np.linspace(-20.0, 50.0, 7001)
    z = road.surface(x, 0 * x)
    assert z.min() >= -1e-15 and z.max() <= 0.02 + 1e-15
    for xs in (10.37, 10.9, 11.0, 11.6):
        f = lambda p: np.atleast_1d(road.surface(p[0], p[1]))  # noqa: E731
        _, grad, hess = road.derivatives(xs, 0.3)
        assert np.allclose(grad, central_difference(f, np.array([xs, 0.3]))[0],
                           rtol=FD_RTOL, atol=FD_ATOL)
        g = lambda p: road.derivatives(p[0], p[1])[1]  # noqa: E731
        assert np.allclose(hess, central_difference(g, np.array([xs, 0.3])),
                           rtol=1e-6, atol=1e-6)


def test_iso8608_realisation_has_the_class_spectrum():
    """The harmonic series' periodogram over one period is the class PSD at each harmonic."""
    road = Road(random={"class": "C", "seed": 7, "length": 50.0, "spacing": 0.25},
                source="test")
    n_samples = 1024
    x = np.arange(n_samples) * 50.0 / n_samples
    spectrum = np.fft.rfft(road.surface(x, 0 * x)) / n_samples
    k = np.arange(1, 101)
    psd = 2.0 * np.abs(spectrum[k]) ** 2 * 50.0  # one-sided, [m^3]: A^2 / (2 dn)
    n = k / 50.0
    assert np.allclose(psd, ISO8608_CLASSES["C"] * (n / 0.1) ** -2.0, rtol=1e-9)
    assert np.abs(spectrum[101:]).max() < 1e-12  # nothing beyond 1 / (2 spacing)


# ----------------------------------------------------------------------------- flat road
@pytest.mark.parametrize("name", ["benchmark", "seed-motorcycle", "sharp-limebeer2001"])
def test_zero_road_leaves_results_unchanged(name):
    """Benchmark; seed motorcycle (rigid rider); Sharp & Limebeer 2001 (crowned tyres with
    radial springs, magic formula, aerodynamics)."""
    kw = {"rider": "rigid", "tyre": "magic_formula"} if name != "benchmark" else {}
    if name == "seed-motorcycle":
        kw = {"rider": "rigid"}
    base = ReducedDynamics(build_vehicle(name, **kw))
    zero = parse_road_text("slope: 0\nbank: 0\nsource: test\n")
    veh = build_vehicle(name, road=zero, **kw)
    assert veh.road is None  # a flat road is no road: the flat code path
    same = ReducedDynamics(veh)
    assert np.abs(_eig(base, 5.0) - _eig(same, 5.0)).max() <= 1e-12
    # A zero profile goes through the surface contact and gives the same numbers.
    profile = parse_road_text("profile: {station: [-5, 0, 5], height: [0, 0, 0]}\nsource: t")
    on = ReducedDynamics(build_vehicle(name, road=profile, **kw))
    lam0, lam1 = _eig(base, 5.0), _eig(on, 5.0)
    assert np.abs(lam0 - lam1).max() <= 1e-12 * np.abs(lam0).max()
    assert on.drive_torque(5.0) == pytest.approx(base.drive_torque(5.0), rel=1e-12, abs=1e-12)
    assert np.allclose(on.tyre_loads(), base.tyre_loads(), rtol=1e-12)


# ----------------------------------------------------------------------------- slope, bank
@pytest.mark.parametrize("name", ["benchmark", "seed-motorcycle"])
def test_drive_torque_on_a_slope_is_m_g_sin_theta_r(name):
    veh = build_vehicle(name, road=load_road(ROADS / "slope5.yaml"))
    rd = ReducedDynamics(veh)
    theta = math.atan(0.05)
    expected = veh.total_mass() * veh.vp.gravity * math.sin(theta) * veh.vp.rear_wheel.radius
    assert rd.drive_torque(5.0) == pytest.approx(expected, rel=1e-12)
    if name == "benchmark":  # downhill: a brake torque (the biomechanical rider is slow)
        down = build_vehicle(name, road=Road(slope=-0.05, source="t"))
        assert ReducedDynamics(down).drive_torque(5.0) == pytest.approx(-expected, rel=1e-12)


def test_knife_edge_bicycle_on_a_bank_runs_upright_in_the_world():
    """A knife-edge bicycle upright in the world touches a laterally tilted plane at the same
    rim points as level ground: same equilibrium (roll = -bank, no steer, no torque) and the
    same eigenvalues."""
    flat = ReducedDynamics(build_vehicle("benchmark"))
    bank = load_road(ROADS / "bank20.yaml")
    rd = ReducedDynamics(build_vehicle("benchmark", road=bank))
    x = rd.equilibrium(5.0)
    assert x[rd.coordinates.index("roll")] == pytest.approx(-bank.bank, abs=1e-12)
    assert abs(x[rd.coordinates.index("steer")]) < 1e-12
    assert np.abs(rd.equilibrium_inputs(5.0)).max() < 1e-10
    for v in (0.0, 3.0, 5.0, 8.0):
        assert np.abs(_eig(flat, v) - _eig(rd, v)).max() < 1e-9


CROWNS = {"rear_wheel.crown_radius": 0.07, "front_wheel.crown_radius": 0.05}


def test_banked_straight_run_with_tyres_is_mirror_symmetric():
    """Sharp & Limebeer 2001 (linear tyres): on a bank the machine runs straight crabbing,
    its tyres' side forces carrying the bank's lateral gravity; the mirror bank mirrors it."""
    out = {}
    for sign in (1.0, -1.0):
        rd = ReducedDynamics(build_vehicle("sharp-limebeer2001",
                                           road=Road(bank=sign * 0.2, source="t")))
        out[sign] = (rd.equilibrium(20.0), rd.equilibrium_inputs(20.0), _eig(rd, 20.0))
    states = rd.states
    lateral = [states.index(s) for s in ("roll", "steer", "frame_twist", "lateral_velocity",
                                         "rear_lateral_force", "front_lateral_force")]
    in_plane = [states.index(s) for s in ("front_suspension", "rear_suspension")]
    x, y = out[1.0][0], out[-1.0][0]
    assert np.allclose(x[lateral], -y[lateral], rtol=1e-9, atol=1e-12)
    assert np.allclose(x[in_plane], y[in_plane], rtol=1e-9, atol=1e-12)
    assert np.allclose(out[1.0][1], -out[-1.0][1], rtol=1e-9, atol=1e-12)
    assert states.index("yaw_rate") is not None and abs(x[states.index("yaw_rate")]) < 1e-12
    veh = rd.vehicle
    side = x[states.index("rear_lateral_force")] + x[states.index("front_lateral_force")]
    # The side forces carry the bank's lateral gravity m g sin(bank), up to the steered front
    # wheel's heading (its lateral axis and longitudinal force turn by about the steer angle).
    assert side == pytest.approx(veh.total_mass() * veh.vp.gravity * math.sin(0.2), rel=0.005)
    assert np.abs(out[1.0][2] - out[-1.0][2]).max() < 1e-8 * np.abs(out[1.0][2]).max()


def test_banked_straight_run_of_the_motorcycle_is_mirror_symmetric():
    """Seed motorcycle (rigid rider, crowned tyres): on a bank it needs lean on the road and
    a steer torque; the mirrored bank mirrors them, and the eigenvalues agree."""
    out = {}
    for sign in (1.0, -1.0):
        rd = ReducedDynamics(build_vehicle("seed-motorcycle", CROWNS, rider="rigid",
                                           road=Road(bank=sign * 0.2, source="t")))
        x, f = rd.equilibrium(10.0), rd.equilibrium_inputs(10.0)
        out[sign] = (x[: len(rd.coordinates)], f, _eig(rd, 10.0), rd)
    rd = out[1.0][3]
    roll, steer = rd.coordinates.index("roll"), rd.coordinates.index("steer")
    torque = list(rd.vehicle.inputs).index("steer_torque")
    # The crowns move the contacts inwards: more lean than the bank, and a steer torque.
    assert out[1.0][0][roll] < -0.21 and abs(out[1.0][1][torque]) > 0.5
    lateral = [roll, steer]
    assert np.allclose(out[1.0][0][lateral], -out[-1.0][0][lateral], atol=1e-12)
    in_plane = [k for k, c in enumerate(rd.coordinates) if c.endswith("suspension")]
    assert np.allclose(out[1.0][0][in_plane], out[-1.0][0][in_plane], atol=1e-12)
    assert out[1.0][1][torque] == pytest.approx(-out[-1.0][1][torque], rel=1e-10)
    assert np.abs(out[1.0][2] - out[-1.0][2]).max() < 1e-8 * np.abs(out[1.0][2]).max()


def test_banked_turn_lean_on_the_road_vanishes_at_the_ideal_bank():
    """Right turn, horizontal radius R: in the road frame a turn of radius R / cos(bank).
    The lean on the road follows the point-mass law tan(lean) = V^2/(g R) - tan(bank) up to
    the gyroscopic correction and vanishes with it as the bank nears atan(V^2/(g R))."""
    V, R, g = 10.0, 30.0, 9.81
    ideal = math.atan(V**2 / (g * R))

    def lean(bank: float, overrides=None) -> float:
        rd = ReducedDynamics(build_vehicle("benchmark", overrides,
                                           road=Road(bank=bank, source="t")))
        return steady_turn(rd, V, radius=-R / math.cos(bank)).roll

    banks = [0.0, 0.5 * ideal, 0.9 * ideal, ideal]
    leans = [lean(b) for b in banks]
    point_mass = [math.atan(V**2 / (g * R) - math.tan(b)) for b in banks]
    assert np.all(np.diff(np.abs(leans)) < 0)
    assert np.allclose(leans, point_mass, atol=math.radians(0.3))
    assert abs(leans[-1]) < 0.015 * leans[0]
    # Most of what is left is the wheels' gyroscopic moment: without wheel inertia it shrinks.
    light = {"IRyy": 1e-6, "IFyy": 1e-6, "IRxx": 1e-6, "IFxx": 1e-6}
    assert abs(lean(ideal, light)) < 0.3 * abs(leans[-1])


# ----------------------------------------------------------------------------- the contact
@pytest.fixture(scope="module")
def bump_rd():
    return ReducedDynamics(build_vehicle("benchmark", road=parse_road_text(NEAR_BUMP)))


def _on_bump(rd, x_rear: float) -> np.ndarray:
    """A configuration with the rear wheel on the bump, leaned and steered, on the surface."""
    veh = rd.vehicle
    q = veh.q0.copy()
    q[veh.index("x")], q[veh.index("y")], q[veh.index("yaw")] = x_rear, 0.3, 0.1
    q[veh.index("roll")], q[veh.index("steer")] = 0.2, 0.3
    dep = veh.indices(veh.dependent_coordinates)
    q[dep] = np.asarray(rd.dependent(q[dep], q)).ravel()
    return q


def test_contact_lies_on_the_surface_with_its_normal(bump_rd):
    """At a configuration satisfying the holonomic constraints, the contact point computed
    by surface_contact lies on the surface (to rounding) and its normal is the surface's
    normal there: the tangent-plane fixed point is the exact contact."""
    rd, veh = bump_rd, bump_rd.vehicle
    road = veh.road
    q = _on_bump(rd, 2.4)
    assert np.abs(np.asarray(rd.f_holonomic(q))).max() < 1e-13
    qs = ca.SX.sym("q", veh.nv)
    for wc in veh.contacts:
        R, p = rd.twin.joint_placements(qs)[veh.joint_id(wc.joint)]
        off, gap, n = surface_contact(R, p, wc.radius - wc.crown_radius, wc.crown_radius,
                                      road.surface)
        f = ca.Function("c", [qs], [p + off, gap, n])
        point, gap_v, normal = (np.asarray(v).ravel() for v in f(q))
        assert abs(gap_v) < 1e-13
        h, grad, _ = road.derivatives(point[0], point[1])
        assert point[2] == pytest.approx(h, abs=1e-13)
        expected = np.array([-grad[0], -grad[1], 1.0]) / math.hypot(1.0, *grad)
        assert np.allclose(normal, expected, atol=1e-13)


def test_contact_jacobians_match_finite_differences(bump_rd, rng):
    rd = bump_rd
    q = _on_bump(rd, 2.6) + 1e-3 * rng.standard_normal(rd.vehicle.nv)
    v = rng.standard_normal(rd.vehicle.nv)
    f_hol = lambda x: np.asarray(rd.f_holonomic(x)).ravel()  # noqa: E731
    G = np.asarray(ca.Function("J", [s := ca.MX.sym("q", rd.vehicle.nv)],
                               [ca.jacobian(rd.f_holonomic(s), s)])(q))
    assert np.allclose(G, central_difference(f_hol, q), rtol=FD_RTOL, atol=FD_ATOL)
    # The normal rows of A are the holonomic gaps' gradients (rows 2 and 5 on rigid rolling).
    A, drift = (np.asarray(m) for m in rd.f_constraint(q, v))
    assert np.allclose(A[[2, 5], :], G[:2, :], rtol=1e-12, atol=1e-12)
    # The drift is (dA/dt) v.
    dA = central_difference(lambda x: np.asarray(rd.f_constraint(x, v)[0]) @ v, q)
    assert np.allclose(drift.ravel(), dA @ v, rtol=1e-6, atol=1e-6)


def test_mirrored_profile_point_gives_mirrored_contact(bump_rd):
    """A profile without lateral slope is mirror-symmetric in y: mirrored configurations
    (y, yaw, roll, steer negated) have the same gaps."""
    rd, veh = bump_rd, bump_rd.vehicle
    q = _on_bump(rd, 2.5)
    m = q.copy()
    for c in ("y", "yaw", "roll", "steer"):
        m[veh.index(c)] = -q[veh.index(c)]
    assert np.allclose(np.asarray(rd.f_holonomic(q)), np.asarray(rd.f_holonomic(m)),
                       atol=1e-15)


# ----------------------------------------------------------------------------- energy
def test_undamped_run_over_a_bump_conserves_energy():
    """Seed motorcycle, rigid rider, suspension and arm damping 0, passive over a 5 mm bump:
    the suspension moves, and the energy drift falls with the integrator tolerance."""
    undamped = {"suspension.front_damping": 0.0, "suspension.rear_damping": 0.0,
                "rider.arm_damping": 0.0}
    veh = build_vehicle("seed-motorcycle", undamped, rider="rigid",
                        road=parse_road_text(NEAR_BUMP))
    rd = ReducedDynamics(veh)
    drift = {}
    for rtol in (1e-6, 1e-8):
        run = simulate(rd, MANEUVERS["passive"](), 6.0, 1.0, rtol=rtol, atol=1e-2 * rtol)
        assert run.completed
        drift[rtol] = float(np.ptp(run.energy))
    stroke = np.ptp(run.q[:, veh.index("front_suspension")])
    assert stroke > 0.003  # the bump excited the suspension (the static sag stays put)
    assert drift[1e-8] < 1e-7 * run.energy[0]
    assert drift[1e-8] < 0.05 * drift[1e-6]


# ----------------------------------------------------------------------------- the CLI
def test_cli_eigen_on_a_banked_road(tmp_path, capsys):
    out = tmp_path / "e.json"
    assert main(["eigen", "benchmark", "--road", str(ROADS / "bank20.yaml"), "--speeds",
                 "1:9:5", "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["road"]["bank"] == pytest.approx(math.radians(20.0))
    assert res["equilibrium"]["roll"] == pytest.approx(-math.radians(20.0), abs=1e-12)
    assert main(["eigen", "benchmark", "--road", str(ROADS / "bump.yaml")]) == 2
    assert "a profile is not an equilibrium" in capsys.readouterr().err


def test_cli_simulate_and_animate_on_a_bump(tmp_path, capsys):
    road = tmp_path / "near.yaml"
    road.write_text(NEAR_BUMP)
    run = tmp_path / "run.npz"
    assert main(["simulate", "benchmark", "--maneuver", "passive", "--speed", "5",
                 "--duration", "1", "--road", str(road), "--out", str(run)]) == 0
    html = tmp_path / "run.html"
    assert main(["animate", str(run), "--road", str(road), "--out", str(html)]) == 0
    from motorider_pin.viz.scene import read_manifest

    assert "profile of 5 stations" in read_manifest(html.read_text())["road"]
    # The run file keeps the road (animate draws it without --road) and each contact's path
    # on it: the contact point lies on the surface, the front wheel rides over the bump.
    kept = tmp_path / "kept.html"
    assert main(["animate", str(run), "--out", str(kept)]) == 0
    assert "profile of 5 stations" in read_manifest(kept.read_text())["road"]
    result = SimulationResult.load(run)
    back = parse_road_text(result.road, "run file")
    xs = np.linspace(-10.0, 40.0, 501)
    np.testing.assert_array_equal(back.surface(xs, 0.0 * xs), load_road(road).surface(xs, 0 * xs))
    for end in ("rear", "front"):
        x, y, z = (result.signals[f"{end}_contact_{a}"] for a in "xyz")
        np.testing.assert_allclose(z, back.surface(x, y), atol=1e-9)
    assert result.signals["front_contact_z"].max() == pytest.approx(0.005, rel=1e-3)
    from motorider_pin.viz.plots import plot_run

    labels = [a.get_ylabel() for a in plot_run(result, tmp_path / "run.png").axes]
    assert {"contact forces [N]", "road height under the wheel [m]"} <= set(labels)
    snap = tmp_path / "snap.html"
    assert main(["snapshot", "benchmark", "--road", str(ROADS / "bump.yaml"),
                 "--out", str(snap)]) == 0
    assert "profile" in read_manifest(snap.read_text())["road"]


@pytest.mark.parametrize("name", ["slope5", "bank20", "bump", "iso8608_b"])
def test_road_file_text_round_trips(name):
    """``Road.to_yaml`` (what the run file keeps) reads back to the same road, exactly."""
    road = load_road(ROADS / f"{name}.yaml")
    back = parse_road_text(road.to_yaml(), "back")
    assert (back.slope, back.bank, back.source) == (road.slope, road.bank, road.source)
    x, y = np.linspace(-20.0, 120.0, 1401), np.linspace(-1.0, 1.0, 1401)
    np.testing.assert_array_equal(back.surface(x, y), road.surface(x, y))


def test_banked_turns_script_runs(tmp_path, capsys):
    import importlib.util

    spec = importlib.util.spec_from_file_location("banked_turns",
                                                  REPO / "analysis" / "banked_turns.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out, data = tmp_path / "banked.png", tmp_path / "banked.json"
    assert module.main(["--banks", "0:20:3", "--out", str(out), "--json", str(data)]) == 0
    assert out.stat().st_size > 10_000
    res = json.loads(data.read_text())
    assert abs(res["lean_on_road_rad"][-1]) < 0.1 * res["lean_on_road_rad"][0]


def test_straight_run_up_a_slope_holds_the_predicted_drive_torque():
    """``simulate --maneuver straight`` up 5 %: the speed controller starts at the linear
    model's drive torque m g sin(theta) r_R (its integral state), and the run holds it and
    the speed from the first sample on."""
    veh = build_vehicle("seed-motorcycle", rider="rigid", road=load_road(ROADS / "slope5.yaml"))
    rd = ReducedDynamics(veh)
    from motorider_pin.control.gains import ControlGains, default_gains_path

    gains = ControlGains.from_file(default_gains_path(veh)).at(10.0)
    run = simulate(rd, MANEUVERS["straight"](), 10.0, 3.0, gains=gains)
    assert run.completed
    expected = veh.total_mass() * veh.vp.gravity * math.sin(math.atan(0.05)) * 0.3
    assert rd.drive_torque(10.0) == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(run.tau[:, veh.index("rear_wheel")], expected, rtol=1e-6)
    np.testing.assert_allclose(run.signals["forward_speed"], 10.0, rtol=1e-8)


def test_lateral_slope_is_a_tilted_surface_under_vertical_gravity():
    """A constant lateral slope tilts the surface, not gravity: the knife-edge benchmark,
    upright in the world, touches it at the same rim points as level ground (the surface
    contact's counterpart of the bank test): same eigenvalues."""
    road = parse_road_text("profile:\n  station: [-50, 50]\n  height: [0, 0]\n"
                           "  lateral_slope: [0.2, 0.2]\nsource: t")
    flat = ReducedDynamics(build_vehicle("benchmark"))
    rd = ReducedDynamics(build_vehicle("benchmark", road=road))
    x = rd.equilibrium(5.0)
    assert np.abs(x[: len(rd.coordinates)]).max() < 1e-12
    for v in (2.0, 5.0, 8.0):
        assert np.abs(_eig(flat, v) - _eig(rd, v)).max() < 1e-9


def test_zero_profile_with_combined_slip_and_dynamic_loads(tmp_path):
    """The surface rows with longitudinal slip (the heading row becomes the slip velocity)
    and dynamic tyre loads: the seed motorcycle on a zero profile is the level one."""
    text = (REPO / "motorider_pin" / "data" / "seed-motorcycle.yaml").read_text()
    group = ("  tyres_longitudinal:\n    rear_stiffness: 1e4\n    front_stiffness: 6657\n"
             "    rear_relaxation_length: 0.1\n    front_relaxation_length: 0.1\n"
             "    shape: 1.6\n")
    path = tmp_path / "slip.yaml"
    path.write_text(text.replace("  handlebar:  ", group + "  handlebar:  ", 1))
    kw = {"rider": "rigid", "tyre": "magic_formula", "tyre_slip": "combined",
          "tyre_load": "dynamic"}
    profile = parse_road_text("profile: {station: [-5, 0, 5], height: [0, 0, 0]}\nsource: t")
    base = ReducedDynamics(build_vehicle(path, **kw))
    on = ReducedDynamics(build_vehicle(path, road=profile, **kw))
    lam0, lam1 = _eig(base, 10.0), _eig(on, 10.0)
    assert np.abs(lam0 - lam1).max() <= 1e-12 * np.abs(lam0).max()
    assert np.allclose(on.tyre_loads(), base.tyre_loads(), rtol=1e-12)
