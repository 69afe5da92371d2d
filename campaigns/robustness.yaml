# Robustness of PID+, SMC and MPC on the paper's disturbance scenario when the robot is not its
# model: the controllers keep the nominal model; the plant's mass (±10 %), inertia (±20 %), CoM
# (a few cm), anchors (5 mm std per coordinate), measurement (noise) and timing (0–2 periods of
# delay) differ, drawn independently per sample. 8 samples × 3 controllers = 24 runs; every
# controller sees the same 8 robots (common random numbers). See docs/campaigns.md.
scenario: ../scenarios/paper_disturbance.yaml
controllers: [pid_plus, smc, mpc]
seed: 2024
samples: 8
vary:
  plant.perturb.mass_scale: {uniform: [0.9, 1.1]}
  plant.perturb.inertia_scale: {uniform: [0.8, 1.2]}
  plant.perturb.com_shift: {choice: [[0.0, 0.0, 0.0], [0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, -0.03]]}
  plant.perturb.anchor_noise: {values: [0.005]}
  plant.sensing.position_noise: {values: [1.0e-5]}
  plant.sensing.orientation_noise: {values: [1.0e-5]}
  plant.delay_steps: {choice: [0, 1, 2]}
