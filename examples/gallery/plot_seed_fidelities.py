"""
The seed motorcycle: three rider fidelities compared
====================================================

The seed paper's motorcycle on linear tyres, 10-80 m/s, with the rigid rider (lumped into
the rear frame), the upper-body rider (a lean hinge) and the biomechanical rider (Table 1's
segments and joints, 48-52 states). Every named lateral mode is drawn; triangles mark the
stability crossings, printed below.
"""

import numpy as np

import motorider_pin as mr
from motorider_pin.viz.plots import comparison_labels, plot_fidelity_comparison

speeds = np.linspace(10.0, 80.0, 71)  # [m/s]
sweeps = {}
for rider in ("rigid", "upper_body", "biomechanical"):
    rd = mr.ReducedDynamics(mr.build_vehicle("seed-motorcycle", rider=rider, tyre="linear"))
    sweeps[rider] = sweep = mr.eigen_sweep(rd, speeds)
    print(f"{rider}: {len(sweep.states)} states")
    for c in sweep.stability_crossings:
        lam = sweep.eigenvalues[np.argmin(np.abs(sweep.speeds - c["speed"])),
                                sweep.column(c["mode"], c["speed"])]
        print(f"  {c['mode']} becomes {c['to']} at {c['speed']:.3f} m/s "
              f"({abs(lam.imag) / (2 * np.pi):.2f} Hz)")
    if "wobble" in sweep.labels:
        f = np.abs(sweep.mode("wobble").imag) / (2 * np.pi)
        print(f"  wobble {f.min():.1f}-{f.max():.1f} Hz")

# %%
out = plot_fidelity_comparison(sweeps, None, labels=comparison_labels(sweeps),
                               title="seed motorcycle, linear tyres: rider fidelities")
