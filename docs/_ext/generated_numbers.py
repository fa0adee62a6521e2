"""The generators behind ``numbers_at_build``: each a cheap function of the package.

Each returns the Markdown of one include file, ``docs/_generated/<name>.md``. They run on
every build (a few seconds of CPU together), so a page never shows a figure the code no
longer gives. The simulation benchmark takes minutes: its figures come from the JSON that
``python analysis/bench_simulate.py --jit --json docs/data/bench_simulate.json`` writes.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
T = np.diag([1.0, -1.0])  # benchmark steer is positive to the right, ours to the left


def _cli(*args: str) -> str:
    """What ``motorider ARGS`` prints (run in process)."""
    from motorider_pin.cli.main import main

    out, cwd = io.StringIO(), os.getcwd()
    os.chdir(ROOT)  # the paths a page shows are relative to the repository root
    try:
        with contextlib.redirect_stdout(out):
            code = main(list(args))
    finally:
        os.chdir(cwd)
    if code != 0:
        raise RuntimeError(f"motorider {' '.join(args)}: exit {code}")
    return out.getvalue()


def _console(args: tuple[str, ...]) -> str:
    return "```console\n$ motorider " + " ".join(args) + "\n" + _cli(*args).rstrip() + "\n```\n"


def quick_start_eigen() -> str:
    return _console(("eigen", "benchmark", "--speeds", "0:10:101"))


def tir_table() -> str:
    return _console(("tir", "tests/data/MagicFormula61_Parameters.tir", "--loads", "1000",
                     "2000", "4000"))


def _benchmark_rows() -> list[str]:
    import motorider_pin as mr

    ref = json.loads((DATA / "meijaard2007_benchmark.json").read_text())
    rd = mr.ReducedDynamics(mr.build_vehicle("benchmark"))
    cm = rd.canonical()
    mat = max(float(np.max(np.abs(T @ getattr(cm, k) @ T - np.array(ref[k]))))
              for k in ("M", "C1", "K0", "K2"))
    rows = ref["eigenvalues"]
    sweep = mr.eigen_sweep(rd, np.array([r["v"] for r in rows], dtype=float))
    worst = 0.0
    for k, row in enumerate(rows):
        want = [row["capsize"], row["castor"]]
        want += [complex(*w) for w in row["weave"]]
        if len(row["weave"]) == 1:  # a complex pair, published as its upper member
            want.append(want[-1].conjugate())
        got = sweep.eigenvalues[k]
        worst = max(worst, max(float(np.min(np.abs(got - w))) for w in want))
    crit = mr.eigen_sweep(rd, np.linspace(0.0, 10.0, 101)).critical_speeds
    c = ref["critical_speeds"]
    src = "Meijaard et al. (2007), `tests/data/meijaard2007_benchmark.json`"
    return [
        f"| {src} | eigenvalues at {len(rows)} speeds, 0-10 m/s [1/s] | 1e-9 | {worst:.1e} |",
        f"| {src} | weave speed v_w [m/s] | 1e-8 | {abs(crit['weave'] - c['v_w']):.1e} |",
        f"| {src} | capsize speed v_c [m/s] | 1e-8 | {abs(crit['capsize'] - c['v_c']):.1e} |",
        f"| {src} | M, C1, K0, K2 (largest entry error) | 1e-10 | {mat:.1e} |",
    ]


def _mfeval_rows() -> list[str]:
    from motorider_pin.tyres.magic_formula import MagicFormula
    from motorider_pin.tyres.tir import read_tir

    reference = json.loads((DATA / "mfeval_reference.json").read_text(encoding="utf-8"))
    rows = []
    for tyre, version in (("MagicFormula61_Parameters", "MF 6.1"),
                          ("MagicFormula52_Parameters", "MF 5.2")):
        tir, points, worst = read_tir(DATA / f"{tyre}.tir"), reference[tyre], {}
        for p in points:
            mf = MagicFormula(tir, pressure=p["pressure"], alpha_star=True)
            o = mf.evaluate(-p["alpha"], -p["gamma"], p["fz"], np.array(p["kappa"]))
            for key, value in (("Fx", o["Fx"]), ("Fy", o["Fy"]), ("Mx", o["Mx"])):
                worst[key] = max(worst.get(key, 0.0), abs(float(value) - p[key]))
        rel = max(worst[k] / max(abs(p[k]) for p in points) for k in worst)
        rows.append(f"| MFeval.jl, {version} sample tyre, `tests/data/mfeval_reference.json` "
                    f"| Fx, Fy, Mx at {len(points)} points (of the peak) | 1e-12 | {rel:.1e} |")
    return rows


def _moore_rows() -> list[str]:
    try:
        from bicycleparameters.models import MooreRiderLean2012Model
        from bicycleparameters.parameter_dicts import mooreriderlean2012_browser_jason
        from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet
    except ImportError:  # the test extra brings it; without it the row says so
        return ["| Moore (2012), bicycleparameters | leaning-rider eigenvalues | 1e-10 | "
                "not measured: `pip install bicycleparameters` |"]
    import motorider_pin as mr

    theirs = MooreRiderLean2012Model(MooreRiderLean2012ParameterSet(
        mooreriderlean2012_browser_jason))
    rd = mr.ReducedDynamics(mr.build_vehicle("moore2012-browser-jason"))
    worst = 0.0
    for v in (0.5, 2.0, 4.0, 6.0, 9.0):
        ref, _ = theirs.calc_eigen(v=v, k9=128.0, c9=50.0)
        ours = np.linalg.eigvals(rd.linearise(v).A)
        for lam in ref[np.abs(ref) > 1e-9]:
            worst = max(worst, float(np.min(np.abs(ours - lam))) / max(1.0, abs(lam)))
    return [f"| Moore (2012), bicycleparameters' `MooreRiderLean2012Model` | eigenvalues, "
            f"0.5-9 m/s (relative) | 1e-10 | {worst:.1e} |"]


def validation_table() -> str:
    head = ["| reference | quantity | tolerance of the test | measured error |",
            "| --- | --- | --- | --- |"]
    return "\n".join(head + _benchmark_rows() + _mfeval_rows() + _moore_rows()) + "\n"


def _cpu(f, repeat: int = 3) -> float:
    """Least CPU time of ``repeat`` calls [s]."""
    best = math.inf
    for _ in range(repeat):
        t0 = time.process_time()
        f()
        best = min(best, time.process_time() - t0)
    return best


def perf_eigen() -> str:
    import motorider_pin as mr

    speeds = np.linspace(0.0, 10.0, 1000)
    build = _cpu(lambda: mr.ReducedDynamics(mr.build_vehicle("benchmark")).canonical())
    rd = mr.ReducedDynamics(mr.build_vehicle("benchmark"))
    mr.eigen_sweep(rd, speeds)  # the labelling grid is made once per model
    sweep = _cpu(lambda: mr.eigen_sweep(rd, speeds))
    return "\n".join([
        "| benchmark bicycle, measured by this build (CPU, least of 3) | |",
        "| --- | --- |",
        f"| model build, parameters -> URDF -> Pinocchio -> CasADi -> canonical form "
        f"| {build * 1e3:.0f} ms |",
        f"| tracked, named sweep of 1000 speeds (crossings, energy shares) "
        f"| {sweep / 1000 * 1e6:.0f} µs per speed |",
    ]) + "\n"


def perf_simulate() -> str:
    path = ROOT / "docs" / "data" / "bench_simulate.json"
    cmd = "python analysis/bench_simulate.py --jit --json docs/data/bench_simulate.json"
    if not path.is_file():
        return f"Not measured yet: run `{cmd}`.\n"
    data = json.loads(path.read_text())
    rows = ["| rider / tyres | states | rhs operations | real-time factor (C) | build, first "
            "(gcc ran) | build, cached | CVODES steps | status |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for case, r in data.items():
        cached = r.get("cached_build_s")
        rows.append(
            f"| {case} | {r['states']} | {r['rhs_operations']} | {r['real_time_factor']:.0f}× "
            f"| {r['build_s']:.1f} s | {'-' if cached is None else f'{cached:.2f} s'} "
            f"| {r['steps']} | {r['status']} |")
    return (f"From `docs/data/bench_simulate.json`, written by `{cmd}` (minutes of CPU; "
            "rerun it to refresh this table):\n\n" + "\n".join(rows) + "\n")


def rider_capacities() -> str:
    """What each loop's muscle group delivers at rest, full activation of the agonists."""
    import motorider_pin as mr
    from motorider_pin.control.loops import active_loops
    from motorider_pin.studies.tune import loop_capacity

    rows = ["| rider | loop | acts on | capacity at rest |", "| --- | --- | --- | --- |"]
    for rider in ("upper_body", "biomechanical"):
        rd = mr.ReducedDynamics(mr.build_vehicle("seed-motorcycle", rider=rider))
        for loop, coord in active_loops(rd.vehicle.q_names):
            lo, hi = loop_capacity(rd, loop.name, coord)
            unit = "N" if loop.name == "leg" else "N m"
            through = " (steer-equivalent, through the arms)" if rd.vehicle.closures and \
                loop.name == "steer" else ""
            rows.append(f"| {rider} | {loop.name} ({loop.equation}) | `{coord}`{through} "
                        f"| {lo:.1f} to {hi:.1f} {unit} |")
    return "\n".join(rows) + "\n"


