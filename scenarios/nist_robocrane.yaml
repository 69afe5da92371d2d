# NIST RoboCrane (robots/nist_robocrane.yaml, the 6-cable robot of the library): follows a recorded
# task, scenarios/nist_robocrane_circle.csv (a 0.3 m circle with a yaw sway), and takes a small
# gust during the hold. CASPR gives the platform 1 kg and 1 kg*m^2: the gains are the paper's
# scaled to that mass (PID+, MPC pose weight) and to the 1 kN cables (MPC rate cap). The pre-flight
# warns of a thin static margin (3 N against 5 % of 1 kN): a 9.81 N platform cannot keep its cables
# 50 N away from tau_min = 0, whatever the path. Measured: max e_trans 2.4 mm PID+, 4.6 mm SMC
# (the 0.5 N gust is 0.5 m/s^2 on 1 kg), 0.006 mm MPC.
robot: ../robots/nist_robocrane.yaml
control_period: 0.001
trajectory:
  csv: nist_robocrane_circle.csv
  max_velocity: 0.5
  max_acceleration: 1.0
  max_jerk: 5.0
  hold: 1.0
disturbances:
  - {start: 8.3, duration: 0.1, wrench: [0.5, 0.5, 2.0, 0.0, 0.0, 0.1]}
controllers:
  pid_plus: {kp: 71.4, ki: 71.4, kd: 71.4}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {horizon: 20, weight_pose: 6.0e6, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 1.0e4}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
