# The same scenario as ../caroca.yaml with the MPC on `profile: as_built` (docs/mpc.md, "The MPC as
# built"): `cdpr ladder scenarios/as_built_mpc/*.yaml --out DIR` is the ladder of docs/ladder.md.
# CAROCA (robots/caroca.yaml, 150 kg, cables 0..1000 N): a waypoint task — three rest-to-rest legs
# through four poses (one with a 0.1 rad yaw), a small gust on the last leg, then a hold. The gains are the
# paper's scaled to the 150 kg platform (PID+, MPC pose weight) and to the 1 kN cables (MPC rate).
# Measured: max e_trans 0.38 mm PID+, 1.3 mm SMC, 0.03 mm MPC; tensions 209..492 N.
robot: ../../robots/caroca.yaml
control_period: 0.001
trajectory:
  waypoints:
    - [ 0.0,  0.0, 1.0, 0.0, 0.0, 0.0]
    - [ 0.5,  0.5, 1.2, 0.0, 0.0, 0.0]
    - [-0.5,  0.5, 1.2, 0.0, 0.0, 0.1]
    - [ 0.0, -0.5, 1.0, 0.0, 0.0, 0.0]
  max_velocity: 0.5
  max_acceleration: 0.5
  max_jerk: 2.0
  hold: 1.0
disturbances:
  - {start: 8.0, duration: 0.1, wrench: [20.0, 20.0, 100.0, 0.0, 0.0, 5.0]}
controllers:
  pid_plus: {kp: 10700.0, ki: 10700.0, kd: 10700.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {profile: as_built}  # every MPC key derived: docs/gains.md, "The as-built MPC"
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
