"""Benchmark: batch eigen-sweeps on a loopback Dask cluster, throughput and scaling.

For each method (``exact``: the full model build per point; ``parametric``: one CasADi
graph per worker) and each number of workers, sweeps a random grid on the benchmark
bicycle (trail, steer axis tilt, rear-body mass and mass-centre position, +-10 %) into a
fresh store and prints

  * the wall time of the computation (first chunk submitted to last chunk written; the
    cluster is started and its workers have imported the package before),
  * points per second, and linearisations (points x speeds) per second per worker,
  * the speed-up over the first worker count,
  * the workers' processor time per point (from the store's ``chunk_cpu_seconds``), which
    does not depend on what else runs on the machine.

Then, with ``--seed-points N``, for the seed motorcycle with each rider fidelity and tyre
model, the parametric path's cost per point on one core, in this process: processor
time per point of :func:`~motorider_pin.sweep.compute_points` over random points (trail,
rider mass, front spring rate, +-10 %; 1:10:21 m/s), after the graphs are built (their
build time is printed apart), split into the parameter checks, the point's model data
(``ReducedDynamics.at``), the linearisations and the eigen-sweep; and the largest deviation
from the exact path (eigenvalues matched per speed, relative to their largest modulus) with
the exact path's time per point, at ``--exact-points`` of those points.

Usage:
  python analysis/bench_sweep.py --json bench_sweep.json [--points 128] [--speeds 0:10:21]
      [--workers 1,2] [--methods exact,parametric] [--chunk-size 16] [--store-dir DIR]
      [--seed-points 32] [--exact-points 2] [--riders rigid,upper_body,biomechanical]
      [--tyres rigid,linear,magic_formula]
  python analysis/bench_sweep.py --json bench10k.json --points 10000 --workers 2 \\
      --methods parametric --chunk-size 64
  python analysis/bench_sweep.py --json seed.json --points 16 --workers 1 --seed-points 32
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from motorider_pin.io import write_json
from motorider_pin.sweep import local_cluster, open_sweep, parse_grid, run_sweep

GRID = """\
model: benchmark
speeds: {speeds}
method: {method}
sample:
  n: {points}
  seed: 20070808
  parameters:
    c: [0.072, 0.088]
    lam: [0.283, 0.346]
    mB: [76.5, 93.5]
    xB: [0.27, 0.33]
"""


def _warm() -> None:
    """Import what a chunk needs, so that the timing excludes one-off imports."""
    import motorider_pin.sweep  # noqa: F401


def _set_deviation(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between eigenvalue sets, matched one to one per speed [1/s]."""
    from scipy.optimize import linear_sum_assignment

    worst = 0.0
    for x, y in zip(a, b, strict=True):
        cost = np.abs(x[:, None] - y[None, :])
        rows, cols = linear_sum_assignment(cost)
        worst = max(worst, float(cost[rows, cols].max()))
    return worst


