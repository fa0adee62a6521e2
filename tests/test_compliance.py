"""Compliance as joints in the description (frame twist, fork bending), radial tyre springs
and aerodynamics (issue 13, items 2-4): each optional, its stiff limit the rigid model at
first order, the aero wrench in the straight-running equilibrium, the parametric twin."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from pinocchio_reference import contact_points

from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.contact import contact_offset
from motorider_pin.model.parametric import ParametricModel
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set

NAME = "sharp-limebeer2001"
NEW = ("compliance.", "tyre_radial.", "aero.")
FORK = {
    "compliance.fork_bending.stiffness": 30000.0,
    "compliance.fork_bending.damping": 50.0,
    "compliance.fork_bending.joint_x": 1.2,  # on the fork, below the steer head
    "compliance.fork_bending.joint_z": 0.62,
}


def sport(keep: tuple[str, ...] = (), **values: float):
    """The sport set with only the new groups named in ``keep`` (prefixes), plus values."""
    base = load_parameter_set(NAME)
    v = {k: x for k, x in base.values.items() if not k.startswith(NEW) or k.startswith(keep)}
    v.update({k.replace("__", "."): x for k, x in values.items()})
    return dataclasses.replace(base, values=v)


def slow(rd: ReducedDynamics, speed: float, cut: float) -> np.ndarray:
    ev = np.linalg.eigvals(rd.linearise(speed).A)
    return np.sort_complex(ev[np.abs(ev) < cut])


def converge(rigid, stiff, ks, speed=20.0, cut=150.0):
    """Errors of the slow eigenvalues of ``stiff(k)`` against ``rigid`` for each k."""
    ref = slow(ReducedDynamics(build_vehicle(rigid)), speed, cut)
    errs = []
    for k in ks:
        got = slow(ReducedDynamics(build_vehicle(stiff(k))), speed, cut)
        assert len(got) == len(ref)
        errs.append(np.abs(got - ref).max())
    return np.array(errs)


def test_absent_groups_add_nothing():
    """Without the groups the description has none of the new joints (the shipped sets'
    URDFs are unchanged: tests/test_description.py)."""
    for name in ("seed-motorcycle", "benchmark", "sharp1971"):
        veh = build_vehicle(name)
        assert not {"frame_twist", "fork_bending", "rear_tyre", "front_tyre"} & set(veh.q_names)
        assert veh.vp.aero is None and all(c.tread is None for c in veh.contacts)
    veh = build_vehicle(NAME)
    assert {"frame_twist", "rear_tyre", "front_tyre"} <= set(veh.q_names)
    assert "fork_bending" not in veh.q_names


@pytest.mark.parametrize(
    ("group", "extra"),
    [
        ("compliance.frame_twist", {}),
        ("compliance.fork_bending", FORK),
    ],
)
def test_stiff_structural_compliance_is_the_rigid_frame_at_first_order(group, extra):
    """Stiffness k -> inf: the slow eigenvalues tend to the rigid frame's, error ~ 1/k."""
    keep = ("compliance.frame_twist",) if group.endswith("twist") else ()

    def stiff(k):
        return sport(keep, **{**extra, f"{group}.stiffness": k})

    errs = converge(sport(), stiff, (1e6, 1e7, 1e8))
    print(group, "errors [1/s]:", errs, "ratios:", errs[:-1] / errs[1:])
    ratios = errs[:-1] / errs[1:]
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errs[-1] < 2e-2  # of eigenvalues up to 150 1/s


def test_stiff_tyre_springs_are_rigid_radial_contact_at_first_order():
    def stiff(k):
        return sport(
            ("tyre_radial.",), tyre_radial__rear_stiffness=k, tyre_radial__front_stiffness=k
        )

    errs = converge(sport(), stiff, (1e7, 1e8, 1e9), cut=200.0)
    print("tyre_radial errors [1/s]:", errs, "ratios:", errs[:-1] / errs[1:])
    ratios = errs[:-1] / errs[1:]
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errs[-1] < 2e-3  # of eigenvalues up to 200 1/s


def test_tyre_springs_carry_the_static_loads():
    """At rest each tyre deflects by its load over its stiffness (radial, upright)."""
    rd = ReducedDynamics(build_vehicle(sport(("tyre_radial.",))))
    veh = rd.vehicle
    x = rd.equilibrium(1.0)
    t = veh.vp.tyre_radial
    for k, end in enumerate(("rear", "front")):
        deflection = x[rd.lin_q.index(veh.index(f"{end}_tyre"))]
        assert deflection * t[f"{end}_stiffness"] == pytest.approx(rd.normal_loads[k], rel=1e-9)


