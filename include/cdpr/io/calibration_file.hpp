#pragma once
//! `cdpr calibrate`'s files (docs/interfaces.md, "Toward the robot"): the measurements CSV in,
//! the JSON summary out. The calibrated robot itself is a robot file (robot_file_writer.hpp).
#include <string>

#include "cdpr/analysis/calibration.hpp"

namespace cdpr::io {

//! MEASUREMENTS.csv: the header `l_1,…,l_m` (m = `num_cables`), optionally preceded by
//! `x,y,z,roll,pitch,yaw` (the poses are then known), then one row of finite numbers per pose
//! (m, rad); blank lines and lines starting with '#' are skipped. Throws cdpr::InputError naming
//! the file, line, column, value and what was expected.
analysis::CalibrationMeasurements parse_calibration_csv(const std::string& text, int num_cables,
                                                        const std::string& file = "<string>");
analysis::CalibrationMeasurements load_calibration_csv(const std::string& path, int num_cables);

//! The summary `cdpr calibrate` prints: `rms_residual_before`, `rms_residual_after` (m),
//! `sigma` (per parameter, m, keyed by the robot file's field), then `estimate`, `change` (m),
//! `undetermined` (names), `length_noise` (m), `poses_known`, `observations`, `unknowns`,
//! `iterations`, `converged`, `warnings`.
std::string calibration_summary_json(const analysis::CalibrationResult& result);

}  // namespace cdpr::io
