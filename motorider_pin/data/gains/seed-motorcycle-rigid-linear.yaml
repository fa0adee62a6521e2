# python analysis/tune_shipped.py rigid linear --speeds 10:40:7 --maxiter 20 --popsize 10 --roll 41 --margin 0.2 --horizon 8 --settle 3 0.025 --overshoot 0.1 --turn-up-to 30 --seed 1
# closed loop stable at every scheduled speed: True; worst real part -0.2221 1/s (max over operating points and activation lags)
# tuned in 111 s (4410 evaluations)
# set-point weights: python analysis/tune_shipped.py rigid linear --setpoint-weights-only --horizon 8 --settle 3 0.025 --overshoot 0.1 (spectrum unchanged; cost: the step cost with them)
source: motorider tune --schedule (differential evolution, seed 1)
tuned_for: {model: seed-motorcycle, rider: rigid, tyre: linear}
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, speed_ki N m/m, speed_*_torque_max
  N m, speed_brake_front_share and *_setpoint_weight 1)
gains: {lean_kp: 0.0, lean_ki: 0.0, lean_kd: 0.0, lateral_kp: 0.0, lateral_ki: 0.0, lateral_kd: 0.0, leg_kp: 0.0,
  leg_ki: 0.0, leg_kd: 0.0, lean_setpoint_weight: 1.0, lateral_setpoint_weight: 1.0, speed_kp: 200.0,
  speed_ki: 50.0, speed_brake_front_share: 0.7, speed_drive_torque_max: 1000.0, speed_brake_torque_max: 2000.0}
schedule:
  speeds: [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
  steer_kp: [192.03574350047808, 66.64197818644091, 49.1261148464174, 50.81774748810312, 31.241221000086927,
    65.9962111142307, 54.336909368327554]
  steer_ki: [170.55181004242436, 55.56906952093623, 43.88036485864069, 39.13446452937697, 16.244350344361536,
    23.170963018739155, 11.540170138512007]
  steer_kd: [81.1356029920593, 18.463504279588495, 6.703383288747, 0.6119835839889731, -13.305368063535717,
    -17.36159474904119, -29.349939384539127]
  steer_setpoint_weight: [0.5410196624968454, 0.4934221912517875, 0.5000647995971672, 0.708203932499369,
    0.6606064612543111, 0.7769091405047646, 0.8427638584089965]
note: 'With tyres the rigid rider''s steer-only roll loop (Eq. 11, the only loop a rigid rider has) cannot
  be stabilised above about 40 m/s once the muscles'' activation lag (>= 10 ms) is in the loop: the 3.6-4.1
  Hz oscillation of 45-80 m/s (open-loop real part +2.9 1/s at 50-80 m/s) needs steer damping the lagged
  loop cannot give (best max real part found: +0.02 1/s at 45 m/s, +0.46 to +1.3 1/s at 50-80 m/s; stabilisable
  with ideal torques). The schedule covers 10-40 m/s; above it the gains are held at the 40 m/s values
  and the closed loop is not stable. Use the upper-body or biomechanical rider there.'
operating_points:
  rolls_rad: [0.0, 0.7155849933176751]
  turns_up_to_speed: 30.0
  activation_lags_s: [0.00515, 0.07767]
  loops: [steer]
spectrum:
  speeds: [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
  max_real_part: [-0.26211, -0.262341, -0.262443, -0.262443, -0.262443, -0.222059, -0.236714]
  cost: [5.2791, 10.5591, 11.5648, 6.35511, 3.99161, 2.51204, 306.786]
  midpoints: [12.5, 17.5, 22.5, 27.5, 32.5, 37.5]
  midpoint_max_real_part: [-0.262443, -0.262443, -0.262443, -0.262443, -0.262443, -0.262443]
