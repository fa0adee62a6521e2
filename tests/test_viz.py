"""MeshCat HTML: self-contained files, what headless Chromium draws, animations, run files, CLI.

Browser tests render with Debian's ``chromium`` (software WebGL, SwiftShader) and skip only
when it is absent; CI installs it (``.ci/install-browser``: ``apt-get install -y chromium``)
and sets ``MOTORIDER_REQUIRE_CHROMIUM=1``, so there a missing browser fails the tests.

Screenshot thresholds. A pixel *differs* when one of its channels differs by more than
``PIXEL_DIFF`` = 40 of 255: above antialiasing and shading shifts, far below the contrast of
the model against the ground and sky (the dark tyres are ~150 levels below the ground).
A scene *shows the model* when more than ``MIN_MODEL_FRACTION`` = 5 % of pixels differ from
the same scene with the model hidden (same ground, camera, lights). Measured at 800 x 600:
the benchmark bicycle covers 17 % (each wheel 4-8 %, the rear-frame box 2 %); two renders of
the same scene differ in 0 pixels (SwiftShader is deterministic), so a render without the
model fails the test by a wide margin, and so would one with only a wheel or two left.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import motorider_pin.cli.main as mcli
from motorider_pin.viz import scene as vscene
from motorider_pin.viz.animation import (
    MIN_PLAYBACK_PERIOD,
    VizInputError,
    animate_mode,
    animate_run,
    load_run,
    mode_motion,
    resample,
)
from motorider_pin.viz.scene import decode_commands, read_manifest, scene_html, visual_model
from motorider_pin.viz.snapshot import snapshot_html, write_html, write_snapshot

PIXEL_DIFF = 40
MIN_MODEL_FRACTION = 0.05
CHROMIUM = shutil.which("chromium")
#: CI sets MOTORIDER_REQUIRE_CHROMIUM=1: a missing browser then fails instead of skipping.
REQUIRE_CHROMIUM = os.environ.get("MOTORIDER_REQUIRE_CHROMIUM") == "1"
NO_CHROMIUM = "chromium is not installed (CI installs it: apt-get install -y chromium)"
needs_chromium = pytest.mark.skipif(CHROMIUM is None and not REQUIRE_CHROMIUM, reason=NO_CHROMIUM)
LINKS = ("rear_frame", "rear_wheel", "front_frame", "front_wheel")


# ---------------------------------------------------------------------------- helpers
def screenshot(html: Path, png: Path, budget_ms: int = 8000) -> np.ndarray:
    """Render ``html`` in headless Chromium at 800 x 600; RGB array, shape (600, 800, 3)."""
    from PIL import Image

    from motorider_pin.viz.browser import screenshot as render

    assert CHROMIUM is not None, NO_CHROMIUM
    render(html, png, (800, 600), budget_ms=budget_ms, timeout=90)
    with Image.open(png) as img:
        return np.asarray(img.convert("RGB"), dtype=int)


def differing(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Mask of pixels where some channel differs by more than PIXEL_DIFF."""
    return np.abs(a - b).max(axis=2) > PIXEL_DIFF


def set_objects(html: str) -> dict[str, dict]:
    return {c["path"]: c for c in decode_commands(html) if c["type"] == "set_object"}


def the_animation(html: str) -> list[dict]:
    anims = [c for c in decode_commands(html) if c["type"] == "set_animation"]
    assert len(anims) == 1
    return anims[0]["animations"]


def fake_run(vehicle, rd, path: Path, n: int = 201, duration: float = 2.0, speed: float = 4.0):
    """A plausible run: rolling at ``speed`` with a small roll-steer wobble, contacts solved."""
    t = np.linspace(0.0, duration, n)
    q = np.tile(vehicle.q0, (n, 1))
    q[:, vehicle.index("x")] = speed * t
    q[:, vehicle.index("rear_wheel")] = speed * t * vehicle.forward_speed_scale
    q[:, vehicle.index("front_wheel")] = speed * t / vehicle.vp.front_wheel.radius
    q[:, vehicle.index("roll")] = 0.05 * np.sin(3 * t)
    q[:, vehicle.index("steer")] = 0.08 * np.sin(3 * t + 0.5)
    for k in range(n):
        q[k, rd.dep_q] = np.asarray(rd.dependent(q[k, rd.dep_q], q[k])).ravel()
    np.savez(path, t=t, q=q, q_names=np.array(vehicle.q_names), urdf=np.array(vehicle.urdf))
    return t, q


