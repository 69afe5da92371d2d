#pragma once
//! Forward kinematics: the platform pose from m ≥ 6 measured cable lengths (docs/kinematics.md).
//!
//! Levenberg–Marquardt on the length residuals r(x) = l(x) − (L − o), with l the model's length
//! function (compute_cable_state, so whatever the model puts into a length comes along) and o
//! each cable's `length_offset` (what an encoder reads beyond the geometric length). The iterate
//! lives on R³ × SO(3): a step δ = [δp; δφ] (m; rad, world frame) moves p ← p + δp and
//! R ← exp(δφ)·R, and the length Jacobian in those coordinates is ∂l/∂δ = −Wᵀ (from l̇ = −Wᵀ·ẋ,
//! ẋ = [ṗ; ω_world]), so no Euler angle is differentiated and the iteration has no gimbal lock.
//! The covariance is reported in the contract's pose coordinates [x y z roll pitch yaw]: there
//! J_pose = −Wᵀ·diag(I, T(rpy)) with ω = T(rpy)·d(rpy)/dt, and cov = (J_poseᵀ·J_pose)⁻¹ per 1 m²
//! of independent length-noise variance.
//!
//! A ForwardKinematics object owns every workspace: solve() allocates nothing after construction,
//! so it can run in a control loop, warm-started from the last pose.
#include <string_view>

#include "cdpr/model/kinematics.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::model {

struct ForwardKinematicsSettings {
  int max_iterations = 100;
  //! Converged when the largest |residual| is below this (m): the lengths are met exactly.
  double residual_tolerance = 1e-12;
  //! Or when the Gauss–Newton step is below this (m, and rad × characteristic length): a
  //! least-squares fit of inconsistent (noisy, m > 6) lengths.
  double step_tolerance = 1e-12;
  //! A stationary point counts as a solution only if its largest |residual| is below this (m);
  //! else it is a local minimum far from the measurement (status not_converged).
  double max_fit_residual = 1e-3;
  //! The pose is ill-conditioned when cond(J) exceeds this, J = −Wᵀ with its rotation columns
  //! divided by the characteristic length (the largest attachment distance, ≥ 1 mm).
  double max_condition_number = 1e8;
  double initial_damping = 1e-6;  //!< λ₀, relative to the largest diagonal entry of JᵀJ
};

enum class ForwardKinematicsStatus {
  converged,        //!< a pose that meets (or best fits) the lengths
  ill_conditioned,  //!< stopped, but the lengths do not determine the pose there
  not_converged,    //!< iteration limit, no progress, or a fit far from the lengths
};

std::string_view to_string(ForwardKinematicsStatus status);

struct ForwardKinematicsResult {
  ForwardKinematicsStatus status = ForwardKinematicsStatus::not_converged;
  bool converged = false;                       //!< status == converged
  PlatformPose pose;                            //!< the last iterate (the best found)
  PoseVector pose_vector = PoseVector::Zero();  //!< [x y z roll pitch yaw], m and rad
  VectorX residuals;                            //!< l(pose) + o − L per cable, m
  double max_residual = 0.0;                    //!< max |residuals|, m
  int iterations = 0;  //!< linearisations (Levenberg–Marquardt iterations)
  double condition_number = 0.0;
  //! Pose covariance per 1 m² of independent length variance, in [x y z roll pitch yaw]
  //! (m², m·rad, rad²): multiply by σ_l² for the covariance of a measurement with noise σ_l.
  //! Zero when ill-conditioned.
  Matrix6 covariance = Matrix6::Zero();
};

class ForwardKinematics {
 public:
  //! Keeps a reference to `model` (it must outlive this object). Throws ArgumentError on
  //! settings out of range (non-positive tolerances or iteration count).
  explicit ForwardKinematics(const RobotModel& model, ForwardKinematicsSettings settings = {});

  //! Solves from `guess` (warm start: the last pose). `measured_lengths`: m finite values (m),
  //! as an encoder reads them (geometric length + length_offset). Throws ArgumentError on a
  //! wrong size or a non-finite value; every numerical outcome is a status. The result stays
  //! valid until the next solve(). Allocates nothing.
  const ForwardKinematicsResult& solve(const VectorX& measured_lengths, const PlatformPose& guess);

  //! A cold start that needs no last pose: zero orientation, the platform's attachment centroid
  //! on the anchors' centroid in x and y, and the height, among 41 from the highest anchor down
  //! to one frame extent below the lowest, whose lengths fit `measured_lengths` best (so a
  //! suspended robot starts below its anchors, not at their mirror image above).
  PlatformPose default_guess(const VectorX& measured_lengths);

  const ForwardKinematicsSettings& settings() const noexcept { return settings_; }
  const RobotModel& model() const noexcept { return model_; }

 private:
  //! r = l(pose) + o − L into residual_, the Jacobian into jacobian_; false if a cable is at zero
  //! length there (no length function).
  bool evaluate(const PlatformPose& pose, const VectorX& measured, bool with_jacobian);
  void finish();  //!< residuals, condition number and covariance at the last iterate

  const RobotModel& model_;
  ForwardKinematicsSettings settings_;
  VectorX offsets_;  //!< length_offset per cable, m
  double characteristic_length_ = 1.0;
  CableState cables_;
  VectorX residual_, trial_residual_;
  MatrixX6 jacobian_;  //!< m × 6, ∂r/∂δ = −Wᵀ
  ForwardKinematicsResult result_;
};

}  // namespace cdpr::model
