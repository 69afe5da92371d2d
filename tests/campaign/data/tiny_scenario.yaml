# A short CoGiRo move for the campaign tests (cheap: well under a second per controller).
robot: ../../../robots/cogiro.yaml
control_period: 0.001
trajectory:
  start: [0.0, 0.0, 3.0, 0.0, 0.0, 0.0]
  goal:  [0.05, 0.0, 3.0, 0.0, 0.0, 0.0]
  max_velocity: 0.5
  max_acceleration: 0.5
  max_jerk: 5.0
  hold: 0.2
disturbances:
  - {start: 0.3, duration: 0.05, wrench: [20.0, 20.0, 100.0, 0.0, 0.0, 5.0]}
controllers:
  pid_plus: {kp: 6500.0, ki: 6500.0, kd: 6500.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {horizon: 5, weight_pose: 6.0e8, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 3.0e5}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
plant:
  perturb: {mass_scale: 1.0}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}
