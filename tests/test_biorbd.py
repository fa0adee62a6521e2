"""The muscle layer against biorbd's (pyomeca ``biorbd-casadi`` 1.12.4), an independent code.

biorbd runs in a virtual environment of its own, built by this module on first use with
``analysis/biorbd_reference.py`` (it pins ``casadi==3.8.1`` exactly, the project does not;
see that script). CI sets ``MOTORIDER_REQUIRE_BIORBD=1``: a venv that cannot be built (no
access to PyPI) then fails the tests instead of skipping them. ``MOTORIDER_BIORBD_PYTHON``
may name an interpreter that already has biorbd-casadi.

biorbd's equations (its ``src/InternalForces/Muscles``: ``HillType``, ``HillThelenType``,
``HillDeGrooteType``, ``MuscleGeometry``, ``StateDynamics``, ``StateDynamicsDeGroote``),
with ``l = l_M / l_opt``, ``v = v_MT / (l_opt v_max)``:

Agree to rounding (identical equations; tolerance below):
  * active force-length of ``HillThelenType``: ``exp(-(l - 1)^2 / 0.45)`` (Thelen 2003;
    OpenSim ``KshapeActive`` 0.45), :meth:`Thelen2003Curves.active_force_length`;
  * passive force-length ``(exp(k (l - 1)/0.6) - 1)/(exp(k) - 1)`` for ``l > 1`` (Thelen
    2003): ``HillDeGrooteType``'s ``k = 4`` is our default ``passive_shape``;
    ``HillThelenType`` hard-codes ``k = 5`` (OpenSim 4's ``Thelen2003Muscle`` default) and
    equals ours with ``passive_shape=5``. Our default 4 is the value of the Gait2392 and Arm26
    model files the rider's muscles come from (see :class:`Thelen2003Curves`);
  * rigid tendon: ``l_M = l_MT - l_s``, fibre velocity ``v_MT`` (no pennation), force
    ``F0 (a f_L f_V + f_PE) cos(alpha)`` (``HillType::getForceFromActivation``, damping
    off, biorbd's default). biorbd's Hill muscles have no compliant tendon, so our elastic
    tendon (Thelen's tendon curve; tests/test_muscles.py) has no counterpart to check;
  * activation dynamics of biorbd's default state (``StateDynamics``):
    ``da/dt = (u - a)/tau``, ``tau = tau_a (0.5 + 1.5 a)`` if ``u > a`` else
    ``tau_d / (0.5 + 1.5 a)``, ``a`` and ``u`` raised to ``a_min`` (Thelen 2003, Eq. 1-2, in
    OpenSim's current form), defaults 10 ms, 40 ms, 0.01 on both sides; for any parameters.

Stated model differences (each tested as stated):
  1. Force-velocity of ``HillThelenType``: lengthening ``(1 + v F_len/k)/(1 + v/k)`` with
     ``k = 0.06``, ``F_len = 1.6`` is our lengthening branch (Thelen 2003, Eq. 6-7 solved for
     the force) with ``c = (2 + 2/A_f)/(F_len - 1) = 1/k``, i.e. ``A_f = 0.25``,
     ``F_len = 1.6`` (our default ``F_len`` is OpenSim 4's 1.4). Shortening
     ``(1 + A) B/(B - v) - A`` with ``A = B = 3/11`` equals ``(1 + v)/(1 - v/B)``: Hill's
     hyperbola of our shortening branch with ``A_f = 3/11`` instead of Thelen's 0.25
     (biorbd's header: "concentric is not from Thelen", fitted through ``f_V(-1/3) = 0.3``).
     And Thelen (2003, Eq. 6; OpenSim's ``Thelen2003Muscle``; ours) scale the maximum
     velocity by ``0.25 + 0.75 a``, biorbd does not: our ``f_V(v (0.25 + 0.75 a), a)`` is
     biorbd's ``f_V(v)``, exactly, on both branches.
  2. Pennation: biorbd keeps ``alpha = alpha_0`` and takes ``l_M = (l_MT - l_s)/cos(alpha_0)``
     with fibre velocity ``v_MT``; we use OpenSim's constant-thickness model
     (``MuscleFixedWidthPennationModel``: ``l_M sin(alpha) = l_opt sin(alpha_0)``,
     ``v_M = v_MT cos(alpha)``). They coincide for ``alpha_0 = 0`` and, for a pennated
     muscle, at ``l_M = l_opt`` at rest; elsewhere biorbd's force is our curves evaluated on
     its kinematics.
  3. ``HillDeGrooteType``'s active force-length (sum of three Gaussians) and force-velocity
     (``d1 asinh(d2 v + d3) + d4``) are De Groote et al. (2016)'s smooth curves, not Thelen's:
     different curves by design; the force combines them as above. biorbd normalises its
     De Groote fibre velocity by ``maxShorteningSpeed`` alone (m/s), its Thelen one by
     ``l_opt maxShorteningSpeed`` (optimal lengths/s): the same bioMod value means different
     speeds in the two types.
  4. ``StateDynamicsDeGroote`` blends the two rates smoothly (De Groote et al. 2016):
     ``da/dt = [(0.5 + f)/(tau_a (0.5 + 1.5 a)) + (0.5 - f)(0.5 + 1.5 a)/tau_d] (u - a)``,
     ``f = 0.5 tanh(b (u - a))`` with biorbd's ``b = 0.1``, so ``|f| <= 0.05`` for
     ``|u - a| <= 1`` (nearly the mean of the two rates, not a switch) and no ``a_min``.
  5. An excitation above 1 is used as it is by biorbd (only divided by ``maximalExcitation``,
     1 here); ours clamps it to 1 (:class:`ActivationDynamics`).

Tolerance: the agreeing quantities are the same closed forms evaluated in another order
(``expm1`` against ``exp - 1``, ``c`` against ``1/k``, CasADi against NumPy), so they differ
by a few ulps times the condition number of the curve (``|d ln f / d ln x| <= 15`` on these
grids, the passive curve at 1.8 l_opt): ``rtol 1e-14`` (45 ulps), and ``atol 1e-14 * scale``
near zero (``scale`` = 1 for the curves, F0 for forces, ``1/tau_a`` for rates).
"""

