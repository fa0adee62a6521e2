"""The sweep store under faults: damaged chunks are found (``--verify``) and repaired (resume).

One clean store (5 points, chunks of 2: the last one partial; one point invalid, so the
string arrays hold reasons) is computed in this process and copied for each fault. A resume
of a damaged copy must end equal to the clean store file for file (bit for bit), apart from
the per-chunk timings and the records that hold their checksums.
"""

from __future__ import annotations

import errno
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
pytest.importorskip("xarray")
pytest.importorskip("zarr")

import motorider_pin.cli.main as cli
from motorider_pin.sweep import (
    StoreAccessError,
    StoreDamagedError,
    open_sweep,
    run_sweep,
    verify_sweep,
)

REPO = Path(__file__).resolve().parents[1]

# Point 2 (w = 0.6 m with rF = 0.35 m) makes the wheels overlap: status invalid, a reason.
GRID = """\
model: benchmark
speeds: 0:10:5
mode: list
parameters:
  c: [0.06, 0.07, 0.08, 0.09, 0.10]
  w: [1.02, 1.02, 0.6, 1.02, 1.02]
"""

#: Files that differ between two runs of the same sweep: compute times, their records.
TIMING = ("chunk_seconds", "chunk_cpu_seconds", "chunk_record")


def write_grid(folder: Path, text: str = GRID) -> Path:
    path = folder / "grid.yaml"
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("clean")
    store = folder / "store.zarr"
    report = run_sweep(write_grid(folder), store, workers=0, chunk_size=2)
    assert report.computed == (0, 1, 2)
    assert report.counts == {"ok": 4, "invalid": 1, "failed": 0}
    return store


@pytest.fixture
def copy(clean, tmp_path) -> Path:
    """A copy of the clean store, beside its grid file."""
    write_grid(tmp_path)
    store = tmp_path / "store.zarr"
    shutil.copytree(clean, store)
    return store


@pytest.fixture
def sweep_cli(capsys):
    def run(*args):
        code = cli.main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


def files(store: Path, *, skip_root: bool = False) -> dict[str, bytes]:
    """Every file of a store except the per-chunk timings and their records."""
    out = {}
    for f in sorted(store.rglob("*")):
        rel = f.relative_to(store).as_posix()
        timing = rel.split("/")[0] in TIMING
        if f.is_file() and not timing and not (skip_root and rel == "zarr.json"):
            out[rel] = f.read_bytes()
    return out


def assert_bitwise_equal(store: Path, clean: Path, *, skip_root: bool = False) -> None:
    # Exact by construction: both stores are computed in this process by the same code on the
    # same machine (BLAS threads pinned), and a repair must restore the very bytes.
    got, ref = files(store, skip_root=skip_root), files(clean, skip_root=skip_root)
    assert sorted(got) == sorted(ref)
    for rel in ref:
        assert got[rel] == ref[rel], rel
    a, b = open_sweep(store), open_sweep(clean)
    for name in ("eigenvalue_real", "critical_speed", "status", "reason", "mode_label"):
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            assert x.tobytes() == y.tobytes(), name
        else:
            assert x.tolist() == y.tolist(), name


def flip_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x40
    path.write_bytes(bytes(data))


def truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def delete(path: Path) -> None:
    path.unlink()


def _add_one(store: Path, name: str, sel: slice) -> None:
    """Replace a chunk by valid Zarr data (codec checksums and all) unlike what was written."""
    import zarr

    arr = zarr.open_group(str(store), mode="r+")[name]
    arr[sel] = np.asarray(arr[sel]) + 1.0


def other_critical_speeds(path: Path) -> None:  # critical_speed/c/1/0
    _add_one(path.parents[3], "critical_speed", slice(2, 4))


def other_chunk_time(path: Path) -> None:  # chunk_seconds/c/1: same size, other content
    _add_one(path.parents[2], "chunk_seconds", slice(1, 2))


