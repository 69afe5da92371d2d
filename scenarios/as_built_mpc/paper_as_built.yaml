# The same scenario as ../paper_as_built.yaml with the MPC on `profile: as_built` (docs/mpc.md, "The MPC as
# built"): `cdpr ladder scenarios/as_built_mpc/*.yaml --out DIR` is the ladder of docs/ladder.md.
# The paper's disturbance study on the robot as built (docs/plant.md): elastic steel cables on
# winches, a true platform 10 % heavier than the controllers' model with CoM, inertia and anchor
# errors, 10 um / 10 urad of measurement noise and one period of delay. Same seed, same run.
robot: ../../robots/hephaestus_standin.yaml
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
  mpc: {profile: as_built}  # every MPC key derived: docs/gains.md, "The as-built MPC"
plant:
  perturb: {mass_scale: 1.1, com_shift: [0.0, 0.02, 0.0], inertia_scale: 1.2, anchor_noise: 0.005}
  cables: {stiffness: 2.0e6, damping: 2.0e3}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5, max_torque: 1000.0}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}
  delay_steps: 1
  seed: 1