def test_frame_twist_trend_against_the_rigid_frame():
    """Frame (twist) compliance lowers the wobble frequency, destabilises wobble at low
    speed and stabilises it at high speed (Spierings 1981; Sharp & Limebeer 2001)."""
    import sys

    from conftest import REPO

    sys.path.insert(0, str(REPO / "analysis"))
    from sport_modes import wobble_and_weave

    rigid = ReducedDynamics(build_vehicle(sport()))
    twist = ReducedDynamics(build_vehicle(sport(("compliance.frame_twist",))))
    lo = [wobble_and_weave(rd, 20.0)[0] for rd in (rigid, twist)]
    hi = [wobble_and_weave(rd, 80.0)[0] for rd in (rigid, twist)]
    assert twist.vehicle.index("frame_twist") >= 0
    assert lo[1].frequency_hz < lo[0].frequency_hz and hi[1].frequency_hz < hi[0].frequency_hz
    assert lo[1].damping_ratio < lo[0].damping_ratio
    assert hi[0].damping_ratio < 0.0 < hi[1].damping_ratio


def test_aero_drag_is_balanced_by_the_drive_and_loads_shift_by_the_moment_balance():
    """Straight running at V (the sport set: frame twist, tyre springs, aero, plus a
    pitching moment): the drive torque is F_D r_R, the rear traction F_D; the normal loads
    carry the weight less the lift and satisfy the moment balance about the rear contact
    with drag, lift and pitching moment at the centre of pressure in the equilibrium
    posture (which the aero load has moved)."""
    pset = sport(NEW, aero__pitch_moment_volume=0.05)  # with the twist and tyre springs
    rd = ReducedDynamics(build_vehicle(pset))
    veh = rd.vehicle
    a, r_rear = veh.vp.aero, veh.vp.rear_wheel.radius
    nl, nt = len(rd.lin_q), len(rd.tyres)
    for V in (20.0, 60.0):
        x = rd.equilibrium(V)
        f0 = np.zeros(len(rd.input_idx))
        lin = rd.linear_function(x=x, V=V, f=f0, fq=np.zeros(nl), Fz=rd.tyre_loads())
        drive = float(lin["drive"])
        q = rd.configuration(x, V)[0]
        h = 0.5 * a["air_density"] * V**2
        drag, lift, moment = h * a["drag_area"], h * a["lift_area"], h * a["pitch_moment_volume"]
        assert drive == pytest.approx(drag * r_rear, rel=1e-9)
        # Normal loads at speed: the reactions with the drive torque applied.
        u = np.zeros(len(rd.ind_v))
        u[rd.fwd_u] = V / r_rear
        tau = np.zeros(veh.nv)
        tau[veh.index("rear_wheel")] = drive
        lam = np.asarray(rd.reactions(q, u, tau, np.zeros(nt))).ravel()
        n_rear, n_front = lam[0], lam[2]
        m, data = veh.model, veh.model.createData()
        weight = veh.total_mass() * veh.vp.gravity
        com = pin.centerOfMass(m, data, q)
        pts = contact_points(veh, q)  # the deflected contacts: the normal forces' points
        # The tangential rows roll on the undeflected radius: the traction acts there, at
        # the deflection above the ground (contact.WheelContact.tread).
        rolling = [
            data.oMi[veh.joint_id(wc.joint)].translation
            + np.array(contact_offset(data.oMi[veh.joint_id(wc.joint)].rotation, wc))
            for wc in veh.contacts
        ]
        traction = sum((rolling[k][2] - pts[0][2]) * lam[2 * k + 1] for k in range(2))
        assert lam[1] == pytest.approx(drag, rel=1e-9) and abs(lam[3]) < 1e-9 * weight
        M = data.oMi[veh.joint_id("pitch")]
        cop = M.act(np.array([a["centre_of_pressure_x"], 0.0, a["centre_of_pressure_z"]]))
        assert n_rear + n_front == pytest.approx(weight - lift, rel=1e-9)
        # Moments about the rear contact, about y (nose-up pitching moment: about -y).
        arm = pts[1] - pts[0]
        balance = (
            -arm[0] * n_front
            + (com[0] - pts[0][0]) * weight
            - (cop[2] - pts[0][2]) * drag
            - (cop[0] - pts[0][0]) * lift
            - moment
            + traction
        )
        assert abs(balance) < 1e-9 * weight
        static = rd.normal_loads
        assert n_front < static[1]  # drag and lift unload the front


def test_parametric_twin_keeps_the_new_elements():
    veh = build_vehicle(sport(NEW, **FORK))
    rp = ReducedDynamics(veh, ParametricModel(veh))
    point = sport(
        NEW,
        **{**FORK, "compliance.fork_bending.stiffness": 20000.0},
        aero__drag_area=0.5,
        tyre_radial__front_stiffness=90000.0,
        compliance__frame_twist__joint_z=0.8,
    )
    exact = slow(ReducedDynamics(build_vehicle(point)), 30.0, 1e9)
    got = slow(rp.at(point), 30.0, 1e9)
    np.testing.assert_allclose(got, exact, rtol=1e-9, atol=1e-9)


def test_info_lists_compliance_joints_and_tyre_springs(capsys):
    assert main(["info", NAME]) == 0
    out = capsys.readouterr().out
    assert "frame_twist" in out and "K = 34100 N m/rad" in out
    assert "rear_tyre" in out and "K = 170000 N/m" in out and "K = 115000 N/m" in out
    assert "aerodynamics on the rear frame" in out and "C_D A = 0.312 m^2" in out
    assert main(["info", "seed-motorcycle"]) == 0
    assert "compliance joints" not in capsys.readouterr().out
