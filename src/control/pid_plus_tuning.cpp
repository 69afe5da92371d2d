#include "cdpr/control/pid_plus_tuning.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace cdpr::control {

namespace {

// The generalised eigenvalues λ of W Wᵀ v = λ M v at the pose, ascending.
Vector6 mode_eigenvalues(const model::RobotModel& model, const model::PlatformPose& pose) {
  const model::CableState cables = model::cable_state(model, pose);
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(model, pose, dynamics);
  const Matrix6 stiffness = cables.wrench_matrix * cables.wrench_matrix.transpose();
  // M is symmetric positive definite, W Wᵀ symmetric: the generalised problem is well posed.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6> modes(stiffness, dynamics.mass_matrix,
                                                                Eigen::EigenvaluesOnly);
  return modes.eigenvalues();
}

}  // namespace

double softest_mode_eigenvalue(const model::RobotModel& model, const model::PlatformPose& pose) {
  return mode_eigenvalues(model, pose).minCoeff();
}

double fastest_pole(const model::RobotModel& model, const model::PlatformPose& pose,
                    const PidPlusGains& gains) {
  if (gains.kp.size() == 0 || gains.kd.size() == 0)
    throw ArgumentError("fastest_pole: empty gains");
  double fastest = 0.0;
  for (const double lambda : mode_eigenvalues(model, pose)) {
    // s² + b s + c = 0: real roots (b ± √(b² − 4c))/2, or a complex pair of modulus √c.
    const double b = lambda * gains.kd[0], c = lambda * gains.kp[0];
    const double discriminant = b * b - 4.0 * c;
    fastest =
        std::max(fastest, discriminant >= 0.0 ? 0.5 * (b + std::sqrt(discriminant)) : std::sqrt(c));
  }
  return fastest;
}

PidPlusGains pid_plus_gains_for_response(const model::RobotModel& model,
                                         const model::PlatformPose& pose,
                                         const PidPlusResponse& response) {
  const double omega = response.natural_frequency, zeta = response.damping_ratio,
               ratio = response.integral_ratio;
  if (!(omega > 0.0) || !std::isfinite(omega))
    throw ArgumentError("pid_plus_gains_for_response: natural_frequency must be > 0, got " +
                        format_number(omega));
  if (!(zeta > 0.0) || !std::isfinite(zeta))
    throw ArgumentError("pid_plus_gains_for_response: damping_ratio must be > 0, got " +
                        format_number(zeta));
  if (!(ratio >= 0.0 && ratio < 2.0 * zeta))
    throw ArgumentError("pid_plus_gains_for_response: integral_ratio must be in [0, 2*zeta), got " +
                        format_number(ratio));
  const double lambda = softest_mode_eigenvalue(model, pose);
  if (!(lambda > 0.0))
    throw ArgumentError(
        "pid_plus_gains_for_response: the cables do not constrain every direction at this pose "
        "(W Wᵀ is singular)");
  const Eigen::Index m = model.num_cables();
  PidPlusGains gains;
  gains.kp = VectorX::Constant(m, omega * omega / lambda);
  gains.kd = VectorX::Constant(m, 2.0 * zeta * omega / lambda);
  gains.ki = VectorX::Constant(m, ratio * omega * omega * omega / lambda);
  return gains;
}

}  // namespace cdpr::control
