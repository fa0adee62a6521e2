"""Batch eigen-sweeps on Dask into Zarr: equal to ``motorider eigen``, resumable, validated.

One loopback LocalCluster (2 worker processes, 1 thread each) serves the module. The main
store is the benchmark over trail x steer axis tilt (3 x 3 points, 21 speeds).
"""

from __future__ import annotations

import json
import logging
import os
import signal
import textwrap
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
pytest.importorskip("xarray")
pytest.importorskip("zarr")

from distributed import Client, LocalCluster

import motorider_pin.cli.main as cli
from motorider_pin.sweep import (
    GridError,
    SweepGrid,
    as_grid,
    compute_points,
    load_grid,
    open_sweep,
    run_sweep,
)

SPEEDS = "0:10:21"
GRID = f"""\
model: benchmark
speeds: {SPEEDS}
mode: grid
parameters:
  c: [0.06, 0.08, 0.10]
  lam: {{start: 0.25, stop: 0.40, num: 3}}
"""


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture(scope="module")
def client():
    with (
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as c,
    ):
        yield c


@pytest.fixture
def sweep_cli():
    """``motorider`` with the sweep subcommand (registered statically by cli.main)."""

    def run(args, capsys):
        code = cli.main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


@pytest.fixture(scope="module")
def full_store(tmp_path_factory, client):
    """The 3 x 3 grid, chunks of 4 points, computed on the cluster."""
    folder = tmp_path_factory.mktemp("full")
    grid = write(folder, "grid.yaml", GRID)
    store = folder / "store.zarr"
    report = run_sweep(grid, store, client=client, chunk_size=4)
    assert report.computed == (0, 1, 2) and report.skipped == 0
    assert report.counts == {"ok": 9, "invalid": 0, "failed": 0}
    return store


def _eigen_json(tmp_path, capsys, c: float, lam: float) -> dict:
    out = tmp_path / f"eigen_{c!r}_{lam!r}.json"
    args = ["eigen", "benchmark", "--speeds", SPEEDS, "--set", f"c={c!r}", "--set", f"lam={lam!r}"]
    assert cli.main([*args, "--json", str(out)]) == 0, capsys.readouterr().err
    return json.loads(out.read_text())


def test_store_equals_motorider_eigen_bitwise(full_store, tmp_path, capsys):
    # Exact by construction: the store and `motorider eigen` run the same code on this machine
    # (BLAS threads pinned), and JSON writes floats with repr, which round-trips exactly.
    ds = open_sweep(full_store)
    assert ds.sizes["point"] == 9 and ds.sizes["speed"] == 21 and ds.sizes["mode"] == 4
    assert ds.attrs["states"] == ["roll", "steer", "roll_rate", "steer_rate"]
    assert ds["eigenvalue_real"].attrs["units"] == "1/s" and ds["speed"].attrs["units"] == "m/s"
    assert ds["c"].attrs["units"] == "m" and ds["lam"].attrs["units"] == "rad"
    assert json.loads(ds.attrs["grid"])["parameters"]["c"] == [0.06, 0.08, 0.10]
    assert bool(ds["complete"].all()) and set(ds["status"].values) == {"ok"}
    for p in (0, 4, 8):
        point = ds.isel(point=p)
        c, lam = float(point["c"]), float(point["lam"])
        ref = _eigen_json(tmp_path, capsys, c, lam)
        np.testing.assert_array_equal(ds["speed"].values, ref["speeds"])
        lam_ref = np.array(ref["eigenvalues"])  # (speed, mode, [re, im])
        np.testing.assert_array_equal(point["eigenvalue_real"].values, lam_ref[..., 0])
        np.testing.assert_array_equal(point["eigenvalue_imag"].values, lam_ref[..., 1])
        np.testing.assert_array_equal(point["frequency_hz"].values, ref["frequencies_hz"])
        damping = np.array(ref["damping_ratios"], dtype=float)  # null -> nan
        np.testing.assert_array_equal(point["damping_ratio"].values, damping)
        assert list(point["mode_label"].values) == ref["modes"][0]
        for label in ("weave", "capsize"):
            got = float(point["critical_speed"].sel(critical=label))
            assert got == ref["critical_speeds"][label]
        n = int(point["n_stable_ranges"])
        assert n == len(ref["stable_speed_ranges"])
        np.testing.assert_array_equal(
            point["stable_speed_range"].values[:n], ref["stable_speed_ranges"]
        )
        assert ref["parameters"]["c"] == c and ref["parameters"]["lam"] == lam


