"""The Sharp & Limebeer (2001) motorcycle set: conversion from the source values, the rider
placed on the machine, every rider fidelity and tyre model, and its wobble and weave."""

from __future__ import annotations

import functools
import json
import math
import sys

import numpy as np
import pytest
from conftest import DATA, REPO

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set, vehicle_parameters
from motorider_pin.rider.anthropometry import DE_LEVA_MALE, RigidBody, compose
from motorider_pin.rider.posture import build_rider

sys.path.insert(0, str(REPO / "analysis"))
from sport_modes import candidates, wobble_and_weave

NAME = "sharp-limebeer2001"
SRC = json.loads((DATA / "sharp_limebeer2001.json").read_text())["parameters"]
#: The set's stated assumptions the tests check the posture against (see the YAML header).
MAIN_FRAME_IYY = 27.0  # kg m^2, in place of the source's unphysical Imny = 34.1
FOOTPEG = (0.72, 0.32)  # m, x and height of the ankle joints
LOWER = ("lower_body", "upper_leg_left", "upper_leg_right", "lower_leg_left", "lower_leg_right")


def sae_body(mass: float, x: float, z: float, ixx: float, iyy: float, izz: float, ixz: float):
    """A body given in SAE axes (z down) as a REP-103 RigidBody (heights -z, xz product -ixz)."""
    inertia = np.array([[ixx, 0.0, -ixz], [0.0, iyy, 0.0], [-ixz, 0.0, izz]])
    return RigidBody(mass, np.array([x, 0.0, -z]), inertia)


@pytest.fixture(scope="module")
def pset():
    return load_parameter_set(NAME)


def test_direct_conversions_from_the_published_values(pset):
    v, P = pset.values, SRC
    eps = P["epsilon"]
    expected = {
        "gravity": P["g"],
        "wheelbase": P["x6"] - P["x7"],
        "steer_axis_tilt": eps,
        # steer axis through p2: its ground point lies -z2 tan(eps) ahead of p2
        "trail": P["x2"] - P["z2"] * math.tan(eps) - P["x6"],
        "rear_wheel.radius": P["rwrad"],
        "rear_wheel.crown_radius": P["r_tcr"],
        "rear_wheel.mass": P["Mrw"],
        "rear_wheel.i_spin": P["Irwy"],
        "rear_wheel.i_diametral": P["Irwy"] / 2,
        "front_wheel.radius": P["fwrad"],
        "front_wheel.crown_radius": P["r_tcf"],
        "front_wheel.mass": P["Mfw"],
        "front_wheel.i_spin": P["Ifwy"],
        "front_wheel.i_diametral": P["Ifwy"] / 2,
        "front_frame.mass": P["Mff_str"],
        "front_frame.com_x": P["x3"],
        "front_frame.com_z": -P["z3"],
        "front_frame.ixx": P["Iff_strx"],
        "front_frame.iyy": P["Iff_stry"],
        "front_frame.izz": P["Iff_strz"],
        "front_frame.ixz": -P["Iff_strxz"],
        "steering.damper": P["Cp_str"],
        "suspension.front_stiffness": P["Ksf"],
        "suspension.front_damping": P["Csf"],
        "suspension.front_lower_mass": P["Mff_sus"],
        "suspension.rear_pivot_x": P["x11"],
        "suspension.rear_pivot_z": -P["z11"],
        "suspension.rear_stiffness": P["Ksr"],
        "suspension.rear_damping": P["Csr"],
        "suspension.swingarm_mass": P["Mswg_arm"],
        "rider.waist_x": P["x9"],
        "rider.waist_z": -P["z9"],
        "rider.lean_stiffness": P["Kp_ubr"],
        "rider.lean_damping": P["Cp_ubr"],
    }
    for end, e in (("front", "f"), ("rear", "r")):
        expected |= {
            f"tyres.{end}_cornering_stiffness": P[f"C_Fa{e}"],
            f"tyres.{end}_camber_stiffness": P[f"C_Fg{e}"],
            f"tyres.{end}_relaxation_length": P[f"sigma_fy{e}"],
            f"tyres.{end}_pneumatic_trail": P[f"t_p{e}"],
            f"tyres.{end}_twist_stiffness": P[f"C_Mg{e}"],
        }
    for key, want in expected.items():
        assert v[key] == pytest.approx(want, rel=1e-12, abs=1e-12), key
    # The front wheel is where p6 says, to the 1 mm static tyre deflection of the source.
    assert v["front_wheel.radius"] == pytest.approx(-P["z6"], abs=1.5e-3)


