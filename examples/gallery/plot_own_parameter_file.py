"""
Your own motorcycle's critical speeds from a parameter file
===========================================================

``examples/my_bicycle.yaml`` is a parameter file in the model's own ``vehicle``
convention (SI units, REP-103 axes): the benchmark bicycle with 25 mm tyre crowns and a
70 mm trail. Copy it, put in your machine's numbers, and this is all it takes; the command
line is ``motorider eigen examples/my_bicycle.yaml --speeds 0:15:301 --json out.json``.
Any parameter can be changed without editing the file (``--set trail=0.09``, here
``overrides``); a rider given by its measured bodies (Moore 2012) is the last case.
"""

from pathlib import Path

import numpy as np

import motorider_pin as mr

examples = Path(mr.__file__).resolve().parents[1] / "examples"
speeds = np.linspace(0.0, 15.0, 301)  # [m/s]


def report(label, vehicle):
    sweep = mr.eigen_sweep(mr.ReducedDynamics(vehicle), speeds)
    crit = ", ".join(f"{k} {v:.3f} m/s" for k, v in sweep.critical_speeds.items()) or "none"
    stable = ", ".join(f"{a:.3f}-{b:.3f} m/s" for a, b in sweep.stable_speed_ranges) or "never"
    print(f"{label}: critical speeds {crit}; self-stable {stable}")
    return sweep


sweep = report("my_bicycle", mr.build_vehicle(examples / "my_bicycle.yaml"))
for trail in (0.05, 0.09):  # [m]
    report(f"my_bicycle, trail {trail} m",
           mr.build_vehicle(examples / "my_bicycle.yaml", overrides={"trail": trail}))

# %%
# A rider given by its measured bodies: the Batavus Browser with rider Jason (Moore 2012),
# leaning on a hinge with its measured stiffness and damping, rigid, and free to lean.
jason = "moore2012-browser-jason"
report("moore2012, upper-body rider", mr.build_vehicle(jason))
report("moore2012, rigid rider", mr.build_vehicle(jason, rider="rigid"))
report("moore2012, free lean", mr.build_vehicle(
    jason, overrides={"rider.bodies.lean_stiffness": 0.0, "rider.bodies.lean_damping": 0.0}))
