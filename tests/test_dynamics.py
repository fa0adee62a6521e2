"""Constrained dynamics: Pinocchio (numeric) against the CasADi twin, and physical invariants."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import FD_ATOL, FD_RTOL, central_difference
from pinocchio_reference import holonomic_residual

from motorider_pin.description.urdf import description_mapping
from motorider_pin.dynamics.kkt import (
    constrained_forward_dynamics,
    constraint_rows,
    mechanical_energy,
)
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set


def torus_vehicle(crown: float):
    """The benchmark bicycle with toroidal tyres of crown radius ``crown`` [m]."""
    import yaml

    from motorider_pin.params import vehicle_parameters
    from motorider_pin.params.parse import parse_parameter_text

    tree = description_mapping(vehicle_parameters(load_parameter_set("benchmark")))
    tree.pop("name")
    tree["rear_wheel"]["crown_radius"] = crown
    tree["front_wheel"]["crown_radius"] = crown
    text = yaml.safe_dump({"name": "torus", "convention": "vehicle", "parameters": tree})
    return build_vehicle(parse_parameter_text(text, "torus.yaml", "torus"))


@pytest.fixture(scope="module", params=[0.0, 0.05], ids=["knife", "torus"])
def reduced(request):
    return ReducedDynamics(torus_vehicle(request.param))


def consistent_state(rd, rng, roll=0.3, steer=0.4):
    """A random configuration on the constraint manifold and speeds satisfying A v = 0."""
    veh = rd.vehicle
    q = veh.q0.copy()
    for name in ("x", "y", "yaw", "rear_wheel", "front_wheel"):
        q[veh.index(name)] = rng.uniform(-np.pi, np.pi)
    q[veh.index("roll")] = rng.uniform(-roll, roll)
    q[veh.index("steer")] = rng.uniform(-steer, steer)
    q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
    scale = {"roll": 0.5, "steer": 1.0, "rear_wheel": 15.0}
    u = rng.normal(size=len(rd.ind_v)) * np.array(
        [scale.get(n, 0.3) for n in veh.independent_speeds]
    )
    _, v, *_ = rd.udot(q, u, np.zeros(veh.nv))
    return q, u, np.asarray(v).ravel()


def test_dependent_coordinates_solve_the_contacts(reduced, rng):
    q, _, _ = consistent_state(reduced, rng)
    np.testing.assert_allclose(holonomic_residual(reduced.vehicle, q), 0.0, atol=1e-14)


def test_torus_height_closed_form():
    """Rolled torus wheels, no steer: pitch stays 0 and the frame rises by rho (1 - cos phi)."""
    rho = 0.05
    rd = ReducedDynamics(torus_vehicle(rho))
    veh = rd.vehicle
    for phi in (0.2, -0.5, 0.9):
        q = veh.q0.copy()
        q[veh.index("roll")] = phi
        qd = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
        np.testing.assert_allclose(qd, [rho * (1 - np.cos(phi)), 0.0], atol=1e-14)


def test_numeric_constraints_equal_twin(reduced, rng):
    """Pinocchio's Jacobians + hand-derived drift equal the CasADi twin (jacobian, jtimes)."""
    veh = reduced.vehicle
    for _ in range(5):
        q, v = rng.uniform(-1, 1, veh.nv), rng.normal(size=veh.nv)
        A, drift = constraint_rows(veh, q, v)
        A2, drift2 = reduced.f_constraint(q, v)
        np.testing.assert_allclose(A, np.asarray(A2), atol=1e-12)
        np.testing.assert_allclose(drift, np.asarray(drift2).ravel(), atol=1e-12)


def test_drift_and_holonomic_rows_against_finite_differences(reduced, rng):
    veh = reduced.vehicle
    q, v = rng.uniform(-1, 1, veh.nv), rng.normal(size=veh.nv)
    _, drift = constraint_rows(veh, q, v)
    fd = central_difference(lambda s: constraint_rows(veh, q + s[0] * v, v)[0] @ v, np.zeros(1))
    np.testing.assert_allclose(fd[:, 0], drift, rtol=FD_RTOL, atol=FD_ATOL)
    A, _ = constraint_rows(veh, q, v)
    dg = central_difference(lambda s: holonomic_residual(veh, q + s[0] * v), np.zeros(1))
    np.testing.assert_allclose(dg[:, 0], (A @ v)[[2, 5]], rtol=FD_RTOL, atol=FD_ATOL)


