# python analysis/tune_shipped.py upper_body magic_formula --speeds 10:80:8 --maxiter 20 --popsize 10 --roll 41 --seed 1
# closed loop stable at every scheduled speed: True; worst real part -0.1101 1/s (max over operating points and activation lags)
# tuned in 6 s (10080 evaluations)
# set-point weights: python analysis/tune_shipped.py upper_body magic_formula --setpoint-weights-only --horizon 8 --settle 3 0.025 --overshoot 0.1 (spectrum unchanged; cost: the step cost with them)
source: motorider tune --schedule (differential evolution, seed 1)
tuned_for: {model: seed-motorcycle, rider: upper_body, tyre: magic_formula}
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, speed_ki N m/m, speed_*_torque_max
  N m, speed_brake_front_share and *_setpoint_weight 1)
gains: {lateral_kp: 0.0, lateral_ki: 0.0, lateral_kd: 0.0, leg_kp: 0.0, leg_ki: 0.0, leg_kd: 0.0, lateral_setpoint_weight: 1.0,
  speed_kp: 200.0, speed_ki: 50.0, speed_brake_front_share: 0.7, speed_drive_torque_max: 1000.0, speed_brake_torque_max: 2000.0}
schedule:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  steer_kp: [208.42407387020475, 72.60418436976126, 118.06136225613511, 118.06136225613511, 130.52762421133767,
    136.99172186399016, 168.85835390078876, 168.85835390078876]
  steer_ki: [215.15490602023135, 7.928414692610275, 36.90297148557722, 36.90297148557722, 62.75636874649422,
    63.70871914223777, 48.584011527666874, 48.584011527666874]
  steer_kd: [56.19863616846037, 3.408024576987545, -1.4862819899122193, -1.4862819899122193, -16.425468629380745,
    -16.594092989844, -3.9279738077039994, -3.9279738077039994]
  lean_kp: [21.080444244338636, -74.20227279816017, 8.211441785535012, 8.211441785535012, -11.101780383442339,
    -68.19212083006731, -201.17231520460587, -201.17231520460587]
  lean_ki: [-89.96581934362125, 10.482949774522243, 46.70226441515979, 46.70226441515979, -84.06024315029347,
    -47.713601168907886, -51.81355585462954, -51.81355585462954]
  lean_kd: [-5.024925256135681, 7.414575236080356, 9.971218702974017, 9.971218702974017, -15.324142489865133,
    -29.18916495384305, -58.64521952488766, -58.64521952488766]
  steer_setpoint_weight: [0.5777354401714705, 0.8624013916335285, 0.8962250683656466, 0.9167247762301787,
    0.8856070198477579, 0.8635202122068443, 0.9095676068386317, 0.8978648968953201]
  lean_setpoint_weight: [0.9996001959025415, 0.9904158592084326, 0.0003998040978194719, 0.00039980409805822237,
    0.00039980409757993965, 0.847565689234543, 0.9291234684681314, 0.911756566435692]
operating_points:
  rolls_rad: [0.0]
  activation_lags_s: [0.00515, 0.07767]
  loops: [steer, lean]
spectrum:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  max_real_part: [-0.262443, -0.110066, -0.262443, -0.262443, -0.262443, -0.262443, -0.208277, -0.262443]
  cost: [0.0158069, 0.0104079, 0.00854296, 0.00956217, 0.010444, 0.011381, 0.0126865, 0.0141411]
  midpoints: [15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0]
  midpoint_max_real_part: [-0.115357, -0.241702, -0.262443, -0.262443, -0.262443, -0.23424, -0.262443]
