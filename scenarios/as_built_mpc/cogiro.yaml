# The same scenario as ../cogiro.yaml with the MPC on `profile: as_built` (docs/mpc.md, "The MPC as
# built"): `cdpr ladder scenarios/as_built_mpc/*.yaml --out DIR` is the ladder of docs/ladder.md.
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
