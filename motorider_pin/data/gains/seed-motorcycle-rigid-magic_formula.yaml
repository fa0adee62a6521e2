# python analysis/tune_shipped.py rigid magic_formula --speeds 10:40:7 --maxiter 20 --popsize 10 --roll 41 --seed 1
# closed loop stable at every scheduled speed: True; worst real part -0.05028 1/s (max over operating points and activation lags)
# tuned in 13 s (4410 evaluations)
# set-point weights: python analysis/tune_shipped.py rigid magic_formula --setpoint-weights-only --horizon 8 --settle 3 0.025 --overshoot 0.1 (spectrum unchanged; cost: the step cost with them)
source: motorider tune --schedule (differential evolution, seed 1)
tuned_for: {model: seed-motorcycle, rider: rigid, tyre: magic_formula}
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, speed_ki N m/m, speed_*_torque_max
  N m, speed_brake_front_share and *_setpoint_weight 1)
gains: {lean_kp: 0.0, lean_ki: 0.0, lean_kd: 0.0, lateral_kp: 0.0, lateral_ki: 0.0, lateral_kd: 0.0, leg_kp: 0.0,
  leg_ki: 0.0, leg_kd: 0.0, lean_setpoint_weight: 1.0, lateral_setpoint_weight: 1.0, speed_kp: 200.0,
  speed_ki: 50.0, speed_brake_front_share: 0.7, speed_drive_torque_max: 1000.0, speed_brake_torque_max: 2000.0}
schedule:
  speeds: [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
  steer_kp: [185.83945056541103, 130.47745030331103, 121.89259437108255, 115.0521661670961, 71.5592411088112,
    70.66542702028471, 55.538376009161894]
  steer_ki: [120.38502024409823, 5.786426120071386, 6.504271847575627, 7.697163535589713, 3.3434756219788753,
    4.116282620687084, 4.772879794026785]
  steer_kd: [46.522752830042876, 22.56972274263036, 10.094099513169418, 0.8410100551727195, -10.414110570767898,
    -17.20199609628915, -26.38253666701945]
  steer_setpoint_weight: [0.7163754063747966, 0.8885360521391933, 0.9139619973518279, 0.9238122297521327,
    0.8870660672216402, 0.8964146808780241, 0.8815773236552666]
note: 'With tyres the rigid rider''s steer-only roll loop (Eq. 11, the only loop a rigid rider has) cannot
  be stabilised above about 40 m/s once the muscles'' activation lag (>= 10 ms) is in the loop: the 3.6-4.1
  Hz oscillation of 45-80 m/s (open-loop real part +2.9 1/s at 50-80 m/s) needs steer damping the lagged
  loop cannot give (best max real part found: +0.02 1/s at 45 m/s, +0.46 to +1.3 1/s at 50-80 m/s; stabilisable
  with ideal torques). The schedule covers 10-40 m/s; above it the gains are held at the 40 m/s values
  and the closed loop is not stable. Use the upper-body or biomechanical rider there.'
operating_points:
  rolls_rad: [0.0]
  activation_lags_s: [0.00515, 0.07767]
  loops: [steer]
spectrum:
  speeds: [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
  max_real_part: [-0.262443, -0.050283, -0.058326, -0.072024, -0.051123, -0.063155, -0.05244]
  cost: [0.0130364, 0.0101734, 0.0089227, 0.00867761, 0.283729, 7.78101, 67.3733]
  midpoints: [12.5, 17.5, 22.5, 27.5, 32.5, 37.5]
  midpoint_max_real_part: [-0.262443, -0.053997, -0.064924, -0.064039, -0.057097, -0.076822]
