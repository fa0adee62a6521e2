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

import motorider_pin as mr

analysis = Path(mr.__file__).resolve().parents[1] / "analysis"
sys.path.insert(0, str(analysis))
import sport_checks  # noqa: E402
import sport_modes  # noqa: E402

sport_modes.main(["--rider", "rigid", "--speeds", "20:80:5", "--every", "1"])

# %%
# Steady turns, trail and damper (the figure the script writes, shown here).
with tempfile.TemporaryDirectory() as tmp:
    png = Path(tmp) / "checks.png"
    sport_checks.main(["--plot", str(png)])
    fig, ax = plt.subplots(figsize=(12, 3.8))
    ax.imshow(mpimg.imread(png))
    ax.set_axis_off()
