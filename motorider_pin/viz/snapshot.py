"""Static MeshCat snapshots of a vehicle: one self-contained HTML file, no network needed.

Example::

    import motorider_pin as mr
    from motorider_pin.viz import write_snapshot

    write_snapshot(mr.build_vehicle("benchmark"), "benchmark.html")
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from motorider_pin.io import atomic_write
from motorider_pin.model.vehicle import Vehicle
from motorider_pin.viz.scene import scene_html, visual_model

__all__ = ["snapshot_html", "write_html", "write_snapshot"]


def snapshot_html(
    vehicle: Vehicle,
    q: np.ndarray | None = None,
    *,
    package_dirs: Sequence[str | Path] | None = None,
    model_visible: bool = True,
) -> str:
    """The MeshCat scene of a vehicle at q, as one self-contained HTML document.

    Parameters
    ----------
    vehicle : Vehicle
        A built vehicle (:func:`motorider_pin.build_vehicle`); its URDF ``<visual>`` elements
        are drawn (boxes, cylinders, spheres, capsules, meshes).
    q : numpy.ndarray, shape (nq,), optional
        Configuration [m, rad], ordered like ``vehicle.q_names``; ``vehicle.q0`` by default.
    package_dirs : sequence of path, optional
        Folders searched for mesh files named by the URDF.
    model_visible : bool
        False draws the same scene without the vehicle (reference image for tests).

    Returns
    -------
    str
        HTML with the MeshCat viewer inlined; geometry nodes are named
        ``/meshcat/motorider/visuals/<link>_<i>`` (e.g. ``rear_wheel_0``).

    Raises
    ------
    ValueError
        If q does not have shape (nq,) or is not finite.
    """
    q = vehicle.q0 if q is None else np.asarray(q, dtype=float)
    if q.shape != (vehicle.model.nq,) or not np.all(np.isfinite(q)):
        raise ValueError(f"q must be finite with shape ({vehicle.model.nq},), got {q.shape}")
    geometry = visual_model(vehicle.model, vehicle.urdf, package_dirs)
    manifest = {
        "kind": "snapshot",
        "model": vehicle.name,
        "q_names": list(vehicle.q_names),
    }
    return scene_html(
        vehicle.model,
        geometry,
        q,
        title=f"motorider: {vehicle.name}",
        manifest=manifest,
        model_visible=model_visible,
        road=vehicle.road,
    )


def write_html(path: str | Path, html: str) -> Path:
    """Write HTML text atomically (complete or absent, never half-written); return the path."""
    data = html.encode("utf-8")
    atomic_write(path, lambda fh: fh.write(data))
    return Path(path)


def write_snapshot(
    vehicle: Vehicle,
    path: str | Path,
    q: np.ndarray | None = None,
    *,
    package_dirs: Sequence[str | Path] | None = None,
) -> Path:
    """Write :func:`snapshot_html` of a vehicle to ``path``, atomically; return the path."""
    return write_html(path, snapshot_html(vehicle, q, package_dirs=package_dirs))
