"""Rendering of the xacro vehicle description to URDF text.

The xacro macros (top-level ``xacro/``, installed as ``motorider_pin.xacro``) read the
validated parameter set through ``xacro.load_yaml``: the parameters have one source of truth,
and the derived geometry of the joints and inertials (steer-axis point, fork offset, local
inertial frames) comes from :mod:`motorider_pin.description.geometry`, whose array-generic
functions the
parametric twin evaluates on CasADi symbols too.
"""

from __future__ import annotations

import math
import tempfile
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import xacro
import yaml

from motorider_pin.description.geometry import derived_geometry
from motorider_pin.params.convert import Body, VehicleParameters, Wheel
from motorider_pin.rider.anthropometry import RigidBody, compose

__all__ = [
    "XACRO_DIR",
    "description_mapping",
    "render_urdf",
    "urdf_differences",
    "urdf_fields",
    "xacro_mapping",
]


def _xacro_dir() -> Path:
    # A source checkout (or editable install) has the top-level xacro/ beside the package; a
    # wheel installs the same folder as the data package motorider_pin.xacro.
    checkout = Path(__file__).resolve().parents[2] / "xacro"
    if (checkout / _TOP).is_file():
        return checkout
    return Path(str(resources.files("motorider_pin") / "xacro"))


_TOP = "vehicle.urdf.xacro"
#: Folder holding the xacro sources.
XACRO_DIR = _xacro_dir()


def _inertial(body: RigidBody, origin: np.ndarray) -> dict[str, Any]:
    I = body.inertia
    return {
        "mass": float(body.mass),
        "com": [float(x) for x in body.com - origin],
        "ixx": float(I[0, 0]),
        "iyy": float(I[1, 1]),
        "izz": float(I[2, 2]),
        "ixy": float(I[0, 1]),
        "ixz": float(I[0, 2]),
        "iyz": float(I[1, 2]),
    }


def _visual(v: Any, origin: np.ndarray) -> dict[str, Any]:
    start = np.array(v.start)
    if v.shape == "sphere":
        return {
            "shape": "sphere",
            "xyz": [float(x) for x in start - origin],
            "rpy": [0, 0, 0],
            "radius": v.radius,
            "length": 0.0,
        }
    end = np.array(v.end)
    d = end - start
    length = float(np.linalg.norm(d))
    z = d / length
    # A rotation taking the cylinder's z axis to d (Rodrigues from z).
    axis = np.cross([0.0, 0.0, 1.0], z)
    angle = float(np.arctan2(np.linalg.norm(axis), z[2]))
    R = np.eye(3) if np.linalg.norm(axis) < 1e-12 else pin.exp3(axis / np.linalg.norm(axis) * angle)
    rpy = pin.rpy.matrixToRpy(R)
    return {
        "shape": "cylinder",
        "xyz": [float(x) for x in 0.5 * (start + end) - origin],
        "rpy": [float(x) for x in rpy],
        "radius": v.radius,
        "length": length,
    }


def description_mapping(vp: VehicleParameters) -> dict[str, Any]:
    """The core (two-wheeler) parameters of ``vp`` as a nested plain-float mapping, vehicle
    names: SI units (m, kg, kg m^2, rad, m/s^2), inertias about each mass centre (REP-103)."""

    def body(b: Body) -> dict[str, float]:
        I = b.inertia
        return {
            "mass": b.mass,
            "com_x": float(b.com[0]),
            "com_z": float(b.com[2]),
            "ixx": float(I[0, 0]),
            "iyy": float(I[1, 1]),
            "izz": float(I[2, 2]),
            "ixz": float(I[0, 2]),
        }

    def wheel(w: Wheel) -> dict[str, float]:
        return {
            "radius": w.radius,
            "crown_radius": w.crown_radius,
            "mass": w.mass,
            "i_diametral": w.i_diametral,
            "i_spin": w.i_spin,
        }

    return {
        "name": vp.name,
        "gravity": vp.gravity,
        "wheelbase": vp.wheelbase,
        "trail": vp.trail,
        "steer_axis_tilt": vp.steer_axis_tilt,
        "rear_wheel": wheel(vp.rear_wheel),
        "front_wheel": wheel(vp.front_wheel),
        "rear_frame": body(vp.rear_frame),
        "front_frame": body(vp.front_frame),
    }