def test_rider_and_chassis_reproduce_the_source_bodies(pset):
    """rider.mass gives de Leva's upper body the source's Mubr; the thorax is de Leva's; and
    chassis + the rider's lower trunk and legs is the source's main frame exactly."""
    v, P = pset.values, SRC
    upper = ("upper_trunk", "middle_trunk", "head")
    fraction = sum(DE_LEVA_MALE[s].mass for s in upper) + 2 * sum(
        DE_LEVA_MALE[s].mass for s in ("upper_arm", "forearm", "hand")
    )
    assert v["rider.mass"] == pytest.approx(P["Mubr"] / fraction, rel=1e-12)
    rider = build_rider(v, "rigid", "spherical", v["steer_axis_tilt"])
    seg = rider.segments
    upper_link = compose(b for k, b in seg.items() if k not in LOWER)
    assert upper_link.mass == pytest.approx(P["Mubr"], rel=1e-12)
    # The thorax: de Leva's upper and middle trunk, upright above the waist (p9).
    thorax_mass = (DE_LEVA_MALE["upper_trunk"].mass + DE_LEVA_MALE["middle_trunk"].mass) * (
        v["rider.mass"]
    )
    assert v["rider.upper_body_mass"] == pytest.approx(thorax_mass, rel=1e-12)
    assert v["rider.pitch"] == 0.0 and P["x10"] == P["x9"]
    main = sae_body(P["Mmain"], P["x8"], P["z8"], P["Imnx"], MAIN_FRAME_IYY, P["Imnz"], P["Imnxz"])
    chassis = vehicle_parameters(pset, with_rider=False).rear_frame
    rebuilt = compose([chassis, *(seg[k] for k in LOWER)])
    assert rebuilt.mass == pytest.approx(main.mass, rel=1e-12)
    np.testing.assert_allclose(rebuilt.com, main.com, atol=1e-12)
    np.testing.assert_allclose(rebuilt.inertia, main.inertia, atol=1e-10)
    # The source's Imny is not a rigid body's; the replacement keeps the chassis physical.
    assert P["Imny"] > P["Imnx"] + P["Imnz"] > MAIN_FRAME_IYY
    e = np.linalg.eigvalsh(chassis.inertia)
    assert e[0] > 0 and e[2] < e[0] + e[1]


def test_rider_sits_on_the_machine(pset):
    """Waist at the source's rider joint, ankles on the footpegs, hands on the grips, hips
    above the seat and below the waist, the knees ahead of the hips."""
    v = pset.values
    rider = build_rider(v, "biomechanical", "spherical", v["steer_axis_tilt"])
    links = {link.name: link for link in rider.links}
    assert links["upper_body"].origin == pytest.approx((v["rider.waist_x"], 0, v["rider.waist_z"]))
    for side, s in (("left", 1.0), ("right", -1.0)):
        ankle = np.array(links[f"lower_leg_{side}"].visuals[0].end)
        np.testing.assert_allclose(ankle[[0, 2]], FOOTPEG, atol=1e-9)
        hip, knee = (np.array(links[f"{p}_{side}"].origin) for p in ("upper_leg", "lower_leg"))
        assert 0.5 < hip[2] < v["rider.waist_z"] and knee[0] > hip[0]
        grip = next(c for c in rider.closures if c.name == f"hand_{side}").point
        assert grip == pytest.approx(
            (v["handlebar.x"], s * v["handlebar.half_width"], v["handlebar.z"])
        )
    # Grips behind the steer axis at their height, within a hand's reach of it.
    lam, x_axis = v["steer_axis_tilt"], v["wheelbase"] + v["trail"]
    axis_x_at_grips = x_axis - v["handlebar.z"] * math.tan(lam)
    assert 0.0 < axis_x_at_grips - v["handlebar.x"] < 0.1