FAULTS = [
    # (damage, file, chunk, words in the line)
    (flip_byte, "eigenvalue_real/c/1/0/0", 1, "cannot be decoded"),
    (flip_byte, "reason/c/1", 1, "cannot be decoded"),
    (truncate, "critical_speed/c/1/0", 1, "truncated"),
    (truncate, "eigenvalue_imag/c/2/0/0", 2, "truncated"),
    (delete, "critical_speed/c/2/0", 2, "missing"),
    (delete, "status/c/0", 0, "missing"),
    (other_critical_speeds, "critical_speed/c/1/0", 1, ""),
    (other_chunk_time, "chunk_seconds/c/1", 1, "content differs from its checksum"),
    (flip_byte, "chunk_complete/c/1", 1, "completion flag cannot be decoded"),
    (truncate, "chunk_complete/c/2", 2, "completion flag cannot be decoded"),
    (truncate, "chunk_record/c/0", 0, "completion record cannot be decoded"),
    (delete, "chunk_record/c/1", 1, "completion record missing"),
]


@pytest.mark.parametrize(("damage", "key", "chunk", "words"), FAULTS)
def test_damage_is_verified_and_repaired_bitwise(copy, clean, sweep_cli, damage, key, chunk, words):
    damage(copy / key)
    named = str(copy / key)

    code, out, err = sweep_cli("sweep", "--verify", copy)  # nothing is computed
    assert code == 1, err
    assert err.count("\n") == 1 and err.startswith(f"damaged: chunk {chunk}: {named}: ")
    assert words in err and "Traceback" not in err
    assert "1 damaged" in out and out.count("\n") == 1
    assert (copy / key).exists() == (damage is not delete)  # --verify changes nothing

    lines: list[str] = []
    report = run_sweep(copy.parent / "grid.yaml", copy, workers=0, warn=lines.append)
    assert len(lines) == 1 and lines[0].startswith(f"chunk {chunk}: {named}: "), lines
    assert lines[0].endswith("recomputing the chunk")
    assert report.computed == (chunk,) and report.repaired == (chunk,)
    assert report.skipped == 2 and "(1 repaired)" in report.summary()
    assert report.counts == {"ok": 4, "invalid": 1, "failed": 0}

    code, out, err = sweep_cli("sweep", "--verify", copy)
    assert code == 0 and err == "" and "sound" in out
    assert_bitwise_equal(copy, clean)


def test_resume_reports_one_line_per_damaged_chunk_through_the_cli(copy, clean, sweep_cli):
    delete(copy / "critical_speed/c/0/0")
    truncate(copy / "status/c/0")  # a second damaged file of chunk 0: still one line
    flip_byte(copy / "damping_ratio/c/2/0/0")
    code, out, err = sweep_cli("sweep", "--verify", copy)
    assert code == 1 and err.count("\n") == 2, err
    first, second = err.splitlines()
    assert first.startswith(f"damaged: chunk 0: {copy / 'critical_speed/c/0/0'}: missing")
    assert first.endswith("(and 1 more damaged file)")
    assert second.startswith(f"damaged: chunk 2: {copy / 'damping_ratio/c/2/0/0'}: ")

    grid = copy.parent / "grid.yaml"
    code, out, err = sweep_cli("sweep", grid, "--out", copy, "--workers", "0", "--quiet")
    assert code == 0, err
    assert err.count("\n") == 2 and all(
        line.startswith("warning: chunk ") for line in err.splitlines()
    )
    assert "2 chunks computed (2 repaired), 1 already in the store" in out
    assert_bitwise_equal(copy, clean)
    code, out, _ = sweep_cli("sweep", grid, "--out", copy, "--workers", "0", "--quiet")
    assert code == 0 and "0 chunks computed, 3 already in the store" in out


