"""Benchmark: eigenvalues of the Meijaard (2007) benchmark at many speeds, beside BicycleParameters.

Prints, in microseconds per speed (best of --repeat runs):
  * motorider_pin, canonical form: eigenvalues from the identified M, C1, K0, K2 (batched);
  * motorider_pin, tracked sweep: the full `eigen_sweep` (eigenvectors, tracking, labels,
    critical speeds refined by root finding);
  * motorider_pin, exact linearisation per speed: CasADi Jacobian of the nonlinear model at
    every speed (the path used when a model is not quadratic in speed);
  * peer: BicycleParameters' closed-form `Meijaard2007Model.calc_eigen` on the same speeds;
and the model build time, parameters -> URDF -> Pinocchio -> CasADi -> ready to linearise.

Then whole processes, as a user runs them (start-up and imports included), side by side and
interleaved so that both see the same load on the machine: ``python -m motorider_pin.cli
eigen benchmark --speeds 0:10:N`` (this checkout first on ``PYTHONPATH``) against a script
that reads the same parameters (``motorider_pin/data/benchmark.yaml``, with PyYAML only) into
BicycleParameters' ``Meijaard2007Model`` and computes its eigenvalues at the same N speeds;
wall time [s] and processor time (user + system of the child) [s], median of
--process-repeat runs, and their ratio (motorider_pin / BicycleParameters; target <= 0.8).

Usage: python analysis/bench_eigen.py [--speeds 1000] [--repeat 5] [--process-repeat 5]
       [--processes-only] [--json FIGURES.json]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from motorider_pin import ReducedDynamics, build_vehicle, eigen_sweep, load_parameter_set


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


ROOT = Path(__file__).resolve().parents[1]
#: The peer as a whole process: the benchmark's parameters (this package's YAML file, read with
#: PyYAML alone: no motorider_pin import) into BicycleParameters, eigenvalues at N speeds.
PEER = """\
import sys
import numpy as np
import yaml
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
with open(sys.argv[1], encoding="utf-8") as fh:
    values = {**yaml.safe_load(fh)["parameters"], "v": 0.0}
model = Meijaard2007Model(Meijaard2007ParameterSet(values, True))
speeds = np.linspace(0.0, 10.0, int(sys.argv[2]))
eigenvalues, _ = model.calc_eigen(v=speeds)
stable = speeds[np.all(eigenvalues.real < 0.0, axis=1)]
print(f"{len(speeds)} speeds; self-stable {stable.min():.4f}-{stable.max():.4f} m/s")
"""


def run_process(command: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall time [s] and processor time (user + system) [s] of one child process."""
    with tempfile.TemporaryFile() as err:
        t = time.perf_counter()
        child = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=err, cwd=ROOT)
        _, status, usage = os.wait4(child.pid, 0)  # the child's own rusage, not a sum
        wall = time.perf_counter() - t
        child.returncode = code = os.waitstatus_to_exitcode(status)
        if code != 0:
            err.seek(0)
            text = err.read().decode(errors="replace").strip()
            raise RuntimeError(f"{' '.join(command[:4])} ...: exit {code}: {text}")
    return wall, usage.ru_utime + usage.ru_stime


def bench_processes(n: int, repeat: int) -> dict[str, dict[str, float]] | None:
    """Median wall and processor time [s] of the ``motorider eigen`` process and of the peer
    script (None without BicycleParameters), run alternately ``repeat`` times each."""
    try:
        import bicycleparameters  # noqa: F401
    except ImportError:
        return None
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    ours = [sys.executable, "-m", "motorider_pin.cli", "eigen", "benchmark",
            "--speeds", f"0:10:{n}"]
    peer = [sys.executable, "-c", PEER, str(ROOT / "motorider_pin/data/benchmark.yaml"), str(n)]
    times: dict[str, list[tuple[float, float]]] = {"motorider_pin": [], "bicycleparameters": []}
    for _ in range(repeat):
        times["motorider_pin"].append(run_process(ours, env))
        times["bicycleparameters"].append(run_process(peer, env))
    out = {
        name: {"wall_s": statistics.median(w for w, _ in runs),
               "cpu_s": statistics.median(c for _, c in runs)}
        for name, runs in times.items()
    }
    out["ratio"] = {k: out["motorider_pin"][k] / out["bicycleparameters"][k]
                    for k in ("wall_s", "cpu_s")}
    return out