def xacro_mapping(vp: VehicleParameters, visuals: bool = True) -> dict[str, Any]:
    """The mapping the xacro macros read: core parameters, lumped rear frame, rider, suspension.

    ``visuals=False`` leaves the rider's visuals out (the dynamics does not read them).

    Rider links are world-aligned at the design posture with their frame at their proximal
    joint; positions are given relative to the parent link's frame (all parents of rider
    links are world-aligned: the rear frame or another rider link).
    """
    tree = description_mapping(vp)
    rider = vp.rider
    lumped = compose([vp.rear_frame, *(rider.lumped_into_rear_frame if rider else ())])
    tree["rear_frame"] = _inertial(lumped, np.zeros(3))
    tree["suspension"] = dict(vp.suspension) if vp.suspension else None
    tree["handlebar"] = dict(vp.handlebar) if vp.handlebar else None
    for key in ("fork_bending", "frame_twist", "tyre_radial"):
        tree[key] = dict(getattr(vp, key)) if getattr(vp, key) else None
    tree["derived"] = derived_geometry(tree)
    links = []
    if rider is not None:
        origins = {"rear_frame": np.zeros(3)}
        for link in rider.links:
            o = np.array(link.origin)
            origins[link.name] = o
            links.append(
                {
                    "name": link.name,
                    "parent": link.parent,
                    "xyz": [float(x) for x in o - origins[link.parent]],
                    "joints": [
                        {"name": j.name, "type": j.kind, "axis": [float(a) for a in j.axis]}
                        for j in link.joints
                    ],
                    "inertial": _inertial(link.body, o) if link.body.mass > 0 else None,
                    "visuals": [_visual(v, o) for v in link.visuals] if visuals else [],
                }
            )
    tree["rider_links"] = links
    # Segments a fidelity lumps into the rear frame are still drawn (massless link).
    tree["rider_visuals"] = (
        [_visual(v, np.zeros(3)) for v in rider.lumped_visuals]
        if rider is not None and visuals
        else []
    )
    return tree


def render_urdf(vp: VehicleParameters) -> str:
    """Render the URDF text of a vehicle.

    Parameters
    ----------
    vp : VehicleParameters
        Validated parameters in the model frame (SI units, REP-103).

    Returns
    -------
    str
        URDF XML. Floats are written with ``repr`` precision, so the round trip through text
        loses nothing.
    """
    with tempfile.TemporaryDirectory(prefix="motorider_") as tmp:
        path = Path(tmp) / "params.yaml"
        path.write_text(yaml.safe_dump(xacro_mapping(vp), sort_keys=True), encoding="utf-8")
        doc = xacro.process_file(str(XACRO_DIR / _TOP), mappings={"params": str(path)})
        text = doc.toprettyxml(indent="  ")
    # xacro's banner names the temporary file; drop it so the text depends on the parameters only.
    lines = [ln for ln in text.splitlines() if not ln.startswith(("<!-- |", "<!-- ===="))]
    return "\n".join(lines) + "\n"


#: Tolerances of :func:`urdf_differences`: relative, and an absolute floor in SI units (m, rad,
#: kg, kg m^2) far below any physical value of a vehicle, so that round-off zeros such as
#: ``-4.1e-18`` (a rotation's last bit on another platform) equal ``0.0``.
URDF_RTOL = 1e-12
URDF_ATOL = 1e-15


def _number(token: str) -> float | None:
    try:
        value = float(token)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _tokens_differ(a: str, b: str, rtol: float, atol: float) -> bool:
    ta, tb = a.split(), b.split()
    if len(ta) != len(tb):
        return True
    for x, y in zip(ta, tb, strict=True):
        fx, fy = _number(x), _number(y)
        if fx is None or fy is None:
            if x != y:
                return True
        elif abs(fx - fy) > atol + rtol * max(abs(fx), abs(fy)):
            return True
    return False


def urdf_differences(
    a: str, b: str, rtol: float = URDF_RTOL, atol: float = URDF_ATOL, most: int = 10
) -> list[str]:
    """Where two URDF texts differ as documents: structure exact, numbers to a tolerance.

    Elements are compared in document order (tag, attribute names, text); an attribute or a
    text made of numbers is compared number by number, ``|x - y| <= atol + rtol max(|x|,
    |y|)``; any other token exactly. Comments, white space and the way a number is written
    (``0.0``, ``-4.1e-18``, ``1e-3``) do not count, so the same model rendered on platforms
    whose libraries round the last bit differently compares equal.

    Parameters
    ----------
    a, b : str
        URDF XML texts.
    rtol, atol : float
        Relative tolerance and absolute floor (SI units).
    most : int
        How many differences to list at the most.

    Returns
    -------
    list of str
        One line per difference (``element path: attribute: a != b``); empty when the two
        describe the same model.
    """
    ea, eb = ET.fromstring(a), ET.fromstring(b)
    out: list[str] = []

    def walk(x: ET.Element, y: ET.Element, path: str) -> None:
        if len(out) >= most:
            return
        here = f"{path}/{x.tag}" + (f"[{x.get('name')}]" if x.get("name") else "")
        if x.tag != y.tag:
            out.append(f"{here}: element {x.tag!r} != {y.tag!r}")
            return
        if set(x.attrib) != set(y.attrib):
            out.append(f"{here}: attributes {sorted(x.attrib)} != {sorted(y.attrib)}")
        for key in sorted(set(x.attrib) & set(y.attrib)):
            if _tokens_differ(x.attrib[key], y.attrib[key], rtol, atol):
                out.append(f"{here}: {key}: {x.attrib[key]!r} != {y.attrib[key]!r}")
        if _tokens_differ(x.text or "", y.text or "", rtol, atol):
            out.append(f"{here}: text {x.text!r} != {y.text!r}")
        cx, cy = list(x), list(y)
        if len(cx) != len(cy):
            out.append(f"{here}: {len(cx)} children != {len(cy)}")
        for u, v in zip(cx, cy, strict=False):
            walk(u, v, here)

    walk(ea, eb, "")
    return out[:most]