def test_geometry_is_physical_and_as_published(pset):
    v, P = pset.values, SRC
    assert 0.0 < v["trail"] < v["wheelbase"]
    # The steer axis passes through the front wheel: its offset from the wheel centre.
    offset = v["front_wheel.radius"] * math.sin(v["steer_axis_tilt"]) - v["trail"] * math.cos(
        v["steer_axis_tilt"]
    )
    assert 0.0 < offset < v["front_wheel.radius"]
    # ... and the source's p6 lies that far ahead of the axis through p2.
    eps = P["epsilon"]
    p6_offset = (P["x6"] - P["x2"]) * math.cos(eps) - (P["z6"] - P["z2"]) * math.sin(eps)
    assert offset == pytest.approx(p6_offset, abs=1.5e-3 * math.sin(eps) + 1e-12)
    assert math.degrees(v["steer_axis_tilt"]) == pytest.approx(29.79, abs=0.01)


@pytest.mark.parametrize("rider", ["rigid", "upper_body", "biomechanical"])
@pytest.mark.parametrize("tyre", ["linear", "magic_formula"])
def test_builds_and_linearises_with_every_rider_and_tyre(rider, tyre):
    veh = build_vehicle(NAME, rider=rider, tyre=tyre)
    P = SRC
    source_total = P["Mmain"] + P["Mubr"] + P["Mff_str"] + P["Mff_sus"] + P["Mfw"] + P["Mrw"]
    m = veh.model
    total = sum(m.inertias[j].mass for j in range(1, m.njoints))
    assert total == pytest.approx(source_total, rel=1e-12)
    lin = ReducedDynamics(veh).linearise(40.0)
    assert np.all(np.isfinite(lin.A))


def sweep(rider: str, tyre: str, speeds):
    rd = ReducedDynamics(build_vehicle(NAME, rider=rider, tyre=tyre))
    return [wobble_and_weave(rd, float(v)) for v in speeds]


SPEEDS = (20.0, 40.0, 60.0, 80.0)


@pytest.mark.parametrize("tyre", ["linear", "magic_formula"])
def test_rigid_rider_wobble_and_weave_in_the_published_ranges(tyre):
    """Ranges and trends, not values: the source's figures were not at hand. Wobble 6-10 Hz
    and weave 2-4 Hz at high speed (issue 13; within Cossalter 2006, ch. 7: weave up to
    about 4 Hz, wobble about 4-10 Hz), weave damping falling with speed. With the source's
    frame twist the wobble is damped at every speed and its damping rises with speed (the
    flexible-frame trend: Spierings 1981, Sharp & Limebeer 2001; the rigid frame's falls
    through zero: tests/test_compliance.py)."""
    modes = sweep("rigid", tyre, SPEEDS)
    wobble = [m[0] for m in modes]
    weave = [m[1] for m in modes]
    assert all(6.0 < w.frequency_hz < 10.0 for w in wobble)
    assert all(2.0 < w.frequency_hz < 4.0 for w in weave[1:])
    # Weave: frequency up, damping down with speed (the classic high-speed weave).
    f = [w.frequency_hz for w in weave]
    z = [w.damping_ratio for w in weave]
    assert f == sorted(f) and z == sorted(z, reverse=True) and z[-1] > 0.0
    # Wobble gains damping with speed on the flexible frame.
    zw = [w.damping_ratio for w in wobble]
    assert zw == sorted(zw) and zw[0] > 0.0


def test_magic_formula_linearises_to_the_linear_tyre():
    A_lin = ReducedDynamics(build_vehicle(NAME, tyre="linear")).linearise(40.0).A
    A_mf = ReducedDynamics(build_vehicle(NAME, tyre="magic_formula")).linearise(40.0).A
    np.testing.assert_allclose(A_mf, A_lin, rtol=1e-8, atol=1e-8)


