#include "cdpr/model/forward_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::model {
namespace {

// Marquardt's schedule: shrink the damping after a good step, grow it after a bad one; give up
// when even a tiny, damped step no longer lowers the cost.
constexpr double kDampingDecrease = 1.0 / 3.0;
constexpr double kDampingIncrease = 4.0;
constexpr double kMaxDamping = 1e12;
constexpr double kMinDamping = 1e-12;  // where a rejected undamped step restarts the damping
// The floor of the damping's diagonal relative to the largest entry: a direction JᵀJ does not
// see still gets some damping.
constexpr double kDiagonalFloor = 1e-9;
constexpr int kGuessHeights = 41;

double sum_of_squares(const VectorX& r) { return r.squaredNorm(); }

Matrix6 normal_matrix(const MatrixX6& J) {
  // Row by row with fixed-size outer products: no heap, whatever Eigen's product heuristics.
  Matrix6 A = Matrix6::Zero();
  for (Eigen::Index i = 0; i < J.rows(); ++i) {
    const Vector6 row = J.row(i).transpose();
    A.noalias() += row * row.transpose();
  }
  return A;
}

Vector6 gradient(const MatrixX6& J, const VectorX& r) {
  Vector6 g = Vector6::Zero();
  for (Eigen::Index i = 0; i < J.rows(); ++i) g += J.row(i).transpose() * r[i];
  return g;
}

PlatformPose moved(const PlatformPose& pose, const Vector6& step) {
  PlatformPose next;
  next.position_world = pose.position_world + step.head<3>();
  next.rotation = rotation_from_vector(step.tail<3>()) * pose.rotation;
  return next;
}

}  // namespace

std::string_view to_string(ForwardKinematicsStatus status) {
  switch (status) {
    case ForwardKinematicsStatus::converged:
      return "converged";
    case ForwardKinematicsStatus::ill_conditioned:
      return "ill_conditioned";
    case ForwardKinematicsStatus::not_converged:
      return "not_converged";
  }
  return "unknown";
}

ForwardKinematics::ForwardKinematics(const RobotModel& model, ForwardKinematicsSettings settings)
    : model_(model), settings_(settings), cables_(make_cable_state(model)) {
  const ForwardKinematicsSettings& s = settings_;
  if (s.max_iterations < 1 || !(s.residual_tolerance > 0.0) || !(s.step_tolerance > 0.0) ||
      !(s.max_fit_residual > 0.0) || !(s.max_condition_number > 1.0) ||
      !(s.initial_damping >= 0.0) || !std::isfinite(s.max_fit_residual) ||
      !std::isfinite(s.initial_damping))
    throw ArgumentError(
        "ForwardKinematics: settings need max_iterations >= 1, positive tolerances, "
        "max_condition_number > 1 and a finite initial_damping >= 0");
  const Eigen::Index m = model.num_cables();
  offsets_ = model.length_offsets();
  // Rotation columns of J are in m/rad; divided by the platform's size they compare with the
  // (unitless) translation columns in the condition number and the step test.
  double rho = 0.0;
  for (Eigen::Index i = 0; i < m; ++i)
    rho = std::max(rho, model.attachments_platform().col(i).norm());
  characteristic_length_ = std::max(rho, 1e-3);
  residual_.setZero(m);
  trial_residual_.setZero(m);
  jacobian_.setZero(m, 6);
  result_.residuals.setZero(m);
}

bool ForwardKinematics::evaluate(const PlatformPose& pose, const VectorX& measured,
                                 bool with_jacobian) {
  // A platform on an anchor has no length function there: a failed trial, not an error.
  for (Eigen::Index i = 0; i < model_.num_cables(); ++i) {
    const Vector3 v = model_.anchors_world().col(i) - pose.position_world -
                      pose.rotation * model_.attachments_platform().col(i);
    if (!(v.norm() > 1e-9)) return false;
  }
  compute_cable_state(model_, pose, cables_);
  VectorX& r = with_jacobian ? residual_ : trial_residual_;
  r = cables_.lengths + offsets_ - measured;
  if (with_jacobian) jacobian_ = -cables_.wrench_matrix.transpose();
  return r.allFinite();
}

