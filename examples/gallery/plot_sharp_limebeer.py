"""
Sharp & Limebeer (2001): wobble, weave, steady turns, trail and steering damper
===============================================================================

The large-capacity motorcycle of Sharp & Limebeer (2001) with the rigid rider, with the
frame twist, radial tyres and aerodynamics of the set (:doc:`/theory/sharp_limebeer`).
Two analysis scripts of the repository do the work, and their output is shown as they
print it:

* ``python analysis/sport_modes.py --rider rigid``: wobble and weave against speed, found
  by eigenvector content (frequency [Hz], damping ratio [1]);
* ``python analysis/sport_checks.py --plot checks.png``: steady turns at 40 degrees roll
  (magic formula, dynamic and static loads), and wobble against the front pneumatic trail
  and the steering damper.

The biomechanical rider's columns take minutes
(``python analysis/sport_modes.py --rider biomechanical``).
"""

import sys
import tempfile
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np

import motorider_pin as mr

analysis = Path(mr.__file__).resolve().parents[1] / "analysis"
sys.path.insert(0, str(analysis))
import sport_checks  # noqa: E402
import sport_modes  # noqa: E402

sport_modes.main(["--rider", "rigid", "--speeds", "20:80:5", "--every", "1"])

# %%
# Every oscillatory mode by the package's names (in-plane modes included: the wheels' hop
# on their radial tyre springs), frequency [Hz] and damping ratio [1].
rd = mr.ReducedDynamics(mr.build_vehicle("sharp-limebeer2001", rider="rigid", tyre="linear"))
speeds = np.array([20.0, 50.0, 80.0])  # [m/s]
sweep = mr.eigen_sweep(rd, speeds)
print("mode            " + "".join(f"{v:>18.0f} m/s" for v in speeds))
for j, label in enumerate(sweep.labels):
    lam = sweep.eigenvalues[:, j]
    if np.all(lam.imag >= 0) and np.any(lam.imag > 0):  # one member of each pair
        cells = (f"{abs(z.imag) / (2 * np.pi):11.2f} Hz {-z.real / abs(z):6.3f}" for z in lam)
        print(f"{label:16s}" + "".join(cells))

# %%
# Steady turns, trail and damper (the figure the script writes, shown here).
with tempfile.TemporaryDirectory() as tmp:
    png = Path(tmp) / "checks.png"
    sport_checks.main(["--plot", str(png)])
    fig, ax = plt.subplots(figsize=(12, 3.8))
    ax.imshow(mpimg.imread(png))
    ax.set_axis_off()
