# The stand-in facade robot (hephaestus_standin.yaml) with swivel pulleys of 0.1 m radius at its
# drawing points, for docs/geometry.md: an assumed layout, not the paper's. Top pulleys: the cable
# comes up the tower from a winch at its foot (axis = entering direction, +z). Ground pulleys: the
# cable comes along the ground from a winch beside the tower, towards the middle (±y).
name: hephaestus-standin-pulleys
gravity: 9.81
platform:
  mass: 1000.0
  com: [0.0, 0.5, 0.0]
  inertia: [400.0, 100.0, 400.0]
tension: {min: 100.0, max: 14000.0}
cables:
  - {anchor: [0.0, -7.0, 13.0], attachment: [-0.5, -1.0, -0.5], pulley: {radius: 0.1, axis: [0, 0, 1]}}
  - {anchor: [4.0, -7.0, 13.0], attachment: [ 0.5, -1.0, -0.5], pulley: {radius: 0.1, axis: [0, 0, 1]}}
  - {anchor: [0.0,  7.0, 13.0], attachment: [-0.5,  1.0, -0.5], pulley: {radius: 0.1, axis: [0, 0, 1]}}
  - {anchor: [4.0,  7.0, 13.0], attachment: [ 0.5,  1.0, -0.5], pulley: {radius: 0.1, axis: [0, 0, 1]}}
  - {anchor: [0.0, -7.0,  0.0], attachment: [-0.5, -1.0,  0.5], pulley: {radius: 0.1, axis: [0, 1, 0]}}
  - {anchor: [4.0, -7.0,  0.0], attachment: [ 0.5, -1.0,  0.5], pulley: {radius: 0.1, axis: [0, 1, 0]}}
  - {anchor: [0.0,  7.0,  0.0], attachment: [-0.5,  1.0,  0.5], pulley: {radius: 0.1, axis: [0, -1, 0]}}
  - {anchor: [4.0,  7.0,  0.0], attachment: [ 0.5,  1.0,  0.5], pulley: {radius: 0.1, axis: [0, -1, 0]}}
