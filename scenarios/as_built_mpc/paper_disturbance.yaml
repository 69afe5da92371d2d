# The same scenario as ../paper_disturbance.yaml with the MPC on `profile: as_built` (docs/mpc.md, "The MPC as
# built"): `cdpr ladder scenarios/as_built_mpc/*.yaml --out DIR` is the ladder of docs/ladder.md.
# The disturbance-rejection study of the paper (Section 4), on the stand-in facade robot.
# Assumptions where the paper is silent: control period 1 ms (it gives none), the impulsive
# wrench lasts 0.1 s, and the CoM offset is 0.5 m (in the robot file): the printed [0 5 0] m needs
# about 49 kN·m of holding moment, which leaves the stand-in only about 270 N of static tension
# margin on this path (13.7 kN of 14 kN) and no feasible pose over most of its workspace.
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
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
