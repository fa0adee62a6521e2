# python analysis/tune_shipped.py upper_body linear --speeds 10:80:8 --maxiter 20 --popsize 10 --roll 41 --margin 0.2 --horizon 8 --settle 3 0.025 --overshoot 0.1 --turn-up-to 30 --seed 1
# closed loop stable at every scheduled speed: True; worst real part -0.2068 1/s (max over operating points and activation lags)
# tuned in 164 s (10080 evaluations)
# set-point weights: python analysis/tune_shipped.py upper_body linear --setpoint-weights-only --horizon 8 --settle 3 0.025 --overshoot 0.1 (spectrum unchanged; cost: the step cost with them)
source: motorider tune --schedule (differential evolution, seed 1)
tuned_for: {model: seed-motorcycle, rider: upper_body, tyre: linear}
units: SI (N m/rad, N m/(rad s), N m s/rad; N/m for leg_*; speed_kp N m s/m, speed_ki N m/m, speed_*_torque_max
  N m, speed_brake_front_share and *_setpoint_weight 1)
gains: {lateral_kp: 0.0, lateral_ki: 0.0, lateral_kd: 0.0, leg_kp: 0.0, leg_ki: 0.0, leg_kd: 0.0, lateral_setpoint_weight: 1.0,
  speed_kp: 200.0, speed_ki: 50.0, speed_brake_front_share: 0.7, speed_drive_torque_max: 1000.0, speed_brake_torque_max: 2000.0}
schedule:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  steer_kp: [323.3806148054094, 4.394582344287912, -21.180963418156516, 226.5004061363694, 218.9237918850144,
    297.21717268080124, 346.7772951289132, 355.31296356697226]
  steer_ki: [149.92896832890813, 45.32772189718122, -37.03157929355258, 29.614795172630792, 38.62207882161215,
    130.32813284463617, 131.48374709292963, 75.37061312862915]
  steer_kd: [91.22428146990119, 26.7550598394823, 9.562924294968056, 9.443696067886354, -3.069412729428689,
    -2.9282417076012646, -4.210275393194641, -15.234929356172378]
  lean_kp: [-1531.5574038239808, -975.7260935109568, -1343.6856944312838, -992.9067471127289, -1046.1317168049113,
    -1041.2324028139958, -995.1540018468006, -739.716680232954]
  lean_ki: [-1927.9989715241218, -377.9367191120007, -1519.5368983216006, -623.0691976822444, -686.9745861120182,
    379.3369002010758, -255.0007465878259, -239.28189911053056]
  lean_kd: [51.64439176119517, 180.2587590022221, 152.43852905621668, 20.34459648206277, -72.56855381700822,
    -68.42042909118496, -56.32869262791945, -76.67738003812057]
  steer_setpoint_weight: [0.9722822852049287, 0.00477807180392841, 0.09808872648035533, 0.929925574986766,
    0.9137449055760672, 0.9877095115648181, 0.858202820029315, 0.9123266459472132]
  lean_setpoint_weight: [0.7596527817929947, 0.6402701106525363, 0.5900007699801668, 0.7839717553238258,
    0.7736601145799368, 0.9996001959024201, 0.8886873550772063, 0.8828121009560009]
operating_points:
  rolls_rad: [0.0, 0.7155849933176751]
  turns_up_to_speed: 30.0
  activation_lags_s: [0.00515, 0.07767]
  loops: [steer, lean]
spectrum:
  speeds: [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
  max_real_part: [-0.262374, -0.262443, -0.223825, -0.249801, -0.262443, -0.20685, -0.254332, -0.235274]
  cost: [3.67839, 12.1702, 8.32391, 0.0492062, 0.032624, 0.0501701, 0.0372027, 0.0246978]
  midpoints: [15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0]
  midpoint_max_real_part: [-0.254711, -0.262443, -0.262443, -0.262443, -0.262443, -0.236681, -0.262443]
