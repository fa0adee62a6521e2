"""Benchmark: a 10 s corner at 20 m/s for each rider fidelity, rigid rolling and linear tyres.

For every ``<rider>/<tyre>`` it builds the model and the compiled closed loop
(:mod:`motorider_pin.simulation.closed_loop`) with the rider's shipped gains for that tyre model,
then
runs it in process, on one core (BLAS limited to one thread). All times are **CPU times**
of this process (``time.process_time``; plus the C compiler's, a child process, with
``--jit``), not wall time: the machine is shared, and a loaded machine stretches wall time,
not CPU time. It prints and, with ``--json OUT``, writes per case:

  * ``real_time_factor``: simulated seconds per CPU second of the run (and
    ``real_time_factor_wall`` per wall second);
  * ``build_s``: model (parameters -> URDF -> Pinocchio -> CasADi), straight-running
    equilibrium, closed-loop graph and its integrator (exact derivatives), with ``--jit``
    the C code generation and compilation into an empty cache folder (``compiled``:
    whether gcc ran); each part separately (``build_parts_s``); with ``--jit``,
    ``cached_build_s`` (and ``_parts_s``): the same build in a second process, which loads
    the libraries the first left in the cache (``$MOTORIDER_JIT_CACHE``, a fresh temporary
    folder unless set);
  * ``second_build_s``: in the same process, on the same model, the build of another case
    of the manoeuvre (speed + 5 m/s, target roll - 5 deg): what a second ``simulate()``
    pays (the graph and integrators are kept in the model's cache; the new speed's
    equilibrium and the case's initial state are computed);
  * the profile of the run: CVODES steps, error-test and Newton convergence failures,
    Newton iterations, ``rhs_evaluations`` (and ``rhs_evaluations_per_second``: in each
    simulated second, the last one partial, where the roll-in's small steps show),
    Jacobian or Jacobian-vector-product calls, CPU seconds in the right-hand side, in the
    derivatives and in the rest (the integrator's linear algebra, output sampling and
    projection, events);
  * the run's status and its final roll [deg].

``--rtol`` changes the integration tolerance (``simulate``'s default 1e-7, atol = rtol/100)
to measure its effect on speed and the final state. ``--python`` also times the Python
reference loop (``simulate(..., compiled=False)``, SciPy LSODA; minutes for the
biomechanical rider).

Usage: python analysis/bench_simulate.py [--duration 10] [--jit] [--rtol 1e-7] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from motorider_pin import ReducedDynamics, build_vehicle
from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.io import write_json
from motorider_pin.simulation.closed_loop import BLOCK, CACHE_ENV, build_closed_loop, run
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate

RIDERS = ("rigid", "upper_body", "biomechanical")
TYRES = ("rigid", "linear")
TARGETS = {"rigid": 100.0, "upper_body": 50.0, "biomechanical": 10.0}


def cpu() -> float:
    """CPU seconds of this process and its finished children (the C compiler)."""
    t = os.times()
    return time.process_time() + t.children_user + t.children_system


def build(rider: str, tyre: str, args: argparse.Namespace):
    """Model, equilibrium, gains, closed-loop graph, integrator and record: the pieces and
    the CPU seconds of each (``compiled``: whether the C compiler ran)."""
    parts = {}
    c = cpu()
    rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre=tyre))
    parts["model"], c = cpu() - c, cpu()
    rd.equilibrium(args.speed)  # the closed loop's initial state starts from it
    parts["equilibrium"], c = cpu() - c, cpu()
    gains = ControlGains.from_file(default_gains_path(rd.vehicle))
    maneuver = MANEUVERS["corner"](math.radians(args.target_roll))
    newton = None if args.newton == "auto" else args.newton
    cl = build_closed_loop(rd, maneuver, args.speed, gains, neural=True,
                           jit="on" if args.jit else "off", newton=newton)
    parts["graph"], c = cpu() - c, cpu()
    children = os.times().children_user
    cl.integrator(args.rtol, args.rtol * 1e-2, args.block)  # exact derivatives (and C) here
    cl.record()  # projection and recorded outputs
    parts["integrator"] = cpu() - c
    return rd, gains, maneuver, cl, parts, os.times().children_user > children


def per_second(t, evaluations) -> list[int]:
    """Right-hand-side evaluations in each simulated second (the last one partial), from
    the run's cumulative count at the output times."""
    ends = [*np.arange(1.0, t[-1] - 1e-9), t[-1]] if t[-1] > 0 else []
    marks = [0.0] + [float(evaluations[np.searchsorted(t, e - 1e-9)]) for e in ends]
    return [int(d) for d in np.diff(marks)]


