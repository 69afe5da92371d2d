# CoGiRo (robots/cogiro.yaml, 91 kg): a 2.5 m diagonal move in the middle of its workspace and a
# 20 N, 5 N*m gust during the hold. The paper's gains are for a 1000 kg platform; these are
# scaled to CoGiRo's mass and tuned so that every controller completes with small errors
# (measured: max e_trans 7.0 mm PID+, 2.4 mm SMC, 0.15 mm MPC; all within 402..854 N).
robot: ../robots/cogiro.yaml
control_period: 0.001
trajectory:
  start: [-1.0, -1.0, 3.0, 0.0, 0.0, 0.0]
  goal:  [ 1.0,  0.5, 3.5, 0.0, 0.0, 0.0]
  max_velocity: 0.5
  max_acceleration: 0.5
  max_jerk: 2.0
  hold: 1.0
disturbances:
  - {start: 6.0, duration: 0.1, wrench: [20.0, 20.0, 100.0, 0.0, 0.0, 5.0]}
controllers:
  pid_plus: {kp: 6500.0, ki: 6500.0, kd: 6500.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {horizon: 20, weight_pose: 6.0e8, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 3.0e5}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
