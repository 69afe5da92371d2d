#pragma once
//! What `cdpr inspect` prints: the model at one pose as JSON (lengths, W, M, g, the static
//! tensions), as a library call so the CLI and bindings share it.
#include <limits>
#include <string>

#include "cdpr/core/types.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

//! The inspect document of `model` at pose x = [x y z roll pitch yaw] (m, rad): keys robot, pose,
//! lengths (m), wrench_matrix, mass_matrix, gravity_wrench (N, N·m), static_tensions (N),
//! feasible, static_tension_case, static_wrench_error, unit_vectors, euler_singular,
//! min_cable_clearance (m) and closest_cables (1-based pair; both null when no pair is checked),
//! and with pulleys leaving_points (m per cable) and wrap_angles (rad) (see docs/interfaces.md).
//! Pretty-printed with two-space indentation, no trailing newline. Throws InputError (field "pose")
//! for a non-finite pose or one where a cable has zero length.
std::string inspect_json(const model::RobotModel& model, const PoseVector& x);

//! Sagging cables for inspect (`--sag`, `--stiffness`): every cable's mass per unstrained metre
//! and its axial stiffness (+∞: inextensible, the default, as the robot file knows no stiffness).
struct InspectSag {
  double mass_per_length = 0.0;                                //!< kg/m, ≥ 0
  double stiffness = std::numeric_limits<double>::infinity();  //!< EA, N, > 0
};

//! The same document with the static tensions of sagging cables (tension/sagging_statics.hpp):
//! static_tensions, feasible, static_tension_case and static_wrench_error are theirs (tensions at
//! the attachments), and it adds sag (m per cable, the largest distance from the chord),
//! anchor_tensions (N per cable, at the anchor end), unstrained_lengths (m) and sag_converged.
//! Throws InputError (field "sag" or "stiffness") for a negative mass or a stiffness ≤ 0.
std::string inspect_json(const model::RobotModel& model, const PoseVector& x,
                         const InspectSag& sag);
struct Scenario;
//! As above; with `plant_scenario` (`cdpr inspect --plant SCENARIO`) also the linearised
//! platform + drums + elastic cables of its plant's nominal winches at x (analysis::
//! cable_drum_modes): `cable_drum_modes_hz`, `modes_hz`, `modes_drum_energy_share` (empty
//! `cable_drum_modes_hz` without winches), and with `profile: as_built` the rule's choices
//! (`mpc_as_built`: bandwidth_hz, kp/kd_translation, horizon, weights; docs/gains.md).
std::string inspect_json(const model::RobotModel& model, const PoseVector& x,
                         const Scenario* plant_scenario);

}  // namespace cdpr::io
