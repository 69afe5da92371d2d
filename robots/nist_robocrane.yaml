# Imported by `cdpr import caspr` from a CASPR model (CASPR's model library:
# github.com/darwinlau/CASPR, data/model_config/models/SCDM/spatial_manipulators):
#   bodies NIST_RoboCrane_bodies.xml, cables NIST_RoboCrane_cables.xml, cable set "original".
# World frame = CASPR's base frame, platform frame = link 1's joint frame. CASPR's pose
# q = [x y z a b g] has R = Rx(a) Ry(b) Rz(g); cdpr's R = Rz(yaw) Ry(pitch) Rx(roll).
name: "NIST ROBOCRANE"
gravity: 9.81
platform:
  mass: 1
  com: [0, 0, 0]
  inertia:
    - [1, 0, 0]
    - [0, 1, 0]
    - [0, 0, 1]
cables:
  - {anchor: [-3, -1.7321, 3], attachment: [0, -0.866, 0], tension: {min: 0, max: 1000}}
  - {anchor: [-3, -1.7321, 3], attachment: [-0.75, 0.433, 0], tension: {min: 0, max: 5000}}
  - {anchor: [3, -1.7321, 3], attachment: [0, -0.866, 0], tension: {min: 0, max: 1000}}
  - {anchor: [3, -1.7321, 3], attachment: [0.75, 0.433, 0], tension: {min: 0, max: 5000}}
  - {anchor: [0, 3.4642, 3], attachment: [-0.75, 0.433, 0], tension: {min: 0, max: 5000}}
  - {anchor: [0, 3.4642, 3], attachment: [0.75, 0.433, 0], tension: {min: 0, max: 5000}}