def wheel_heights(vehicle, qs: np.ndarray) -> np.ndarray:
    """Height [m] of each wheel's lowest point (torus: rim radius r, crown radius rc)."""
    data = vehicle.model.createData()
    out = []
    for q in qs:
        pin.forwardKinematics(vehicle.model, data, q)
        row = []
        for wc in vehicle.contacts:
            M = data.oMi[vehicle.joint_id(wc.joint)]
            axle = M.rotation[:, 1]  # wheels spin about their joint's y axis
            rim = wc.radius - wc.crown_radius
            row.append(M.translation[2] - rim * np.sqrt(1 - axle[2] ** 2) - wc.crown_radius)
        out.append(row)
    return np.array(out)


# ---------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def files(tmp_path_factory, benchmark_vehicle, benchmark_reduced):
    """HTML files written once: snapshot, the same scene without the model, animations.

    Also records every MeshCat server process started, to check none outlives its call.
    """
    from motorider_pin.viz import _server

    folder = tmp_path_factory.mktemp("viz")
    started = []
    real_start = _server.start

    def recording_start():
        proc, url = real_start()
        started.append(proc)
        return proc, url

    out = {"dir": folder, "servers": started}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_server, "start", recording_start)
        out["snapshot"] = write_snapshot(benchmark_vehicle, folder / "benchmark.html")
        out["hidden"] = write_html(
            folder / "hidden.html", snapshot_html(benchmark_vehicle, model_visible=False)
        )
        fake_run(benchmark_vehicle, benchmark_reduced, folder / "run.npz")
        out["run"] = animate_run(folder / "run.npz", folder / "run.html")
        out["mode"] = animate_mode(benchmark_reduced, "weave", 5.0, folder / "weave.html")
    return out


@pytest.fixture(scope="module")
def shots(files):
    """Screenshots: the model, the model-less scene twice, and MeshCat's empty scene."""
    if CHROMIUM is None and not REQUIRE_CHROMIUM:
        pytest.skip(NO_CHROMIUM)
    import meshcat

    folder = files["dir"]
    with vscene._viewer() as vis:  # an empty MeshCat scene, as meshcat draws it
        empty = write_html(folder / "empty.html", vis.static_html())
        assert isinstance(vis, meshcat.Visualizer)
    return {
        "model": screenshot(files["snapshot"], folder / "model.png"),
        "hidden": screenshot(files["hidden"], folder / "hidden.png"),
        "hidden_again": screenshot(files["hidden"], folder / "hidden_again.png"),
        "empty": screenshot(empty, folder / "empty.png"),
    }


# ---------------------------------------------------------------------------- HTML
def test_snapshot_is_self_contained(files):
    html = files["snapshot"].read_text(encoding="utf-8")
    assert 0.8e6 < len(html) < 2e6
    assert "MeshCat.Viewer" in html and "<title>motorider: benchmark</title>" in html
    # No external resources: no src/href attributes, no stylesheet links, no module imports.
    assert not re.search(r"<(script|img|link|iframe)[^>]*\s(src|href)\s*=", html, re.I)
    assert "@import" not in html
    manifest = read_manifest(html)
    assert manifest["kind"] == "snapshot" and manifest["model"] == "benchmark"
    for link in LINKS:
        assert f"{link}_0" in manifest["geometries"]
        assert f"/meshcat/motorider/visuals/{link}_0" in manifest["nodes"]
    objects = set_objects(html)
    for node in manifest["nodes"]:
        assert node in objects  # the scene itself, not only the manifest, has every node
    assert "/meshcat/ground/plane" in objects and "/meshcat/ground/grid" in objects
    assert "/meshcat/motorider/visuals/rear_wheel_0_spoke0" in objects
    assert manifest["animation"] is None


def test_no_server_outlives_its_call(files):
    assert len(files["servers"]) == 4
    assert all(proc.poll() is not None for proc in files["servers"])