def test_grid_order_and_nd_view(full_store):
    ds = open_sweep(full_store)
    grid = as_grid(ds)
    assert grid["eigenvalue_real"].dims == ("c", "lam", "speed", "mode")
    assert grid.sizes == {"c": 3, "lam": 3, "speed": 21, "mode": 4, "critical": 3} | {
        k: grid.sizes[k] for k in ("interval", "bound")
    }
    np.testing.assert_array_equal(grid["c"].values, [0.06, 0.08, 0.10])
    # C order: the first parameter varies slowest.
    np.testing.assert_array_equal(ds["c"].values, np.repeat([0.06, 0.08, 0.10], 3))
    weave = grid["critical_speed"].sel(critical="weave")
    assert float(weave.sel(c=0.08, lam=0.325)) == float(
        ds["critical_speed"].isel(point=4).sel(critical="weave")
    )


def test_resume_after_interruption_computes_only_missing_chunks(full_store, client, tmp_path):
    grid = write(tmp_path, "grid.yaml", GRID)
    store = tmp_path / "store.zarr"
    written = []

    def stop_after_two(index: int) -> None:
        written.append(index)
        if len(written) == 2:
            raise KeyboardInterrupt  # the run is interrupted with chunks still in flight

    with pytest.raises(KeyboardInterrupt):
        run_sweep(grid, store, client=client, chunk_size=2, on_chunk=stop_after_two)
    ds = open_sweep(store)
    done = np.flatnonzero(ds["chunk_complete"].values == 1)
    assert sorted(done) == sorted(written)
    assert (ds["status"].values == "pending").sum() == 9 - 2 * 2
    report = run_sweep(grid, store, client=client)  # the store's chunk size is kept
    assert report.chunk_size == 2 and report.n_chunks == 5
    assert set(report.computed) == set(range(5)) - set(written)
    assert report.skipped == 2

    # A chunk whose completion marker is gone is recomputed, and only that one.
    (store / "chunk_complete" / "c" / "3").unlink()
    assert open_sweep(store)["status"].values[6:8].tolist() == ["pending", "pending"]
    report = run_sweep(grid, store, client=client)
    assert report.computed == (3,) and report.skipped == 4
    assert run_sweep(grid, store, client=client).computed == ()

    ref, got = open_sweep(full_store), open_sweep(store)
    for name in ("eigenvalue_real", "eigenvalue_imag", "critical_speed", "mode_label"):
        np.testing.assert_array_equal(got[name].values, ref[name].values, err_msg=name)


def test_a_dying_worker_loses_no_finished_chunk(full_store, client, tmp_path):
    grid = write(tmp_path, "grid.yaml", GRID)
    store = tmp_path / "store.zarr"
    killed = []

    pids = client.run(os.getpid)  # worker address -> process id (processes of this test)

    def kill_a_worker(index: int) -> None:
        if not killed:
            worker = sorted(pids)[0]
            killed.append(worker)
            os.kill(pids[worker], signal.SIGKILL)  # the nanny starts a new worker

    report = run_sweep(grid, store, client=client, chunk_size=1, on_chunk=kill_a_worker)
    assert killed and sorted(report.computed) == list(range(9))
    ref, got = open_sweep(full_store), open_sweep(store)
    np.testing.assert_array_equal(got["eigenvalue_real"].values, ref["eigenvalue_real"].values)
    client.wait_for_workers(2, timeout=60)


