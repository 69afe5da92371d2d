#pragma once
//! What `cdpr inspect` prints: the model at one pose as JSON (lengths, W, M, g, the static
//! tensions), as a library call so the CLI and bindings share it.
#include <string>

#include "cdpr/core/types.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

//! The inspect document of `model` at pose x = [x y z roll pitch yaw] (m, rad): keys robot, pose,
//! lengths (m), wrench_matrix, mass_matrix, gravity_wrench (N, N·m), static_tensions (N),
//! feasible, static_tension_case, static_wrench_error, unit_vectors, euler_singular (see
//! docs/interfaces.md). Pretty-printed with two-space indentation, no trailing newline.
//! Throws InputError (field "pose") for a non-finite pose or one where a cable has zero length.
std::string inspect_json(const model::RobotModel& model, const PoseVector& x);

struct Scenario;
//! As above; with `plant_scenario` (`cdpr inspect --plant SCENARIO`) also the linearised
//! platform + drums + elastic cables of its plant's nominal winches at x (analysis::
//! cable_drum_modes): `cable_drum_modes_hz`, `modes_hz`, `modes_drum_energy_share` (empty
//! `cable_drum_modes_hz` without winches), and with `profile: as_built` the rule's choices
//! (`mpc_as_built`: bandwidth_hz, kp/kd_translation, horizon, weights; docs/gains.md).
std::string inspect_json(const model::RobotModel& model, const PoseVector& x,
                         const Scenario* plant_scenario);

}  // namespace cdpr::io
