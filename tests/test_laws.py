"""Each controller law is written once, for floats and NumPy and for CasADi symbols: the
Python loop (simulation/reference.py), the gain search's linear rows (studies/tune.py) and
the compiled closed loop (simulation/closed_loop.py) call the same functions. Here each law
is evaluated on floats and on SX symbols (then the SX graph evaluated at the same numbers):
they agree to 1e-12 relative."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from motorider_pin.control.arms import ArmSteering
from motorider_pin.control.gains import ControlGains
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.control.loops import LOOPS
from motorider_pin.control.pid import PID, pid_law
from motorider_pin.dynamics.kkt import mechanical_energy
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import (
    MANEUVERS,
    Maneuver,
    _smooth_step,
    symbolic_window,
)
from motorider_pin.simulation.seat import seat_pair_map

TOL = 1e-12


@pytest.fixture(scope="module")
def bio():
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="biomechanical"))


def _on_sx(law, *values):
    """``law`` traced on SX symbols of the shapes of ``values``, then evaluated at them: a
    list of NumPy arrays, one per output (a scalar output or a tuple of them)."""
    syms = [ca.SX.sym(f"x{k}", *np.shape(np.atleast_1d(v))) for k, v in enumerate(values)]
    args = [s if np.ndim(v) else s[0] for s, v in zip(syms, values, strict=True)]
    out = law(*args)
    outs = list(out) if isinstance(out, tuple | list) else [out]
    f = ca.Function("law", syms, [ca.SX(o) for o in outs])
    got = f(*[np.atleast_1d(np.asarray(v, dtype=float)) for v in values])
    got = got if isinstance(got, tuple | list) else [got]
    return [np.asarray(g).ravel() for g in got]


def _agree(floats, symbolic) -> None:
    floats = floats if isinstance(floats, tuple | list) else [floats]
    assert len(floats) == len(symbolic)
    for a, b in zip(floats, symbolic, strict=True):
        a = np.atleast_1d(np.asarray(a, dtype=float)).ravel()
        scale = max(1.0, float(np.abs(a).max()))
        np.testing.assert_allclose(b, a, rtol=0, atol=TOL * scale)


def test_pid_law_on_floats_and_symbols_and_the_pid_class(rng):
    """u = kp (b r - y) + ki I - kd dy/dt and e = r - y; PID.evaluate's unsaturated output
    is the same law, bit for bit."""
    for _ in range(20):
        kp, ki, kd, I, r, y, dy = rng.normal(scale=50.0, size=7)
        b = rng.uniform()
        u, e = pid_law(kp, ki, kd, I, r, y, dy, b)
        _agree((u, e), _on_sx(lambda *x: pid_law(*x), kp, ki, kd, I, r, y, dy, b))
        out = PID(kp, ki, kd, setpoint_weight=b).evaluate(I, r, y, dy)
        assert (out.unsaturated, out.integral_rate) == (u, e)


@pytest.mark.parametrize("name", list(LOOPS))
def test_each_loop_measures_and_demands_alike_on_floats_and_symbols(rng, name):
    """What a loop measures (roll, rider roll, pelvis) and its demand, from a gains set."""
    loop = LOOPS[name]
    gains = ControlGains(**{g: float(x) for g, x in zip(loop.gain_names,
                                                        rng.normal(scale=100.0, size=3),
                                                        strict=True)},
                         **({loop.setpoint_weight_name: 0.6}
                            if loop.setpoint_weight_name else {}))

    def law(ref, phi, dphi, qc, vc, integral):
        return loop.demand(gains, integral, *loop.measure(ref, phi, dphi, qc, vc))

    for _ in range(10):
        x = rng.normal(scale=0.3, size=6)
        _agree(law(*x), _on_sx(law, *x))
    ref, phi, dphi, qc, vc = 0.2, 0.05, 0.1, 0.03, -0.4
    expected = {"roll": (ref, phi, dphi), "rider_roll": (ref, phi + qc, dphi + vc),
                "pelvis": (0.0, qc, vc)}[loop.signal]
    assert loop.measure(ref, phi, dphi, qc, vc) == expected


def test_speed_loop_on_floats_and_symbols(bio, rng):
    """The speed controller's torques (drive, brakes, saturations) and the speed loop's
    joint torques, error and signals."""
    veh = bio.vehicle
    sc = SpeedController.of(bio, ControlGains(speed_drive_torque_max=300.0,
                                              speed_brake_torque_max=400.0))
    for err, integral, accel in ((0.3, 1.0, 0.5), (-2.0, -3.0, -4.0), (5.0, 10.0, 2.0),
                                 (-0.1, 0.2, 0.0)):
        lt = sc.torques(err, integral, accel)
        _agree((lt.drive, lt.front_brake, lt.rear_brake, lt.rear),
               _on_sx(lambda *x: (lambda o: (o.drive, o.front_brake, o.rear_brake, o.rear))(
                   sc.torques(*x)), err, integral, accel))
    v = rng.normal(size=veh.nv)
    v[veh.index(veh.forward_speed_joint)] = -19.0 * veh.forward_speed_scale

    def loop(v, integral, dv, accel):
        tau, error, sig = sc.speed_loop(veh, 20.0, (dv, accel), v, integral)
        return (tau, error, *sig.values())

    for args in ((v, 1.0, -0.5, -2.0), (v, -1.0, 0.8, 1.0)):
        _agree(loop(*args), _on_sx(loop, *args))
    tau, _, sig = sc.speed_loop(veh, 20.0, (0.0, 0.0), v, 1.0, controlled=False)
    assert not tau.any() and sig == {}


def test_arm_laws_on_floats_and_symbols(bio, rng):
    """The arms' joint state, steer map (traced speeds), joint forces and handlebar torque
    through the closure reactions."""
    arms = ArmSteering(bio)
    veh = bio.vehicle
    q0 = veh.q0.copy()
    for _ in range(3):
        q = q0.copy()
        q[bio.lin_q] += 0.02 * rng.normal(size=len(bio.lin_q))
        q[bio.dep_q] = np.asarray(bio.dependent(q[bio.dep_q], q)).ravel()
        v = rng.normal(size=veh.nv)
        _agree(arms.joint_state(q, v), _on_sx(arms.joint_state, q, v))
        _agree(arms.joint_gains(q), _on_sx(arms.joint_gains, q))
        tx = rng.normal(scale=20.0, size=arms.C.shape[0])
        _agree(arms.joint_forces(tx), _on_sx(arms.joint_forces, tx))
        lam = rng.normal(scale=100.0, size=len(arms.closure_rows) + arms.closure_rows[0])
        _agree(arms.handlebar_torque(q, lam), _on_sx(arms.handlebar_torque, q, lam))


def test_disturbance_on_floats_and_symbols(bio, rng):
    """A manoeuvre's generalised forces: forces on coordinates and the pelvis-seat pair,
    at a float or a symbolic time (the pulse's window on symbols)."""
    veh = bio.vehicle
    pair = seat_pair_map(bio)
    q = veh.q0 + 0.01 * rng.normal(size=veh.nv)

    def pulse(t):
        return 150.0 * (symbolic_window(t, 0.2, 0.4) if isinstance(t, ca.SX)
                        else float(0.2 <= t <= 0.4))

    m = Maneuver("test", lambda t: (0.0, 0.0), disturbance=lambda t: {"steer": 3.0 * t,
                                                                       "no_such": 1.0},
                 seat_force=pulse)
    for man in (m, MANEUVERS["pelvis_disturbance"]()):
        for t in (0.1, 0.3, 1.1, 1.3):
            def law(t, q, man=man):
                tau, sig = man.forces(veh, t, q, pair)
                return (tau, *sig.values())

            _agree(law(t, q), _on_sx(law, t, q))
    assert m.forces(veh, 0.3, q, pair)[1] == {"pelvis_seat_force": 150.0}


@pytest.mark.parametrize("rider", ["rigid", "biomechanical"])
def test_mechanical_energy_on_floats_and_symbols(bio, rng, rider):
    """Kinetic + gravitational + spring energy: Pinocchio's on floats, the mass matrix and
    the CasADi twin's placements on symbols."""
    rd = bio if rider == "biomechanical" else ReducedDynamics(
        build_vehicle("seed-motorcycle", rider=rider))
    veh = rd.vehicle
    for _ in range(3):
        q = veh.q0 + 0.05 * rng.normal(size=veh.nv)
        v = rng.normal(size=veh.nv)
        e = mechanical_energy(veh, q, v)
        assert isinstance(e, float)
        _agree(e, _on_sx(lambda q, v: mechanical_energy(veh, q, v, rd), q, v))


def test_smooth_step_on_floats_and_symbols():
    """The manoeuvres' cosine ramp and its rate, before, inside and after the ramp."""
    for t in (-1.0, 0.5, 0.7, 1.2, 1.9999, 2.0, 3.0):
        _agree(_smooth_step(t, 0.5, 2.0), _on_sx(lambda t: _smooth_step(t, 0.5, 2.0), t))
    assert math.isclose(_smooth_step(1.25, 0.5, 2.0)[0], 0.5)