from __future__ import annotations

import importlib.util
import itertools
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

from motorider_pin.rider.groups import MUSCLE_GROUPS, muscle_group
from motorider_pin.rider.muscles import (
    ActivationDynamics,
    MuscleParameters,
    Thelen2003Curves,
    rigid_tendon_state,
)

REQUIRE = os.environ.get("MOTORIDER_REQUIRE_BIORBD") == "1"
RTOL = 1e-14
ATOL = 1e-14  # times the quantity's scale

# biorbd's Thelen force-velocity constants expressed as our parameters (difference 1)
THELEN_LONG = Thelen2003Curves(passive_shape=5.0, flen=1.6, af=0.25)
THELEN_SHORT = Thelen2003Curves(passive_shape=5.0, flen=1.6, af=3.0 / 11.0)
DEFAULT = Thelen2003Curves()

F0, LOPT, LS, VMAX = 1000.0, 0.10, 0.20, 10.0  # N, m, m, l_opt/s
MUSCLE = MuscleParameters("slider", F0, LOPT, LS, 0.0, VMAX)
PENNATED = MuscleParameters("pennated", F0, LOPT, LS, 0.3, VMAX)
L_NORM = np.linspace(0.4, 1.8, 15)  # l_M / l_opt
V_NORM = np.array([-1.3, -1.0, -0.8, -0.5, -0.2, -0.03, 0.0, 0.03, 0.2, 0.5, 1.0, 4.0])
ACTIVATIONS = np.array([0.01, 0.3, 0.7, 1.0])
RATES = np.array([0.0, 0.004, 0.01, 0.02, 0.1, 1 / 3, 0.5, 0.8, 0.99, 1.0])  # a and u
SLOW = {"activation_time_constant": 0.015, "deactivation_time_constant": 0.05,
        "minimum_activation": 0.02}


def _unpennated_rider_muscles():
    return [act for g in MUSCLE_GROUPS for act in muscle_group(g).actuators
            if act.muscle.pennation_angle_at_optimal == 0.0]


def _pennated_rider_muscles():
    return [act.muscle for g in MUSCLE_GROUPS for act in muscle_group(g).actuators
            if act.muscle.pennation_angle_at_optimal > 0.0]