def reproduce_seed() -> str:
    """The tables of ``motorider reproduce-seed --quick`` (about 15 s of CPU), run now."""
    import tempfile

    from motorider_pin.studies.reproduce import reproduce_seed as run

    with tempfile.TemporaryDirectory(prefix="motorider_docs_") as tmp:
        run(Path(tmp), quick=True, progress=lambda _: None)
        data = json.loads((Path(tmp) / "summary.json").read_text())
    rows = ["| manoeuvre | rider | speed [m/s] | peak steer torque [N m] | max roll [deg] "
            "| max steer [deg] | status |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in data["maneuvers"]:
        rows.append(f"| {r['maneuver']} | {r['rider']} | {r['speed']:g} "
                    f"| {r['peak steer torque [N m]']:.1f} | {r['max roll [deg]']:.1f} "
                    f"| {r['max steer [deg]']:.2f} | {r['status']} |")
    for name, r in data["paper"].items():
        cells = [r.get(k) for k in ("peak steer torque [N m]", "max roll [deg]",
                                    "max steer [deg]")]
        rows.append(f"| {name} | | | " + " | ".join("–" if c is None else f"{c:g}"
                                                     for c in cells) + " | |")
    keys = ("rider", "tyre", "max roll [deg]", "max steer [deg]", "steer growth rate [1/s]",
            "roll growth rate [1/s]", "steer oscillation [Hz]",
            "closed-loop max Re at 60 m/s [1/s]", "oscillation")
    drows = ["| " + " | ".join(keys) + " |", "|" + " --- |" * len(keys)]
    for r in data["pelvis_disturbance"]:
        drows.append("| " + " | ".join(_cell(r.get(k)) for k in keys) + " |")
    return ("From `motorider reproduce-seed --quick`, run when this page was built (the full "
            "run adds the biomechanical rider's disturbance and Magic Formula tyres):\n\n"
            + "\n".join(rows) + "\n\nThe pelvis disturbance at 60 m/s:\n\n"
            + "\n".join(drows) + "\n")


def _cell(value) -> str:
    if isinstance(value, float):
        return "–" if not math.isfinite(value) else f"{value:.3g}"
    return "–" if value in (None, "") else str(value)


def facade() -> str:
    """An autosummary of ``motorider_pin.__all__``, each name where its stage defines it (so
    that a module moved to another stage moves here by itself)."""
    import motorider_pin as mr

    names = []
    for name in mr.__all__:
        module = getattr(getattr(mr, name), "__module__", None)
        if module and module.startswith("motorider_pin."):
            names.append(f"   {module}.{name}")
    return ".. autosummary::\n\n" + "\n".join(names) + "\n"


def substitutions() -> dict[str, str]:
    """Inline numbers, ``{{ name }}`` on a page."""
    from motorider_pin.simulation.closed_loop import JIT_PAYS_OFF
    from motorider_pin.studies.tune import activation_lags

    fast, slow = activation_lags()
    return {
        "lag_fast_ms": f"{fast * 1e3:.1f} ms",
        "lag_slow_ms": f"{slow * 1e3:.1f} ms",
        "jit_pays_off": f"{JIT_PAYS_OFF:.1e}",
        **_arm_geometry(),
    }


def _arm_geometry() -> dict[str, str]:
    """The biomechanical rider's arms at the design posture (``control.arms``)."""
    import motorider_pin as mr
    from motorider_pin.control.arms import arm_steering, equilibrium_configuration

    rd = mr.ReducedDynamics(mr.build_vehicle("seed-motorcycle", rider="biomechanical"))
    arms = arm_steering(rd)
    s = arms.joint_gains(equilibrium_configuration(rd, 1.0))
    left = arms.sides.index("left")

    def vec(side: str) -> str:
        return "(" + ", ".join(f"{x:+.3f}" for x in arms.elevation_axis(side)) + ")"

    return {
        "arm_axis_right": vec("right"),
        "arm_axis_left": vec("left"),
        "arm_elevation_deg": f"{math.degrees(arms.shoulder_elevation('right')):.1f}°",
        "arm_elbow_deg": f"{math.degrees(arms.elbow_flexion('right')):.1f}°",
        "arm_steer_map_left": f"{s[2 * left]:.3f} and {s[2 * left + 1]:.3f}",
    }


GENERATORS = {
    "facade.rst": facade,
    "rider_capacities": rider_capacities,
    "reproduce_seed": reproduce_seed,
    "quick_start_eigen": quick_start_eigen,
    "tir_table": tir_table,
    "validation_table": validation_table,
    "perf_eigen": perf_eigen,
    "perf_simulate": perf_simulate,
}
