"""The reduced dynamics' public accessors: index sets, configuration of a linear state, the
linear function by name, and the per-point cache that ReducedDynamics.at replaces."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from motorider_pin.dynamics.reduced import IndexSets, PointCache, ReducedDynamics
from motorider_pin.model.parametric import ParametricModel
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set


def test_index_sets_are_frozen_and_named(benchmark_reduced):
    rd = benchmark_reduced
    idx = rd.indices
    assert isinstance(idx, IndexSets) and idx == IndexSets.of(rd.vehicle)
    with pytest.raises(dataclasses.FrozenInstanceError):
        idx.fwd_u = 0
    assert (rd.lin_q, rd.dep_q, rd.fwd_u) == (idx.lin_q, idx.dep_q, idx.fwd_u)
    assert [rd.vehicle.q_names[i] for i in idx.lin_q] == list(rd.coordinates)


def test_configuration_of_a_linear_state(benchmark_reduced):
    rd = benchmark_reduced
    veh, nl = rd.vehicle, len(rd.lin_q)
    x = rd.equilibrium(4.0).copy()
    x[:nl] += [0.05, -0.02]  # a rolled and steered state
    x[nl:] = [0.3, -0.1]
    q, u = rd.configuration(x, 4.0)
    # Linear coordinates from x, the dependent ones on the constraints, cyclic ones at q0.
    np.testing.assert_array_equal(q[rd.lin_q], veh.q0[rd.lin_q] + x[:nl])
    assert np.abs(np.asarray(rd.f_holonomic(q))).max() < 1e-12
    cyclic = veh.indices(veh.cyclic_coordinates)
    np.testing.assert_array_equal(q[cyclic], veh.q0[cyclic])
    # Rates from x, the rear wheel spinning at V / r_R.
    np.testing.assert_array_equal(u[rd.lin_u], x[nl:])
    assert u[rd.fwd_u] == pytest.approx(4.0 / veh.vp.rear_wheel.radius, rel=1e-15)
    # Symbolic inputs give expressions of the same map.
    xs, Vs = ca.MX.sym("x", x.size), ca.MX.sym("V")
    qs, us = rd.configuration(xs, Vs)
    f = ca.Function("f", [xs, Vs], [qs, us])
    np.testing.assert_array_equal(np.asarray(f(x, 4.0)[0]).ravel(), q)


def test_linear_function_by_name_equals_linearise(benchmark_reduced):
    rd = benchmark_reduced
    x = rd.equilibrium(5.0)
    out = rd.linear_function(x=x, V=5.0, f=np.zeros(2), fq=np.zeros(2), Fz=rd.tyre_loads())
    lin = rd.linearise(5.0)
    np.testing.assert_array_equal(np.asarray(out["A"]), lin.A)
    np.testing.assert_array_equal(rd.linearise(5.0, x, np.zeros(2)).A, lin.A)


def test_at_starts_a_fresh_cache():
    template = build_vehicle("benchmark")
    rd = ReducedDynamics(template, ParametricModel(template))
    rd.canonical()
    point = rd.at(load_parameter_set("benchmark").with_overrides({"c": 0.1}))
    assert isinstance(point.cache, PointCache) and point.cache is not rd.cache
    assert point.cache.canonical is None and point.cache.equilibria == {}
    assert point.cache.quadratic_checked  # the template's check carries over
    assert point._graphs is rd._graphs  # graphs are shared
    exact = ReducedDynamics(build_vehicle("benchmark", overrides={"c": 0.1}))
    np.testing.assert_allclose(point.canonical().K2, exact.canonical().K2, atol=1e-12)
    assert rd.cache.canonical is not point.cache.canonical


def test_a_cached_failure_is_raised_again_as_a_fresh_error():
    rd = ReducedDynamics(build_vehicle("sharp1971"))
    errors = []
    for _ in range(2):
        with pytest.raises(ValueError, match="no second-order canonical form") as info:
            rd.canonical()
        errors.append(info.value)
    assert errors[0] is not errors[1] and str(errors[0]) == str(errors[1])
