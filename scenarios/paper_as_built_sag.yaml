# scenarios/paper_as_built.yaml with sagging cables: 6 mm steel, 0.14 kg/m, EA = 3e6 N, each
# cable an elastic catenary (docs/geometry_sag.md). The controllers' model keeps straight cables.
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
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 8.0e5}
plant:
  perturb: {mass_scale: 1.1, com_shift: [0.0, 0.02, 0.0], inertia_scale: 1.2, anchor_noise: 0.005}
  cables: {stiffness: 3.0e6, damping: 2.0e3, mass_per_length: 0.14}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5, max_torque: 1000.0}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}
  delay_steps: 1
  seed: 1