def urdf_fields(tree: dict[str, Any]) -> dict[str, Any]:
    """The parameter-dependent joint origins, link inertials and joint axes of the URDF.

    Lists, for the mapping :func:`xacro_mapping` gives the xacro, every number the xacro
    writes into a moving joint's ``origin`` and ``axis`` and a link's ``inertial`` (the
    numbers themselves come from ``tree`` and its ``derived`` geometry, not from here).
    Entries that the description fixes whatever the parameters (the symmetry plane's zeros,
    untilted frames) are the integer ``0``; everything else is a float (or, on a symbolic
    tree, an expression). Joints and links not listed (the pose chain, massless links,
    fixed joints) carry constants.

    Returns
    -------
    dict
        ``origins``: joint -> ``[x, y, z, pitch]`` (origin xyz [m] and rpy ``(0, pitch, 0)``
        [rad]); ``inertials``: link -> ``[x, y, z, pitch, mass, ixx, ixy, ixz, iyy, iyz,
        izz]`` (inertial origin in the link frame [m], its rpy ``(0, pitch, 0)`` [rad], mass
        [kg], inertia about the mass centre in the inertial frame [kg m^2]); ``axes``:
        joint -> ``[ax, ay, az]`` (rider joints, unit, link frame).
    """
    D, lam = tree["derived"], tree["steer_axis_tilt"]
    rR, S = tree["rear_wheel"]["radius"], tree.get("suspension")
    fo = D["fork_offset"]
    origins: dict[str, list[Any]] = {
        "steer": [D["sx"], 0, D["sz"], -lam],
        "front_wheel": [fo, 0, 0, lam],
    }
    if S is None:
        origins["rear_wheel"] = [0, 0, rR, 0]
    else:
        px, pz = S["rear_pivot_x"], S["rear_pivot_z"]
        origins["rear_suspension"] = [px, 0, pz, 0]
        origins["rear_wheel"] = [-px, 0, rR - pz, 0]
    FT, FB = tree.get("frame_twist"), tree.get("fork_bending")
    if FT is not None:
        origins["frame_twist"] = [FT["joint_x"], 0, FT["joint_z"], -lam]
        origins["steer"] = [D["twist_steer_x"], 0, D["twist_steer_z"], 0]
    if FB is not None:
        bx, bz = D["fork_bending_x"], D["fork_bending_z"]
        origins["fork_bending"] = [bx, 0, bz, 0]
        if S is None:
            origins["front_wheel"] = [fo - bx, 0, -bz, lam]
        else:
            origins["front_suspension"] = [-bx, 0, -bz, 0]
    if tree.get("tyre_radial") is not None:
        # The tread frames sit where the wheel joints do (the same numbers).
        origins["rear_tyre"] = list(origins["rear_wheel"])
        origins["front_tyre"] = list(origins["front_wheel"])

    def wheel(w: dict[str, Any]) -> list[Any]:
        d = w["i_diametral"]
        return [0, 0, 0, 0, w["mass"], d, 0, 0, w["i_spin"], 0, d]

    B, H = tree["rear_frame"], tree["front_frame"]
    inertials: dict[str, list[Any]] = {
        "rear_frame": [*B["com"], 0, B["mass"], *(B[k] for k in _SIX)],
        "front_frame": [
            D["front_frame_x"], 0, D["front_frame_z"], lam,
            H["mass"], H["ixx"], 0, H["ixz"], H["iyy"], 0, H["izz"],
        ],
        "rear_wheel": wheel(tree["rear_wheel"]),
        "front_wheel": wheel(tree["front_wheel"]),
    }  # fmt: skip
    if S is not None:
        SA, fl = D["swingarm"], D["fork_lower_i"]
        inertials["swingarm"] = [
            SA["x"], 0, SA["z"], 0, S["swingarm_mass"], SA["ixx"], 0, 0, SA["iyy"], 0, SA["iyy"]
        ]  # fmt: skip
        inertials["fork_lower"] = [fo, 0, 0, 0, S["front_lower_mass"], fl, 0, 0, fl, 0, fl]
    axes: dict[str, list[Any]] = {}
    for link in tree.get("rider_links", ()):
        origins[link["joints"][0]["name"]] = [*link["xyz"], 0]
        for j in link["joints"]:
            axes[j["name"]] = list(j["axis"])
        i = link["inertial"]
        if i is not None:
            inertials[link["name"]] = [*i["com"], 0, i["mass"], *(i[k] for k in _SIX)]
    return {"origins": origins, "inertials": inertials, "axes": axes}


_SIX = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