def test_server_stopped_on_error(monkeypatch, benchmark_vehicle):
    from motorider_pin.viz import _server

    started = []
    real_start = _server.start

    def recording_start():
        proc, url = real_start()
        started.append(proc)
        return proc, url

    def boom(*_args, **_kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(_server, "start", recording_start)
    monkeypatch.setattr(vscene, "_ground", boom)
    with pytest.raises(RuntimeError, match="boom"):
        snapshot_html(benchmark_vehicle)
    assert len(started) == 1 and started[0].poll() is not None


def listening_addresses(pid: int) -> list[str]:
    """Local addresses of the TCP sockets process ``pid`` listens on (Linux /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        with contextlib.suppress(OSError):
            target = os.readlink(fd)
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    found = []
    for table in ("tcp", "tcp6"):
        for row in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            cols = row.split()
            if cols[3] == "0A" and cols[9] in inodes:  # state LISTEN
                hexaddr = cols[1].split(":")[0]
                if table == "tcp":
                    found.append(".".join(str(b) for b in bytes.fromhex(hexaddr)[::-1]))
                else:
                    found.append(f"ipv6:{hexaddr}")
    return found


@pytest.mark.skipif(not Path("/proc/self/net/tcp").exists(), reason="needs Linux /proc")
def test_server_listens_on_loopback_only():
    from motorider_pin.viz import _server

    proc, url = _server.start()
    try:
        assert url.startswith(f"tcp://{_server.LOOPBACK}:")
        addresses = listening_addresses(proc.pid)
        # ZeroMQ and HTTP/WebSocket: both on 127.0.0.1, nothing on 0.0.0.0 or IPv6.
        assert len(addresses) == 2 and set(addresses) == {_server.LOOPBACK}, addresses
    finally:
        proc.kill()
        proc.wait()


def test_snapshot_rejects_bad_q(benchmark_vehicle):
    with pytest.raises(ValueError, match="shape"):
        snapshot_html(benchmark_vehicle, np.zeros(3))


# ---------------------------------------------------------------------------- browser
@needs_chromium
def test_browser_draws_the_model(shots):
    model, hidden, again, empty = (shots[k] for k in ("model", "hidden", "hidden_again", "empty"))
    assert model.shape == (600, 800, 3)
    # The model changes many pixels of the otherwise identical scene ...
    assert differing(model, hidden).mean() > MIN_MODEL_FRACTION
    # ... while the metric does not fire on an empty scene against itself (render noise),
    assert differing(again, hidden).mean() < MIN_MODEL_FRACTION / 10
    # and MeshCat's empty scene (sky, grid) is not what we drew either.
    assert differing(model, empty).mean() > MIN_MODEL_FRACTION


@needs_chromium
def test_browser_bicycle_looks_like_a_bicycle(shots):
    """Two upright tyres side by side on the ground, the rear-frame box above the rear one."""
    model, hidden = shots["model"], shots["hidden"]
    mask = differing(model, hidden)
    tyre = mask & (model.max(axis=2) < 80)
    box = mask & (model[..., 0] > 170) & (model[..., 1] < 110) & (model[..., 2] < 110)
    ys, xs = np.nonzero(tyre)
    blobs = []
    for side in (xs < 400, xs >= 400):  # rear wheel left, front wheel right (seen from the right)
        assert side.mean() > 0.2 and side.sum() > 0.015 * tyre.size
        bx, by = xs[side], ys[side]
        width, height = bx.max() - bx.min(), by.max() - by.min()
        assert height > 0.7 * width  # upright discs; a flat one would be a thin ellipse
        blobs.append((bx.mean(), by.mean()))
    (rx, ry), (fx, fy) = blobs
    assert fx - rx > 200 and abs(fy - ry) < 80
    assert box.sum() > 0.01 * box.size
    by, bx = np.nonzero(box)
    assert by.mean() < min(ry, fy) - 100  # above the wheels
    assert abs(bx.mean() - rx) < abs(bx.mean() - fx)  # over the rear wheel


@needs_chromium
def test_browser_plays_the_mode_animation(files):
    folder = files["dir"]
    early = screenshot(files["mode"], folder / "mode_early.png", budget_ms=1500)
    later = screenshot(files["mode"], folder / "mode_later.png", budget_ms=2500)
    for img in (early, later):  # the bicycle is there: dark tyre pixels in both halves
        dark = img.max(axis=2) < 80
        assert dark[:, :400].mean() > 0.02 and dark[:, 400:].mean() > 0.02
    assert differing(early, later).mean() > 0.002  # spokes turned, the ground moved


# ---------------------------------------------------------------------------- animations
def test_run_animation_clip(files, benchmark_vehicle):
    html = files["run"].read_text(encoding="utf-8")
    manifest = read_manifest(html)
    assert manifest["kind"] == "run" and manifest["run_samples"] == 201
    anim = manifest["animation"]
    assert anim["frames"] == 61 and anim["duration_s"] == pytest.approx(2.0)  # 200 Hz -> 30 fps
    clips = {a["path"]: a["clip"] for a in the_animation(html)}
    assert set(manifest["nodes"]) <= set(clips) and "/meshcat" in clips  # camera follows
    wheel = clips["/meshcat/motorider/visuals/rear_wheel_0"]
    assert wheel["fps"] == 30
    tracks = {tr["name"]: tr["keys"] for tr in wheel["tracks"]}
    assert set(tracks) == {".position", ".quaternion"}
    times = np.array([k["time"] for k in tracks[".position"]]) / wheel["fps"]
    assert times[0] == 0 and np.all(np.diff(times) > 0) and times[-1] == pytest.approx(2.0)
    assert np.diff(times).min() >= 1 / 30 - 1e-9
    x_end = tracks[".position"][-1]["value"][0]
    assert x_end == pytest.approx(8.0, abs=1e-3)  # 4 m/s for 2 s; the axle is above x (pitch ~0)
    radius = benchmark_vehicle.vp.rear_wheel.radius
    z = [k["value"][2] for k in tracks[".position"]]
    assert max(z) == pytest.approx(radius, abs=2e-3)  # slight roll lowers the axle


def test_resample_limits():
    t = np.linspace(0, 10, 10_001)
    q = np.column_stack([t, t**2])
    times, qs = resample(t, q)
    assert times.size == 301 and np.allclose(qs[:, 0], times) and times[-1] == 10
    sparse = np.array([0.0, 0.5, 2.0])
    times, qs = resample(sparse, np.ones((3, 1)))
    assert np.array_equal(times, sparse)  # already below 30 fps: the run's own samples
    times, _ = resample(np.linspace(0, 3600, 100_001), np.zeros((100_001, 1)))
    assert times.size <= 3600 and times[-1] == 3600


def test_mode_motion_weave(benchmark_reduced):
    import motorider_pin as mr

    rd = benchmark_reduced
    motion = mode_motion(rd, "weave", 5.0)
    sweep = mr.eigen_sweep(rd, np.array([5.0, 6.0]))
    weave = sweep.eigenvalues[0, [j for j, lab in enumerate(sweep.labels) if lab == "weave"]]
    assert motion.eigenvalue == pytest.approx(weave[np.argmax(weave.imag)], abs=1e-12)
    assert motion.oscillates and motion.time_scale == 1.0
    # Envelope scaled out: constant amplitude, largest angle 5 degrees, a seamless loop.
    lin = motion.q[:, rd.lin_q]
    assert np.abs(lin).max() == pytest.approx(np.deg2rad(5.0), rel=1e-3)
    np.testing.assert_allclose(lin[0], lin[-1], atol=1e-12)
    period = 2 * np.pi / motion.eigenvalue.imag
    assert motion.times[-1] == pytest.approx(3 * period, abs=1 / 60)
    # Rolling forward at 5 m/s, contacts exact at every frame.
    x = motion.q[:, rd.vehicle.index("x")]
    np.testing.assert_allclose(x, 5.0 * motion.times, atol=1e-12)
    assert np.abs(wheel_heights(rd.vehicle, motion.q)).max() < 1e-10


def test_mode_motion_real_mode_rises_and_falls(benchmark_reduced):
    motion = mode_motion(benchmark_reduced, "capsize", 5.0, amplitude=np.deg2rad(3.0))
    assert not motion.oscillates
    roll = motion.q[:, benchmark_reduced.vehicle.index("roll")]
    assert roll[0] == 0 and np.abs(roll).max() == pytest.approx(np.deg2rad(3.0))


def test_mode_motion_slows_fast_modes(benchmark_reduced, monkeypatch):
    import motorider_pin.viz.animation as va

    monkeypatch.setattr(va, "MIN_PLAYBACK_PERIOD", 10.0)
    motion = va.mode_motion(benchmark_reduced, "weave", 5.0, periods=1)
    period = 2 * np.pi / motion.eigenvalue.imag
    assert motion.time_scale == pytest.approx(period / 10.0)
    assert motion.times[-1] == pytest.approx(10.0, abs=1 / 60)
    assert pytest.approx(2 / 3) == MIN_PLAYBACK_PERIOD


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"label": "wobble"}, "no mode labelled 'wobble'.*modes: castor, capsize, weave"),
        ({"speed": float("nan")}, "not finite"),
        ({"amplitude": np.deg2rad(60)}, r"\(0, 45\]"),
    ],
)
def test_mode_motion_bad_input(benchmark_reduced, kwargs, pattern):
    args = {"label": "weave", "speed": 5.0, **kwargs}
    with pytest.raises(VizInputError, match=pattern):
        mode_motion(benchmark_reduced, args.pop("label"), args.pop("speed"), **args)


def test_mode_animation_clip(files):
    html = files["mode"].read_text(encoding="utf-8")
    manifest = read_manifest(html)
    assert manifest["kind"] == "mode" and manifest["mode"] == "weave"
    assert manifest["speed_m_s"] == 5.0 and manifest["envelope"] == "scaled out"
    assert manifest["eigenvalue"][0] < 0 < manifest["eigenvalue"][1]
    assert max(a for a, _ in manifest["shape"].values()) == pytest.approx(np.deg2rad(5))
    anim = manifest["animation"]
    assert anim["repetitions"] > 1 and anim["frames"] > 90
    clips = {a["path"]: a["clip"] for a in the_animation(html)}
    assert set(manifest["nodes"]) <= set(clips)
    options = next(c for c in decode_commands(html) if c["type"] == "set_animation")["options"]
    assert options["play"] is True


# ---------------------------------------------------------------------------- geometry
def test_capsule_sphere_mesh_and_material(tmp_path, benchmark_vehicle):
    import coal

    stl = tmp_path / "meshes" / "tet.stl"
    stl.parent.mkdir()
    pts = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    facets = "".join(
        " facet normal 0 0 0\n  outer loop\n"
        + "".join(f"   vertex {x} {y} {z}\n" for x, y, z in (pts[i] for i in f))
        + "  endloop\n endfacet\n"
        for f in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))
    )
    stl.write_text(f"solid t\n{facets}endsolid t\n")
    extra = (
        '<visual><origin xyz="0.3 0 1.2"/><geometry><capsule radius="0.1" length="0.4"/>'
        "</geometry></visual>"
        '<visual><origin xyz="0.3 0 1.5"/><geometry><sphere radius="0.1"/></geometry>'
        '<material name="skin"><color rgba="0.9 0.7 0.6 1"/></material></visual>'
        '<visual><geometry><mesh filename="package://meshes/tet.stl"/></geometry></visual>'
    )
    urdf = re.sub(
        r"(<link name=\"rear_frame\">.*?)(</link>)",
        rf"\1{extra}\2",
        benchmark_vehicle.urdf,
        flags=re.S,
    )
    gm = visual_model(benchmark_vehicle.model, urdf, package_dirs=[tmp_path])
    by_name = {o.name: o for o in gm.geometryObjects}
    assert isinstance(by_name["rear_frame_1"].geometry, coal.Capsule)
    assert by_name["rear_frame_1"].geometry.halfLength == pytest.approx(0.2)
    assert isinstance(by_name["rear_frame_2"].geometry, coal.Sphere)
    np.testing.assert_allclose(by_name["rear_frame_2"].meshColor, [0.9, 0.7, 0.6, 1])
    assert by_name["rear_frame_3"].meshPath.endswith("tet.stl")
    assert "front_wheel_0_spoke1" in by_name and "front_frame_0_spoke0" not in by_name
    html = scene_html(benchmark_vehicle.model, gm)
    objects = set_objects(html)
    mesh = objects["/meshcat/motorider/visuals/rear_frame_3"]["object"]["geometries"][0]
    assert mesh["type"] == "_meshfile" and mesh["format"] == "stl"  # embedded, not linked
    assert "/meshcat/motorider/visuals/rear_frame_1" in objects


# ---------------------------------------------------------------------------- run files
def _write(path, **arrays):
    np.savez(path, **arrays)
    return path


@pytest.fixture
def good_run(tmp_path, benchmark_vehicle):
    n = 5
    q = np.tile(benchmark_vehicle.q0, (n, 1))
    return {
        "t": np.linspace(0, 1, n),
        "q": q,
        "q_names": np.array(benchmark_vehicle.q_names),
        "urdf": np.array(benchmark_vehicle.urdf),
    }


@pytest.mark.parametrize(
    ("change", "pattern"),
    [
        ({"urdf": None}, "missing key.* urdf"),
        ({"t": None, "q": None}, "missing key.* t, q"),
        ({"q": np.zeros((5, 8))}, r"'q' must have shape .* \(5, 9\); got \(5, 8\)"),
        ({"q": np.zeros((4, 9))}, r"'q' must have shape"),
        ({"t": np.array([0, 1, 1, 2, 3.0])}, "strictly increasing"),
        ({"t": np.zeros((5, 1))}, r"'t' must be"),
        ({"q": np.full((5, 9), np.nan)}, "non-finite"),
        ({"q_names": np.arange(9)}, "array of strings"),
        ({"urdf": np.array("<robot")}, "'urdf' does not parse"),
        ("rename steer=handlebar", "unknown coordinate name.* handlebar"),
        ("drop steer", "model does not match.* steer"),
        ("repeat roll", "repeated coordinate name.* roll"),
    ],
)
def test_run_file_errors(tmp_path, good_run, change, pattern):
    arrays = dict(good_run)
    names = list(arrays["q_names"])
    if change == "rename steer=handlebar":
        names[names.index("steer")] = "handlebar"
        arrays["q_names"] = np.array(names)
    elif change == "drop steer":
        keep = [i for i, n in enumerate(names) if n != "steer"]
        arrays["q_names"], arrays["q"] = np.array(names)[keep], arrays["q"][:, keep]
    elif change == "repeat roll":
        names[names.index("pitch")] = "roll"
        arrays["q_names"] = np.array(names)
    else:
        for key, value in change.items():
            if value is None:
                arrays.pop(key)
            else:
                arrays[key] = value
    path = _write(tmp_path / "bad.npz", **arrays)
    with pytest.raises(VizInputError, match=pattern) as info:
        load_run(path)
    assert isinstance(info.value, ValueError)
    message = str(info.value)
    assert "\n" not in message and "bad.npz" in message


def test_run_file_unreadable(tmp_path):
    with pytest.raises(VizInputError, match="does not exist"):
        load_run(tmp_path / "none.npz")
    (tmp_path / "text.npz").write_text("not a zip")
    with pytest.raises(VizInputError, match="not a readable NPZ"):
        load_run(tmp_path / "text.npz")
    np.savez(
        tmp_path / "obj.npz",
        t=np.array([0.0, 1.0]),
        q=np.zeros((2, 1)),
        q_names=np.array(["a", None], dtype=object),
        urdf=np.array("x"),
    )
    with pytest.raises(VizInputError, match="not a readable NPZ") as info:
        load_run(tmp_path / "obj.npz")
    assert "\n" not in str(info.value)
    np.save(tmp_path / "single.npy", np.zeros(3))
    with pytest.raises(VizInputError, match="not an NPZ archive"):
        load_run(tmp_path / "single.npy")


def test_run_columns_follow_names(tmp_path, good_run, benchmark_vehicle):
    """Columns in any order land on the model's joints by name."""
    arrays = dict(good_run)
    order = np.arange(9)[::-1]
    q = np.arange(45, dtype=float).reshape(5, 9)
    arrays["q"], arrays["q_names"] = q[:, order], arrays["q_names"][order]
    run = load_run(_write(tmp_path / "rev.npz", **arrays))
    np.testing.assert_array_equal(run.q, q)
    assert list(run.model.names[1:]) == list(benchmark_vehicle.q_names)


# ---------------------------------------------------------------------------- CLI
@pytest.fixture
def cli(capsys):
    def run(*args):
        code = mcli.main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


def test_cli_snapshot_and_animate(cli, tmp_path, files):
    out = tmp_path / "b.html"
    code, stdout, err = cli("snapshot", "benchmark", "--set", "c=0.1", "--out", out)
    assert code == 0, err
    assert "snapshot of benchmark" in stdout and out.stat().st_size > 0.8e6
    code, stdout, err = cli("animate", files["dir"] / "run.npz", "--out", tmp_path / "r.html")
    assert code == 0, err
    assert read_manifest((tmp_path / "r.html").read_text())["kind"] == "run"


def test_cli_mode(cli, tmp_path):
    out = tmp_path / "capsize.html"
    code, _stdout, err = cli(
        "snapshot",
        "benchmark",
        "--mode",
        "capsize",
        "--speed",
        "3",
        "--amplitude",
        "4",
        "--out",
        out,
    )
    assert code == 0, err
    manifest = read_manifest(out.read_text())
    assert manifest["mode"] == "capsize" and manifest["envelope"] == "rise and fall"
    assert manifest["amplitude_rad"] == pytest.approx(np.deg2rad(4))


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["snapshot", "benchmark"], "required: --out"),
        (["snapshot", "benchmark", "--out", "{tmp}/b.png"], "name it \\*.html"),
        (["snapshot", "benchmark", "--out", "/no/such/dir/b.html"], "does not exist"),
        (["snapshot", "nope", "--out", "{tmp}/b.html"], "unknown model 'nope'"),
        (["snapshot", "benchmark", "--set", "mQ=1", "--out", "{tmp}/b.html"], "unknown parameter"),
        (["snapshot", "benchmark", "--set", "c", "--out", "{tmp}/b.html"], "NAME=VALUE"),
        (["snapshot", "benchmark", "--mode", "weave", "--out", "{tmp}/b.html"], "go together"),
        (["snapshot", "benchmark", "--speed", "5", "--out", "{tmp}/b.html"], "go together"),
        (
            [
                "snapshot",
                "benchmark",
                "--mode",
                "weave",
                "--speed",
                "fast",
                "--out",
                "{tmp}/b.html",
            ],
            "--speed fast: must be a number",
        ),
        (
            ["snapshot", "benchmark", "--mode", "wobble", "--speed", "5", "--out", "{tmp}/b.html"],
            "no mode labelled 'wobble'",
        ),
        (
            [
                "snapshot",
                "benchmark",
                "--mode",
                "weave",
                "--speed",
                "5",
                "--amplitude",
                "90",
                "--out",
                "{tmp}/b.html",
            ],
            r"\(0, 45\] degrees",
        ),
        (["snapshot", "benchmark", "--amplitude", "3", "--out", "{tmp}/b.html"], "needs --mode"),
        (["animate", "{tmp}/none.npz", "--out", "{tmp}/b.html"], "does not exist"),
        (["animate", "{tmp}/bad.npz", "--out", "{tmp}/b.html"], "missing key"),
        (["animate", "{tmp}/bad.npz"], "required: --out"),
    ],
)
def test_cli_bad_input_exit_2(cli, tmp_path, args, pattern):
    np.savez(tmp_path / "bad.npz", t=np.arange(3.0))
    before = sorted(p.name for p in tmp_path.iterdir())
    code, _stdout, err = cli(*(a.replace("{tmp}", str(tmp_path)) for a in args))
    assert code == 2, err
    assert re.search(pattern, err), err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written


def test_register_cli_on_a_fresh_parser():
    import argparse

    from motorider_pin.cli.viz import register_cli

    parser = argparse.ArgumentParser(prog="t")
    register_cli(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["animate", "r.npz", "--out", "r.html"])
    assert args.run_file == "r.npz" and callable(args.run)
    args = parser.parse_args(["snapshot", "benchmark", "--out", "b.html"])
    assert args.mode is None and args.set == []


def test_pin_model_unchanged_by_visual_model(benchmark_vehicle):
    nq = benchmark_vehicle.model.nq
    visual_model(benchmark_vehicle.model, benchmark_vehicle.urdf)
    assert benchmark_vehicle.model.nq == nq and isinstance(benchmark_vehicle.model, pin.Model)
