# python analysis/tune_shipped.py rigid rigid --speeds 10:80:8 --maxiter 20 --popsize 10 --roll 41 --seed 1
# closed loop stable at every scheduled speed: True; worst real part -0.05005 1/s (max over operating points and activation lags)
# tuned in 34 s (5040 evaluations)
# set-point weights: python analysis/tune_shipped.py rigid rigid --setpoint-weights-only --horizon 8 --settle 3 0.025 --overshoot 0.1 (spectrum unchanged; cost: the step cost with them)
source: motorider tune --schedule (differential evolution, seed 1)
tuned_for: {model: seed-motorcycle, rider: rigid, tyre: rigid}
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, speed_ki N m/m, speed_*_torque_max
  N m, speed_brake_front_share and *_setpoint_weight 1)
gains: {lean_kp: 0.0, lean_ki: 0.0, lean_kd: 0.0, lateral_kp: 0.0, lateral_ki: 0.0, lateral_kd: 0.0, leg_kp: 0.0,
  leg_ki: 0.0, leg_kd: 0.0, lean_setpoint_weight: 1.0, lateral_setpoint_weight: 1.0, speed_kp: 200.0,
  speed_ki: 50.0, speed_brake_front_share: 0.7, speed_drive_torque_max: 1000.0, speed_brake_torque_max: 2000.0}
schedule:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  steer_kp: [269.74530584818444, 213.8039628975245, 258.1298248482076, 292.4202195347558, 318.72956899034756,
    333.22784031543443, 332.41739086520835, 342.95887212873157]
  steer_ki: [12.082654674992899, 10.83030667968794, 13.34406206863834, 14.98487848486505, 16.12840310242447,
    16.376706371836125, 16.376706371836125, 16.84698679588461]
  steer_kd: [62.696229284337534, 26.031411470962485, 22.94623676507186, 25.2266563295769, 27.875823361826725,
    30.676154774459196, 32.039146120290084, 33.54445979882597]
  steer_setpoint_weight: [0.9135773121108945, 0.9738469666294647, 0.9920690244727794, 0.9989034866676983,
    0.9999454528723855, 0.9999449234137449, 0.9999425857596704, 0.9999458844395321]
operating_points:
  rolls_rad: [0.0, 0.7155849933176751]
  activation_lags_s: [0.00515, 0.07767]
  loops: [steer]
spectrum:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  max_real_part: [-0.050099, -0.052756, -0.052936, -0.052257, -0.051538, -0.050051, -0.050233, -0.050117]
  cost: [0.0866666, 0.00733204, 0.00707295, 0.00764612, 0.00848044, 0.00942553, 0.0104309, 0.0114606]
  midpoints: [15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0]
  midpoint_max_real_part: [-0.050761, -0.053107, -0.052757, -0.052016, -0.050886, -0.050237, -0.050262]