@functools.cache
def _biomechanical() -> ReducedDynamics:
    return ReducedDynamics(build_vehicle(NAME, rider="biomechanical"))


def test_biomechanical_rider_wobble_and_weave():
    """The passive biomechanical rider (lower body held by the saddle, as the source) keeps
    wobble 6-10 Hz and weave 2-4 Hz at high speed (issue 13), both damped, and damps the
    weave more than the rigid rider at high speed (its arms and upper body absorb it)."""
    import sport_modes

    rigid = sweep("rigid", "linear", (80.0,))[0]
    # Followed by continuity (sport_modes.track): at 60-80 m/s the frame-twist mode
    # (12-13 Hz, twist and rider lean) carries as large a steer share as the wobble.
    bio = [r[1:] for r in sport_modes.track(_biomechanical(), np.array(SPEEDS))]
    for speed, (wob, wea) in zip(SPEEDS, bio, strict=True):
        assert wob.damping_ratio > 0.0 and 0.5 < wea.frequency_hz < 4.0 and wea.damping_ratio > 0.0
        assert 6.0 < wob.frequency_hz < 10.0, speed
    assert all(wea.frequency_hz > 2.0 for _, wea in bio[1:])
    assert bio[-1][1].damping_ratio > rigid[1].damping_ratio


def test_rider_roll_on_the_saddle_is_what_raises_the_biomechanical_wobble():
    """Why the set holds the rider's lower body stiffly: with the seed's pelvis-saddle and
    lumbar compliance (20 kN/m, 10 kN m/rad) the rider (lower body, legs, trunk) rolls on the
    saddle inside the wobble (its eigenvector: lower-body roll as large as the machine's),
    which rises with speed to 10.1 Hz at 80 m/s while the rigid rider's falls to 6.55 Hz;
    held as in the source (the set), the wobble stays within 10 % of the rigid rider's.
    (10x stiffer than the set: 6.14 against 6.12 Hz at 80 m/s; not rebuilt here.)"""
    soft = {"rider.pelvis_slide_stiffness": 2.0e4, "rider.lumbar_stiffness": 1.0e4}

    def wobble(rd):
        # The wobble: the steer mode at 20 m/s (unambiguous there), followed to 80 m/s.
        lam = wobble_and_weave(rd, 20.0)[0].eigenvalue
        for V in (50.0, 80.0):
            lam = min((c[1] for c in candidates(rd, V)[0]), key=lambda x: abs(x - lam))
        return lam

    lam_soft = wobble(ReducedDynamics(build_vehicle(NAME, soft, rider="biomechanical")))
    f_soft, f_set = lam_soft.imag / (2 * np.pi), wobble(_biomechanical()).imag / (2 * np.pi)
    rigid = sweep("rigid", "linear", (80.0,))[0][0].frequency_hz
    assert f_soft > 10.0 and abs(f_set - rigid) < 0.1 * rigid


