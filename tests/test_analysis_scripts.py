"""The analysis scripts run (smoke tests with small arguments); they are thin over the API."""

from __future__ import annotations

import importlib.util
import sys

import pytest
from conftest import REPO

pytestmark = pytest.mark.slow


def _load(name: str):
    path = REPO / "analysis" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"analysis_{name}", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_bench_eigen_runs(capsys):
    assert _load("bench_eigen").main(["--speeds", "50", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "BicycleParameters" in out and "biomechanical rider" in out


def test_render_urdfs_matches_committed(tmp_path, capsys):
    assert _load("render_urdfs").main(["--out", str(tmp_path)]) == 0
    from motorider_pin.description.urdf import urdf_differences

    rendered = sorted(tmp_path.glob("*.urdf"))
    assert [p.name for p in rendered] == sorted(p.name for p in (REPO / "urdf").glob("*.urdf"))
    for path in rendered:  # as documents: numbers toleranced (round-off is no drift)
        assert not urdf_differences(path.read_text(), (REPO / "urdf" / path.name).read_text())
    assert _load("render_urdfs").main(["--check"]) == 0


def test_turning_damping_runs(tmp_path, capsys):
    out = tmp_path / "turn.png"
    assert _load("turning_damping").main(["--model", "benchmark", "--speed", "5", "--rolls",
                                          "0:20:5", "--degrees", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000


def test_bench_simulate_runs(tmp_path, capsys):
    import json

    out = tmp_path / "bench.json"
    args = ["--duration", "0.3", "--riders", "rigid", "--tyres", "rigid", "linear",
            "--json", str(out)]
    assert _load("bench_simulate").main(args) == 0
    data = json.loads(out.read_text())
    assert set(data) == {"rigid/rigid", "rigid/linear"}
    for entry in data.values():
        assert entry["real_time_factor"] > 0 and entry["build_s"] > 0
        assert entry["rhs_evaluations"] > 0
        assert sum(entry["rhs_evaluations_per_second"]) == entry["rhs_evaluations"]
    assert "rigid/linear" in capsys.readouterr().out


def test_bench_sport_sweep_runs(tmp_path, capsys):
    import json

    out = tmp_path / "bench.json"
    assert _load("bench_sport_sweep").main(["--speeds", "20:40:2", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["sweep_cpu_s"] > 0 and data["equilibria"] > 2
    assert "eigen_sweep" in capsys.readouterr().out
