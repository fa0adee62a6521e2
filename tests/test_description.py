"""The xacro description: committed URDFs, structure, geometry in REP-103 frames."""

from __future__ import annotations

import io
import sys

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from conftest import REPO
from pinocchio_reference import contact_points, holonomic_residual

sys.path.insert(0, str(REPO / "analysis"))
from render_urdfs import default_descriptions

from motorider_pin.description.urdf import render_urdf, urdf_differences
from motorider_pin.params import vehicle_parameters

POSE_CHAIN = ("x", "y", "z", "yaw", "roll", "pitch")


@pytest.mark.parametrize(("name", "pset"), list(default_descriptions()), ids=lambda x: str(x)[:40])
def test_committed_urdf_does_not_drift(name, pset):
    committed = REPO / "urdf" / f"{name}.urdf"
    assert committed.is_file(), f"run analysis/render_urdfs.py to create {committed}"
    rendered = render_urdf(vehicle_parameters(pset))
    # As documents, numbers toleranced: a byte-for-byte text check fails wherever a library
    # rounds the last bit differently (-4.1e-18 for 0.0) although the model is the same.
    drift = urdf_differences(rendered, committed.read_text())
    assert not drift, f"{committed}: {drift}; run analysis/render_urdfs.py"


def test_urdf_differences_sees_a_real_change_and_not_round_off():
    text = (REPO / "urdf" / "benchmark.urdf").read_text()
    assert urdf_differences(text, text) == []
    # Round-off: a zero written as -4e-18, a number written another way.
    noisy = text.replace(' xyz="0 0 0"', ' xyz="-4.118039299883879e-18 0.0 0e0"', 1)
    assert noisy != text and urdf_differences(noisy, text) == []
    # A real change: one mass by one part in 1e9, a renamed joint, a missing element.
    mass = text.index('<mass value="')
    start = mass + len('<mass value="')
    value = float(text[start:text.index('"', start)])
    heavier = text[:start] + repr(value * (1 + 1e-9)) + text[text.index('"', start):]
    assert any("mass" in d and "value" in d for d in urdf_differences(heavier, text))
    renamed = text.replace('name="steer"', 'name="steering"', 1)
    assert urdf_differences(renamed, text)
    fewer = text.replace(text[mass:text.index("/>", mass) + 2], "", 1)
    assert urdf_differences(fewer, text)


def test_structure(benchmark_vehicle):
    m = benchmark_vehicle.model
    assert m.nq == m.nv == 9
    assert benchmark_vehicle.q_names == (*POSE_CHAIN, "rear_wheel", "steer", "front_wheel")
    assert all(j.nq == j.nv == 1 for j in list(m.joints)[1:])
    # Only the massless links of the pose chain lack mass; every body has its own inertia.
    masses = {m.names[j]: m.inertias[j].mass for j in range(1, m.njoints)}
    assert [n for n, mass in masses.items() if mass == 0.0] == list(POSE_CHAIN[:-1])
    assert benchmark_vehicle.total_mass() == pytest.approx(94.0, abs=1e-12)


def test_urdf_parses_with_an_independent_parser(benchmark_vehicle):
    """yourdfpy reads the same text: same joints, same link masses."""
    robot = yourdfpy.URDF.load(io.StringIO(benchmark_vehicle.urdf), load_meshes=False)
    movable = {j.name for j in robot.robot.joints if j.type != "fixed"}
    assert movable == set(benchmark_vehicle.q_names)
    total = sum(link.inertial.mass for link in robot.robot.links if link.inertial is not None)
    assert total == pytest.approx(94.0, abs=1e-12)


def test_geometry_in_rep103(benchmark_vehicle):
    """Contacts at (0,0,0) and (w,0,0); steer axis through (w+c, 0, 0), tilted back by lam."""
    veh = benchmark_vehicle
    q = veh.q0
    np.testing.assert_allclose(holonomic_residual(veh, q), 0.0, atol=1e-15)
    np.testing.assert_allclose(contact_points(veh, q), [[0, 0, 0], [1.02, 0, 0]], atol=1e-15)
    m, d = veh.model, veh.model.createData()
    pin.forwardKinematics(m, d, q)
    oM = d.oMi[veh.joint_id("steer")]
    axis = oM.rotation[:, 2]
    lam = veh.vp.steer_axis_tilt
    np.testing.assert_allclose(axis, [-np.sin(lam), 0, np.cos(lam)], atol=1e-15)
    t = -oM.translation[2] / axis[2]
    np.testing.assert_allclose(oM.translation + t * axis, [1.02 + 0.08, 0, 0], atol=1e-15)
    # Mass centres where the parameters put them (z up).
    com = pin.centerOfMass(m, d, q)
    want = (
        85 * np.array([0.3, 0, 0.9])
        + 4 * np.array([0.9, 0, 0.7])
        + 2 * np.array([0, 0, 0.3])
        + 3 * np.array([1.02, 0, 0.35])
    ) / 94
    np.testing.assert_allclose(com, want, atol=1e-14)
    # Wheel frames are world-aligned at q0, spinning about y (left).
    for wheel in ("rear_wheel", "front_wheel"):
        np.testing.assert_allclose(d.oMi[veh.joint_id(wheel)].rotation, np.eye(3), atol=1e-15)


def test_front_frame_inertia_in_world_axes(benchmark_vehicle):
    """The tilted front-frame link still carries the published inertia in world axes."""
    veh = benchmark_vehicle
    m, d = veh.model, veh.model.createData()
    pin.forwardKinematics(m, d, veh.q0)
    jid = veh.joint_id("steer")
    R = d.oMi[jid].rotation
    I_world = R @ m.inertias[jid].inertia @ R.T
    np.testing.assert_allclose(I_world, veh.vp.front_frame.inertia, atol=1e-15)
    np.testing.assert_allclose(
        d.oMi[jid].act(m.inertias[jid].lever), veh.vp.front_frame.com, atol=1e-15
    )