def test_open_sweep_shows_damaged_points_not_their_data(copy):
    delete(copy / "critical_speed/c/1/0")  # read back as NaN it would mean "no critical speed"
    delete(copy / "status/c/2")  # read back as '' it would count as a point
    ds = open_sweep(copy)
    assert ds["status"].values.tolist() == ["ok", "ok", "damaged", "damaged", "damaged"]
    assert ds["complete"].values.tolist() == [True, True, False, False, False]
    assert ds["chunk_complete"].values.tolist() == [1, 0, 0]
    assert np.isnan(ds["eigenvalue_real"].values[2:]).all()  # damaged chunks: fill values
    assert np.isfinite(ds["eigenvalue_real"].values[:2]).all()
    flip_byte(copy / "status/c/0")  # sizes agree: the status read itself finds it
    assert open_sweep(copy)["status"].values.tolist()[:2] == ["damaged", "damaged"]
    check = verify_sweep(copy, checksums=False)
    assert [d.chunk for d in check.damaged] == [1, 2] and check.complete == (0,)


def test_verify_a_sound_and_a_partial_store(clean, tmp_path, sweep_cli):
    code, out, err = sweep_cli("sweep", "--verify", clean)
    assert code == 0 and err == ""
    assert out == f"verify: {clean}: sound (3 of 3 chunks complete; sizes and checksums checked)\n"
    store = tmp_path / "partial.zarr"
    shutil.copytree(clean, store)
    delete(store / "chunk_complete/c/1")  # no flag: not computed yet, which is not damage
    code, out, err = sweep_cli("sweep", "--verify", store)
    assert code == 0 and err == "" and "2 of 3 chunks complete, 1 pending" in out

    for args, words in [
        (["--verify", tmp_path / "nothing.zarr"], "nothing.zarr: no such store"),
        (["--verify", tmp_path], "is not a motorider sweep store"),
        (["--verify", clean, "--out", store], "drop --out"),
        ([write_grid(tmp_path), "--verify", clean], "drop GRID.yaml"),
        ([], "give GRID.yaml and --out STORE"),
    ]:
        code, out, err = sweep_cli("sweep", *args)
        assert code == 2 and words in err and err.count("\n") == 1, (args, err)


def _no_space(when, code=errno.ENOSPC):
    """A zarr local-store write that fails (ENOSPC) where ``when(path)`` holds."""
    from zarr.storage import _local

    real = _local._put

    def put(path, value, exclusive=False):
        if when(str(path)):
            raise OSError(code, os.strerror(code))
        return real(path, value, exclusive)

    return put


def test_full_disk_is_an_environment_error_naming_the_path(clean, tmp_path, sweep_cli, monkeypatch):
    from zarr.storage import _local

    grid, store = write_grid(tmp_path), tmp_path / "store.zarr"
    with monkeypatch.context() as m:  # the store cannot even be created
        m.setattr(_local, "_put", _no_space(lambda p: True))
        code, out, err = sweep_cli("sweep", grid, "--out", store, "--workers", "0")
    assert code == 1 and out == "" and err.count("\n") == 1, err
    assert err.startswith(f"error: cannot create the store {store}")
    assert "No space left on device [ENOSPC]" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grid.yaml"]  # nothing left

    with monkeypatch.context() as m:  # the disk fills up while chunk 1 is written
        m.setattr(_local, "_put", _no_space(lambda p: "eigenvalue_imag/c/1/" in p))
        code, out, err = sweep_cli(
            "sweep", grid, "--out", store, "--workers", "0", "--chunk-size", "2"
        )
    assert code == 1 and out == "" and err.count("\n") == 1, err
    named = store / "eigenvalue_imag/c/1/0/0"
    assert err.startswith(f"error: cannot write chunk 1 to {named}: No space left on device")
    assert "Traceback" not in err and "rerun to resume" in err
    check = verify_sweep(store)
    assert check.complete == (0,) and check.pending == (1, 2) and check.sound

    with monkeypatch.context() as m:  # the library raises the same error
        m.setattr(_local, "_put", _no_space(lambda p: True, errno.EROFS))
        with pytest.raises(StoreAccessError, match=r"Read-only file system \[EROFS\]"):
            run_sweep(grid, store, workers=0)

    report = run_sweep(grid, store, workers=0)  # space again: only the missing chunks
    assert report.computed == (1, 2) and report.repaired == ()
    assert_bitwise_equal(store, clean, skip_root=True)