def test_analysis_script_prints_the_table(capsys, tmp_path):
    import sport_modes

    assert sport_modes.main(["--speeds", "60:80:2", "--every", "1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split() == ["speed_m_s", "wobble_hz", "wobble_zeta", "weave_hz", "weave_zeta"]
    assert [float(line.split()[0]) for line in out[1:]] == [60.0, 80.0]


def test_not_modelled_block_keeps_the_source_values():
    """Frame twist, tyre radial stiffness and aerodynamics are modelled (their groups equal
    the source, heights -z); the rest stays recorded for the elements still to come."""
    import yaml

    from motorider_pin.params.parse import _data_dir

    doc = yaml.safe_load((_data_dir() / f"{NAME}.yaml").read_text())
    nm, P, par = doc["notes"]["not_modelled"], SRC, doc["parameters"]
    assert par["compliance"] == {
        "frame_twist": {
            "joint_x": P["x2"],
            "joint_z": -P["z2"],
            "stiffness": P["Kp_twst"],
            "damping": P["Cp_twst"],
        }
    }
    t = par["tyre_radial"]
    assert (t["front_stiffness"], t["rear_stiffness"]) == (P["Ktf"], P["Ktr"])
    a = par["aero"]
    assert (a["centre_of_pressure_x"], a["centre_of_pressure_z"]) == (P["x1"], -P["z1"])
    assert (a["drag_area"], a["lift_area"]) == (P["CDA"], P["CLA"])
    assert not {"frame_twist", "tyre_radial", "aerodynamics"} & set(nm)
    assert nm["suspension_preload"] == {"front": P["f_sprld0"], "rear": P["r_sprld0"]}
    load = nm["tyre_load_dependence"]
    for k in ("n_af", "n_ar", "n_gf", "n_gr", "p_agf", "p_agr", "p_ggf", "p_ggr"):
        assert load[k] == P[k], k
    for k in ("q_aaf", "q_aar", "q_ggf", "q_ggr"):
        assert load[k] == P[k], k
    assert (load["nominal_load_front"], load["nominal_load_rear"]) == (P["fw_ld0"], P["rw_ld0"])
    assert nm["rear_spring_points"] == {
        "bottom": [P["x12"], -P["z12"]],
        "top": [P["x13"], -P["z13"]],
    }
    assert nm["front_suspension_joint"] == [P["x4"], -P["z4"]]


def _wobble_at(overrides, speeds):
    rd = ReducedDynamics(build_vehicle(NAME, overrides, rider="rigid", tyre="linear"))
    return [wobble_and_weave(rd, V)[0] for V in speeds]


def test_steering_damper_damps_the_wobble_at_every_speed():
    """The steering damper's classic effect (Sharp 1971; Cossalter 2006, ch. 7): wobble
    damping rises with the damper at every speed; without it (the source's 7.4 N m s/rad
    removed) the low-speed wobble is unstable."""
    speeds = (20.0, 50.0, 80.0)
    none, source, double = (
        _wobble_at({"steering.damper": c}, speeds) for c in (0.0, 7.4, 14.8)
    )
    for a, b, c in zip(none, source, double, strict=True):
        assert a.damping_ratio < b.damping_ratio < c.damping_ratio
    assert none[0].damping_ratio < 0.0 < source[0].damping_ratio


def test_pneumatic_trail_raises_the_wobble_frequency_and_costs_low_speed_damping():
    """The front pneumatic trail adds to the mechanical trail's aligning stiffness: the wobble
    frequency rises with it at every speed, and at low and medium speed (20, 50 m/s) its
    damping falls (measured: zeta 0.054, 0.023, 0.000 at 20 m/s for 0, 0.03, 0.06 m)."""
    speeds = (20.0, 50.0)
    rows = [_wobble_at({"tyres.front_pneumatic_trail": t}, speeds) for t in (0.0, 0.03, 0.06)]
    for k in range(len(speeds)):
        f = [r[k].frequency_hz for r in rows]
        z = [r[k].damping_ratio for r in rows]
        assert f == sorted(f) and z == sorted(z, reverse=True), speeds[k]


def test_sport_checks_script_prints_and_writes(tmp_path, capsys):
    """analysis/sport_checks.py: steady turns at 40 deg roll (dynamic and static loads) and the
    trail and damper studies, to --json; the turns steer into the turn (right) with a torque
    into the turn, and dynamic loads change the torque by less than 1 % there."""
    import sport_checks

    out = tmp_path / "c.json"
    args = ["--turn-speeds", "20:40:2", "--wobble-speeds", "40:40:1", "--json", str(out)]
    assert sport_checks.main(args) == 0
    doc = json.loads(out.read_text())
    dyn, sta = doc["steady_turns"]["dynamic"], doc["steady_turns"]["static"]
    assert [t["speed"] for t in dyn] == [20.0, 40.0]
    for d, s in zip(dyn, sta, strict=True):
        assert d["steer"] < 0.0 and d["steer_torque"] < 0.0 and d["radius"] < 0.0
        assert d["steer_torque"] == pytest.approx(s["steer_torque"], rel=1e-2)
    assert set(doc["wobble"]) == {"tyres.front_pneumatic_trail", "steering.damper"}
    assert "steady turns at 40 deg roll" in capsys.readouterr().out