def _spec(m: MuscleParameters, kind: str = "hillthelen", **extra) -> dict:
    return {"type": kind, "max_isometric_force": m.max_isometric_force,
            "optimal_fiber_length": m.optimal_fiber_length,
            "tendon_slack_length": m.tendon_slack_length,
            "pennation_angle": m.pennation_angle_at_optimal,
            "max_shortening_speed": m.max_contraction_velocity, **extra}


def _grid_points(m: MuscleParameters) -> list[list[float]]:
    """(l_MT, v_MT, a, u) over L_NORM x V_NORM x ACTIVATIONS, unpennated slider muscle."""
    return [[m.tendon_slack_length + ln * m.optimal_fiber_length,
             vn * m.max_contraction_velocity * m.optimal_fiber_length, a, a]
            for ln, vn, a in itertools.product(L_NORM, V_NORM, ACTIVATIONS)]


def _rate_points(m: MuscleParameters, excitations=RATES) -> list[list[float]]:
    l_mt = m.tendon_slack_length + m.optimal_fiber_length
    return [[l_mt, 0.0, a, u] for a, u in itertools.product(RATES, excitations)]


def _rider_points() -> tuple[list[list[float]], list[tuple]]:
    """Per unpennated rider muscle: its (l_MT(q), v_MT(q, qdot)) on a posture grid."""
    cases = []
    for act in _unpennated_rider_muscles():
        pts = []
        for q, qdot, a in itertools.product(np.linspace(-0.3, 0.3, 7), (-3.0, 0.0, 3.0),
                                            (0.05, 0.6, 1.0)):
            pts.append([act.mtu_length(q), act.mtu_velocity(q, qdot), a, a])
        cases.append((act.name, act.muscle, pts))
    return cases


def _request() -> dict:
    cases = {
        "thelen": {"muscle": _spec(MUSCLE), "points": _grid_points(MUSCLE)},
        "thelen_pennated": {"muscle": _spec(PENNATED), "points": [
            [LS + ln * LOPT * math.cos(0.3), vn * VMAX * LOPT, a, a]
            for ln, vn, a in itertools.product(L_NORM, V_NORM, ACTIVATIONS)]},
        "activation": {"muscle": _spec(MUSCLE), "points": _rate_points(MUSCLE)},
        "activation_slow": {"muscle": _spec(MUSCLE, **SLOW), "points": _rate_points(MUSCLE)},
        "activation_above_one": {"muscle": _spec(MUSCLE),
                                 "points": _rate_points(MUSCLE, np.array([1.2, 1.5]))},
        # De Groote's velocity unit is m/s in biorbd: v_max l_opt for the same muscle
        "degroote": {"muscle": _spec(MUSCLE, "hilldegroote", state_type="degroote",
                                     max_shortening_speed=VMAX * LOPT),
                     "points": _grid_points(MUSCLE)},
        "degroote_lopt_units": {"muscle": _spec(MUSCLE, "hilldegroote"),
                                "points": _grid_points(MUSCLE)},
        "degroote_activation": {"muscle": _spec(MUSCLE, "hilldegroote", state_type="degroote",
                                                **SLOW),
                                "points": _rate_points(MUSCLE)},
    }
    for name, m, pts in _rider_points():
        cases[f"rider_{name}"] = {"muscle": _spec(m), "points": pts}
    for m in _pennated_rider_muscles():  # at l_M = l_opt, at rest, a few activations
        l_mt = m.tendon_slack_length + m.optimal_fiber_length * math.cos(
            m.pennation_angle_at_optimal)
        cases[f"rider_pennated_{m.name}"] = {"muscle": _spec(m), "points": [
            [l_mt, 0.0, a, a] for a in (0.05, 0.6, 1.0)]}
    return {"cases": cases}