def print_processes(n: int, repeat: int, figures: dict | None) -> None:
    print(f"whole processes, benchmark at {n} speeds, median of {repeat} (alternating)")
    if figures is None:
        print("  BicycleParameters not installed (pip install .[bench]): no comparison")
        return
    for name, label in (("motorider_pin", f"motorider eigen benchmark --speeds 0:10:{n}"),
                        ("bicycleparameters", "BicycleParameters Meijaard2007Model script")):
        f = figures[name]
        print(f"  {label:<60} wall {f['wall_s']:6.3f} s   cpu {f['cpu_s']:6.3f} s")
    r = figures["ratio"]
    print(f"  {'ratio motorider_pin / BicycleParameters (target <= 0.8)':<60} "
          f"wall {r['wall_s']:6.2f} x   cpu {r['cpu_s']:6.2f} x")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--process-repeat", type=int, default=5, metavar="N",
                        help="runs of each whole process (median; default 5)")
    parser.add_argument("--processes-only", action="store_true",
                        help="only the whole-process comparison")
    parser.add_argument("--json", metavar="FIGURES.json", help="write the figures as JSON")
    args = parser.parse_args(argv)
    speeds = np.linspace(0.0, 10.0, args.speeds)
    n = len(speeds)
    figures: dict = {"speeds": n}
    processes = bench_processes(n, max(1, args.process_repeat))
    figures["processes"] = processes
    print_processes(n, max(1, args.process_repeat), processes)
    if not args.processes_only:
        figures["in_process"] = in_process(n, speeds, args.repeat)
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.json}")
    return 0


def in_process(n: int, speeds: np.ndarray, repeat: int) -> dict[str, float]:
    """The in-process figures (printed), by name."""

    def build():
        rd = ReducedDynamics(build_vehicle("benchmark"))
        rd.canonical()
        return rd

    t_build = best(build, repeat)
    rd = build()
    cm = rd.canonical()
    rows = [("model build (parameters -> ready to linearise)", t_build * 1e3, "ms total")]
    t = best(lambda: np.linalg.eigvals(cm.state_matrices(speeds)), repeat)
    rows.append(("motorider_pin eigenvalues, canonical form", t / n * 1e6, "us/speed"))
    t = best(lambda: eigen_sweep(rd, speeds), repeat)
    rows.append(("motorider_pin tracked + labelled sweep", t / n * 1e6, "us/speed"))
    sub = speeds[:: max(1, n // 100)]
    t = best(lambda: [np.linalg.eigvals(rd.linearise(float(V)).A) for V in sub], 1)
    rows.append(("motorider_pin exact linearisation per speed", t / len(sub) * 1e6, "us/speed"))
    try:
        from bicycleparameters.models import Meijaard2007Model
        from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
    except ImportError:
        rows.append(
            ("BicycleParameters calc_eigen (not installed: pip install .[bench])", float("nan"), "")
        )
    else:
        values = {**load_parameter_set("benchmark").values, "v": 0.0}
        model = Meijaard2007Model(Meijaard2007ParameterSet(values, True))
        t = best(lambda: model.calc_eigen(v=speeds), repeat)
        rows.append(
            ("BicycleParameters Meijaard2007Model.calc_eigen (peer)", t / n * 1e6, "us/speed")
        )
    print(f"benchmark bicycle, {n} speeds in 0..10 m/s, best of {repeat}")
    for name, value, unit in rows:
        print(f"  {name:<60} {value:10.2f} {unit}")
    figures = {f"{name} [{unit}]": value for name, value, unit in rows}

    # The seed motorcycle with each rider fidelity (and tyres): build, then a sweep 0..80 m/s.
    print(f"seed-motorcycle, {n} speeds (tyres: 1..80 m/s), best of {max(1, repeat // 2)}")
    for rider, tyre in (
        ("rigid", "rigid"),
        ("upper_body", "rigid"),
        ("biomechanical", "rigid"),
        ("biomechanical", "linear"),
    ):

        def build_seed(rider=rider, tyre=tyre):
            rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre=tyre))
            rd.speed_polynomial()  # ready to sweep: equilibrium and exact speed polynomial
            with contextlib.suppress(ValueError):  # the labels weight coordinates by its M
                rd.canonical()
            return rd

        t_b = best(build_seed, max(1, repeat // 2))
        rd = build_seed()
        sp = np.linspace(1.0 if tyre != "rigid" else 0.0, 80.0, n)
        t_s = best(lambda rd=rd, sp=sp: eigen_sweep(rd, sp), max(1, repeat // 2))
        label = f"{rider} rider, {tyre} tyres ({len(rd.states)} states)"
        print(
            f"  {label:<44} build {t_b:6.2f} s   sweep {t_s:6.2f} s ({t_s / n * 1e3:.2f} ms/speed)"
        )
        figures[f"seed-motorcycle {label} build [s]"] = t_b
        figures[f"seed-motorcycle {label} sweep [s]"] = t_s
    return figures


if __name__ == "__main__":
    sys.exit(main())
