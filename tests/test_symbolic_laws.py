"""The rider's laws are written once: the same functions evaluated on floats (the Python loop)
and on CasADi symbols (the compiled loop's graph), then evaluated numerically, agree.

Each test traces one law on SX symbols, turns the expression into a ``casadi.Function`` and
evaluates it at the points where the float evaluation is made, across the law's branches
(shortening/lengthening, slack/taut, wrapped/straight, inside/beyond the muscles' capacity).
Tolerance 1e-12 relative to the quantity's magnitude: the two evaluations run the same
operations in the same order except where the dispatch uses a different but exact form
(``math.hypot`` against ``sqrt(x^2 + y^2)``), a few ulps.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from motorider_pin.control.neural import NeuralCommand, allocate_activations
from motorider_pin.rider.groups import MUSCLE_GROUPS, arm_group, muscle_group
from motorider_pin.rider.muscles import ActivationDynamics, Thelen2003Curves, rigid_tendon_state
from motorider_pin.rider.paths import JointCrossingPath, WrapCylinder

TOL = 1e-12


def _agree(symbolic, numeric) -> None:
    numeric = np.asarray(numeric, dtype=float)
    symbolic = np.asarray(symbolic, dtype=float).reshape(numeric.shape)
    scale = max(1.0, float(np.max(np.abs(numeric), initial=0.0)))
    np.testing.assert_allclose(symbolic, numeric, rtol=0, atol=TOL * scale)


def _traced(law, n_in: int):
    """``law`` traced on ``n_in`` SX scalars, as a function of floats returning a flat array."""
    x = [ca.SX.sym(f"x{i}") for i in range(n_in)]
    out = law(*x)
    out = out if isinstance(out, list | tuple) else [out]
    f = ca.Function("law", x, [ca.vertcat(*[ca.vec(ca.SX(o)) for o in out])])
    return lambda *v: np.asarray(f(*v), dtype=float).ravel()


def test_thelen_curves_on_floats_and_symbols():
    cur = Thelen2003Curves()
    lengths = np.linspace(0.3, 1.9, 33)  # below, at and beyond optimal: f_PE 0 and > 0
    velocities = np.linspace(-1.6, 1.6, 33)  # v' <= -1, shortening, lengthening
    f_l = _traced(lambda x: (cur.active_force_length(x), cur.passive_force_length(x)), 1)
    f_v = _traced(cur.force_velocity, 2)
    for x in lengths:
        _agree(f_l(x), [cur.active_force_length(x), cur.passive_force_length(x)])
    for a in (0.01, 0.4, 1.0):
        for v in velocities:
            _agree(f_v(v, a), cur.force_velocity(v, a))
    assert cur.force_velocity(-1.6, 1.0) == 0.0 < cur.force_velocity(-0.5, 1.0) < 1.0


def test_activation_dynamics_on_floats_and_symbols():
    ad = ActivationDynamics()
    rate = _traced(lambda a, u: (ad.derivative(a, u), ad.time_constant(a, u)), 2)
    grid = (-0.1, 0.0, 0.005, 0.01, 0.2, 1 / 3, 0.7, 1.0, 1.2)  # outside [a_min, 1] too
    for a in grid:
        for u in grid:  # activation (u > a) and deactivation
            _agree(rate(a, u), [ad.derivative(a, u), ad.time_constant(a, u)])


def _single_joint_paths():
    paths = [act.path for name in sorted(MUSCLE_GROUPS) for act in muscle_group(name).actuators]
    R = 0.02  # a pulley about the joint: wraps near q = 0, straight beyond
    paths.append(JointCrossingPath((0.0, 0.3, 0.0), (0.0, -0.2, 0.0), (0.0, 0.0, 0.0),
                                   (0.0, 0.0, 1.0), wrap=WrapCylinder((0.0, 0.0, 0.0), R)))
    # the insertion inside the cylinder: no wrapping solution, the straight line
    paths.append(JointCrossingPath((0.0, 0.3, 0.0), (0.0, -0.2, 0.0), (0.0, 0.0, 0.0),
                                   (0.0, 0.0, 1.0), wrap=WrapCylinder((0.0, 0.0, 0.0), 0.25)))
    return paths


def test_paths_on_floats_and_symbols():
    qs = np.linspace(-2.5, 2.5, 41)
    wrapped = set()
    for path in _single_joint_paths():
        traced = _traced(path.length_and_moment_arm, 1)
        for q in qs:
            _agree(traced(q), path.length_and_moment_arm(q))
        if path.wrap is not None and path.wrap.radius == 0.02:
            wrapped = {abs(path.moment_arm(q)) == pytest.approx(0.02, rel=1e-13) for q in qs}
    assert wrapped == {True, False}  # the pulley path was traced wrapped and straight


def test_multi_joint_paths_on_floats_and_symbols(rng):
    group = arm_group()
    n = len(group.joints)

    def flat(path, x) -> list:
        length, r = path.length_and_moment_arm(x)
        return [length, *r]

    for act in group.actuators:
        traced = _traced(lambda *x, p=act.path: flat(p, list(x)), n)
        for x in rng.uniform(-0.6, 0.6, (8, n)):
            _agree(traced(*x), flat(act.path, x))


def test_rigid_tendon_state_on_floats_and_symbols():
    fields = ("fiber_length", "normalized_fiber_velocity", "active_force_length",
              "passive_force_length", "force_velocity", "tendon_force", "cos_pennation")
    for name in sorted(MUSCLE_GROUPS):
        for act in muscle_group(name).actuators[:3]:
            mus, cur = act.muscle, act.curves
            lengths = mus.tendon_slack_length + mus.optimal_fiber_length * np.array(
                [-0.5, 0.005, 0.4, 0.9, 1.0, 1.3, 1.7])  # slack first, then taut
            traced = _traced(lambda a, lmt, v, m=mus, c=cur: [
                getattr(rigid_tendon_state(m, a, lmt, v, c), f) for f in fields], 3)
            for lmt in lengths:
                for v in (-0.8, -0.05, 0.0, 0.3):
                    vmt = v * mus.max_contraction_velocity * mus.optimal_fiber_length
                    st = rigid_tendon_state(mus, 0.6, lmt, vmt, cur)
                    _agree(traced(0.6, lmt, vmt), [getattr(st, f) for f in fields])
            assert rigid_tendon_state(mus, 0.6, lengths[0], 0.0, cur).tendon_force == 0.0


def _terms(out) -> list:
    G, P, F, R, _, r = out
    return [*G, P, *F, *R, *(x for row in r for x in row)]


@pytest.mark.parametrize("name", [*sorted(MUSCLE_GROUPS), "arms"])
def test_muscle_terms_on_floats_and_symbols(name, rng):
    group = arm_group() if name == "arms" else muscle_group(name)
    cmd = NeuralCommand(group)
    nm, nj = cmd.n_muscles, max(len(group.joints), 1)

    def law(*x):
        a, q, v, w = x[:nm], x[nm : nm + nj], x[nm + nj : nm + 2 * nj], x[nm + 2 * nj :]
        if not group.joints:
            return _terms(cmd.muscle_terms(list(a), None, q[0], v[0]))
        return _terms(cmd.muscle_terms(list(a), None, list(q), list(v), list(w)))

    traced = _traced(law, nm + 3 * nj)
    for _ in range(6):
        a = rng.uniform(0.01, 1.0, nm)
        q, v, w = rng.uniform(-0.5, 0.5, nj), rng.uniform(-3.0, 3.0, nj), rng.uniform(
            -1.0, 1.0, nj)
        numeric = (cmd.muscle_terms(a, None, q[0], v[0]) if not group.joints
                   else cmd.muscle_terms(a, None, q, v, w))
        _agree(traced(*a, *q, *v, *w), np.array(_terms(numeric), dtype=float))


def test_allocation_on_floats_and_symbols(rng):
    amin = ActivationDynamics().minimum_activation
    n = 9
    traced = _traced(lambda *x: allocate_activations(list(x[:n]), x[n], amin), n + 1)
    for _ in range(10):
        G = rng.uniform(-40.0, 40.0, n)
        G[rng.integers(n)] = 0.0  # a muscle without moment arm: no breakpoints
        top, bottom = G @ np.where(G > 0, 1.0, amin), G @ np.where(G < 0, 1.0, amin)
        for target in (bottom - 5.0, bottom, 0.3 * bottom, 0.0, 0.7 * top, top, top + 5.0):
            a = allocate_activations(G, target, amin)
            _agree(traced(*G, target), a)
            if bottom < target < top:
                assert G @ a == pytest.approx(target, rel=1e-12)
    _agree(traced(*np.zeros(n), 3.0), np.full(n, amin))  # no muscle acts: all at a_min
    assert math.isclose(float(allocate_activations(np.zeros(n), 3.0, amin)[0]), amin)
