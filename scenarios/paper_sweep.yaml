# A sweep of the stand-in's workspace (robots/hephaestus_standin.yaml), for
# `cdpr prediction … --sweep scenarios/paper_sweep.yaml`: the MPC's prediction error over the
# positions. A serpentine in the facade region, rest-to-rest legs: four rows 8 m long at heights
# 2, 4.5, 7 and 9 m, alternately at depth x = 1.5 and 2.5 m, rolling by ±0.2 rad along each row.
# The poses stay where the stand-in can hold itself at rest (`cdpr workspace
# robots/hephaestus_standin.yaml --box 0 4 -6 6 1 12 --step 0.5`: x 1–3 m, y −4.5…5.5 m up to
# z = 8 m, narrower above). Same control settings as paper_turn.yaml (5 ms, 20 steps).
robot: ../robots/hephaestus_standin.yaml
control_period: 0.005
trajectory:
  waypoints:
    - [1.5, -4.0, 2.0,  0.0, 0.0, 0.0]
    - [1.5,  0.0, 2.0,  0.2, 0.0, 0.0]
    - [1.5,  4.0, 2.0,  0.0, 0.0, 0.0]
    - [2.5,  4.0, 4.5,  0.0, 0.0, 0.0]
    - [2.5,  0.0, 4.5, -0.2, 0.0, 0.0]
    - [2.5, -3.5, 4.5,  0.0, 0.0, 0.0]
    - [1.5, -3.5, 7.0,  0.0, 0.0, 0.0]
    - [1.5,  0.0, 7.0,  0.2, 0.0, 0.0]
    - [1.5,  4.0, 7.0,  0.0, 0.0, 0.0]
    - [2.5,  4.0, 9.0,  0.0, 0.0, 0.0]
    - [2.5,  0.5, 9.0, -0.2, 0.0, 0.0]
    - [2.5, -3.0, 9.0,  0.0, 0.0, 0.0]
  max_velocity: 1.0
  max_acceleration: 1.0
  max_jerk: 3.0
  hold: 0.3
controllers:
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 8.0e5}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
