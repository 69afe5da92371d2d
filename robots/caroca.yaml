# Imported by `cdpr import caspr` from a CASPR model (CASPR's model library:
# github.com/darwinlau/CASPR, data/model_config/models/SCDM/spatial_manipulators):
#   bodies CAROCA_bodies.xml, cables CAROCA_cables.xml, cable set "original".
# World frame = CASPR's base frame, platform frame = link 1's joint frame. CASPR's pose
# q = [x y z a b g] has R = Rx(a) Ry(b) Rz(g); cdpr's R = Rz(yaw) Ry(pitch) Rx(roll).
name: "Large Platform (Gazebo sim)"
gravity: 9.81
platform:
  mass: 150
  com: [0, 0, 0]
  inertia:
    - [6.5, 0, 0]
    - [0, 20, 0]
    - [0, 0, 22.5]
tension: {min: 0, max: 1000}
cables:
  - {anchor: [1.659, -2.85, 3.221], attachment: [0.16, 0.14, 0.105]}
  - {anchor: [1.35, -3.159, 3.221], attachment: [-0.13, -0.21, -0.105]}
  - {anchor: [-1.35, -3.159, 3.221], attachment: [0.13, -0.21, 0.105]}
  - {anchor: [-1.659, -2.85, 3.221], attachment: [-0.16, 0.14, -0.105]}
  - {anchor: [-1.659, 2.85, 3.221], attachment: [-0.16, -0.14, 0.105]}
  - {anchor: [-1.35, 3.159, 3.221], attachment: [0.13, 0.21, -0.105]}
  - {anchor: [1.359, 3.159, 3.221], attachment: [-0.13, 0.21, 0.105]}
  - {anchor: [1.659, 2.85, 3.221], attachment: [0.16, -0.14, -0.105]}
