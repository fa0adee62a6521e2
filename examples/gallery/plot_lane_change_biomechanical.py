"""
A lane change with the biomechanical rider
==========================================

The seed motorcycle with the biomechanical rider (Table 1's segments and joints) at
20 m/s, rigid rolling contact, rolls to 10 degrees, through to -10 degrees and back
upright (0.5-4.5 s). The rider's PID loops (:doc:`/theory/rider_control`) act through the
muscles: the steer demand becomes excitations of the arm muscles, which pull on the
handlebar through the grips. The compiled closed loop with ``jit="off"`` (CasADi's
virtual machine: no C compiler call). The command line is ``motorider simulate
seed-motorcycle --rider biomechanical --maneuver lane_change --target-roll 10 --speed 20
--duration 5 --out lane.npz --plot lane.png``, and ``motorider animate lane.npz --out
lane.html`` shows the run in 3-D.
"""

import math

import numpy as np

import motorider_pin as mr
from motorider_pin.control.gains import default_gains_path
from motorider_pin.viz.plots import plot_run

vehicle = mr.build_vehicle("seed-motorcycle", rider="biomechanical")
gains = mr.ControlGains.from_file(default_gains_path(vehicle))
rd = mr.ReducedDynamics(vehicle)
run = mr.simulate(rd, mr.MANEUVERS["lane_change"](target=math.radians(10.0)), 20.0, 5.0,
                  gains=gains.at(20.0), jit="off")

roll = np.degrees(run.q[:, run.q_names.index("roll")])
print(f"outcome: {run.outcome}; {len(run.q_names)} coordinates")
print(f"roll: max {roll.max():.2f} deg, min {roll.min():.2f} deg, at the end {roll[-1]:.2f} deg")

# %%
fig = plot_run(run, None, title="Biomechanical rider: lane change at 20 m/s")