const ForwardKinematicsResult& ForwardKinematics::solve(const VectorX& measured_lengths,
                                                        const PlatformPose& guess) {
  const Eigen::Index m = model_.num_cables();
  if (measured_lengths.size() != m)
    throw ArgumentError("ForwardKinematics::solve: " + std::to_string(measured_lengths.size()) +
                        " lengths for a robot with " + std::to_string(m) + " cables");
  if (!measured_lengths.allFinite())
    throw ArgumentError("ForwardKinematics::solve: the lengths must be finite numbers (m)");
  if (!guess.position_world.allFinite() || !guess.rotation.allFinite())
    throw ArgumentError("ForwardKinematics::solve: the guess must be a finite pose");

  const ForwardKinematicsSettings& s = settings_;
  ForwardKinematicsResult& out = result_;
  out.status = ForwardKinematicsStatus::not_converged;
  out.iterations = 0;
  PlatformPose pose{guess.position_world, orthonormalize(guess.rotation)};

  if (!evaluate(pose, measured_lengths, true)) {
    out.pose = pose;
    out.pose_vector = pose.to_vector();
    out.residuals.setConstant(std::numeric_limits<double>::infinity());
    out.max_residual = std::numeric_limits<double>::infinity();
    out.converged = false;
    out.condition_number = std::numeric_limits<double>::infinity();
    out.covariance.setZero();
    return out;
  }
  double cost = sum_of_squares(residual_);
  Matrix6 A = normal_matrix(jacobian_);
  double lambda = s.initial_damping;  // relative: the damping adds λ·diag(JᵀJ)
  bool stationary = false;
  const Vector6 scale =
      (Vector6() << 1, 1, 1, characteristic_length_, characteristic_length_, characteristic_length_)
          .finished();

  while (out.iterations < s.max_iterations) {
    if (residual_.cwiseAbs().maxCoeff() <= s.residual_tolerance) {
      stationary = true;
      break;
    }
    ++out.iterations;
    const Vector6 g = gradient(jacobian_, residual_);
    const double diagonal_floor = kDiagonalFloor * std::max(A.diagonal().maxCoeff(), 1e-300);
    bool accepted = false;
    while (!accepted) {
      Matrix6 damped = A;
      for (int j = 0; j < 6; ++j) damped(j, j) += lambda * std::max(A(j, j), diagonal_floor);
      const Vector6 step = -damped.ldlt().solve(g);
      const double step_size = step.cwiseProduct(scale).norm();
      if (!step.allFinite()) {
        lambda = std::max(lambda * kDampingIncrease, kMinDamping);
      } else {
        const PlatformPose trial = moved(pose, step);
        const bool valid = evaluate(trial, measured_lengths, false);
        const double trial_cost = valid ? sum_of_squares(trial_residual_) : 0.0;
        if (valid && trial_cost < cost) {
          pose = trial;
          cost = trial_cost;
          evaluate(pose, measured_lengths, true);
          A = normal_matrix(jacobian_);
          lambda *= kDampingDecrease;
          accepted = true;
          if (step_size <= s.step_tolerance) stationary = true;
        } else if (valid && step_size <= s.step_tolerance) {
          // A step below the tolerance that rounding keeps from lowering the cost: the gradient
          // is zero to working precision, a stationary point.
          stationary = true;
          break;
        } else {
          lambda = std::max(lambda * kDampingIncrease, kMinDamping);
        }
      }
      if (lambda > kMaxDamping) break;  // no step lowers the cost: stuck
    }
    if (stationary || !accepted) break;
  }

  out.pose = pose;
  out.pose_vector = pose.to_vector();
  finish();
  if (stationary && out.max_residual <= s.max_fit_residual)
    out.status = out.condition_number > s.max_condition_number
                     ? ForwardKinematicsStatus::ill_conditioned
                     : ForwardKinematicsStatus::converged;
  else if (out.condition_number > s.max_condition_number)
    out.status = ForwardKinematicsStatus::ill_conditioned;
  else
    out.status = ForwardKinematicsStatus::not_converged;
  out.converged = out.status == ForwardKinematicsStatus::converged;
  if (!out.converged && out.status == ForwardKinematicsStatus::ill_conditioned)
    out.covariance.setZero();
  return out;
}

void ForwardKinematics::finish() {
  ForwardKinematicsResult& out = result_;
  out.residuals = residual_;
  out.max_residual = residual_.cwiseAbs().maxCoeff();
  const Matrix6 A = normal_matrix(jacobian_);
  // Condition number of J with the rotation columns in units of the platform's size.
  Vector6 inverse_scale;
  inverse_scale << 1, 1, 1, 1.0 / characteristic_length_, 1.0 / characteristic_length_,
      1.0 / characteristic_length_;
  const Matrix6 scaled = inverse_scale.asDiagonal() * A * inverse_scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(scaled, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues()[0];
  const double largest = eigen.eigenvalues()[5];
  out.condition_number =
      smallest > 0.0 ? std::sqrt(largest / smallest) : std::numeric_limits<double>::infinity();
  out.covariance.setZero();
  if (!(out.condition_number <= settings_.max_condition_number)) return;
  // (JᵀJ)⁻¹ in twist coordinates, then into [x y z roll pitch yaw]: δrpy = T⁻¹·δφ.
  const Matrix6 twist_covariance = A.ldlt().solve(Matrix6::Identity());
  const RpyRateMap map = rpy_rates_from_angular_velocity(out.pose_vector.tail<3>());
  if (map.singular) {
    out.condition_number = std::numeric_limits<double>::infinity();  // Euler angles undefined
    return;
  }
  Matrix6 G = Matrix6::Identity();
  G.bottomRightCorner<3, 3>() = map.matrix;
  out.covariance = G * twist_covariance * G.transpose();
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();
}

PlatformPose ForwardKinematics::default_guess(const VectorX& measured_lengths) {
  const Eigen::Index m = model_.num_cables();
  if (measured_lengths.size() != m || !measured_lengths.allFinite())
    throw ArgumentError("ForwardKinematics::default_guess: needs " + std::to_string(m) +
                        " finite lengths (m)");
  const Matrix3X& anchors = model_.anchors_world();
  const Vector3 anchor_centroid = anchors.rowwise().mean();
  const Vector3 attachment_centroid = model_.attachments_platform().rowwise().mean();
  const double extent = (anchors.rowwise().maxCoeff() - anchors.rowwise().minCoeff()).maxCoeff();
  const double top = anchors.row(2).maxCoeff();
  const double bottom = anchors.row(2).minCoeff() - std::max(extent, 1e-3);
  PlatformPose best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGuessHeights; ++k) {
    const double z = top + (bottom - top) * k / (kGuessHeights - 1);
    PlatformPose candidate;
    candidate.position_world =
        Vector3(anchor_centroid.x(), anchor_centroid.y(), z) - attachment_centroid;
    if (!evaluate(candidate, measured_lengths, false)) continue;
    const double cost = sum_of_squares(trial_residual_);
    if (cost < best_cost) {
      best_cost = cost;
      best = candidate;
    }
  }
  if (!std::isfinite(best_cost)) best.position_world = anchor_centroid - attachment_centroid;
  return best;
}

}  // namespace cdpr::model
