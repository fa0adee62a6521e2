"""PID math on analytic signals, anti-windup, and the seed paper's Eq. (9)-(12).

Tolerances: identities of floating-point expressions to 1e-12 (a few ulps of O(1-100)
values); ``solve_ivp`` comparisons at 1e-9 (integrator rtol 1e-11); sampled integrals at
the trapezoidal rule's error bound ``T dt^2 max|e''| / 12``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from paper_controllers import (
    lateral_torque_pid,
    leg_force_pid,
    paper_eq9,
    paper_eq10,
    paper_eq11,
    paper_eq12,
    roll_torque_pid,
    steer_torque_pid,
)
from scipy.integrate import solve_ivp

from motorider_pin.control.pid import PID, PIDState


def test_continuous_terms_on_analytic_signals():
    # r(t) = sin t, y(t) = t^2: e = sin t - t^2, de/dt = cos t - 2 t
    kp, ki, kd = 3.0, 2.0, 0.5
    on_error = PID(kp, ki, kd, derivative_on="error")
    on_meas = PID(kp, ki, kd, derivative_on="measurement")
    for t in (0.0, 0.4, 1.3):
        r, rdot, y, ydot = math.sin(t), math.cos(t), t * t, 2 * t
        integral = (1 - math.cos(t)) - t**3 / 3  # int_0^t e
        out = on_error.evaluate(integral, r, y, ydot, rdot)
        assert out.error == pytest.approx(r - y, abs=1e-15)
        assert out.output == pytest.approx(kp * (r - y) + ki * integral + kd * (rdot - ydot),
                                           abs=1e-12)
        assert on_meas.evaluate(integral, r, y, ydot, rdot).derivative_term == -kd * ydot


def test_integral_state_in_an_ode():
    pid = PID(1.0, 4.0)

    def rhs(t, x):
        return [pid.derivative(x[0], math.sin(t), 0.0)]

    sol = solve_ivp(rhs, (0, 2.0), [0.0], rtol=1e-11, atol=1e-13, dense_output=True)
    for t in (0.5, 1.0, 2.0):
        assert sol.sol(t)[0] == pytest.approx(1 - math.cos(t), abs=1e-9)
    assert pid.evaluate(sol.sol(2.0)[0], math.sin(2.0), 0.0).output == pytest.approx(
        math.sin(2.0) + 4 * (1 - math.cos(2.0)), abs=1e-8)


def test_sampled_integral_and_derivative():
    dt = 1e-3
    pid = PID(0.0, 1.0, 2.0, derivative_on="measurement")
    state = PIDState()
    out, state = pid.step(state, 0.0, 0.0, dt)  # first sample at t = 0
    assert state.integral == 0.0 and out.derivative_term == 0.0
    for k in range(1, 1001):
        t = k * dt
        # e(t) = t is piecewise linear: the trapezoidal integral is exact
        out, state = pid.step(state, t + t * t, t * t, dt)
    assert state.integral == pytest.approx(0.5, abs=1e-12)
    # backward difference of y = t^2 is exactly 2t - dt
    assert out.derivative_term == pytest.approx(-2.0 * (2 * 1.0 - dt), abs=1e-8)
    # a smooth error: O(dt^2) trapezoidal error, bound T dt^2 max|e''|/12 = 2 dt^2 / 12
    state = PIDState()
    for k in range(0, 2001):
        _, state = pid.step(state, math.sin(k * dt), 0.0, dt)
    assert state.integral == pytest.approx(1 - math.cos(2.0), abs=2 * dt**2 / 12)


def test_anti_windup_by_clamping():
    dt, limit = 0.01, 0.5
    clamped = PID(0.0, 1.0, output_max=limit)
    plain = PID(0.0, 1.0)
    s_c, s_p = PIDState(), PIDState()
    for _ in range(1000):  # ~10 s of error +1 (the integral would reach ~10)
        out_c, s_c = clamped.step(s_c, 1.0, 0.0, dt)
        _, s_p = plain.step(s_p, 1.0, 0.0, dt)
    assert out_c.output == pytest.approx(limit, abs=1e-15)
    assert out_c.integral_rate == 0.0  # clamped
    assert s_c.integral == pytest.approx(limit, abs=1e-15)  # stopped where it met the limit
    assert s_p.integral == pytest.approx(999 * dt, abs=1e-12)  # 999 intervals after sample 0
    # the error reverses: the clamped PID leaves saturation at once
    out_c, s_c = clamped.step(s_c, -1.0, 0.0, dt)
    out_c, s_c = clamped.step(s_c, -1.0, 0.0, dt)
    assert out_c.output < limit and out_c.integral_rate == -1.0
    # continuous form: no integration while saturated and pushing, integration otherwise
    assert clamped.derivative(1.0, 1.0, 0.0) == 0.0
    assert clamped.derivative(1.0, -1.0, 0.0) == -1.0
    assert clamped.derivative(0.1, 1.0, 0.0) == 1.0


def test_paper_factories_reproduce_the_printed_equations(rng):
    for _ in range(20):
        g = rng.uniform(0.1, 50.0, 4)
        I, r, y, ydot, rdot = rng.normal(size=5)
        e = r - y
        # (10): derivative of the error, gains as printed, C3 in the proportional term
        out = lateral_torque_pid(*g).evaluate(I, r, y, ydot, rdot).output
        assert out == pytest.approx(paper_eq10(e, I, rdot - ydot, *g), abs=1e-12)
        # (11), (12): D term on the roll rate, not on the error
        out = steer_torque_pid(*g[:3]).evaluate(I, r, y, ydot, rdot).output
        assert out == pytest.approx(paper_eq11(e, I, ydot, *g[:3]), abs=1e-12)
        out = roll_torque_pid(*g[:3]).evaluate(I, r, y, ydot, rdot).output
        assert out == pytest.approx(paper_eq12(e, I, ydot, *g[:3]), abs=1e-12)
        # (9) as printed, and resolved (D sign flipped)
        out = leg_force_pid(*g, as_printed=True).evaluate(I, r, y, ydot).output
        assert out == pytest.approx(paper_eq9(e, I, ydot, *g), abs=1e-12)
        out = leg_force_pid(*g).evaluate(I, r, y, ydot).output
        assert out == pytest.approx(paper_eq9(e, I, ydot, *g) - 2 * g[3] * ydot, abs=1e-12)
        # steer in the model's REP-103 convention (positive left) is the negated torque
        model = steer_torque_pid(*g[:3], steer_positive_left=True).evaluate(I, r, y, ydot)
        assert model.output == pytest.approx(-paper_eq11(e, I, ydot, *g[:3]), abs=1e-12)


def test_eq11_derivative_equals_the_error_rate_form_for_a_constant_reference():
    K = (30.0, 5.0, 2.0)
    pid = steer_torque_pid(*K)
    phi, phidot, I = 0.1, -0.3, 0.02
    printed = pid.evaluate(I, 0.0, phi, phidot).output
    error_rate_form = -(K[0] * (0 - phi) + K[1] * I + K[2] * (0 - phidot))
    assert printed == pytest.approx(error_rate_form, abs=1e-14)


def _closed_loop_eigenvalues(pid: PID, mass: float) -> np.ndarray:
    """Eigenvalues of m y'' = F(y, y') with y_ref = 0, F from the PID (PD, I = 0)."""
    h = 1e-6
    dF_dy = (pid.evaluate(0, 0, h, 0).output - pid.evaluate(0, 0, -h, 0).output) / (2 * h)
    dF_dv = (pid.evaluate(0, 0, 0, h).output - pid.evaluate(0, 0, 0, -h).output) / (2 * h)
    return np.linalg.eigvals(np.array([[0.0, 1.0], [dF_dy / mass, dF_dv / mass]]))


def test_eq9_as_printed_is_anti_damping_and_the_resolution_damps():
    # rider lateral motion, 70 kg, positive gains: the printed sign gives Re(lambda) > 0
    gains = (800.0, 1.0, 0.0, 150.0)
    printed = _closed_loop_eigenvalues(leg_force_pid(*gains, as_printed=True), 70.0)
    resolved = _closed_loop_eigenvalues(leg_force_pid(*gains), 70.0)
    assert np.all(printed.real > 0)
    assert np.all(resolved.real < 0)
    assert resolved.real == pytest.approx(-150.0 / (2 * 70.0), rel=1e-6)  # -c/(2m)


def test_validation():
    with pytest.raises(ValueError, match="derivative_on"):
        PID(1.0, derivative_on="setpoint")
    with pytest.raises(ValueError, match="output_min"):
        PID(1.0, output_min=1.0, output_max=-1.0)
    with pytest.raises(ValueError, match="dt"):
        PID(1.0).step(PIDState(), 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        PID(math.nan)


def test_setpoint_weight_enters_the_proportional_term_only():
    """``u = kp (b r - y) + ki I - kd dy/dt``; the integral still integrates ``r - y``
    (continuous and sampled forms), and ``b = 1`` is the plain law."""
    kp, ki, kd, b = 3.0, 2.0, 0.5, 0.25
    pid = PID(kp, ki, kd, setpoint_weight=b)
    out = pid.evaluate(0.7, 2.0, 0.5, measurement_rate=0.2)
    assert out.output == pytest.approx(kp * (b * 2.0 - 0.5) + ki * 0.7 - kd * 0.2, abs=1e-15)
    assert out.integral_rate == pytest.approx(1.5) and out.error == pytest.approx(1.5)
    plain = PID(kp, ki, kd).evaluate(0.7, 2.0, 0.5, measurement_rate=0.2)
    assert plain.output == pytest.approx(kp * 1.5 + ki * 0.7 - kd * 0.2, abs=1e-15)
    first, state = pid.step(PIDState(), 2.0, 0.5, 0.1)
    assert first.proportional == pytest.approx(kp * (b * 2.0 - 0.5)) and state.integral == 0.0
    second, state = pid.step(state, 2.0, 0.5, 0.1)
    assert state.integral == pytest.approx(0.15)
    assert second.output == pytest.approx(kp * (b * 2.0 - 0.5) + ki * 0.15)
    with pytest.raises(ValueError, match="setpoint_weight"):
        PID(1.0, setpoint_weight=math.nan)