def seed_per_point(
    rider: str, tyre: str, points: int, exact_points: int, seed: int = 12
) -> dict[str, object]:
    """Parametric cost per point [ms of processor time] for the seed motorcycle, and its
    deviation from the exact path."""
    from threadpoolctl import threadpool_limits

    from motorider_pin.params import load_parameter_set
    from motorider_pin.stability.eigen_sweep import _EigenSource, eigen_sweep
    from motorider_pin.sweep import compute_points
    from motorider_pin.sweep.points import _parametric_for

    base = load_parameter_set("seed-motorcycle").with_options(rider=rider, tyre=tyre)
    names = ["trail", "rider.mass", "suspension.front_stiffness"]
    centre = np.array([base.values[n] for n in names])
    rng = np.random.default_rng(seed)
    values = centre * (1.0 + 0.1 * rng.uniform(-1.0, 1.0, (points, len(names))))
    speeds = np.linspace(1.0, 10.0, 21)
    with threadpool_limits(1):
        c0 = time.process_time()
        fast = _parametric_for(base)
        fast.at(base)  # the template's own equilibrium and checks
        build = time.process_time() - c0
        parts = np.zeros(4)
        for row in values:
            t0 = time.process_time()
            pset = base.with_overrides(dict(zip(names, map(float, row), strict=True)))
            t1 = time.process_time()
            rd = fast.at(pset)
            t2 = time.process_time()
            _EigenSource(rd)
            t3 = time.process_time()
            eigen_sweep(rd, speeds)
            parts += [t1 - t0, t2 - t1, t3 - t2, time.process_time() - t3]
        res = compute_points(base, names, values, speeds, method="parametric")
        k = min(exact_points, points)
        c0 = time.process_time()
        exact = compute_points(base, names, values[:k], speeds)
        exact_ms = 1e3 * (time.process_time() - c0) / max(k, 1)
    dev = max(
        (_set_deviation(res.eigenvalues[i], exact.eigenvalues[i]) for i in range(k)),
        default=float("nan"),
    )
    scale = max(1.0, float(np.abs(exact.eigenvalues[:k]).max())) if k else 1.0
    crit = np.abs(res.critical_speeds[:k] - exact.critical_speeds)
    return {
        "rider": rider,
        "tyre": tyre,
        "points": points,
        "states": int(res.eigenvalues.shape[2]),
        "build_s": round(build, 3),
        "ms_per_point": round(1e3 * res.cpu_seconds / points, 2),
        "ms_checks": round(1e3 * parts[0] / points, 2),
        "ms_model_data": round(1e3 * parts[1] / points, 2),
        "ms_linearisations": round(1e3 * parts[2] / points, 2),
        "ms_eigen_sweep": round(1e3 * parts[3] / points, 2),
        "exact_ms_per_point": round(exact_ms, 1),
        "exact_points": k,
        "max_relative_eigenvalue_deviation": dev / scale,
        "max_critical_speed_deviation": float(np.nanmax(crit)) if np.isfinite(crit).any() else 0.0,
        "ok": int((res.status == "ok").sum()),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--json", "--out", dest="out", required=True, help="write the numbers as JSON here"
    )
    parser.add_argument("--points", type=int, default=128)
    parser.add_argument("--speeds", default="0:10:21")
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    parser.add_argument("--methods", default="exact,parametric")
    parser.add_argument("--chunk-size", type=int, default=16)
    parser.add_argument("--store-dir", help="keep the stores here (default: a temporary folder)")
    parser.add_argument(
        "--seed-points", type=int, default=0, help="seed-motorcycle points per model (0: none)"
    )
    parser.add_argument("--exact-points", type=int, default=2)
    parser.add_argument("--riders", default="rigid,upper_body,biomechanical")
    parser.add_argument("--tyres", default="rigid,linear,magic_formula")
    args = parser.parse_args(argv)
    counts = [int(w) for w in args.workers.split(",")]
    methods = args.methods.split(",")
    out = Path(args.out)

    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        folder = Path(args.store_dir or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for method in methods:
            grid = parse_grid(
                GRID.format(speeds=args.speeds, method=method, points=args.points), "bench"
            )
            base = None
            for n in counts:
                t0 = time.perf_counter()
                with local_cluster(n) as cluster, cluster.get_client() as client:
                    client.wait_for_workers(n)
                    client.run(_warm)
                    t_start = time.perf_counter() - t0
                    store = folder / f"{method}_{n}w_{args.points}p.zarr"
                    report = run_sweep(grid, store, client=client, chunk_size=args.chunk_size)
                wall = report.compute_seconds
                lin = report.linearisations
                cpu = float(np.nansum(open_sweep(store)["chunk_cpu_seconds"].values))
                row = {
                    "method": method,
                    "workers": n,
                    "points": report.n_points,
                    "speeds": report.n_speeds,
                    "chunk_size": report.chunk_size,
                    "cluster_start_s": round(t_start, 3),
                    "compute_s": round(wall, 3),
                    "points_per_s": round(report.n_points / wall, 2),
                    "ms_per_point_per_worker": round(1e3 * wall * n / report.n_points, 2),
                    "linearisations_per_s_per_worker": round(lin / wall / n, 1),
                    "cpu_ms_per_point": round(1e3 * cpu / report.n_points, 2),
                    "linearisations_per_cpu_s": round(lin / cpu, 1),
                    "ok": report.counts["ok"],
                }
                base = base or wall
                row["speedup"] = round(base / wall, 3)
                row["efficiency"] = round(base / wall / (n / counts[0]), 3)
                rows.append(row)
                print(
                    f"{method:<10} {n} worker(s): {report.n_points} points x {report.n_speeds} "
                    f"speeds in {wall:8.2f} s  ({row['points_per_s']:8.2f} points/s, "
                    f"{row['ms_per_point_per_worker']:7.2f} ms/point/worker, "
                    f"{row['linearisations_per_s_per_worker']:9.1f} linearisations/s/worker, "
                    f"speed-up {row['speedup']:.2f}; worker CPU {row['cpu_ms_per_point']:.2f} "
                    f"ms/point; cluster start {t_start:.1f} s)",
                    flush=True,
                )
    seed_rows = []
    if args.seed_points > 0:
        for rider in args.riders.split(","):
            for tyre in args.tyres.split(","):
                row = seed_per_point(rider, tyre, args.seed_points, args.exact_points)
                seed_rows.append(row)
                print(
                    f"seed-motorcycle {rider:<13} {tyre:<13} {row['states']:3d} states: "
                    f"parametric {row['ms_per_point']:7.2f} ms/point (checks "
                    f"{row['ms_checks']:.1f}, model data {row['ms_model_data']:.1f}, "
                    f"linearisations {row['ms_linearisations']:.1f}, eigen-sweep "
                    f"{row['ms_eigen_sweep']:.1f}); graphs {row['build_s']:.2f} s; exact "
                    f"{row['exact_ms_per_point']:8.1f} ms/point; max deviation "
                    f"{row['max_relative_eigenvalue_deviation']:.1e} (eigenvalues, relative), "
                    f"{row['max_critical_speed_deviation']:.1e} m/s (critical speeds)",
                    flush=True,
                )
    write_json(out, {"grid": GRID, "rows": rows, "seed_per_point": seed_rows})
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
