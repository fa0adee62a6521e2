"""Activation dynamics, Hill-type muscle curves, muscle-tendon units, paths, groups, neural command.

Tolerances: closed-form quantities are compared to 1e-12 (a few ulps of the O(1) values);
comparisons with ``solve_ivp`` use rtol 1e-12 / atol 1e-14 in the integrator and 1e-10 in
the test (the integrator's global error over these short, smooth solutions is ~1e-13);
finite differences use conftest's FD_RTOL / FD_ATOL (1e-7, see ``central_difference``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import FD_ATOL, FD_RTOL, central_difference
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize

from motorider_pin.control.neural import NeuralCommand, allocate_activations
from motorider_pin.rider import groups
from motorider_pin.rider.groups import MUSCLE_GROUPS, POSTURE, leg_group, muscle_group, steer_group
from motorider_pin.rider.muscles import (
    ActivationDynamics,
    MuscleActuator,
    MuscleParameters,
    PolynomialMomentArm,
    Thelen2003Curves,
    elastic_equilibrium_fiber_length,
    elastic_fiber_velocity,
    rigid_tendon_state,
)
from motorider_pin.rider.paths import JointCrossingPath, WrapCylinder, rotate

ACT = ActivationDynamics()
CURVES = Thelen2003Curves()
ODE = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}
P63 = 1.0 - math.exp(-1.0)


# ---------------------------------------------------------------------------------------
# Activation dynamics
# ---------------------------------------------------------------------------------------
def test_published_defaults_and_local_time_constants():
    # OpenSim MuscleFirstOrderActivationDynamicModel: 10 ms, 40 ms, a_min 0.01
    assert (ACT.activation_time_constant, ACT.deactivation_time_constant,
            ACT.minimum_activation) == (0.010, 0.040, 0.01)
    # tau = tau_a (0.5 + 1.5 a) rising, tau_d / (0.5 + 1.5 a) falling: equal to tau_a, tau_d
    # at a = 1/3, 2 tau_a and tau_d / 2 at a = 1
    assert ACT.time_constant(1 / 3, 0.9) == pytest.approx(0.010, rel=1e-15)
    assert ACT.time_constant(1 / 3, 0.1) == pytest.approx(0.040, rel=1e-15)
    assert ACT.time_constant(1.0, 1.0) == pytest.approx(0.020, rel=1e-15)  # u = a: falling
    assert ACT.time_constant(0.9, 1.0) == pytest.approx(0.010 * 1.85, rel=1e-15)


@pytest.mark.parametrize(("du", "tau"), [(+1e-6, 0.010), (-1e-6, 0.040)])
def test_small_step_at_one_third_has_the_published_time_constant(du, tau):
    # Near a = 1/3 a small step is a first-order lag with tau = tau_a or tau_d exactly, up
    # to the O(|du|) = 1e-6 change of tau along the way: 63.2 % of the step after tau.
    a0 = 1.0 / 3.0
    a = ACT.step(a0, a0 + du, tau)
    assert (a - a0) / du == pytest.approx(P63, abs=abs(du))


def test_full_rise_and_fall_reach_63_percent_when_the_ode_predicts():
    # separable ODE, exact times to cover 63.2 % of a step (see ActivationDynamics.step):
    # rise   t = tau_a [c ln(1/(1-p)) - 1.5 p (u - a0)],           c = 0.5 + 1.5 u
    # fall   t = tau_d / c ln[((0.5+1.5a)/(a-u)) / ((0.5+1.5a0)/(a0-u))]
    for a0, u in ((ACT.minimum_activation, 1.0), (0.2, 0.6)):
        c = 0.5 + 1.5 * u
        t_pred = ACT.activation_time_constant * (c - 1.5 * P63 * (u - a0))
        target = a0 + P63 * (u - a0)
        hit = solve_ivp(lambda t, a, u=u: ACT.derivative(a, u), (0, 1), [a0],
                        events=lambda t, a, target=target: a[0] - target, **ODE).t_events[0][0]
        assert hit == pytest.approx(t_pred, rel=1e-9)  # event location at rtol 1e-12
        assert ACT.step(a0, u, t_pred) == pytest.approx(target, abs=1e-12)
    for a0, u in ((1.0, 0.0), (0.7, 0.3)):
        u_eff = max(u, ACT.minimum_activation)  # excitation below a_min acts as a_min
        c = 0.5 + 1.5 * u_eff
        target = a0 + P63 * (u_eff - a0)
        t_pred = ACT.deactivation_time_constant / c * math.log(
            ((0.5 + 1.5 * target) / (target - u_eff)) / ((0.5 + 1.5 * a0) / (a0 - u_eff)))
        hit = solve_ivp(lambda t, a, u=u: ACT.derivative(a, u), (0, 2), [a0],
                        events=lambda t, a, target=target: a[0] - target, **ODE).t_events[0][0]
        assert hit == pytest.approx(t_pred, rel=1e-9)
        assert ACT.step(a0, u, t_pred) == pytest.approx(target, abs=1e-12)


def test_exact_step_equals_solve_ivp_and_composes(rng):
    a0 = rng.uniform(0.0, 1.0, 40)
    u = rng.uniform(-0.2, 1.2, 40)  # out-of-range excitations are clamped
    dt = rng.uniform(1e-4, 0.2, 40)
    for ai, ui, hi in zip(a0, u, dt, strict=True):
        ref = solve_ivp(lambda t, a, ui=ui: ACT.derivative(a, ui), (0, hi), [ACT.clamp(ai)],
                        **ODE).y[0, -1]
        assert ACT.step(ai, ui, hi) == pytest.approx(ref, abs=1e-10)
        # exactness: two half steps equal one full step (a one-step scheme would not)
        half = ACT.step(ACT.step(ai, ui, hi / 2), ui, hi / 2)
        assert half == pytest.approx(ACT.step(ai, ui, hi), abs=1e-13)


def test_minimum_activation_is_respected():
    amin = ACT.minimum_activation
    assert ACT.derivative(amin, 0.0) == 0.0  # zero excitation cannot push below a_min
    sol = solve_ivp(lambda t, a: ACT.derivative(a, 0.0), (0, 1.0), [1.0], **ODE)
    assert sol.y.min() >= amin - 1e-12
    assert ACT.step(1.0, 0.0, 5.0) == pytest.approx(amin, abs=1e-12)
    assert ACT.step(0.0, 0.0, 0.0) == amin  # a state below a_min reads as a_min


# ---------------------------------------------------------------------------------------
# Curves
# ---------------------------------------------------------------------------------------
def test_active_force_length_gaussian():
    x = np.linspace(0.3, 1.7, 1401)
    f = CURVES.active_force_length(x)
    assert f.max() == 1.0 and x[f.argmax()] == pytest.approx(1.0)
    # width 0.45: f = exp(-1) at 1 +- sqrt(0.45)
    assert CURVES.active_force_length(1 + math.sqrt(0.45)) == pytest.approx(math.exp(-1),
                                                                            rel=1e-14)


def test_passive_force_length_exponential():
    assert CURVES.passive_force_length(1.6) == pytest.approx(1.0, rel=1e-14)  # e0M = 0.6
    assert np.all(CURVES.passive_force_length(np.linspace(0.2, 1.0, 9)) == 0.0)
    # kPE = 4: f(1 + 0.3) = (e^2 - 1)/(e^4 - 1)
    assert CURVES.passive_force_length(1.3) == pytest.approx(math.expm1(2) / math.expm1(4))


def test_tendon_force_strain():
    e0 = CURVES.tendon_strain_at_one
    assert e0 == 0.033
    assert CURVES.tendon_force_length(e0) == pytest.approx(1.0, rel=1e-13)
    assert CURVES.tendon_force_length(0.0) == 0.0 and CURVES.tendon_force_length(-0.01) == 0.0
    e_toe = 99 * e0 * math.exp(3) / (166 * math.exp(3) - 67)
    assert e_toe / e0 == pytest.approx(0.609, abs=5e-4)  # Thelen's published rounding
    assert CURVES.tendon_force_length(e_toe) == pytest.approx(0.33, rel=1e-13)
    # the toe and linear pieces meet with equal slopes (C1), slope 1.712/e0 as published
    h = 1e-7
    left = (CURVES.tendon_force_length(e_toe) - CURVES.tendon_force_length(e_toe - h)) / h
    right = (CURVES.tendon_force_length(e_toe + h) - CURVES.tendon_force_length(e_toe)) / h
    assert left == pytest.approx(right, rel=1e-5)  # one-sided differences: O(h) ~ 1e-5
    assert right * e0 == pytest.approx(1.712, abs=5e-4)  # Thelen prints 1.712 (3 decimals)


def test_force_velocity_landmarks():
    assert CURVES.force_velocity(0.0) == 1.0
    assert CURVES.force_velocity(-1.0, 1.0) == 0.0
    assert CURVES.force_velocity(-0.625, 0.5) == 0.0  # v_max scaled by 0.25 + 0.75 a
    assert CURVES.force_velocity(-0.5, 1.0) == pytest.approx(0.5 / 3.0, rel=1e-15)  # Hill
    high = CURVES.force_velocity(np.array([1.0, 10.0, 1e3, 1e6]))
    assert np.all(np.diff(high) > 0) and np.all(high < CURVES.flen)
    # -> Flen = 1.4 as (Flen - 1)/(1 + c v), c = (2 + 2/Af)/(Flen - 1) = 25
    assert CURVES.flen - high[-1] == pytest.approx(0.4 / (1 + 25e6), rel=1e-6)
    # slopes at rest: 1 + 1/Af shortening, twice that lengthening (Thelen's design)
    h = 1e-8  # one-sided differences: O(h f'') + O(eps/h), both ~1e-8
    assert (1 - CURVES.force_velocity(-h)) / h == pytest.approx(5.0, rel=1e-6)
    assert (CURVES.force_velocity(h) - 1) / h == pytest.approx(10.0, rel=1e-6)


def test_force_velocity_inverse(rng):
    for a in (1.0, 0.4, ACT.minimum_activation):
        scale = 0.25 + 0.75 * a
        f_hi = CURVES.fv_extrapolation_threshold * CURVES.flen
        v_hi = float(CURVES.fiber_velocity(f_hi, a))
        v = rng.uniform(-scale, v_hi, 200)
        back = CURVES.fiber_velocity(CURVES.force_velocity(v, a), a)
        np.testing.assert_allclose(back, v, rtol=0, atol=1e-13)
        # beyond the threshold the inverse continues linearly with matching slope (C1)
        h = 1e-7
        left = (CURVES.fiber_velocity(f_hi, a) - CURVES.fiber_velocity(f_hi - h, a)) / h
        right = (CURVES.fiber_velocity(f_hi + 2 * h, a) - CURVES.fiber_velocity(f_hi + h, a)) / h
        assert right == pytest.approx(left, rel=1e-4)  # one-sided differences, O(h / (Flen-f))


# ---------------------------------------------------------------------------------------
# Muscle-tendon units
# ---------------------------------------------------------------------------------------
MUSCLE = MuscleParameters("test", 1000.0, 0.10, 0.20, 0.3)


def test_rigid_tendon_fiber_velocity_is_the_time_derivative():
    l_mt, v_mt, h = 0.31, 0.05, 1e-7
    st = rigid_tendon_state(MUSCLE, 0.5, l_mt, v_mt, CURVES)
    lp = rigid_tendon_state(MUSCLE, 0.5, l_mt + v_mt * h, v_mt, CURVES).fiber_length
    lm = rigid_tendon_state(MUSCLE, 0.5, l_mt - v_mt * h, v_mt, CURVES).fiber_length
    v_fd = (lp - lm) / (2 * h) / (MUSCLE.max_contraction_velocity * MUSCLE.optimal_fiber_length)
    assert st.normalized_fiber_velocity == pytest.approx(v_fd, rel=1e-7)
    # constant thickness: l_M sin(alpha) = l_opt sin(alpha_0)
    assert st.fiber_length * math.sin(st.pennation_angle) == pytest.approx(
        MUSCLE.optimal_fiber_length * math.sin(0.3), rel=1e-14)
    fl = CURVES.active_force_length(st.normalized_fiber_length)
    fpe = CURVES.passive_force_length(st.normalized_fiber_length)
    assert fpe > 0  # the fibre is stretched beyond l_opt here
    assert st.tendon_force == pytest.approx(
        1000 * (0.5 * fl * st.force_velocity + fpe) * math.cos(st.pennation_angle), rel=1e-14)
    assert rigid_tendon_state(MUSCLE, 1.0, 0.2, 0.0, CURVES).tendon_force == 0.0  # slack


def test_elastic_equilibrium_converges_to_rigid_as_tendon_stiffens():
    # isometric equilibrium: tendon stretch ~ e0T l_s, so the force error is O(e0T)
    l_mt, a = 0.30, 0.5
    rigid = rigid_tendon_state(MUSCLE, a, l_mt, 0.0, CURVES).tendon_force
    errors = []
    for e0 in (0.033, 0.0033, 0.00033, 0.000033):
        curves = Thelen2003Curves(tendon_strain_at_one=e0)
        lm = elastic_equilibrium_fiber_length(MUSCLE, a, l_mt, curves)
        velocity, st = elastic_fiber_velocity(MUSCLE, a, lm, l_mt, curves)
        assert abs(velocity) < 1e-9  # equilibrium: the fibre is at rest (f_V = 1)
        errors.append(abs(st.tendon_force - rigid) / rigid)
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    # first order in e0T: x10 per decade, up to an O(e0T) relative correction that is ~20 %
    # at the published 0.033 and <= 2 % from 0.0033 down
    assert ratios[0] > 8
    np.testing.assert_allclose(ratios[1:], 10.0, rtol=0.05)
    assert errors[-1] < 1e-4


def test_elastic_dynamics_settle_at_the_equilibrium():
    # step activation 0.1 -> 0.8 at constant l_MT: the fibre ODE ends at the new equilibrium
    l_mt = 0.30
    lm0 = elastic_equilibrium_fiber_length(MUSCLE, 0.1, l_mt, CURVES)
    sol = solve_ivp(lambda t, x: [elastic_fiber_velocity(MUSCLE, 0.8, x[0], l_mt, CURVES)[0]],
                    (0, 0.5), [lm0], method="BDF", rtol=1e-10, atol=1e-13)
    assert sol.y[0, -1] == pytest.approx(
        elastic_equilibrium_fiber_length(MUSCLE, 0.8, l_mt, CURVES), rel=1e-8)
    assert sol.y[0, -1] < lm0  # more activation: the fibre shortens, the tendon stretches


# ---------------------------------------------------------------------------------------
# Moment arms and paths
# ---------------------------------------------------------------------------------------
def test_polynomial_moment_arm_is_minus_dl_dq(rng):
    arm = PolynomialMomentArm((0.04, -0.01, 0.003), 0.35)
    for q in rng.uniform(-1.5, 1.5, 10):
        dl = central_difference(lambda x: arm.mtu_length(float(x[0])), np.array([q]))[0, 0]
        assert -dl == pytest.approx(arm.moment_arm(q), rel=FD_RTOL, abs=FD_ATOL)
    const = PolynomialMomentArm((0.05,), 0.3)
    assert const.mtu_length(0.4) == pytest.approx(0.3 - 0.05 * 0.4, rel=1e-15)


def _all_actuators():
    return [(g, act) for g in MUSCLE_GROUPS for act in muscle_group(g).actuators]


@pytest.mark.parametrize(("group", "actuator"), _all_actuators(),
                         ids=[f"{g}-{a.name}" for g, a in _all_actuators()])
def test_group_moment_arms_are_minus_dl_dq(group, actuator, rng):
    for q in rng.uniform(-0.35, 0.35, 5):
        dl = central_difference(lambda x: actuator.mtu_length(float(x[0])), np.array([q]))
        assert -dl[0, 0] == pytest.approx(actuator.moment_arm(q), rel=FD_RTOL, abs=FD_ATOL)
    # and the integral form l(q) = l(0) - int_0^q r
    q = 0.3
    integral = quad(actuator.moment_arm, 0.0, q, epsabs=1e-13, epsrel=1e-11)[0]
    assert actuator.mtu_length(q) == pytest.approx(actuator.mtu_length(0.0) - integral,
                                                   abs=1e-11)


def test_pulley_wrap_has_its_radius_as_moment_arm():
    # a tendon over a cylinder centred on the joint axis has moment arm R (when wrapping)
    R = 0.02
    path = JointCrossingPath(origin=(0.0, 0.3, 0.0), insertion=(0.0, -0.2, 0.0),
                             joint_center=(0.0, 0.0, 0.0), axis=(0.0, 0.0, 1.0),
                             wrap=WrapCylinder((0.0, 0.0, 0.0), R))
    # wraps while pi - |q| exceeds the tangent half-angles acos(R/0.3) + acos(R/0.2)
    for q in (-0.1, 0.0, 0.12):
        assert abs(path.moment_arm(q)) == pytest.approx(R, rel=1e-13)
        # and the length is tangent + arc + tangent
        beta = math.pi - abs(q) - math.acos(R / 0.3) - math.acos(R / 0.2)
        expect = math.sqrt(0.3**2 - R**2) + math.sqrt(0.2**2 - R**2) + R * beta
        assert path.mtu_length(q) == pytest.approx(expect, rel=1e-14)
    # far from wrapping the path is the straight line
    straight = JointCrossingPath((0.0, 0.3, 0.0), (0.0, -0.2, 0.0), (0.0, 0.0, 0.0),
                                 (0.0, 0.0, 1.0))
    q = 2.5
    assert path.mtu_length(q) == pytest.approx(straight.mtu_length(q), rel=1e-15)


def test_elbow_muscles_wrap_over_the_arm26_cylinder():
    # Arm26's TRI cylinder: brachialis wraps over it near extension, triceps when flexed
    for name, elbow, sign in (("BRA_r", 30.0, -1.0), ("TRIlat_r", 90.0, +1.0)):
        g = steer_group(elbow_flexion=math.radians(elbow))
        act = next(a for a in g.actuators if a.name == name)
        p = act.path
        bare = JointCrossingPath(p.origin, p.insertion, p.joint_center, p.axis, p.gain,
                                 p.offset, p.fixed_length)
        assert act.mtu_length(0.0) > bare.mtu_length(0.0) + 1e-5  # the wrap is active
        # right flexors steer right (negative), right extensors left (positive)
        assert np.sign(act.moment_arm(0.0)) == sign


# ---------------------------------------------------------------------------------------
# Groups
# ---------------------------------------------------------------------------------------
def test_registry_lists_valid_names():
    with pytest.raises(ValueError, match=r"leg, rider_lateral, rider_lean, steer"):
        muscle_group("wrist")
    assert {muscle_group(n).coordinate for n in MUSCLE_GROUPS} == {
        "steer", "rider_lean", "rider_lateral", "pelvis_y"}


@pytest.mark.parametrize("name", sorted(MUSCLE_GROUPS))
def test_groups_are_antagonist_and_physiological(name):
    g = muscle_group(name)
    r = g.moment_arms(0.0)
    n = len(r) // 2  # right side first, then the mirrored left side
    np.testing.assert_allclose(r[:n], -r[n:], rtol=1e-13)  # mirror symmetry at q = 0
    assert (r > 0).any() and (r < 0).any()
    # plausibility of the posture and geometry: published human moment arms about the
    # anatomical joint (r / gain: the leg group's r is in m/m) are 0.5-10 cm, and fibres of
    # a working posture sit on the Gaussian's useful range 0.5-1.5 l_opt -- except
    # Gait2392's psoas at the seated 70 deg hip flexion (0.49 l_opt, f_L 0.56)
    arm = r / np.array([abs(act.path.gain) for act in g.actuators])
    assert np.all((np.abs(arm) > 0.005) & (np.abs(arm) < 0.10))
    for act in g.actuators:
        low = 0.45 if act.name.startswith("psoas") else 0.5
        assert low < act.rigid_state(0.5, 0.0, 0.0).normalized_fiber_length < 1.5
        assert "osim" in act.muscle.source


def test_leg_group_keeps_the_knees_on_the_motorcycle():
    """The leg group's kinematics: sliding the pelvis by y (to the left) turns each femur
    so that its knee moves by -y relative to the pelvis (Gait2392 pelvis frame: +y e_z,
    z to the right), to first order in y (the drift along the thigh is y^2 / (2 |d|))."""
    g = leg_group()
    knee_angle = -POSTURE["knee_flexion"][0]
    knee = (float(CubicSpline(*groups._KNEE_SPLINE_X, bc_type="natural")(knee_angle)),
            float(CubicSpline(*groups._KNEE_SPLINE_Y, bc_type="natural")(knee_angle)), 0.0)
    d = rotate((0.0, 0.0, 1.0), POSTURE["hip_flexion"][0], knee)
    assert np.linalg.norm(d) == pytest.approx(0.4138, abs=1e-4)  # Gait2392's femur
    for act in (g.actuators[0], g.actuators[len(g.actuators) // 2]):  # right, left
        p = act.path
        femur_knee = JointCrossingPath(p.origin, tuple(d), p.joint_center, p.axis, p.gain)
        for y in (1e-3, -2e-3, 4e-3):
            moved = femur_knee.insertion_point(y) - femur_knee.insertion_point(0.0)
            np.testing.assert_allclose(moved, [0.0, 0.0, y], rtol=0, atol=0.6 * y * y / 0.41)


def test_leg_group_mirror_symmetry_and_disjoint_muscles():
    """Mirror symmetry (REP-103 y -> -y swaps the legs): r_left(y) = -r_right(-y) and
    l_left(y) = l_right(-y); no muscle is in both the leg and the rider_lateral group."""
    g = leg_group()
    n = len(g.actuators) // 2
    assert [a.name[:-2] for a in g.actuators[:n]] == [a.name[:-2] for a in g.actuators[n:]]
    for y in (0.0, 0.01, -0.03, 0.05):
        r, rm = g.moment_arms(y), g.moment_arms(-y)
        np.testing.assert_allclose(r[n:], -rm[:n], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(g.mtu_lengths(y)[n:], g.mtu_lengths(-y)[:n], rtol=1e-13)
    assert not set(g.muscle_names) & set(muscle_group("rider_lateral").muscle_names)
    # a slide to the left abducts the right hip: its abductors (glut_max1) shorten
    assert g.moment_arms(0.0)[g.muscle_names.index("glut_max1_r")] > 0
    assert g.moment_arms(0.0)[g.muscle_names.index("pect_r")] < 0  # an adductor
    # at rest (a_min) the muscles' force on the slide is odd in y and restoring
    nc = NeuralCommand(g)
    for y in (0.005, 0.02):
        f = nc.delivered_torque(nc.initial_state(y), y, 0.0)
        assert f < 0 and nc.delivered_torque(nc.initial_state(-y), -y, 0.0) == pytest.approx(
            -f, rel=1e-12)


def test_steer_moment_arm_is_half_width_times_elbow_arm_over_lever():
    k = POSTURE["handlebar_half_width"][0] / POSTURE["grip_lever"][0]
    g = steer_group()
    for act in g.actuators:
        p = act.path
        elbow = JointCrossingPath(p.origin, p.insertion, p.joint_center, p.axis, 1.0,
                                  p.offset, p.fixed_length, p.wrap)
        sign = -1.0 if act.name.endswith("_r") else 1.0  # right elbow extends steering left
        assert act.moment_arm(0.0) == pytest.approx(sign * k * elbow.moment_arm(0.0),
                                                     rel=1e-14)


# ---------------------------------------------------------------------------------------
# Neural command
# ---------------------------------------------------------------------------------------
def test_allocation_is_the_least_squares_optimum(rng):
    amin = ACT.minimum_activation
    for _ in range(5):
        G = rng.uniform(-40, 40, 8)
        target = rng.uniform(0.2, 0.8) * G[G > 0].sum()
        a = allocate_activations(G, target, amin)
        assert G @ a == pytest.approx(target, rel=1e-12)
        ref = minimize(lambda x: x @ x, np.full(8, 0.5), jac=lambda x: 2 * x,
                       bounds=[(amin, 1.0)] * 8, method="SLSQP", options={"ftol": 1e-14},
                       constraints={"type": "eq", "fun": lambda x, G=G, t=target: G @ x - t})
        assert a @ a <= ref.fun + 1e-9  # SLSQP converged to ftol 1e-14: ours is no worse
        np.testing.assert_allclose(a, ref.x, atol=1e-5)  # and is the (unique) optimum


@pytest.mark.parametrize("name", sorted(MUSCLE_GROUPS))
def test_delivered_torque_reaches_demand_then_saturates(name):
    nc = NeuralCommand(muscle_group(name))
    x0 = nc.initial_state(0.0)
    first = nc.derivative(x0, 0.0, 0.0, 0.0)
    lo, hi = first.capacity
    for demand in (0.4 * hi, 0.8 * lo):
        u = nc.derivative(x0, demand, 0.0, 0.0).excitation  # constant at fixed q: exact steps
        x = ACT.step(x0, u, 1.0)
        assert nc.delivered_torque(x, 0.0, 0.0) == pytest.approx(demand, rel=1e-9)
        assert nc.derivative(x, demand, 0.0, 0.0).state_derivative == pytest.approx(0, abs=1e-9)
    for demand, limit in ((3 * hi, hi), (3 * lo, lo)):
        u = nc.derivative(x0, demand, 0.0, 0.0).excitation
        x = ACT.step(x0, u, 1.0)
        assert nc.delivered_torque(x, 0.0, 0.0) == pytest.approx(limit, rel=1e-9)


def test_activation_lag_delays_the_delivered_torque():
    nc = NeuralCommand(muscle_group("steer"))
    x0 = nc.initial_state(0.0)
    demand = 30.0
    sol = solve_ivp(lambda t, x: nc.derivative(x, demand, 0.0, 0.0).state_derivative,
                    (0, 0.2), x0, t_eval=[0.002, 0.2], **ODE)
    u = nc.derivative(x0, demand, 0.0, 0.0).excitation
    for k, t in enumerate(sol.t):  # the ODE reproduces the closed-form activation lag
        np.testing.assert_allclose(sol.y[:, k], ACT.step(x0, u, t), atol=1e-10)
    early = nc.delivered_torque(sol.y[:, 0], 0.0, 0.0)
    assert 0 < early < 0.6 * demand  # 2 ms after the step, activation has far to go
    assert nc.delivered_torque(sol.y[:, 1], 0.0, 0.0) == pytest.approx(demand, rel=1e-6)


def test_elastic_tendon_reaches_demand():
    nc = NeuralCommand(muscle_group("rider_lean"), tendon="elastic")
    q, demand = 0.05, 60.0
    x0 = nc.initial_state(q)
    assert x0.shape == (12,)
    sol = solve_ivp(lambda t, x: nc.derivative(x, demand, q, 0.0).state_derivative,
                    (0, 1.0), x0, method="BDF", rtol=1e-9, atol=1e-12)
    # tolerance: BDF at rtol 1e-9; the slowest mode (deactivation, ~0.1 s) has decayed e^-10
    assert nc.delivered_torque(sol.y[:, -1], q, 0.0) == pytest.approx(demand, rel=1e-5)


def test_ideal_mode_and_state_checks():
    nc = NeuralCommand(muscle_group("rider_lateral"), mode="ideal_torque")
    x0 = nc.initial_state(0.0)
    out = nc.derivative(x0, 123.0, 0.1, -0.2)
    assert out.delivered_torque == 123.0 and not out.state_derivative.any()
    with pytest.raises(ValueError, match="shape"):
        nc.derivative(np.zeros(3), 1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="tendon"):
        NeuralCommand(muscle_group("steer"), tendon="springy")


def test_actuator_torque_sign():
    act = MuscleActuator(MUSCLE, PolynomialMomentArm((0.03,), 0.30))
    assert act.rigid_torque(1.0, 0.0, 0.0) > 0  # positive moment arm, positive torque
    assert act.mtu_velocity(0.0, 2.0) == pytest.approx(-0.06)  # dl/dt = -r qdot
