"""
A short corner with the rigid rider
===================================

The seed motorcycle with the rigid rider and rigid rolling contact, taken into a
20-degree corner at 20 m/s by the rider's PID loops with the shipped gains
(``motorider_pin/data/gains/``). Two seconds of the compiled closed loop with
``jit="off"`` (no C compiler call, so the example is quick); the command line is
``motorider simulate seed-motorcycle --rider rigid --maneuver corner --target-roll 20
--speed 20 --duration 2 --out corner.npz --plot corner.png``.
"""

import math

import numpy as np

import motorider_pin as mr
from motorider_pin.control.gains import default_gains_path
from motorider_pin.viz.plots import plot_run

vehicle = mr.build_vehicle("seed-motorcycle", rider="rigid")
gains = mr.ControlGains.from_file(default_gains_path(vehicle))
rd = mr.ReducedDynamics(vehicle)
maneuver = mr.MANEUVERS["corner"](target=math.radians(20.0))
run = mr.simulate(rd, maneuver, 20.0, 2.0, gains=gains.at(20.0), jit="off")

roll = run.q[:, run.q_names.index("roll")]
print(f"outcome: {run.outcome}, {run.t.size} samples to {run.t[-1]:.2f} s")
print(f"roll at the end: {np.degrees(roll[-1]):.2f} deg (reference 20 deg)")
print(f"largest holonomic residual: {np.max(np.abs(run.constraint_residual)):.1e} m")

# %%
# Roll, steer and the loops' torques against time.
fig = plot_run(run, None, title="Seed motorcycle, rigid rider: corner to 20 deg at 20 m/s")
