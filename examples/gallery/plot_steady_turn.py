"""
A steady turn of the seed motorcycle
====================================

The seed paper's motorcycle with the rigid rider on linear tyres, in steady turns at
20 m/s and roll angles up to 40 degrees (right, positive roll): the steer angle and the
steer torque the rider must hold, and the turn radius. ``steady_turn`` solves the turn
equations by Newton's method, continued in roll from straight running.
"""

import matplotlib.pyplot as plt
import numpy as np

import motorider_pin as mr

vehicle = mr.build_vehicle("seed-motorcycle", rider="rigid", tyre="linear")
rd = mr.ReducedDynamics(vehicle)
speed = 20.0  # [m/s]
rolls = np.radians([10.0, 20.0, 30.0, 40.0])  # [rad], positive right
turns = [mr.steady_turn(rd, speed, roll=float(r)) for r in rolls]

print(" roll [deg]  steer [deg]  steer torque [N m]  radius [m]")
for t in turns:
    print(f"{np.degrees(t.roll):11.1f}  {np.degrees(t.steer):11.3f}  {t.steer_torque:18.2f}"
          f"  {t.radius:10.1f}")

# %%
# The steer torque the rider holds against the roll angle.
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(np.degrees(rolls), [t.steer_torque for t in turns], "o-")
ax.set(xlabel="roll [deg] (right)", ylabel="steer torque [N m] (left +)",
       title=f"Seed motorcycle, rigid rider, linear tyres, {speed:g} m/s")
ax.grid(True)
