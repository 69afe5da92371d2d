#pragma once
//! Calibration of the geometry from measured cable lengths (docs/kinematics.md, "Calibration").
//!
//! Model of one measurement (cable i at pose j): L_ij = |A_i − p_j − R_j·b_i| + o_i + n_ij, with
//! A_i the anchors (world frame) and o_i the length offsets (the robot file's `length_offset`)
//! estimated, b_i the attachments held at the robot file's values, n_ij white noise. The poses
//! are given (a tracker) or unknown and estimated jointly (started from the forward kinematics of
//! each row on the nominal robot). Gauss–Newton with Levenberg–Marquardt damping on all the
//! residuals at once.
//!
//! Gauge: with unknown poses a rigid motion of every anchor and every pose together leaves every
//! length unchanged, so the world frame is fixed by six inner constraints on the anchor
//! corrections ΔA_i = A_i − A_i,nominal: Σ ΔA_i = 0 and Σ (A_i,nominal − c) × ΔA_i = 0 (c their
//! centroid) — the calibrated frame is the nominal anchors' frame in the least-squares sense.
//! Directions the data does not determine (singular values of the column-scaled Jacobian below
//! `undetermined_ratio` of the largest) are left at the nominal values and their parameters warned
//! about; the standard deviations come from σ_l²·(JᵀJ)⁻¹ in the determined directions, σ_l the
//! given length noise or, by default, the residuals' RMS corrected for the degrees of freedom.
#include <optional>
#include <string>
#include <vector>

#include "cdpr/model/robot_model.hpp"

namespace cdpr::analysis {

struct CalibrationMeasurements {
  MatrixX lengths;               //!< N × m measured lengths, m (row j: pose j)
  std::optional<MatrixX> poses;  //!< N × 6 [x y z roll pitch yaw] (m, rad) when known
};

struct CalibrationSettings {
  bool estimate_offsets = true;  //!< else the offsets stay at the robot's length_offset
  double length_noise = 0.0;     //!< σ_l, m; 0: estimated from the residuals
  int max_iterations = 50;
  double step_tolerance = 1e-12;     //!< m (and rad): converged below this step
  double undetermined_ratio = 1e-7;  //!< see above
};

struct CalibrationParameter {
  std::string name;  //!< the robot file's field: "cables[2].anchor.y", "cables[2].length_offset"
  double nominal = 0.0;    //!< m, from the robot file
  double estimate = 0.0;   //!< m
  double sigma = 0.0;      //!< m, its standard deviation (0 when undetermined)
  bool determined = true;  //!< false: the data does not fix it (left at the nominal value)
};

struct CalibrationResult {
  model::RobotDescription robot;  //!< the nominal robot with the estimated parameters
  std::vector<CalibrationParameter> parameters;
  std::vector<PoseVector> poses;  //!< the poses (given, or estimated)
  bool poses_known = false;
  double rms_residual_before = 0.0;  //!< m, nominal robot (at its FK poses when unknown)
  double rms_residual_after = 0.0;   //!< m
  double length_noise = 0.0;         //!< σ_l used for the sigmas, m
  int observations = 0;              //!< N·m
  int unknowns = 0;                  //!< estimated numbers (including poses) minus the gauge
  int iterations = 0;
  bool converged = false;
  std::vector<std::string> warnings;  //!< one line each: undetermined parameters, FK failures
};

//! Throws cdpr::InputError when the measurements do not fit the robot (columns ≠ m, poses rows ≠
//! length rows, non-finite values, fewer observations than unknowns) naming the field.
CalibrationResult calibrate(const model::RobotModel& nominal,
                            const CalibrationMeasurements& measurements,
                            const CalibrationSettings& settings = {});

}  // namespace cdpr::analysis
