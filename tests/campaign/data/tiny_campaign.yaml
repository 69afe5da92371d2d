# 2 grid values x 3 samples x 2 controllers = 12 short runs.
scenario: tiny_scenario.yaml
controllers: [pid_plus, smc]
seed: 7
samples: 3
vary:
  trajectory.max_velocity: {values: [0.2, 0.4]}
  plant.perturb.mass_scale: {uniform: [0.9, 1.1]}
  plant.perturb.com_shift: {choice: [[0.0, 0.0, 0.0], [0.0, 0.01, 0.0]]}
  disturbances.0.wrench: {values: [[20.0, 20.0, 100.0, 0.0, 0.0, 5.0]]}