def _start(args: list[str], folder: Path, **kw) -> subprocess.Popen:
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]),
    }
    return subprocess.Popen(
        [sys.executable, "-m", "motorider_pin.cli", *args],
        cwd=folder,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


def _wait_for(path: Path, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < end, "no chunk written in time"
        time.sleep(0.01)


# Enough work per chunk (about 0.1 s) that a signal sent when the first chunk is done lands
# while the others are still computed (with 5 speeds the whole sweep could end first).
LONG_GRID = """\
model: benchmark
speeds: 0:10:101
mode: list
chunk_size: 1
parameters:
  c: [0.06, 0.065, 0.07, 0.075, 0.08, 0.085, 0.09, 0.095, 0.10, 0.105, 0.11, 0.115]
"""


@pytest.mark.parametrize(
    ("sig", "code", "words"),
    [(signal.SIGTERM, 143, "terminated (SIGTERM)"), (signal.SIGINT, 130, "interrupted (SIGINT)")],
)
def test_signals_end_with_one_line_and_keep_the_chunks(tmp_path, sig, code, words):
    write_grid(tmp_path, LONG_GRID)
    proc = _start(["sweep", "grid.yaml", "--out", "s.zarr", "--workers", "0"], tmp_path)
    _wait_for(tmp_path / "s.zarr/chunk_complete/c/0", proc)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert out == "" and err.count("\n") == 1 and err.startswith(f"error: {words}"), err
    check = verify_sweep(tmp_path / "s.zarr")
    assert check.sound and 1 <= len(check.complete) < 12
    report = run_sweep(tmp_path / "grid.yaml", tmp_path / "s.zarr", workers=0)
    assert set(report.computed) == set(check.pending)


def test_ctrl_c_to_the_process_group_with_workers(tmp_path):
    """Ctrl-C reaches the client and its worker processes: one line, no worker traceback,
    and no process of the group is left behind."""
    write_grid(tmp_path, LONG_GRID)
    proc = _start(
        ["sweep", "grid.yaml", "--out", "s.zarr", "--workers", "1"],
        tmp_path,
        start_new_session=True,
    )
    _wait_for(tmp_path / "s.zarr/chunk_complete/c/0", proc, timeout=240)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and err.startswith("error: interrupted (SIGINT)"), err
    end = time.monotonic() + 30
    while True:  # the workers go with the client
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        assert time.monotonic() < end, "worker processes left running"
        time.sleep(0.2)
    assert verify_sweep(tmp_path / "s.zarr").sound


def test_worker_deaths_and_restarts_are_reported(clean, tmp_path):
    from distributed import Client

    from motorider_pin.sweep import local_cluster

    grid, store = write_grid(tmp_path), tmp_path / "store.zarr"
    lines: list[str] = []
    with local_cluster(1) as cluster, Client(cluster) as client:
        pids = client.run(os.getpid)
        killed = []

        def kill_the_worker(index: int) -> None:
            if not killed:
                (address,) = pids
                killed.append(address)
                os.kill(pids[address], signal.SIGKILL)

        report = run_sweep(
            grid, store, client=client, chunk_size=2, on_chunk=kill_the_worker, warn=lines.append
        )
    assert report.computed == (0, 1, 2)
    (address,) = killed
    assert (
        lines[0]
        == f"worker {address} died or left the cluster; its chunks in flight are computed again"
    )
    assert lines[1].startswith(f"worker {address} restarted as tcp://127.0.0.1:")
    assert len(lines) == 2
    assert_bitwise_equal(store, clean, skip_root=True)


def test_an_unreachable_scheduler_leaves_no_store(tmp_path, sweep_cli):
    import socket

    with socket.socket() as sock:  # a free port that nothing listens on
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    grid, store = write_grid(tmp_path), tmp_path / "store.zarr"
    code, out, err = sweep_cli(
        "sweep", grid, "--out", store, "--scheduler", f"tcp://127.0.0.1:{port}"
    )
    assert out == ""
    assert code == 2 and err.count("\n") == 1 and "cannot connect" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grid.yaml"]


def test_a_chunk_that_kills_its_worker_every_time_ends_in_one_line(clean, tmp_path):
    """A crash loop: chunk 1 kills every worker that runs it. The run ends (SweepFailedError,
    exit 1 in the command) after Dask's allowed failures; the other chunks are kept."""
    import dask
    from distributed import Client
    from distributed.diagnostics.plugin import WorkerPlugin

    from motorider_pin.sweep import SweepFailedError, local_cluster

    class CrashOnChunkOne(WorkerPlugin):
        def setup(self, worker):
            import motorider_pin.sweep.store as store

            real = store.compute_points

            def compute_points(parameters, names, values, *args, **kwargs):
                if values[0, 0] == 0.08:  # the first point of chunk 1
                    os._exit(1)
                return real(parameters, names, values, *args, **kwargs)

            store.compute_points = compute_points

    grid, store = write_grid(tmp_path), tmp_path / "store.zarr"
    lines: list[str] = []
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 1}),
        local_cluster(1) as cluster,
        Client(cluster) as client,
    ):
        client.register_plugin(CrashOnChunkOne())
        with pytest.raises(SweepFailedError) as info:
            run_sweep(grid, store, client=client, chunk_size=2, warn=lines.append)
    message = str(info.value)
    # Chunk 1, or chunk 2 if it was queued on the same worker each time it died.
    assert message.startswith(("chunk 1 failed: KilledWorker", "chunk 2 failed: KilledWorker"))
    assert "its worker died each time it ran" in message and "\n" not in message
    assert any("died or left the cluster" in line for line in lines), lines
    check = verify_sweep(store)
    assert check.sound and 1 in check.pending
    report = run_sweep(grid, store, workers=0)  # another cluster (here: none) resumes
    assert 1 in report.computed and report.repaired == ()
    assert_bitwise_equal(store, clean, skip_root=True)


