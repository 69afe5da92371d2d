# The paper's disturbance study (paper_disturbance.yaml) on a robot that is not its model: the true
# platform is 5 % heavier (plant.perturb.mass_scale, 490.5 N more weight at the CoM, so also
# 245 N*m about x at the reference point) and a constant push of [100, 0, -200] N acts from
# t = 0.5 s to the end, on top of the paper's gust at t = 2 s.
# The MPC is offset-free (docs/mpc.md): a Kalman filter estimates the wrench its model misses and
# the prediction includes it; its tension penalty is measured from the static tensions that hold
# the reference pose against gravity and that wrench (tension_reference: static), so neither the
# wrench nor the paper's K_U*tau penalty leaves a steady error. Setting offset_free: false and
# tension_reference: zero gives the paper's MPC on the same robot.
# Exact sensing: the filter is tuned for a good pose sensor (kalman.position_noise, 10 um).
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
  - {start: 0.5, duration: 10.0, wrench: [100.0, 0.0, -200.0, 0.0, 0.0, 0.0]}  # never ends in this run
  - {start: 2.0, duration: 0.1, wrench: [55.0, 55.0, 550.0, 0.0, 0.0, 0.0]}
controllers:
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5,
        max_tension_rate: 8.0e5, offset_free: true, tension_reference: static}
plant:
  perturb: {mass_scale: 1.05}
