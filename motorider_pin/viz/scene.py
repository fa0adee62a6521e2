"""MeshCat scenes of a Pinocchio model, written as one self-contained HTML file.

The scene is built with ``pinocchio.visualize.MeshcatVisualizer`` on a ``meshcat.Visualizer``
connected to a MeshCat server that listens on 127.0.0.1 only (:mod:`._server`), and read
back with ``Visualizer.static_html()``: the viewer's JavaScript (three.js and MeshCat,
about 0.85 MB) is inlined, every scene command (objects, meshes, transforms, animation) is
a base64 ``data:`` URL, so the file opens from disk with no network and no server.

Added to the model: a ground plane at z = 0 with a 0.5 m (or coarser) line grid (on a road
with a profile, its surface ``h(x, y)`` as a mesh with lines across it; the scene is the road
frame, so a road's slope and bank are not shown as a tilt but named in the manifest), a key light
that does not fade with distance, a camera framing the model from its right-front side
(REP-103: x forward, y left, z up), and, optionally, a light cross on each wheel so that
its spin shows. Geometry: URDF boxes, cylinders, spheres and meshes (STL, OBJ, DAE; their
data embedded) through ``pinocchio.buildGeomFromUrdfString``; ``<capsule radius length>``
(not in the URDF standard, accepted by Gazebo and Drake) becomes a capsule.

MeshCat 0.3's orbit controls always look at the world origin, so the framed point is moved
there: the node ``/meshcat`` (model and ground) is translated by minus the camera target, and
an animation "follows" the model by animating that translation.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import re
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from motorider_pin.model.road import Road

__all__ = [
    "MANIFEST_ID",
    "Camera",
    "SceneAnimation",
    "decode_commands",
    "read_manifest",
    "scene_html",
    "visual_model",
]

#: ``id`` of the JSON manifest embedded in every written HTML file.
MANIFEST_ID = "motorider-manifest"
#: Root of the model in the MeshCat tree: geometry nodes are ``/meshcat/<ROOT>/visuals/<name>``.
ROOT = "motorider"
#: Playback frame rate of baked animations [frames/s].
FPS = 30.0

_TYRE = (0.13, 0.13, 0.14, 1.0)
_MARKER = (0.92, 0.92, 0.92, 1.0)
_PALETTE = (
    (0.80, 0.22, 0.16, 1.0),  # red
    (0.16, 0.42, 0.80, 1.0),  # blue
    (0.95, 0.66, 0.12, 1.0),  # amber
    (0.30, 0.66, 0.32, 1.0),  # green
    (0.58, 0.36, 0.72, 1.0),  # purple
    (0.30, 0.70, 0.74, 1.0),  # teal
)
_GROUND = 0xC9C3B5
_GRID = 0x8C8677
_REVOLUTE = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}


# ---------------------------------------------------------------------------- geometry
def _capsules_as_cylinders(urdf: str) -> tuple[str, dict[str, tuple[float, float]]]:
    """Rewrite ``<capsule>`` visuals as cylinders; return the text and ``{geometry: (r, l)}``.

    Pinocchio names the i-th visual of link L ``L_i`` (0-based, in file order), which the
    rewrite keeps, so each capsule is found again by name after parsing.
    """
    if "capsule" not in urdf:
        return urdf, {}
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError:
        return urdf, {}
    found: dict[str, tuple[float, float]] = {}
    for link in root.iter("link"):
        for i, visual in enumerate(link.findall("visual")):
            geometry = visual.find("geometry")
            shape = geometry[0] if geometry is not None and len(geometry) else None
            if shape is None or shape.tag.rpartition(":")[2].rpartition("}")[2] != "capsule":
                continue
            try:
                r, length = float(shape.get("radius", "")), float(shape.get("length", ""))
            except ValueError:
                raise ValueError(
                    f"link '{link.get('name')}': a capsule needs numeric radius and length"
                ) from None
            shape.tag = "cylinder"
            found[f"{link.get('name')}_{i}"] = (r, length)
    if not found:
        return urdf, {}
    return ET.tostring(root, encoding="unicode"), found


def _joint_axis(model: pin.Model, joint_id: int) -> np.ndarray | None:
    """Unit axis of a revolute joint in its own frame, or None for any other joint."""
    joint = model.joints[joint_id]
    kind = joint.shortname()
    if kind in _REVOLUTE:
        axis = np.zeros(3)
        axis[_REVOLUTE[kind]] = 1.0
        return axis
    if kind == "JointModelRevoluteUnaligned":
        return np.asarray(joint.extract().axis, dtype=float)
    return None


def _is_wheel(model: pin.Model, obj: pin.GeometryObject) -> bool:
    """A disc-like cylinder centred on, and coaxial with, its revolute parent joint."""
    import coal

    if not isinstance(obj.geometry, coal.Cylinder):
        return False
    axis = _joint_axis(model, obj.parentJoint)
    if axis is None:
        return False
    cyl_axis = obj.placement.rotation[:, 2]
    centre = obj.placement.translation
    off_axis = centre - axis * (axis @ centre)
    r, half = obj.geometry.radius, obj.geometry.halfLength
    return bool(
        abs(abs(axis @ cyl_axis) - 1.0) < 1e-6
        and np.linalg.norm(off_axis) < 1e-6 * max(r, 1.0)
        and r > half
    )


def visual_model(
    model: pin.Model,
    urdf: str,
    package_dirs: Sequence[str | Path] | None = None,
    *,
    wheel_markers: bool = True,
) -> pin.GeometryModel:
    """The visual ``GeometryModel`` of a URDF, with colours and wheel markers.

    Parameters
    ----------
    model : pinocchio.Model
        The model built from the same URDF.
    urdf : str
        URDF text. Boxes, cylinders, spheres, meshes and ``<capsule radius length>``.
    package_dirs : sequence of path, optional
        Folders searched for mesh files (``package://`` and relative file names).
    wheel_markers : bool
        Add a light cross (two thin boxes, named ``<geometry>_spoke0/1``) to every wheel-like
        geometry: a disc cylinder coaxial with a revolute joint. It makes the spin visible.

    Returns
    -------
    pinocchio.GeometryModel
        Visuals without a URDF ``<material>`` get a colour: wheels dark grey, other links
        from a palette, one colour per link.
    """
    import coal

    text, capsules = _capsules_as_cylinders(urdf)
    dirs = [str(p) for p in package_dirs] if package_dirs else None
    gm = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL, package_dirs=dirs)
    colour_of_frame: dict[int, tuple[float, ...]] = {}
    wheels = []
    for obj in gm.geometryObjects:
        if obj.name in capsules:
            r, length = capsules[obj.name]
            obj.geometry = coal.Capsule(r, length)
        wheel = _is_wheel(model, obj)
        if wheel:
            wheels.append(obj)
        if not obj.overrideMaterial:
            if wheel:
                obj.meshColor = np.array(_TYRE)
            else:
                colour = colour_of_frame.setdefault(
                    obj.parentFrame, _PALETTE[len(colour_of_frame) % len(_PALETTE)]
                )
                obj.meshColor = np.array(colour)
    if wheel_markers:
        for obj in wheels:
            r, half = obj.geometry.radius, obj.geometry.halfLength
            bar = max(0.08 * r, 0.01)
            for k, size in enumerate(
                ((1.8 * r, bar, 2 * half + 0.006), (bar, 1.8 * r, 2 * half + 0.006))
            ):
                gm.addGeometryObject(
                    pin.GeometryObject(
                        f"{obj.name}_spoke{k}",
                        obj.parentJoint,
                        obj.parentFrame,
                        obj.placement,
                        coal.Box(*size),
                        "",
                        np.ones(3),
                        False,
                        np.array(_MARKER),
                    )
                )
    return gm


# ---------------------------------------------------------------------------- framing
def _world_aabb(
    model: pin.Model, gm: pin.GeometryModel, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """Axis-aligned box [m] around every visual at configuration q, or None without visuals."""
    if not gm.ngeoms:
        return None
    data, gdata = model.createData(), gm.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, gm, gdata)
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    signs = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T
    for k, obj in enumerate(gm.geometryObjects):
        geom = obj.geometry
        geom.computeLocalAABB()
        box = geom.aabb_local
        corners = np.where(signs, box.max_, box.min_) * np.asarray(obj.meshScale)
        M = gdata.oMg[k]
        world = corners @ M.rotation.T + M.translation
        lo, hi = np.minimum(lo, world.min(axis=0)), np.maximum(hi, world.max(axis=0))
    return lo, hi


@dataclass(frozen=True)
class Camera:
    """Viewer camera: orbit target, position and zoom, world frame [m].

    Attributes
    ----------
    target : numpy.ndarray, shape (3,)
        Point the camera looks at and orbits about.
    position : numpy.ndarray, shape (3,)
        Camera position.
    zoom : float
        three.js camera zoom: MeshCat's 75 degree vertical field of view narrowed to
        ``2 atan(tan(37.5 deg) / zoom)``, for less perspective distortion.
    """

    target: np.ndarray
    position: np.ndarray
    zoom: float = 1.8

    @classmethod
    def framing(
        cls,
        lo: np.ndarray,
        hi: np.ndarray,
        direction: Sequence[float] = (0.32, -1.0, 0.36),
        zoom: float = 1.8,
        aspect: float = 4.0 / 3.0,
        fill: float = 0.85,
    ) -> Camera:
        """Frame the box ``[lo, hi]`` [m] seen from ``direction`` (default: right-front side).

        The distance is the smallest at which every corner of the box lies inside ``fill``
        of the field of view, for windows at least ``aspect`` wide (width / height).
        """
        lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        centre = 0.5 * (lo + hi)
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        right = np.cross(-d, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, -d)
        tv = fill * np.tan(np.deg2rad(75.0) / 2) / zoom
        th = tv * aspect
        signs = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T
        p = np.where(signs, hi, lo) - centre
        need = p @ d + np.maximum(np.abs(p @ up) / tv, np.abs(p @ right) / th)
        distance = max(float(need.max()), 0.1)
        return cls(centre, centre + distance * d, zoom)


# ---------------------------------------------------------------------------- viewer
def _light(kind: str, intensity: float, position: Sequence[float], ground: int = 0) -> Any:
    """A three.js ``DirectionalLight`` or ``HemisphereLight`` as a MeshCat object.

    The light is the child of a group: MeshCat turns ``castShadow`` on for the top object it
    receives, and a shadow-casting light would need a shadow camera that follows the model.
    """
    import meshcat.geometry as mg

    class Light(mg.Object):
        def __init__(self) -> None:
            mg.SceneElement.__init__(self)

        def lower(self) -> dict[str, Any]:
            matrix = np.eye(4)
            matrix[:3, 3] = position
            light: dict[str, Any] = {
                "uuid": f"{self.uuid}-light",
                "type": kind,
                "color": 0xFFFFFF,
                "intensity": intensity,
                "castShadow": False,
                "matrix": list(matrix.T.flatten()),
            }
            if kind == "HemisphereLight":
                light["groundColor"] = ground
            group = {
                "uuid": self.uuid,
                "type": "Group",
                "matrix": list(np.eye(4).flatten()),
                "children": [light],
            }
            return {"metadata": {"version": 4.5, "type": "Object"}, "object": group}

    return Light()


def _import_meshcat() -> Any:
    """Import meshcat (and Pinocchio's viewer) without pyzmq's deprecation notice for meshcat."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "zmq.eventloop.ioloop is deprecated", DeprecationWarning)
        import meshcat
        import pinocchio.visualize  # noqa: F401  (imports meshcat too)
    return meshcat


@contextlib.contextmanager
def _viewer() -> Iterator[Any]:
    """A ``meshcat.Visualizer`` on a private loopback-only server, stopped on exit."""
    meshcat = _import_meshcat()

    from motorider_pin.viz._server import start

    proc, zmq_url = start()
    vis = None
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the viewer URL
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        yield vis
    finally:
        if vis is not None:
            vis.window.zmq_socket.close(linger=0)
        proc.kill()
        proc.wait()


@dataclass(frozen=True)
class SceneAnimation:
    """Configurations to bake into a MeshCat animation clip.

    Attributes
    ----------
    times : numpy.ndarray, shape (n,)
        Playback times [s], increasing, starting at 0.
    q : numpy.ndarray, shape (n, nq)
        Configurations at those times.
    repetitions : int
        How many times the clip plays (then it holds the last frame).
    follow : bool
        Move the camera with the model (horizontally) so it stays in view.
    """

    times: np.ndarray
    q: np.ndarray
    repetitions: int = 1
    follow: bool = True


def _ground(vis: Any, lo: np.ndarray, hi: np.ndarray) -> None:
    import meshcat.geometry as mg

    size = hi - lo
    centre = 0.5 * (lo + hi)
    thickness = 0.01
    plane = vis["ground/plane"]
    plane.set_object(mg.Box([size[0], size[1], thickness]), mg.MeshLambertMaterial(color=_GROUND))
    T = np.eye(4)
    T[:3, 3] = [centre[0], centre[1], -0.5 * thickness - 0.0005]
    plane.set_transform(T)
    spacing = 0.5
    while max(size[0], size[1]) / spacing > 200:
        spacing *= 2
    xs = np.arange(np.ceil(lo[0] / spacing), np.floor(hi[0] / spacing) + 1) * spacing
    ys = np.arange(np.ceil(lo[1] / spacing), np.floor(hi[1] / spacing) + 1) * spacing
    z = 0.0005
    seg = [[(x, lo[1], z), (x, hi[1], z)] for x in xs] + [
        [(lo[0], y, z), (hi[0], y, z)] for y in ys
    ]
    points = np.asarray(seg, dtype=np.float32).reshape(-1, 3).T
    vis["ground/grid"].set_object(
        mg.LineSegments(mg.PointsGeometry(points), mg.LineBasicMaterial(color=_GRID))
    )


def _road_surface(vis: Any, lo: np.ndarray, hi: np.ndarray, road: Road) -> None:
    """The road surface ``h(x, y)`` [m] over the ground rectangle: a mesh at most 0.05 m
    (and 2000 columns) apart along x, 10 strips across, and lines across it every 0.5 m."""
    import meshcat.geometry as mg

    nx = int(min(2000, max(2, np.ceil((hi[0] - lo[0]) / 0.05)))) + 1
    xs, ys = np.linspace(lo[0], hi[0], nx), np.linspace(lo[1], hi[1], 11)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    Z = np.asarray(road.surface(X.ravel(), Y.ravel()), dtype=float).reshape(X.shape)
    vertices = np.column_stack([X.ravel(), Y.ravel(), Z.ravel() - 0.0005])
    k = np.arange(nx - 1)[:, None] * len(ys) + np.arange(len(ys) - 1)[None, :]
    k = k.ravel()
    faces = np.concatenate([np.column_stack([k, k + len(ys), k + 1]),
                            np.column_stack([k + 1, k + len(ys), k + len(ys) + 1])])
    vis["ground/plane"].set_object(
        mg.TriangularMeshGeometry(vertices.astype(np.float32), faces.astype(np.uint32)),
        mg.MeshLambertMaterial(color=_GROUND),
    )
    lines = xs[:: max(1, round(0.5 / (xs[1] - xs[0])))]
    seg = []
    for x in lines:
        z = np.asarray(road.surface(np.full(len(ys), x), ys), dtype=float) + 0.0005
        seg += [[(x, ys[j], z[j]), (x, ys[j + 1], z[j + 1])] for j in range(len(ys) - 1)]
    points = np.asarray(seg, dtype=np.float32).reshape(-1, 3).T
    vis["ground/grid"].set_object(
        mg.LineSegments(mg.PointsGeometry(points), mg.LineBasicMaterial(color=_GRID))
    )


def _set_camera(vis: Any, camera: Camera) -> None:
    # MeshCat 0.3's orbit controls always look at the world origin (there is no command to
    # move their target), so the scene is shifted instead: the node /meshcat, holding the
    # model and the ground, is translated by -target. The camera sits in a node rotated
    # +90 degrees about x (three.js is y-up), hence the (x, z, -y) order.
    T = np.eye(4)
    T[:3, 3] = -camera.target
    vis.set_transform(T)
    dx, dy, dz = camera.position - camera.target
    cam = vis["/Cameras/default/rotated/<object>"]
    cam.set_property("position", [float(dx), float(dz), float(-dy)])
    cam.set_property("zoom", camera.zoom)


def _lights(vis: Any, camera: Camera) -> None:
    # MeshCat's default point lights fade out 10 m from the origin; for a model that travels,
    # a directional key light from behind the camera and a hemisphere light do not fade.
    vis["/Lights/PointLightNegativeX"].set_property("visible", False)
    vis["/Lights/PointLightPositiveX"].set_property("visible", False)
    key = camera.position - camera.target + np.array([0.0, 0.0, 2.0])
    vis["/Lights/AmbientLight/<object>"].set_property("intensity", 0.45)
    vis["/Lights/KeyLight"].set_object(_light("DirectionalLight", 0.5, key))
    vis["/Lights/SkyLight"].set_object(_light("HemisphereLight", 0.25, [0, 0, 10], 0x4A4436))


def _quaternion_xyzw(R: np.ndarray) -> list[float]:
    quat = pin.Quaternion(R)
    return [float(quat.x), float(quat.y), float(quat.z), float(quat.w)]


def _manifest_block(manifest: Mapping[str, Any]) -> str:
    text = json.dumps(manifest, indent=1, allow_nan=False).replace("</", "<\\/")
    return f'<script type="application/json" id="{MANIFEST_ID}">\n{text}\n</script>\n'


def scene_html(
    model: pin.Model,
    geometry: pin.GeometryModel,
    q: np.ndarray | None = None,
    *,
    title: str = "motorider",
    manifest: Mapping[str, Any] | None = None,
    animation: SceneAnimation | None = None,
    model_visible: bool = True,
    road: Road | None = None,
) -> str:
    """The static, self-contained MeshCat HTML of a model at q, optionally animated.

    Parameters
    ----------
    model : pinocchio.Model
        The kinematic model.
    geometry : pinocchio.GeometryModel
        Its visuals (:func:`visual_model`).
    q : numpy.ndarray, shape (nq,), optional
        Configuration shown (and framed); neutral by default; with an animation, its first
        configuration.
    title : str
        HTML ``<title>``.
    manifest : mapping, optional
        Extra JSON-serialisable entries for the embedded manifest.
    animation : SceneAnimation, optional
        Configurations baked into a clip that plays on opening.
    model_visible : bool
        False hides the model and keeps everything else (ground, camera, lights): the
        reference image for visual tests.
    road : motorider_pin.model.road.Road, optional
        Draw its surface as the ground (with a profile; the scene is in the road frame) and
        describe it in the manifest (``road``).

    Returns
    -------
    str
        HTML (about 0.9 MB plus the scene) with a JSON manifest in
        ``<script type="application/json" id="motorider-manifest">``: node paths, the
        camera, and the animation's frame count and duration.
    """
    _import_meshcat()
    if animation is not None:
        q = animation.q[0]
    q = pin.neutral(model) if q is None else np.asarray(q, dtype=float)
    if q.shape != (model.nq,):
        raise ValueError(f"q has shape {q.shape}, the model needs ({model.nq},)")
    camera, ground_lo, ground_hi, follow = _framing(model, geometry, q, animation)
    with _viewer() as vis:
        nodes = _draw_scene(vis, model, geometry, q, model_visible, camera, road,
                            (ground_lo, ground_hi))
        info: dict[str, Any] = {
            "generator": "motorider_pin.viz",
            "title": title,
            "geometries": [obj.name for obj in geometry.geometryObjects],
            "nodes": [f"/meshcat/{n}" for n in nodes],
            "camera": {
                "target": camera.target.tolist(),
                "position": camera.position.tolist(),
                "zoom": camera.zoom,
            },
            "q": q.tolist(),
            "animation": None,
            "road": None if road is None else road.describe(),
        }
        if animation is not None:
            info["animation"] = _bake(vis, model, geometry, nodes, animation, camera, follow)
        html = vis.static_html()
    info.update(manifest or {})
    return _finish(html, title, info)


def _framing(
    model: pin.Model,
    geometry: pin.GeometryModel,
    q: np.ndarray,
    animation: SceneAnimation | None,
) -> tuple[Camera, np.ndarray, np.ndarray, list[np.ndarray]]:
    """``(camera, ground corners [m], centres [m] of the model's box per animation frame)``."""
    # The ground covers the whole track with a margin of at least 2 m.
    box = _world_aabb(model, geometry, q)
    lo, hi = box if box is not None else (np.array([-0.5, -0.5, 0.0]), np.array([0.5, 0.5, 1.0]))
    camera = Camera.framing(lo, hi)
    track_lo, track_hi = lo.copy(), hi.copy()
    follow: list[np.ndarray] = []
    if animation is not None:
        for qk in animation.q:
            b = _world_aabb(model, geometry, qk)
            if b is None:
                continue
            track_lo, track_hi = np.minimum(track_lo, b[0]), np.maximum(track_hi, b[1])
            follow.append(0.5 * (b[0] + b[1]))
    margin = max(2.0, 1.5 * float(np.max(hi - lo)))
    ground_lo = np.minimum(track_lo, 0.0) - margin
    ground_hi = np.maximum(track_hi, 0.0) + margin
    return camera, ground_lo, ground_hi, follow


def _draw_scene(
    vis: Any,
    model: pin.Model,
    geometry: pin.GeometryModel,
    q: np.ndarray,
    model_visible: bool,
    camera: Camera,
    road: Road | None,
    ground: tuple[np.ndarray, np.ndarray],
) -> list[str]:
    """Send the model at ``q``, ground (corners [m]), camera and lights; return the node paths."""
    from pinocchio.visualize import MeshcatVisualizer

    viz = MeshcatVisualizer(model, None, geometry)
    viz.initViewer(viewer=vis)
    viz.loadViewerModel(rootNodeName=ROOT)
    viz.display(q)
    if not model_visible:
        vis[f"{ROOT}/visuals"].set_property("visible", False)
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)
    if road is not None and road.has_surface:
        _road_surface(vis, *ground, road)
    else:
        _ground(vis, *ground)
    _set_camera(vis, camera)
    _lights(vis, camera)
    return [viz.getViewerNodeName(obj, pin.GeometryType.VISUAL) for obj in geometry.geometryObjects]


def _bake(
    vis: Any,
    model: pin.Model,
    geometry: pin.GeometryModel,
    nodes: list[str],
    animation: SceneAnimation,
    camera: Camera,
    follow: list[np.ndarray],
) -> dict[str, Any]:
    """Bake position and quaternion tracks of every visual (and the camera) into one clip."""
    from meshcat.animation import Animation

    times = np.asarray(animation.times, dtype=float)
    anim = Animation(default_framerate=FPS)
    data, gdata = model.createData(), geometry.createData()
    for k, (tk, qk) in enumerate(zip(times, animation.q, strict=True)):
        pin.forwardKinematics(model, data, qk)
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        frame = anim.at_frame(vis, float(tk) * FPS)
        for g, node in enumerate(nodes):
            M = gdata.oMg[g]
            # Position and orientation only: the mesh scale set by display() stays.
            clip = frame[node].get_clip()
            clip.set_property(frame.current_frame, "position", "vector3", M.translation.tolist())
            clip.set_property(
                frame.current_frame, "quaternion", "quaternion", _quaternion_xyzw(M.rotation)
            )
        if animation.follow and follow:
            # The camera follows by shifting the scene (see _set_camera), horizontally.
            T = np.eye(4)
            T[:3, 3] = -camera.target
            T[:2, 3] -= follow[k][:2] - follow[0][:2]
            frame.set_transform(T)
    vis.set_animation(anim, play=True, repetitions=int(animation.repetitions))
    return {
        "frames": int(times.size),
        "duration_s": float(times[-1] - times[0]),
        "fps": FPS,
        "repetitions": int(animation.repetitions),
        "camera_follows": bool(animation.follow),
    }


def _finish(html: str, title: str, info: Mapping[str, Any]) -> str:
    safe = title.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    html = html.replace("<title>MeshCat</title>", f"<title>{safe}</title>", 1)
    block = _manifest_block(info)
    head, sep, tail = html.rpartition("</body>")
    return f"{head}{block}{sep}{tail}" if sep else html + block


# ---------------------------------------------------------------------------- reading back
def read_manifest(html: str) -> dict[str, Any]:
    """The JSON manifest embedded by :func:`scene_html`."""
    match = re.search(
        rf'<script type="application/json" id="{MANIFEST_ID}">\s*(.*?)\s*</script>', html, re.S
    )
    if match is None:
        raise ValueError("no motorider manifest in this HTML")
    return json.loads(match.group(1).replace("<\\/", "</"))


def decode_commands(html: str) -> list[dict[str, Any]]:
    """The MeshCat commands baked into a static HTML file, decoded (msgpack) in order."""
    import umsgpack

    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]*)"\)', html)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