def cached_build(rider: str, tyre: str, argv: list[str]) -> dict:
    """The build in a second process, from the libraries the first left in the cache:
    its parts' CPU seconds (the process's own measurement, imports excluded)."""
    out = subprocess.run([sys.executable, __file__, *argv, "--riders", rider, "--tyres", tyre,
                          "--build-only"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.splitlines()[-1])


def bench(rider: str, tyre: str, args: argparse.Namespace, argv: list[str]) -> dict:
    """Build and run one case; the figures of the JSON entry."""
    rtol, atol = args.rtol, args.rtol * 1e-2  # simulate()'s defaults: 1e-7, 1e-9
    rd, gains, maneuver, cl, parts, compiled = build(rider, tyre, args)
    stats: dict = {}
    t1, c1 = time.perf_counter(), time.process_time()
    res = run(rd, maneuver, args.speed, args.duration, gains, True, 0.01, 1.2, rtol, atol,
              loop=cl, block=args.block, stats=stats)
    wall, run_cpu = time.perf_counter() - t1, time.process_time() - c1
    simulated = float(res.t[-1])
    rhs_cpu = float(stats.get("t_proc_daeF", 0.0))
    der_cpu = float(stats.get("t_proc_jacF", 0.0) + stats.get("t_proc_jtimesF", 0.0))
    out = {
        "real_time_factor": simulated / run_cpu,
        "real_time_factor_wall": simulated / wall,
        "build_s": sum(parts.values()),
        "build_parts_s": parts,
        "compiled": compiled,
        "cached_build_s": None,
        "cached_build_parts_s": None,
        "rhs_evaluations": int(res.signals["rhs_evaluations"][-1]),
        "rhs_evaluations_per_second": per_second(res.t, res.signals["rhs_evaluations"]),
        "simulated_s": simulated,
        "cpu_s": run_cpu,
        "wall_s": wall,
        "status": res.status,
        "final_roll_deg": math.degrees(float(res.q[-1, rd.vehicle.index("roll")])),
        "states": int(cl.z0.size),
        "rhs_operations": int(cl.rhs.n_instructions()),
        "newton": cl.newton,
        "jit": cl.jit,
        "rtol": rtol,
        "steps": int(stats.get("nsteps", 0)),
        "error_test_failures": int(stats.get("netfails", 0)),
        "convergence_failures": int(stats.get("nncfails", 0)),
        "newton_iterations": int(stats.get("nniters", 0)),
        "jacobians": int(stats.get("n_call_jacF", 0)),
        "jacobian_products": int(stats.get("n_call_jtimesF", 0)),
        "rhs_cpu_s": rhs_cpu,
        "derivative_cpu_s": der_cpu,
        "other_cpu_s": run_cpu - rhs_cpu - der_cpu,
        "target_real_time_factor": TARGETS[rider],
    }
    c = cpu()  # another case on the same model: the built loop moved, as simulate() does
    other = MANEUVERS["corner"](math.radians(args.target_roll - 5.0))
    newton = None if args.newton == "auto" else args.newton
    build_closed_loop(rd, other, args.speed + 5.0, gains, neural=True,
                      jit="on" if args.jit else "off", newton=newton).integrator(
        rtol, atol, args.block)
    out["second_build_s"] = cpu() - c
    if args.jit:  # a second process: the same graph's libraries from the cache
        again = cached_build(rider, tyre, argv)
        out["cached_build_s"], out["cached_build_parts_s"] = sum(again.values()), again
    if args.python:
        c2 = time.process_time()
        ref = simulate(rd, maneuver, args.speed, args.duration, gains=gains, compiled=False,
                       rtol=rtol, atol=atol)
        out["python_real_time_factor"] = float(ref.t[-1]) / (time.process_time() - c2)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    parser.add_argument("--speed", type=float, default=20.0, help="forward speed [m/s]")
    parser.add_argument("--target-roll", type=float, default=41.0, help="corner roll [deg]")
    parser.add_argument("--riders", nargs="+", default=list(RIDERS), choices=RIDERS)
    parser.add_argument("--tyres", nargs="+", default=list(TYRES), choices=TYRES)
    parser.add_argument("--jit", action="store_true", help="compile to C with gcc")
    parser.add_argument("--newton", choices=("auto", "direct", "gmres"), default="auto",
                        help="CVODES linear algebra (auto: GMRES above 60 states)")
    parser.add_argument("--block", type=int, default=BLOCK,
                        help="output intervals per integrator restart")
    parser.add_argument("--rtol", type=float, default=1e-7,
                        help="relative tolerance (atol = rtol/100; simulate's default 1e-7)")
    parser.add_argument("--python", action="store_true", help="also time the Python loop")
    parser.add_argument("--json", type=Path, help="write the figures here")
    parser.add_argument("--build-only", action="store_true", help=argparse.SUPPRESS)
    argv = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(argv)
    if args.build_only:  # the second process of --jit: one case's build parts, as JSON
        with threadpool_limits(1):
            parts = build(args.riders[0], args.tyres[0], args)[4]
        print(json.dumps(parts))
        return 0
    child_argv = [a for a in argv if a not in ("--python",)]
    if args.jit:  # the first build compiles: an empty cache of its own, left for the second
        os.environ.setdefault(CACHE_ENV, tempfile.mkdtemp(prefix="bench_jit_"))
    results = {}
    print(f"{args.duration:g} s corner to {args.target_roll:g} deg at {args.speed:g} m/s, "
          f"one core, CPU times, jit={args.jit}, newton={args.newton}, block={args.block}, "
          f"rtol={args.rtol:g}")
    with threadpool_limits(1):
        for rider in args.riders:
            for tyre in args.tyres:
                r = bench(rider, tyre, args, child_argv)
                results[f"{rider}/{tyre}"] = r
                extra = (f", python {r['python_real_time_factor']:.2f}x"
                         if "python_real_time_factor" in r else "")
                p = r["build_parts_s"]
                print(f"  {rider + '/' + tyre:<22} {r['real_time_factor']:7.1f}x real time "
                      f"per CPU s (target {r['target_real_time_factor']:g}x; "
                      f"{r['real_time_factor_wall']:.1f}x per wall s){extra}  {r['status']}, "
                      f"final roll {r['final_roll_deg']:.4f} deg")
                print(f"    build {r['build_s']:.2f} s (model {p['model']:.2f}, equilibrium "
                      f"{p['equilibrium']:.2f}, graph {p['graph']:.2f}, integrator "
                      f"{p['integrator']:.2f}{', gcc ran' if r['compiled'] else ''})  "
                      f"{r['states']} states, rhs {r['rhs_operations']} operations")
                print(f"    second build (same model, another case) {r['second_build_s']:.3f} s")
                if r["cached_build_s"] is not None:
                    print(f"    cached build (second process) {r['cached_build_s']:.2f} s "
                          f"(integrator {r['cached_build_parts_s']['integrator']:.2f})")
                print(f"    run {r['cpu_s']:.2f} s: {r['steps']} steps ({r['error_test_failures']}"
                      f" error-test, {r['convergence_failures']} convergence failures), "
                      f"{r['newton_iterations']} Newton iterations, rhs {r['rhs_evaluations']} "
                      f"({r['rhs_cpu_s']:.2f} s), [{r['newton']}] jacobians {r['jacobians']} "
                      f"products {r['jacobian_products']} ({r['derivative_cpu_s']:.2f} s), "
                      f"other {r['other_cpu_s']:.2f} s")
                print(f"    rhs per simulated second {r['rhs_evaluations_per_second']}")
    if args.json:
        write_json(args.json, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
