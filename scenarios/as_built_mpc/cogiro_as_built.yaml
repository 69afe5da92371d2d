# CoGiRo as built (the ladder's model-error rung as a scenario: elastic cables on winches, a true
# platform 10 % heavier with CoM, inertia and anchor errors, 10 um noise, one period of delay), the MPC
# on `profile: as_built`. The base of campaigns/as_built_robustness_cogiro.yaml.
# CoGiRo (robots/cogiro.yaml, 91 kg): a 2.5 m diagonal move in the middle of its workspace and a
# 20 N, 5 N*m gust at the end of the move. The paper's gains are for a 1000 kg platform; these are
# scaled to CoGiRo's mass and tuned so that every controller completes with small errors
# (measured: max e_trans 7.0 mm PID+, 2.4 mm SMC, 0.15 mm MPC; all within 402..854 N).
robot: ../../robots/cogiro.yaml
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
  mpc: {profile: as_built}  # every MPC key derived: docs/gains.md, "The as-built MPC"
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
plant:
  perturb: {mass_scale: 1.1, com_shift: [0.0, 0.02, 0.0], inertia_scale: 1.2, anchor_noise: 0.005}
  cables: {stiffness: 2.0e6, damping: 2.0e3}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5, max_torque: 1000.0}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}
  delay_steps: 1
  seed: 1
