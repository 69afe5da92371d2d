# Robustness of the as-built MPC (controllers.mpc.profile: as_built) beside the SMC on the
# stand-in as built (scenarios/as_built_mpc/paper_as_built.yaml: elastic cables on winches, a
# heavier platform, noise, delay). The controllers know the nominal cables and winches; the truth
# differs: EA × [0.5, 2], drum inertia × [0.5, 2], drum friction × [0.5, 2], mass × [0.9, 1.1],
# anchors σ = 5 mm, pose noise 10–100 µm, delay 0–2 periods. Both controllers see the same robots
# (common random numbers). docs/mpc.md, "The MPC as built", has the result.
scenario: ../scenarios/as_built_mpc/paper_as_built.yaml
controllers: [smc, mpc]
seed: 2027
samples: 8
vary:
  plant.perturb.cable_stiffness_scale: {choice: [0.5, 0.7, 1.0, 1.4, 2.0]}
  plant.perturb.winch_inertia_scale: {choice: [0.5, 0.7, 1.0, 1.4, 2.0]}
  plant.perturb.friction_scale: {choice: [0.5, 1.0, 2.0]}
  plant.perturb.mass_scale: {uniform: [0.9, 1.1]}
  plant.perturb.anchor_noise: {values: [0.005]}
  plant.sensing.position_noise: {choice: [1.0e-5, 3.0e-5, 1.0e-4]}
  plant.sensing.orientation_noise: {values: [1.0e-5]}
  plant.delay_steps: {choice: [0, 1, 2]}
