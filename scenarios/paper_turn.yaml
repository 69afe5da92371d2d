# A fast turning move of the stand-in (robots/hephaestus_standin.yaml), for `cdpr prediction`:
# four rest-to-rest legs of 0.58 m in the facade plane, each rolling the platform by 0.3 or
# 0.6 rad, at up to 0.9 m/s and 0.9 rad/s. Roll, not yaw: the stand-in's crossed cables hold
# ±0.4 rad of roll or pitch but only ±0.1 rad of yaw (`cdpr inspect … --pose 2 -1 4.5 0 0 0.2`
# is infeasible).
# Control period 5 ms (the paper gives none; paper_disturbance.yaml assumes 1 ms): the MPC's
# 20-step horizon then spans 0.1 s, in which the platform turns by up to 0.09 rad — what one LTI
# model held over the horizon misses (docs/prediction.md). The paper's MPC weights track it
# within 0.17 mm and 0.11 mrad.
robot: ../robots/hephaestus_standin.yaml
control_period: 0.005
trajectory:
  waypoints:
    - [2.0, -1.0, 4.5,  0.0, 0.0, 0.0]
    - [2.0, -0.5, 4.8,  0.3, 0.0, 0.0]
    - [2.0,  0.0, 4.5, -0.3, 0.0, 0.0]
    - [2.0,  0.5, 4.8,  0.3, 0.0, 0.0]
    - [2.0,  0.0, 4.5,  0.0, 0.0, 0.0]
  max_velocity: 1.0
  max_acceleration: 2.0
  max_jerk: 10.0
  hold: 0.3
controllers:
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 8.0e5}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
