# The rules of `cdpr ladder`'s rungs (docs/ladder.md): these are the defaults, so that
# `cdpr ladder --rungs scenarios/ladder_rungs.yaml ...` is the same as no --rungs. Copy the file and
# change a value to build another ladder; a field left out keeps its default.
#
# Each "max" / "per_..." pair is the rule x = min(max, per_... x scale): the paper's robots (10 m
# frames and more, tau_max 5-14 kN) get the max, a smaller robot a machine of its own size.
# Scales: D = the diagonal of the anchors' bounding box (m), L = the largest distance of an
# attachment point from the platform's reference point (m), tau_max (N), the platform's mass m (kg).
rules:
  delay:
    delay_steps: 1                  # control periods between a measurement and its tension
  noise:
    position_noise_max: 1.0e-5      # m: sigma_p = min(this, position_noise_per_frame * D)
    position_noise_per_frame: 1.0e-6
    orientation_noise: 1.0e-5       # rad
    velocity_cutoff: 50.0           # Hz, filtered-difference velocities
  winches:
    stiffness_max: 2.0e+6           # N: EA = min(this, stiffness_per_tension_max * tau_max)
    stiffness_per_tension_max: 400.0  # 1/strain: the cable stretches 0.25 % at tau_max
    damping_time: 1.0e-3            # s: cable damping = EA * this (N s)
    drum_radius: 0.05               # m
    inertia_max: 0.01               # kg m^2: J = min(this, reflected_mass_share * m * r^2)
    reflected_mass_share: 0.05      # J / r^2 as a share of the platform's mass
    coulomb_friction_max: 0.5       # N m: = min(this, coulomb_tension_share * tau_max * r)
    coulomb_tension_share: 0.01
    viscous_time: 0.1               # s: viscous friction = Coulomb friction * this (N m s/rad)
    max_torque: 1000.0              # N m, the motor's limit
  model_error:
    mass_scale: 1.1                 # true mass = this x the model's
    inertia_scale: 1.2
    com_shift_max: 0.02             # m along y: = min(this, com_shift_per_platform * L)
    com_shift_per_platform: 0.02
    anchor_noise_max: 0.005         # m: sigma of each anchor = min(this, anchor_noise_per_frame * D)
    anchor_noise_per_frame: 5.0e-4