def _load_reference():
    path = REPO / "analysis" / "biorbd_reference.py"
    spec = importlib.util.spec_from_file_location("analysis_biorbd_reference", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def biorbd(request, tmp_path_factory) -> dict:
    """biorbd's values for :func:`_request`, per case and column (NumPy arrays)."""
    ref = _load_reference()
    python = os.environ.get("MOTORIDER_BIORBD_PYTHON")
    if not python:
        cache = getattr(request.config, "cache", None)  # absent under -p no:cacheprovider
        base = (Path(cache.mkdir("biorbd")) if cache is not None
                else tmp_path_factory.getbasetemp())
        venv = base / f"venv-{ref.REQUIREMENT.replace('==', '-')}-py{sys.version_info[0]}" \
                      f"{sys.version_info[1]}"
        try:
            python = ref.make_venv(venv)
        except (OSError, subprocess.SubprocessError) as exc:
            why = f"could not build the biorbd-casadi venv at {venv}: {exc}"
            if REQUIRE:
                pytest.fail(why)
            pytest.skip(why)
    reply = ref.evaluate(python, _request())
    reply["cases"] = {name: {k: np.asarray(v) for k, v in cols.items()}
                      for name, cols in reply["cases"].items()}
    return reply


def _ours(m: MuscleParameters, l_mt, v_mt, a):
    """Our rigid-tendon state at biorbd's (l_MT, v_MT, a), with difference 1 mapped: the
    velocity scaled by 0.25 + 0.75 a and the branch's A_f."""
    out = []
    for lmt, vmt, ai in zip(l_mt, v_mt, a, strict=True):
        curves = THELEN_SHORT if vmt < 0 else THELEN_LONG
        out.append(rigid_tendon_state(m, ai, lmt, vmt * (0.25 + 0.75 * ai), curves))
    return out


def _inputs(case):
    """(l_MT [m], v_MT [m/s]) as biorbd evaluated them, and the requested activations."""
    return case["mtu_length"], case["velocity"], case["_a"]


@pytest.fixture(scope="module")
def cases(biorbd) -> dict:
    """biorbd's values with the requested activation and excitation of each point added."""
    req = _request()["cases"]
    out = {}
    for name, cols in biorbd["cases"].items():
        pts = np.asarray(req[name]["points"])
        out[name] = {**cols, "_a": pts[:, 2], "_u": pts[:, 3]}
    return out


# ---------------------------------------------------------------------------------------
def test_reference_is_the_pinned_biorbd_in_its_own_casadi(biorbd):
    # the comparison is with the pinned release, on the CasADi that release requires
    assert biorbd["versions"] == {"biorbd_casadi": "1.12.4", "casadi": "3.8.1"}


def test_rigid_tendon_kinematics(cases):
    # unpennated, inextensible tendon: l_M = l_MT - l_s and v_M = v_MT in both codes
    c = cases["thelen"]
    np.testing.assert_allclose(c["fiber_length"], c["mtu_length"] - LS, rtol=RTOL, atol=1e-15)
    requested = np.asarray(_request()["cases"]["thelen"]["points"])[:, 1]
    np.testing.assert_allclose(c["velocity"], requested, rtol=RTOL)
    for lmt, vmt, lm in zip(c["mtu_length"], c["velocity"], c["fiber_length"], strict=True):
        st = rigid_tendon_state(MUSCLE, 0.5, lmt, vmt, DEFAULT)
        assert st.fiber_length == pytest.approx(lm, rel=RTOL)
        assert st.normalized_fiber_velocity == pytest.approx(vmt / (LOPT * VMAX), rel=RTOL)
        assert st.pennation_angle == 0.0


def test_thelen_active_and_passive_force_length(cases):
    c = cases["thelen"]
    ln = c["fiber_length"] / LOPT
    np.testing.assert_allclose(DEFAULT.active_force_length(ln), c["FlCE"], rtol=RTOL,
                               atol=ATOL)
    np.testing.assert_allclose(THELEN_LONG.passive_force_length(ln), c["FlPE"], rtol=RTOL,
                               atol=ATOL)
    # biorbd's Thelen k_PE = 5 is not our default 4 (the model files' value): both curves
    # are 0 at l_opt and 1 at 1 + e0M = 1.6, and differ by over 5 % elsewhere when stretched
    apart = (ln > 1.05) & (np.abs(ln - 1.6) > 0.05)
    assert np.all(np.abs(DEFAULT.passive_force_length(ln[apart]) - c["FlPE"][apart])
                  > 0.05 * c["FlPE"][apart])
    assert np.all(c["FlPE"][ln <= 1.0] <= 1e-15)


def test_degroote_passive_force_length_is_our_default(cases):
    c = cases["degroote"]
    ln = c["fiber_length"] / LOPT
    np.testing.assert_allclose(DEFAULT.passive_force_length(ln), c["FlPE"], rtol=RTOL,
                               atol=ATOL)


def test_thelen_force_velocity_with_the_stated_mapping(cases):
    c = cases["thelen"]
    v, a = c["velocity"] / (LOPT * VMAX), c["_a"]
    ours = np.array([(THELEN_SHORT if vi < 0 else THELEN_LONG).force_velocity(
        vi * (0.25 + 0.75 * ai), ai) for vi, ai in zip(v, a, strict=True)])
    np.testing.assert_allclose(ours, c["FvCE"], rtol=RTOL, atol=ATOL)
    # one A_f cannot give both of biorbd's branches: ours with 0.25 is another hyperbola
    short = (v < -0.05) & (v > -1.0) & (a == 1.0)
    assert np.all(np.abs(THELEN_LONG.force_velocity(v[short], 1.0) - c["FvCE"][short]) > 1e-3)


def test_thelen_muscle_force(cases):
    c = cases["thelen"]
    ours = np.array([st.tendon_force for st in _ours(MUSCLE, *_inputs(c))])
    np.testing.assert_allclose(ours, c["force"], rtol=RTOL, atol=ATOL * F0)
    assert np.ptp(c["force"]) > 0.5 * F0  # the grid spans the curves, not one corner


def test_rider_muscles_agree_where_unpennated(cases):
    # every unpennated muscle of the three groups, at its own l_MT(q), v_MT(q, qdot)
    names = [act.name for act in _unpennated_rider_muscles()]
    assert len(names) >= 10
    for act in _unpennated_rider_muscles():
        c = cases[f"rider_{act.name}"]
        ours = np.array([st.tendon_force for st in _ours(act.muscle, *_inputs(c))])
        np.testing.assert_allclose(ours, c["force"], rtol=RTOL,
                                   atol=ATOL * act.muscle.max_isometric_force,
                                   err_msg=act.name)


def test_pennated_muscles_coincide_at_optimal_length_at_rest(cases):
    for m in _pennated_rider_muscles():
        c = cases[f"rider_pennated_{m.name}"]
        ours = [rigid_tendon_state(m, a, lmt, 0.0, THELEN_LONG)
                for lmt, a in zip(c["mtu_length"], c["_a"], strict=True)]
        np.testing.assert_allclose([st.normalized_fiber_length for st in ours], 1.0,
                                   rtol=RTOL)
        np.testing.assert_allclose([st.tendon_force for st in ours], c["force"], rtol=RTOL,
                                   err_msg=m.name)


def test_pennation_model_is_the_stated_difference(cases):
    # biorbd: constant alpha_0, l_M = (l_MT - l_s)/cos(alpha_0), fibre velocity v_MT; our
    # curves on those kinematics give its force exactly
    c = cases["thelen_pennated"]
    alpha0 = PENNATED.pennation_angle_at_optimal
    lb = (c["mtu_length"] - LS) / math.cos(alpha0)
    np.testing.assert_allclose(c["fiber_length"], lb, rtol=RTOL)
    v, a = c["velocity"] / (LOPT * VMAX), c["_a"]
    fv = np.array([(THELEN_SHORT if vi < 0 else THELEN_LONG).force_velocity(
        vi * (0.25 + 0.75 * ai), ai) for vi, ai in zip(v, a, strict=True)])
    stated = F0 * (a * DEFAULT.active_force_length(lb / LOPT) * fv
                   + THELEN_LONG.passive_force_length(lb / LOPT)) * math.cos(alpha0)
    np.testing.assert_allclose(stated, c["force"], rtol=RTOL, atol=ATOL * F0)
    # and our constant-thickness model is another one away from l_opt: on 0.5-1.5 l_opt (of
    # biorbd's fibre) the fibre lengths differ by up to 0.062 l_opt, the forces by up to
    # 10 % of F0, 4.3 % isometric at full activation (docs/theory/rider_control.md)
    states = _ours(PENNATED, *_inputs(c))
    ours = np.array([st.tendon_force for st in states])
    band = (lb / LOPT >= 0.5 - 1e-9) & (lb / LOPT <= 1.5 + 1e-9)
    l_ours = np.array([st.normalized_fiber_length for st in states])
    assert np.max(np.abs(l_ours - lb / LOPT)[band]) == pytest.approx(0.0617, abs=5e-4)
    assert np.max(np.abs(ours - c["force"])[band]) / F0 == pytest.approx(0.103, abs=1e-3)
    rest = band & (c["velocity"] == 0.0) & (a == 1.0)
    assert np.max(np.abs(ours - c["force"])[rest]) / F0 == pytest.approx(0.043, abs=1e-3)


def test_degroote_force_combines_its_curves_the_same_way(cases):
    c = cases["degroote"]
    a = c["_a"]
    np.testing.assert_allclose(F0 * (a * c["FlCE"] * c["FvCE"] + c["FlPE"]), c["force"],
                               rtol=RTOL, atol=ATOL * F0)
    # De Groote's active curve peaks at l_opt too but is narrower than Thelen's gamma = 0.45
    # Gaussian: 0.30 against 0.70 at 0.6 l_opt, the largest gap on 0.6-1.4 l_opt
    # (docs/theory/rider_control.md)
    ln = c["fiber_length"] / LOPT
    assert np.all(np.abs(c["FlCE"][np.isclose(ln, 1.0)] - 1.0) < 1e-3)
    work = (ln >= 0.6 - 1e-9) & (ln <= 1.4 + 1e-9)
    gap = c["FlCE"][work] - DEFAULT.active_force_length(ln[work])
    assert gap.min() == pytest.approx(-0.401, abs=1e-3)
    assert ln[work][np.argmin(gap)] == pytest.approx(0.6)
    # biorbd's De Groote velocity unit: maxShorteningSpeed = 10 reads as 10 m/s, not
    # 10 l_opt/s, so the same velocity is 10x slower in normalised terms
    slow = cases["degroote_lopt_units"]
    ref = {round(v, 12): f for v, f in zip(c["velocity"], c["FvCE"], strict=True)}
    for v, f in zip(slow["velocity"], slow["FvCE"], strict=True):
        key = round(v / VMAX, 12)
        if key in ref:
            assert f == pytest.approx(ref[key], rel=RTOL)


@pytest.mark.parametrize(("case", "params"), [("activation", {}), ("activation_slow", SLOW)])
def test_activation_dynamics(cases, case, params):
    act = ActivationDynamics(**params)
    c = cases[case]
    scale = 1.0 / act.activation_time_constant
    np.testing.assert_allclose(act.derivative(c["_a"], c["_u"]), c["activation_dot"],
                               rtol=RTOL, atol=ATOL * scale)


def test_excitation_above_one_is_clamped_here_not_in_biorbd(cases):
    act = ActivationDynamics()
    c = cases["activation_above_one"]
    a = np.maximum(c["_a"], act.minimum_activation)
    raw = (c["_u"] - a) / act.time_constant(a, 1.0)  # 1.0 > a except at a = 1: same branch
    rising = a < 1.0
    np.testing.assert_allclose(raw[rising], c["activation_dot"][rising], rtol=RTOL)
    assert np.all(act.derivative(c["_a"], c["_u"])[rising] < c["activation_dot"][rising])


def test_degroote_activation_is_the_stated_smooth_blend(cases):
    act = ActivationDynamics(**SLOW)
    c = cases["degroote_activation"]
    a, u = c["_a"], c["_u"]  # not raised to a_min in this model
    g = 0.5 + 1.5 * a
    f = 0.5 * np.tanh(0.1 * (u - a))
    stated = ((0.5 + f) / (act.activation_time_constant * g)
              + (0.5 - f) * g / act.deactivation_time_constant) * (u - a)
    np.testing.assert_allclose(stated, c["activation_dot"], rtol=RTOL,
                               atol=ATOL / act.activation_time_constant)
    # and it is not our switch: deactivating from full activation it is about twice as fast
    ours = act.derivative(a, u)
    apart = np.abs(u - a) > 0.1
    assert np.max(np.abs(ours[apart] / c["activation_dot"][apart] - 1.0)) > 0.5