def test_cli_on_an_existing_scheduler_and_resume_checks(
    full_store, client, tmp_path, capsys, sweep_cli
):
    grid = write(tmp_path, "grid.yaml", GRID)
    store = tmp_path / "store.zarr"
    address = client.scheduler.address
    code, out, err = sweep_cli(["sweep", grid, "--out", store, "--scheduler", address], capsys)
    assert code == 0, err
    assert "9 points x 21 speeds" in out and "9 ok" in out
    code, out, _ = sweep_cli(["sweep", grid, "--out", store, "--scheduler", address], capsys)
    assert code == 0 and "0 chunks computed" in out

    other = write(tmp_path, "other.yaml", GRID.replace("0.10]", "0.12]"))
    code, out, err = sweep_cli(["sweep", other, "--out", store, "--workers", "0"], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "different sweep" in err and "values of 'c'" in err
    code, _, err = sweep_cli(["sweep", grid, "--out", store, "--chunk-size", "5"], capsys)
    assert code == 2 and "chunk size" in err and err.count("\n") == 1


def test_cli_local_cluster(tmp_path, capsys, sweep_cli):
    grid = write(
        tmp_path,
        "grid.yaml",
        """\
        model: benchmark
        speeds: [1.0, 5.0, 9.0]
        mode: list
        parameters: {mB: [80.0, 90.0]}
        """,
    )
    store = tmp_path / "s.zarr"
    code, out, err = sweep_cli(["sweep", grid, "--out", store, "--workers", "1"], capsys)
    assert code == 0, err
    assert "2 points x 3 speeds" in out
    ds = open_sweep(store)
    np.testing.assert_array_equal(ds["mB"].values, [80.0, 90.0])


def test_invalid_points_are_recorded_not_fatal(tmp_path):
    grid = write(
        tmp_path,
        "grid.yaml",
        """\
        model: benchmark
        speeds: 0:10:11
        parameters:
          w: [0.6, 1.02]     # with rF = 0.35 m, w = 0.6 m makes the wheels overlap
          rR: [0.3, 0.4]
        """,
    )
    store = tmp_path / "s.zarr"
    report = run_sweep(grid, store, workers=0)
    assert report.counts == {"ok": 2, "invalid": 2, "failed": 0}
    ds = open_sweep(store)
    assert list(ds["status"].values) == ["invalid", "invalid", "ok", "ok"]
    reason = str(ds["reason"].values[0])
    assert "'w'" in reason and "wheels overlap" in reason and "\n" not in reason
    assert np.isnan(ds["eigenvalue_real"].values[:2]).all()
    assert list(ds["mode_label"].values[0]) == [""] * 4
    assert np.isfinite(ds["eigenvalue_real"].values[2:]).all()


def test_random_grid_is_reproducible(tmp_path, client):
    text = """\
    model: benchmark
    speeds: 0:10:11
    sample:
      n: 6
      seed: 3
      parameters:
        c: [0.05, 0.12]
        mB: [70, 100]
    """
    g1 = load_grid(write(tmp_path, "r1.yaml", text))
    g2 = load_grid(write(tmp_path, "r2.yaml", text))
    g3 = load_grid(write(tmp_path, "r3.yaml", text.replace("seed: 3", "seed: 4")))
    assert g1.mode == "random" and g1.n_points == 6
    np.testing.assert_array_equal(g1.values(), g2.values())
    assert g1.fingerprint == g2.fingerprint != g3.fingerprint
    assert not np.array_equal(g1.values(), g3.values())
    expect = np.random.default_rng(3).random((6, 2)) * [0.07, 30.0] + [0.05, 70.0]
    np.testing.assert_allclose(g1.values(), expect, rtol=1e-15)
    np.testing.assert_array_equal(g1.values(2, 5), g1.values()[2:5])

    a = run_sweep(g1, tmp_path / "a.zarr", client=client, chunk_size=4)
    b = run_sweep(g2, tmp_path / "b.zarr", workers=0, chunk_size=3)  # other executor, chunks
    assert a.counts["ok"] == b.counts["ok"] == 6
    da, db = open_sweep(a.store), open_sweep(b.store)
    np.testing.assert_array_equal(da["c"].values, g1.values()[:, 0])
    for name in ("c", "mB", "eigenvalue_real", "eigenvalue_imag", "critical_speed"):
        np.testing.assert_array_equal(da[name].values, db[name].values, err_msg=name)


def test_parametric_method_matches_exact():
    grid = load_grid_text(GRID)
    values = grid.values()
    exact = compute_points(grid.parameters, grid.names, values, grid.speed_array)
    fast = compute_points(
        grid.parameters, grid.names, values, grid.speed_array, method="parametric"
    )
    assert list(fast.status) == ["ok"] * 9
    assert (fast.labels == exact.labels).all()
    np.testing.assert_allclose(fast.eigenvalues, exact.eigenvalues, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.critical_speeds, exact.critical_speeds, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.stable_ranges, exact.stable_ranges, rtol=0, atol=1e-9)


def test_parametric_grid_random_parameters(rng):
    """All 26 benchmark parameters perturbed: the parametric graph equals the full build."""
    base = load_grid_text(GRID).parameters
    names = [n for n in base.values if n not in ("g",)]
    values = np.array([[base.values[n] * (1 + 0.1 * rng.uniform(-1, 1)) for n in names]])
    speeds = np.linspace(0.0, 10.0, 11)
    exact = compute_points(base, names, values, speeds)
    fast = compute_points(base, names, values, speeds, method="parametric")
    assert exact.status[0] == fast.status[0]
    if exact.status[0] == "ok":
        np.testing.assert_allclose(fast.eigenvalues, exact.eigenvalues, rtol=1e-9, atol=1e-9)


def load_grid_text(text: str) -> SweepGrid:
    from motorider_pin.sweep import parse_grid

    return parse_grid(textwrap.dedent(text), "grid.yaml")


BAD_GRIDS = [
    (
        "model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: [0.1]\n  cc: [1, 2]\n",
        ["grid.yaml:5:", "unknown parameter 'cc'", "close matches: c"],
    ),
    ("model: benchmark\nspeeds: 0:10:3\nparameters:\n  mb: [80]\n", ["'mb'", "mB"]),
    (
        "model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: {start: 0.1, stop: 0.2, num: 0}\n",
        ["grid.yaml:4:", "num must be >= 1"],
    ),
    (
        "model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: {start: 0.1, stop: 0.2}\n",
        ["{start, stop, num}"],
    ),
    (
        "model: benchmark\nspeeds: 0:10:3\nsample: {n: 4, parameters: {c: [0.2, 0.1]}}\n",
        ["grid.yaml:3:", "bad range"],
    ),
    ("model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: []\n", ["empty grid"]),
    ("model: benchmark\nspeeds: 0:10:3\nparameters: {}\n", ["empty grid"]),
    ("model: benchmark\nspeeds: 0:10:3\n", ["empty grid"]),
    (
        "model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: [0.1, .nan]\n",
        ["grid.yaml:4:", "must be finite"],
    ),
    ("model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: [0.1, inf]\n", ["must be finite"]),
    ("model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: [0.1, true]\n", ["must be a number"]),
    (
        "model: benchmark\nspeeds: 0:10:3\nmode: list\nparameters:\n  c: [0.1, 0.2]\n"
        "  lam: [0.3]\n",
        ["equal numbers of values", "c: 2, lam: 1"],
    ),
    ("model: benchmark\nspeeds: 0:10\nparameters: {c: [0.1]}\n", ["grid.yaml:2:", "speeds"]),
    ("model: benchmark\nspeeds: 1:10:1\nparameters: {c: [0.1]}\n", ["N must be an integer >= 2"]),
    ("model: benchmark\nspeeds: [1, 1]\nparameters: {c: [0.1]}\n", ["distinct"]),
    (
        "model: benchmark\nspeeds: 0:10:3\nparamters: {c: [0.1]}\n",
        ["grid.yaml:3:", "did you mean 'parameters'"],
    ),
    ("model: benchmark\nspeeds: 0:10:3\nparameters: {c: [0.1, 0.1]}\n", ["duplicate"]),
    ("model: benchmark\nspeeds: [0, 1\n", ["not valid YAML"]),
    ("model: nope\nspeeds: 0:10:3\nparameters: {c: [0.1]}\n", ["grid.yaml:1:", "unknown model"]),
    ("model: benchmark\nspeeds: 0:10:3\nmode: cube\nparameters: {c: [1]}\n", ["mode must be"]),
    (
        "model: benchmark\nspeeds: 0:10:3\nmode: random\nparameters: {c: [0.1, 0.2]}\n",
        ["sample"],
    ),
    ("model: benchmark\nspeeds: 0:10:3\nparameters:\n  c: [1]\n  c: [2]\n", ["duplicate key"]),
]


@pytest.mark.parametrize(("text", "patterns"), BAD_GRIDS)
def test_bad_grids_exit_2_one_line(tmp_path, capsys, monkeypatch, sweep_cli, text, patterns):
    grid = tmp_path / "grid.yaml"
    grid.write_text(text)
    store = tmp_path / "store.zarr"
    monkeypatch.chdir(tmp_path)  # messages name the grid as given
    code, out, err = sweep_cli(["sweep", "grid.yaml", "--out", store, "--workers", "0"], capsys)
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err and out == ""
    for pattern in patterns:
        assert pattern in err
    assert not store.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grid.yaml"]


def test_bad_store_and_flags(tmp_path, capsys, sweep_cli):
    grid = write(tmp_path, "grid.yaml", GRID)
    (tmp_path / "not_a_store").mkdir()
    cases = [
        (["--out", tmp_path / "no" / "s.zarr"], "does not exist"),
        (["--out", tmp_path / "not_a_store"], "not a motorider sweep store"),
        (["--out", tmp_path / "s.zarr", "--workers", "-1"], "--workers"),
        (["--out", tmp_path / "s.zarr", "--scheduler", "tcp://x:1", "--workers", "2"], "one"),
        (["--out", tmp_path / "s.zarr", "--chunk-size", "0"], "--chunk-size"),
    ]
    for extra, pattern in cases:
        code, _, err = sweep_cli(["sweep", grid, *extra], capsys)
        assert code == 2 and pattern in err and err.count("\n") == 1, (extra, err)
    assert not (tmp_path / "s.zarr").exists()
    with pytest.raises(GridError, match="method must be one of"):
        load_grid_text(GRID + "method: fastest\n")


def _script(name: str):
    import importlib.util

    path = Path(__file__).resolve().parents[1] / "analysis" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_stability_map_script(full_store, tmp_path, capsys):
    png, sens = tmp_path / "map.png", tmp_path / "sens.json"
    args = [str(full_store), "--out", str(png), "--json", str(sens), "--local"]
    assert _script("stability_map").main(args) == 0
    assert png.stat().st_size > 10_000
    res = json.loads(sens.read_text())
    assert res["x"] == "c" and res["y"] == "lam"
    # Trail raises both critical speeds (benchmark: about 11.5 and 28.9 m/s per m).
    for kind in ("grid", "local"):
        assert res[kind]["weave"]["d/dc"] > 0 and res[kind]["capsize"]["d/dc"] > 0
    assert res["local"]["weave"]["d/dc"] == pytest.approx(11.48, rel=1e-2)
    assert res["local"]["weave"]["value"] == pytest.approx(4.2923825, abs=1e-6)
    assert "sensitivities" in capsys.readouterr().out


def test_bench_script(tmp_path, capsys):
    out = tmp_path / "bench.json"
    args = ["--out", str(out), "--points", "8", "--workers", "1", "--methods", "parametric"]
    assert _script("bench_sweep").main([*args, "--chunk-size", "4"]) == 0
    (row,) = json.loads(out.read_text())["rows"]
    assert row["points"] == 8 and row["ok"] == 8 and row["linearisations_per_s_per_worker"] > 0
