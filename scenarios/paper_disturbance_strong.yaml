# The paper's study (Section 4) with a gust strong enough for the tension limits to bind.
# The paper's own impulse [55 55 550 0 0 0] N is small for a 1000 kg platform: on the stand-in
# robot no controller gets near tau_max (about 4.8 kN of 14 kN), so the MPC's advantage - using
# the limits inside its QP instead of being cut by them - cannot show. Here the gust is an 8 kN
# horizontal push perpendicular to the facade (+x, away from the building) for 0.2 s at t = 2 s:
# it drives the sliding-mode controller to tau_max = 14 kN, PID+ to about 13.7 kN, and the MPC onto
# both tau_max and its 800 kN/s rate cap. (An upward push, like the paper's, unloads the cables
# instead: 10x the paper's impulse still stays below 5 kN.) Everything else is the paper scenario.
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
  - {start: 2.0, duration: 0.2, wrench: [8000.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
controllers:
  pid_plus: {kp: 71400.0, ki: 71400.0, kd: 71400.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5, max_tension_rate: 8.0e5}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
