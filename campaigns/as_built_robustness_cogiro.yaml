# The same campaign as as_built_robustness.yaml on CoGiRo as built
# (scenarios/as_built_mpc/cogiro_as_built.yaml): EA, drum inertia, friction, mass, anchors, noise
# and delay vary; the controllers know the nominal actuators. docs/mpc.md has the result.
scenario: ../scenarios/as_built_mpc/cogiro_as_built.yaml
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
