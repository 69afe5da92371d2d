# The paper's disturbance study (paper_disturbance.yaml) measured by a noisy pose sensor: 100 um and
# 100 urad of white noise per coordinate (plant.sensing), velocities by the sensor's filtered
# difference (50 Hz), seed 1. With the measurement as it is, the paper's MPC (pose weight 6e9)
# turns the noise into tension moves: 28 mm error, 41 QP iterations per step on average
# (estimator: none below). Its Kalman filter (docs/mpc.md) is told the sensor's sigma and a
# slowly varying disturbance (force_rate, moment_rate: 200 N/sqrt(s), N*m/sqrt(s)); the QP then
# starts from the estimate: about 0.1 mm error and 0.5 iterations per step (docs/performance.md,
# "With measurement noise").
robot: ../robots/hephaestus_standin.yaml
control_period: 0.001
trajectory:
  start: [2.0, -1.0, 4.0, 0.0, 0.0, 0.0]
  goal:  [2.0,  0.0, 4.5, 0.0, 0.0, 0.0]
  max_velocity: 0.3
  max_acceleration: 0.3
  max_jerk: 1.0
  hold: 1.0
disturbances:
  - {start: 2.0, duration: 0.1, wrench: [55.0, 55.0, 550.0, 0.0, 0.0, 0.0]}
controllers:
  pid_plus: {kp: 71400.0, ki: 71400.0, kd: 71400.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5,
        max_tension_rate: 8.0e5, estimator: kalman,
        kalman: {position_noise: 1.0e-4, orientation_noise: 1.0e-4, force_rate: 200.0, moment_rate: 200.0}}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
plant: {sensing: {position_noise: 1.0e-4, orientation_noise: 1.0e-4}, seed: 1}
