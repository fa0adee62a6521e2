"""Braking, accelerating and straight running: load transfer, energy, drag, the CLI.

The longitudinal tyre force is the rolling contact's tangential reaction (no slip); drive
and brake torques act on the wheel spin joints (:mod:`motorider_pin.control.longitudinal`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import simpson

from motorider_pin.cli.main import main
from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.contact import contact_offset
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate


@pytest.fixture(scope="module")
def seed_rigid():
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid"))


def _gains(rd, speed):
    return ControlGains.from_file(default_gains_path(rd.vehicle)).at(speed)


def _predicted_loads(veh, q, decel, spin_decelerates=True):
    """Normal loads (rear, front) [N] of steady straight running at deceleration ``decel``
    [m/s^2] (negative: accelerating) in configuration ``q``, from the moment balance about
    the rear contact: ``N_F w = m g x_G + m a h + a sum(I_k / r_k)``. ``x_G, h``: the whole
    system's COM ahead of and above the rear contact, ``w`` the wheelbase, all at ``q``
    (suspension sag included); the last term is the wheels' spin deceleration ``a / r_k``
    (spin inertia ``I_k``), about 1.4 % of the transfer of this machine (absent from the
    quasi-steady model, ``spin_decelerates=False``, which holds the spin rates)."""
    model = veh.model
    data = model.createData()
    com = pin.centerOfMass(model, data, q)
    pin.forwardKinematics(model, data, q)
    points, spin = [], 0.0
    for wc in veh.contacts:
        jid = veh.joint_id(wc.joint)
        M = data.oMi[jid]
        points.append(M.translation + np.array(contact_offset(M.rotation, wc)))
        spin += model.inertias[jid].inertia[1, 1] / wc.radius * spin_decelerates
    rear, front = points
    w, x_g, h = front[0] - rear[0], com[0] - rear[0], com[2] - rear[2]
    m, g = veh.total_mass(), -model.gravity.linear[2]
    front_load = (m * g * x_g + m * decel * h + decel * spin) / w
    return m * g - front_load, front_load


def _steady_check(run, veh, t_from):
    """Largest relative error of the predicted rear and front loads from ``t_from`` [s],
    with the deceleration measured from the run (central differences of the speed)."""
    V, dt = run.signals["forward_speed"], run.t[1] - run.t[0]
    worst = 0.0
    for k in np.flatnonzero(run.t >= t_from)[:-1]:
        decel = -(V[k + 1] - V[k - 1]) / (2 * dt)
        pred = _predicted_loads(veh, run.q[k], decel)
        for end, p in zip(("rear", "front"), pred, strict=True):
            got = run.signals[f"{end}_normal_load"][k]
            worst = max(worst, abs(got - p) / abs(got))
    return worst


def test_braking_front_load_transfer(seed_rigid):
    """Steady braking at 3 m/s^2 from 30 m/s: once the suspension and the speed loop have
    settled (~3 s after braking starts), each normal load is the static one plus the
    transfer m a h / w (and the wheels' spin term) to 1e-6 relative; the run ends
    cleanly at half the set speed."""
    veh = seed_rigid.vehicle
    run = simulate(seed_rigid, MANEUVERS["brake"](3.0), 30.0, 60.0,
                   gains=_gains(seed_rigid, 30.0), rtol=1e-10, atol=1e-12)
    assert run.completed, run.status
    # Ends at half the set speed: V_ref = 30 - 3 (t - 1.25) = 15 at t = 6.25 s.
    assert run.t[-1] == pytest.approx(6.25)
    assert run.signals["speed_reference"][-1] == pytest.approx(15.0, abs=1e-9)
    assert _steady_check(run, veh, 4.5) < 1e-6
    # The ground's longitudinal forces on the tyres (rolling reactions along the headings):
    # once settled, their sum decelerates the whole mass, m dV/dt (Newton); no side force
    # (beyond the rounding-level asymmetry the unstable capsize mode grows: < 1e-9 m g).
    V, dt = run.signals["forward_speed"], run.t[1] - run.t[0]
    k = np.flatnonzero(run.t >= 4.5)[:-1]
    longitudinal = sum(run.signals[f"{end}_longitudinal_force"][k] for end in ("rear", "front"))
    np.testing.assert_allclose(longitudinal, veh.total_mass() * (V[k + 1] - V[k - 1]) / (2 * dt),
                               rtol=1e-6)
    weight = veh.total_mass() * veh.vp.gravity
    for end in ("rear", "front"):
        assert np.abs(run.signals[f"{end}_lateral_force"]).max() < 1e-9 * weight
    # The front load rose by about m a h / w, and the front brake does 70 % of the braking.
    front = run.signals["front_normal_load"]
    assert front[-1] > 1.5 * front[0]
    f_front = run.signals["front_brake_torque"][-1] / veh.vp.front_wheel.radius
    f_rear = run.signals["rear_brake_torque"][-1] / veh.vp.rear_wheel.radius
    assert f_front / (f_front + f_rear) == pytest.approx(0.7, abs=1e-12)
    assert run.signals["drive_torque"][-1] == 0.0
    from motorider_pin.viz.plots import plot_run

    labels = [a.get_ylabel() for a in plot_run(run).axes]
    assert {"forward speed [m/s]", "contact forces [N]"} <= set(labels)
    assert "road height under the wheel [m]" not in labels  # flat ground


def test_accelerating_rear_load_transfer(seed_rigid):
    """Accelerating at 2 m/s^2 from 20 m/s: the rear load rises by m a h / w (to 1e-6),
    the drive torque on the rear wheel, no braking."""
    veh = seed_rigid.vehicle
    run = simulate(seed_rigid, MANEUVERS["accelerate"](2.0), 20.0, 5.5,
                   gains=_gains(seed_rigid, 20.0), rtol=1e-10, atol=1e-12)
    assert run.completed, run.status
    assert _steady_check(run, veh, 4.5) < 1e-6
    rear = run.signals["rear_normal_load"]
    assert rear[-1] > rear[0]
    assert run.signals["drive_torque"][-1] > 0.0
    assert run.signals["front_brake_torque"][-1] == run.signals["rear_brake_torque"][-1] == 0.0
    assert run.signals["forward_speed"][-1] == pytest.approx(20.0 + 2.0 * 4.25, abs=1e-3)


def test_straight_without_drag_needs_no_torque(seed_rigid):
    """Straight running without aerodynamics: the speed holds with zero drive torque."""
    run = simulate(seed_rigid, MANEUVERS["straight"](), 20.0, 3.0, gains=_gains(seed_rigid, 20.0))
    assert run.completed, run.status
    veh = seed_rigid.vehicle
    for key in ("drive_torque", "front_brake_torque", "rear_brake_torque"):
        assert np.abs(run.signals[key]).max() < 1e-9
    assert np.abs(run.signals["forward_speed"] - 20.0).max() < 1e-9
    assert np.abs(run.q[:, veh.index("roll")]).max() < 1e-12


def test_straight_with_drag_needs_the_drag_torque():
    """sharp-limebeer2001 (aero group): straight running holds the speed with the drive
    torque that the drag needs, 1/2 rho C_D A V^2 times the rolling radius V / omega_R."""
    rd = ReducedDynamics(build_vehicle("sharp-limebeer2001"))
    veh = rd.vehicle
    run = simulate(rd, MANEUVERS["straight"](), 30.0, 0.5, gains=ControlGains())
    assert run.completed, run.status
    aero = veh.vp.aero
    vx, spin = run.v[:, veh.index("x")], run.v[:, veh.index("rear_wheel")]
    drag_torque = 0.5 * aero["air_density"] * aero["drag_area"] * vx**2 * (vx / spin)
    np.testing.assert_allclose(run.signals["drive_torque"], drag_torque, rtol=1e-6)
    np.testing.assert_allclose(run.signals["forward_speed"], 30.0, rtol=1e-9)


def test_brake_energy_balance(seed_rigid):
    """Rigid rolling is workless: the work of the applied torques (brakes, and the rider's
    loops, ~0 in straight running) minus the suspension dampers' dissipation is the change
    of kinetic + potential + spring energy. Simpson's rule on the 10 ms samples."""
    veh = seed_rigid.vehicle
    run = simulate(seed_rigid, MANEUVERS["brake"](5.0), 20.0, 3.0,
                   gains=_gains(seed_rigid, 20.0), rtol=1e-10, atol=1e-12)
    assert run.completed, run.status
    C = veh.passive_damping
    power = np.einsum("ij,ij->i", run.tau, run.v) - np.einsum("ij,jk,ik->i", run.v, C, run.v)
    work = simpson(power, x=run.t)
    wheels = [veh.index("rear_wheel"), veh.index("front_wheel")]
    brake_work = simpson(np.einsum("ij,ij->i", run.tau[:, wheels], run.v[:, wheels]), x=run.t)
    loss = run.energy[0] - run.energy[-1]
    assert loss > 0.5 * veh.total_mass() * (20.0**2 - 11.0**2)  # it did slow down
    assert work == pytest.approx(-loss, rel=1e-6)
    assert brake_work == pytest.approx(work, rel=1e-3)  # the brakes do nearly all of it


def test_compiled_and_python_loops_agree_when_braking(seed_rigid):
    """The compiled loop traces the speed reference symbolically: same run as the Python
    loop, braking in a turn."""
    m = MANEUVERS["brake"](4.0, math.radians(15.0))
    g = _gains(seed_rigid, 20.0)
    a = simulate(seed_rigid, m, 20.0, 2.0, gains=g, rtol=1e-9, atol=1e-11)
    b = simulate(seed_rigid, m, 20.0, 2.0, gains=g, rtol=1e-9, atol=1e-11, compiled=False)
    assert a.completed and b.completed
    for key in ("speed_reference", "front_normal_load", "front_brake_torque", "forward_speed",
                "front_longitudinal_force", "rear_lateral_force", "front_contact_x"):
        np.testing.assert_allclose(a.signals[key], b.signals[key], rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(a.q, b.q, atol=1e-6)


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["--maneuver", "brake", "--decel", "0"], "--decel 0.0: must be a finite number > 0"),
        (["--maneuver", "brake", "--decel", "nan"], "--decel nan: must be a finite number"),
        (["--maneuver", "brake", "--decel", "-2"], "--decel -2.0: must be a finite number"),
        (["--maneuver", "accelerate", "--accel", "inf"], "--accel inf: must be a finite"),
        (["--maneuver", "corner", "--decel", "3"], "--decel: only for brake, not corner"),
        (["--maneuver", "brake", "--accel", "3"], "--accel: only for accelerate, not brake"),
        (["--maneuver", "straight", "--target-roll", "5"], "--target-roll: only for corner"),
    ],
)
def test_cli_bad_longitudinal_input_exit_2(tmp_path, capsys, args, pattern):
    out = tmp_path / "run.npz"
    code = main(["simulate", "seed-motorcycle", "--rider", "rigid", *args, "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert pattern in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_cli_brake_run_file(tmp_path, capsys):
    """The run file keeps the wheel torques in tau, the normal loads and the speed
    reference; the CLI says the run ended before standstill."""
    from motorider_pin.simulation.result import SimulationResult

    out = tmp_path / "run.npz"
    code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "brake",
                 "--decel", "6", "--speed", "12", "--duration", "10", "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0
    assert "note: the brake manoeuvre ends at t = 2.250 s" in text
    run = SimulationResult.load(out)
    i = run.q_names.index("front_wheel")
    np.testing.assert_allclose(run.tau[:, i], run.signals["front_brake_torque"])
    for key in ("rear_normal_load", "front_normal_load", "speed_reference", "drive_torque"):
        assert key in run.signals
    with np.load(out) as z:
        assert "signal_front_normal_load" in z and "signal_speed_reference" in z


def test_gains_file_longitudinal_errors(tmp_path, capsys):
    """A gains file's brake balance outside [0, 1] or a negative saturation: exit 2, one line."""
    for text, pattern in (("speed_brake_front_share: 1.5", "speed_brake_front_share 1.5"),
                          ("speed_drive_torque_max: -1.0", "speed_drive_torque_max -1.0")):
        path = tmp_path / "g.yaml"
        path.write_text(f"gains:\n  {text}\n")
        code = main(["simulate", "seed-motorcycle", "--rider", "rigid", "--maneuver", "straight",
                     "--gains", str(path), "--out", str(tmp_path / "r.npz")])
        err = capsys.readouterr().err.strip()
        assert code == 2 and pattern in err and len(err.splitlines()) == 1



@pytest.mark.parametrize("decel", [4.0, -2.5])
def test_quasi_steady_load_transfer(decel):
    """The quasi-steady state (tilted effective gravity, speed held): its contact reactions
    are the static loads plus m a h / w at its own equilibrium posture, to rounding; the
    front brake torque takes its share of the braking force."""
    from motorider_pin.stability.quasi_steady import quasi_steady

    veh = build_vehicle("seed-motorcycle", rider="rigid")
    rd = quasi_steady(veh, decel, 0.7)
    q, _ = rd.configuration(rd.equilibrium(1.0), 1.0)
    np.testing.assert_allclose(rd.normal_loads,
                               _predicted_loads(veh, q, decel, spin_decelerates=False),
                               rtol=1e-10)
    front = rd.vehicle.passive_preload[veh.index("front_wheel")]
    expected = -0.7 * veh.total_mass() * decel * veh.vp.front_wheel.radius if decel > 0 else 0.0
    assert front - veh.passive_preload[veh.index("front_wheel")] == pytest.approx(expected)


@pytest.mark.slow
def test_braking_destabilises_the_wobble():
    """sharp-limebeer2001 at 40 and 50 m/s, quasi-steady: braking at 5 m/s^2 moves the
    wobble root towards instability (its real part rises), accelerating at 3 m/s^2 damps it
    slightly more, as Limebeer, Sharp & Evangelou (2001, Proc. IMechE C 215, 1095-1109)
    report: "the wobble mode of a motorcycle is significantly destabilized when [...]
    braking on a level surface [...] the damping of the wobble mode is substantially
    increased when [...] accelerating". The wobble is named on level running
    (eigen_sweep) and followed in steps of 0.5 m/s^2 (nearest root)."""
    from motorider_pin.stability.eigen_sweep import eigen_sweep
    from motorider_pin.stability.quasi_steady import quasi_steady

    veh = build_vehicle("sharp-limebeer2001")
    speeds = np.array([40.0, 50.0])
    level = eigen_sweep(quasi_steady(veh, 0.0, 0.7), speeds)
    start = level.eigenvalues[:, level.column("wobble")]

    def follow(to):
        lam = start.copy()
        for a in np.linspace(0.0, to, math.ceil(abs(to)) + 1)[1:]:
            rd = quasi_steady(veh, a, 0.7)
            for k, V in enumerate(speeds):
                ev = np.linalg.eigvals(rd.linearise(V).A)
                lam[k] = ev[np.argmin(np.abs(ev - lam[k]))]
        return lam

    braking, accelerating = follow(5.0), follow(-3.0)
    assert np.all(braking.real > start.real + 0.4)  # -5.26 -> -4.80, -7.05 -> -6.11 1/s
    assert np.all(accelerating.real < start.real)  # slightly more damped (0.01-0.06 1/s)
    assert np.all(np.abs(braking.imag - start.imag) < 5.0)  # the same mode (~7 Hz)


def test_cli_eigen_decel(tmp_path, capsys):
    out = tmp_path / "e.json"
    code = main(["eigen", "seed-motorcycle", "--rider", "rigid", "--decel", "5", "--speeds",
                 "5:10:2", "--json", str(out)])
    assert code == 0
    import json

    doc = json.loads(out.read_text())
    assert doc["deceleration"] == 5.0
    assert doc["normal_loads"]["front"] > 1.5 * doc["normal_loads"]["rear"]
    for value, pattern in (("nan", "--decel nan: a deceleration"), ("25", "--decel 25.0"),
                           ("15", "the rear wheel lifts off")):
        code = main(["eigen", "seed-motorcycle", "--rider", "rigid", "--decel", value,
                     "--speeds", "5:10:2", "--json", str(tmp_path / "x.json")])
        err = capsys.readouterr().err.strip()
        assert code == 2 and pattern in err and len(err.splitlines()) == 1
        assert not (tmp_path / "x.json").exists()
