# CoGiRo (LIRMM / Tecnalia): 8-cable suspended robot, about 15 x 11 x 6 m, 91 kg platform.
# Source: CASPR model library (github.com/darwinlau/CASPR, data/model_config/models/SCDM/
# spatial_manipulators/CoGiRo/CoGiRo_bodies.xml and CoGiRo_cables.xml, cable set "original"),
# written by hand from those numbers; cable order as in the XML (cable 1 ... cable 8).
# Frames: the world frame is CASPR's base frame (link 0), the platform frame its link-1 joint
# frame; CASPR's pose q = [x y z a b g] uses R = Rx(a) Ry(b) Rz(g), cdpr's R = Rz(yaw) Ry(pitch)
# Rx(roll): translations agree, orientations convert through R (equal when only one angle is
# non-zero).
name: cogiro
gravity: 9.81
platform:
  mass: 91.058
  com: [-0.034, -0.013, 0.264]
  inertia:                       # about the CoM, platform frame (CASPR inertia ref="com")
    - [36.598, -0.453,  3.012]
    - [-0.453, 35.982, -1.539]
    - [ 3.012, -1.539, 25.439]
tension: {min: 100.0, max: 5000.0}
cables:
  - {anchor: [-7.1775, -5.4361, 5.3911], attachment: [ 0.5032, -0.4928,  0.0000]}
  - {anchor: [-7.4594, -5.1504, 5.3999], attachment: [-0.5097,  0.3508,  0.9976]}
  - {anchor: [-7.3911,  5.1940, 5.3976], attachment: [-0.5032, -0.2700,  0.0000]}
  - {anchor: [-7.1026,  5.4753, 5.4094], attachment: [ 0.4960,  0.3561,  0.9996]}
  - {anchor: [ 7.2398,  5.3759, 5.4093], attachment: [-0.5032,  0.4928,  0.0000]}
  - {anchor: [ 7.5208,  5.0851, 5.4200], attachment: [ 0.4998, -0.3404,  0.9991]}
  - {anchor: [ 7.4461, -5.2539, 5.3874], attachment: [ 0.5021,  0.2750, -0.0007]}
  - {anchor: [ 7.1608, -5.5342, 5.3973], attachment: [-0.5045, -0.3463,  0.9976]}
