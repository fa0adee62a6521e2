"""
Sharp (1971) motorcycle: wobble, weave and capsize on linear tyres
==================================================================

Sharp's (1971) motorcycle with relaxation-length tyres, 5-60 m/s: the names the mode
tracker gives (:doc:`/theory/modes`), each oscillating mode's frequency range and every
speed where a mode changes stability (refined by Brent's method). The command line is
``motorider eigen sharp1971 --tyre linear --speeds 5:60:56 --plot sharp.png``.
"""

import numpy as np

import motorider_pin as mr
from motorider_pin.viz.plots import plot_eigen_sweep

rd = mr.ReducedDynamics(mr.build_vehicle("sharp1971", tyre="linear"))
sweep = mr.eigen_sweep(rd, np.linspace(5.0, 60.0, 56))  # [m/s]

print("modes:", ", ".join(sweep.labels))
for name in ("wobble", "weave"):
    f = np.abs(sweep.mode(name).imag) / (2 * np.pi)
    print(f"{name}: {f.min():.2f}-{f.max():.2f} Hz over 5-60 m/s")
for c in sweep.stability_crossings:
    print(f"{c['mode']} becomes {c['to']} at {c['speed']:.3f} m/s")

# %%
fig = plot_eigen_sweep(sweep, None, title="Sharp (1971) motorcycle, linear tyres")
