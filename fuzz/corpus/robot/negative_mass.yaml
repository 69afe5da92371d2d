# Stand-in for the 8-cable facade robot of the paper (its Fig. 2 geometry is not available).
# Facade plane x = 0 (building at x < 0), y along the facade, z up. Two 13 m towers at y = ±7 m,
# each with drawing points at depth x = 0 and x = 4 m, at the top (z = 13) and at the ground (z = 0).
# Cables are crossed: top drawing points go to the bottom corners of a 1 x 2 x 1 m platform box.
name: hephaestus-standin
gravity: 9.81
platform:
  mass: -5
  com: [0.0, 0.5, 0.0]      # the paper prints [0 5 0] m; see the note in the scenario file
  inertia: [400.0, 100.0, 400.0]
tension: {min: 100.0, max: 14000.0}
cables:
  - {anchor: [0.0, -7.0, 13.0], attachment: [-0.5, -1.0, -0.5]}
  - {anchor: [4.0, -7.0, 13.0], attachment: [ 0.5, -1.0, -0.5]}
  - {anchor: [0.0,  7.0, 13.0], attachment: [-0.5,  1.0, -0.5]}
  - {anchor: [4.0,  7.0, 13.0], attachment: [ 0.5,  1.0, -0.5]}
  - {anchor: [0.0, -7.0,  0.0], attachment: [-0.5, -1.0,  0.5]}
  - {anchor: [4.0, -7.0,  0.0], attachment: [ 0.5, -1.0,  0.5]}
  - {anchor: [0.0,  7.0,  0.0], attachment: [-0.5,  1.0,  0.5]}
  - {anchor: [4.0,  7.0,  0.0], attachment: [ 0.5,  1.0,  0.5]}
