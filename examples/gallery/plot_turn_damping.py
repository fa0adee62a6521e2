"""
Damping against roll in steady turns
====================================

The seed paper claims the damping improves with roll. Steady turns are solved at each
roll angle, linearised with the steer torque and the speed held, and their modes tracked
across roll, each branch keeping the name its mode has in straight running.
``analysis/turning_damping.py`` does it; here for the seed motorcycle with the
biomechanical rider on linear tyres at 60 m/s, and for Sharp's (1971) motorcycle at
40 m/s. Columns: damping ratio ``zeta = -Re/|lambda|``, frequency ``f = |Im|/2 pi`` [Hz]
and the share of roll + steer in the mode's kinetic energy.
"""

import sys
import tempfile
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt

import motorider_pin as mr

sys.path.insert(0, str(Path(mr.__file__).resolve().parents[1] / "analysis"))
import turning_damping

cases = {
    "seed": ["--model", "seed-motorcycle", "--rider", "biomechanical", "--tyre", "linear",
             "--speed", "60", "--rolls", "0:45:10", "--degrees"],
    "sharp": ["--model", "sharp1971", "--tyre", "linear", "--speed", "40",
              "--rolls", "0:40:9", "--degrees"],
}
with tempfile.TemporaryDirectory() as tmp:
    for name, args in cases.items():
        png = Path(tmp) / f"{name}.png"
        turning_damping.main([*args, "--out", str(png)])
        fig, ax = plt.subplots(figsize=(12, 4))
        ax.imshow(mpimg.imread(png))
        ax.set_axis_off()