def test_kkt_dynamics_equal_reduced_dynamics(reduced, rng):
    """Pinocchio CRBA/RNEA + KKT solve agrees with the twin's Kane-form reduced accelerations."""
    veh = reduced.vehicle
    for _ in range(3):
        q, u, v = consistent_state(reduced, rng)
        tau = rng.normal(size=veh.nv)
        res = constrained_forward_dynamics(veh, q, v, tau)
        ud, *_ = reduced.udot(q, u, tau)
        np.testing.assert_allclose(res.a[reduced.ind_v], np.asarray(ud).ravel(), atol=1e-10)
        A, drift = constraint_rows(veh, q, v)
        np.testing.assert_allclose(A @ res.a + drift, 0.0, atol=1e-10)


def test_rolling_constraints_do_no_work(reduced, rng):
    """Torque-free motion on the constraint manifold conserves kinetic + potential energy."""
    veh = reduced.vehicle
    q, _, v = consistent_state(reduced, rng)
    a = constrained_forward_dynamics(veh, q, v, np.zeros(veh.nv)).a
    dE = central_difference(
        lambda s: mechanical_energy(veh, q + s[0] * v, v + s[0] * a), np.zeros(1), h=1e-5
    )[0, 0]
    scale = abs(
        central_difference(lambda s: mechanical_energy(veh, q, v + s[0] * a), np.zeros(1))[0, 0]
    )
    assert scale > 1.0  # the energy exchange is large; its sum is not
    assert abs(dE) < 1e-7 * scale
    # The contact forces are orthogonal to the admissible speeds.
    res = constrained_forward_dynamics(veh, q, v, np.zeros(veh.nv))
    A, _ = constraint_rows(veh, q, v)
    assert abs(v @ A.T @ res.contact_forces.ravel()) < 1e-9


def test_mirror_symmetry(reduced, rng):
    """Lateral dynamics is odd: mirroring states and inputs mirrors the derivative."""
    for _ in range(3):
        x = rng.normal(size=4) * 0.3
        f = rng.normal(size=2)
        xd, ud = reduced.state_derivative(x, 4.0, f)
        xdm, udm = reduced.state_derivative(-x, 4.0, -f)
        np.testing.assert_allclose(xdm, -xd, atol=1e-11)
        # The forward acceleration is even (mirror images accelerate alike).
        assert udm[reduced.fwd_u] == pytest.approx(ud[reduced.fwd_u], abs=1e-10)


def test_ad_linearisation_equals_finite_differences(reduced):
    for V in (0.0, 5.0):
        lm = reduced.linearise(V)
        fd = central_difference(lambda x, V=V: reduced.state_derivative(x, V)[0], np.zeros(4))
        np.testing.assert_allclose(lm.A, fd, rtol=FD_RTOL, atol=FD_ATOL * np.abs(lm.A).max())
        fdB = central_difference(
            lambda f, V=V: reduced.state_derivative(np.zeros(4), V, f)[0], np.zeros(2)
        )
        np.testing.assert_allclose(lm.B, fdB, rtol=FD_RTOL, atol=FD_ATOL)


def test_forward_speed_decouples_at_linear_order(reduced):
    """Dropping the forward speed as a state is exact at linear order (mirror symmetry)."""
    for V in (0.0, 5.0):
        np.testing.assert_allclose(reduced.forward_speed_coupling(V), 0.0, atol=1e-12)


def test_crown_radius_limit_converges():
    """Eigenvalues are continuous as the crown radius goes to the knife edge."""
    lam0 = np.sort_complex(np.linalg.eigvals(ReducedDynamics(torus_vehicle(0.0)).linearise(5).A))
    errs = []
    for rho in (1e-2, 1e-3, 1e-4):
        lam = np.sort_complex(np.linalg.eigvals(ReducedDynamics(torus_vehicle(rho)).linearise(5).A))
        errs.append(np.abs(lam - lam0).max())
    assert errs[0] > 1e-4  # the crown matters
    # First-order convergence: each tenfold smaller crown divides the error by ten.
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