@pytest.mark.parametrize("key", ["c/c/0", "speed/c/0", "critical/c/0"])
def test_a_damaged_coordinate_is_verified_and_rewritten(copy, clean, sweep_cli, key):
    flip_byte(copy / key)
    folder = copy / key.split("/")[0]
    code, out, err = sweep_cli("sweep", "--verify", copy)
    assert code == 1 and "1 damaged" in out
    assert err == f"damaged: coordinate: {folder}: cannot be decoded (checksum mismatch)\n"
    with pytest.raises(StoreDamagedError, match="run the sweep again to repair it"):
        open_sweep(copy)
    lines: list[str] = []
    report = run_sweep(copy.parent / "grid.yaml", copy, workers=0, warn=lines.append)
    assert lines == [
        f"coordinate: {folder}: cannot be decoded (checksum mismatch); rewriting it from the grid"
    ]
    assert report.computed == ()
    assert_bitwise_equal(copy, clean)


def test_damaged_metadata_is_named_and_not_repaired(copy, sweep_cli):
    meta = copy / "critical_speed" / "zarr.json"
    truncate(meta)
    code, out, err = sweep_cli("sweep", "--verify", copy)
    assert code == 1 and out == "" and err.count("\n") == 1
    assert err.startswith(f"damaged: {meta}: the array's metadata is damaged")
    grid = copy.parent / "grid.yaml"
    code, out, err = sweep_cli("sweep", grid, "--out", copy, "--workers", "0")
    assert code == 1 and out == "" and err.count("\n") == 1
    assert err.startswith(f"error: {meta}: the array's metadata is damaged")
    assert "compute the sweep again into a new store" in err
