"""
Benchmark bicycle: eigenvalues against speed, critical speeds
=============================================================

The Meijaard et al. (2007) benchmark bicycle, built from its 26 parameters (parameters ->
xacro -> URDF -> Pinocchio -> CasADi twin), linearised about straight running and swept
over 0-10 m/s. The critical speeds (weave ``v_w``, capsize ``v_c``) are compared with the
published values kept in ``tests/data/meijaard2007_benchmark.json``; the same command line
is ``motorider eigen benchmark --speeds 0:10:201 --plot benchmark_eigen.png``.
"""

import json
from pathlib import Path

import numpy as np

import motorider_pin as mr
from motorider_pin.viz.plots import plot_eigen_sweep

vehicle = mr.build_vehicle("benchmark")
rd = mr.ReducedDynamics(vehicle)
sweep = mr.eigen_sweep(rd, np.linspace(0.0, 10.0, 201))  # forward speeds [m/s]

print("states:", ", ".join(sweep.states))
print("modes:", ", ".join(sweep.labels))
print("self-stable:", ", ".join(f"{a:.6f}-{b:.6f} m/s" for a, b in sweep.stable_speed_ranges))

# %%
# Against the published benchmark: each critical speed and its error [m/s].
data = Path(mr.__file__).resolve().parents[1] / "tests" / "data"
published = json.loads((data / "meijaard2007_benchmark.json").read_text())["critical_speeds"]
for name, key in (("weave", "v_w"), ("capsize", "v_c")):
    ours = sweep.critical_speeds[name]
    print(f"{name:8s} {ours:.12f} m/s  published {published[key]:.12f}  "
          f"error {abs(ours - published[key]):.1e} m/s")

# %%
# Real part [1/s], frequency [Hz] and root locus against speed, by mode name.
fig = plot_eigen_sweep(sweep, None, title="Benchmark bicycle, 0-10 m/s")

# %%
# Mode shapes at 5 m/s: each coordinate's amplitude and phase relative to the largest.
from motorider_pin.viz.plots import plot_mode_shapes  # noqa: E402

fig = plot_mode_shapes(sweep, 5.0, None, title="benchmark bicycle")
