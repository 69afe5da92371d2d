# scenarios/cogiro.yaml on elastic cables with weight: 6 mm steel, 0.14 kg/m,
# EA = 3e6 N, each cable an elastic catenary (docs/geometry.md), on the stand-in's winches.
# The controllers' model keeps straight massless cables. scripts/sag_study.py varies the mass.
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
plant:
  cables: {stiffness: 3.0e6, damping: 2.0e3, mass_per_length: 0.14}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5, max_torque: 1000.0}
