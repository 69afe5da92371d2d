// PID+ gains from a wanted response: the linearised closed loop, assembled independently as a
// state matrix from M and W, has its slowest mode at the asked natural frequency and damping, is
// stable below the documented integral bound and unstable above it.
#include "cdpr/control/pid_plus_tuning.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/standin.hpp"

namespace cdpr::control {
namespace {

// Eigenvalues of the closed loop M·δẍ = −W·diag(k)·Wᵀ·(kp δx + kd δẋ + ki ∫δx), state
// [∫δx; δx; δẋ] (18), or [δx; δẋ] (12) without the integral.
Eigen::VectorXcd closed_loop_eigenvalues(const model::RobotModel& robot,
                                         const model::PlatformPose& pose, const PidPlusGains& g,
                                         bool with_integral) {
  const model::CableState cables = model::cable_state(robot, pose);
  model::DynamicsTerms dyn;
  model::compute_mass_and_gravity(robot, pose, dyn);
  const Matrix6X& W = cables.wrench_matrix;
  const Matrix6 minv = dyn.mass_matrix.inverse();
  const Matrix6 kp = -minv * W * g.kp.asDiagonal() * W.transpose();
  const Matrix6 kd = -minv * W * g.kd.asDiagonal() * W.transpose();
  const Matrix6 ki = -minv * W * g.ki.asDiagonal() * W.transpose();
  const int n = with_integral ? 18 : 12, o = with_integral ? 6 : 0;
  MatrixX a = MatrixX::Zero(n, n);
  if (with_integral) a.block(0, 6, 6, 6).setIdentity(), a.block(12, 0, 6, 6) = ki;
  a.block(o, o + 6, 6, 6).setIdentity();
  a.block(o + 6, o, 6, 6) = kp;
  a.block(o + 6, o + 6, 6, 6) = kd;
  return Eigen::EigenSolver<MatrixX>(a, false).eigenvalues();
}

model::PlatformPose start_pose() {
  return model::PlatformPose::from_vector(test::paper_trajectory().start);
}

TEST(PidPlusTuning, SlowestModeHasTheAskedFrequencyAndDamping) {
  for (const double mass : {1000.0, 91.0}) {
    SCOPED_TRACE(mass);
    model::RobotDescription d = test::standin_description();
    d.mass = mass;
    d.inertia_com_platform *= mass / 1000.0;
    const model::RobotModel robot(d);
    PidPlusResponse response;
    response.natural_frequency = 8.0;
    response.damping_ratio = 0.5;
    response.integral_ratio = 0.0;
    const PidPlusGains g = pid_plus_gains_for_response(robot, start_pose(), response);
    const Eigen::VectorXcd s = closed_loop_eigenvalues(robot, start_pose(), g, false);
    Eigen::Index slowest = 0;
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      EXPECT_LT(s[i].real(), 0.0) << s[i];
      if (std::abs(s[i]) < std::abs(s[slowest])) slowest = i;
    }
    EXPECT_NEAR(std::abs(s[slowest]), 8.0, 1e-6);
    EXPECT_NEAR(-s[slowest].real() / std::abs(s[slowest]), 0.5, 1e-6);
  }
}

TEST(PidPlusTuning, GainsScaleWithTheMass) {
  // Same geometry, mass and inertia × 0.091: M scales by 0.091, λ_min by 1/0.091, the gains by
  // 0.091.
  model::RobotDescription light = test::standin_description();
  light.mass = 91.0;
  light.inertia_com_platform *= 0.091;
  const PidPlusResponse response{10.0, 1.0, 0.1};
  const PidPlusGains heavy_gains =
      pid_plus_gains_for_response(*test::standin_robot(), start_pose(), response);
  const PidPlusGains light_gains =
      pid_plus_gains_for_response(model::RobotModel(light), start_pose(), response);
  EXPECT_NEAR(light_gains.kp[0] / heavy_gains.kp[0], 0.091, 1e-9);
  EXPECT_NEAR(light_gains.kd[3] / heavy_gains.kd[3], 0.091, 1e-9);
  EXPECT_NEAR(light_gains.ki[7] / heavy_gains.ki[7], 0.091, 1e-9);
  // k_i = r·ω·k_p and k_d = 2ζ/ω·k_p, whatever the robot.
  EXPECT_NEAR(heavy_gains.ki[0], 0.1 * 10.0 * heavy_gains.kp[0], 1e-9 * heavy_gains.ki[0]);
  EXPECT_NEAR(heavy_gains.kd[0], 2.0 / 10.0 * heavy_gains.kp[0], 1e-9 * heavy_gains.kd[0]);
}

TEST(PidPlusTuning, IntegralBoundIsTheStabilityLimit) {
  const auto robot = test::standin_robot();
  const PidPlusResponse response{6.0, 0.7, 1.3};  // r = 1.3 < 2ζ = 1.4
  PidPlusGains g = pid_plus_gains_for_response(*robot, start_pose(), response);
  EXPECT_LT(closed_loop_eigenvalues(*robot, start_pose(), g, true).real().maxCoeff(), 0.0);
  g.ki *= 1.5 / 1.3;  // r = 1.5 > 2ζ: the softest mode goes unstable
  EXPECT_GT(closed_loop_eigenvalues(*robot, start_pose(), g, true).real().maxCoeff(), 0.0);
}

TEST(PidPlusTuning, RejectsResponsesOutsideTheirRanges) {
  const auto robot = test::standin_robot();
  for (const PidPlusResponse bad : {PidPlusResponse{0.0, 1.0, 0.1}, PidPlusResponse{5.0, 0.0, 0.0},
                                    PidPlusResponse{5.0, 0.5, 1.0}, PidPlusResponse{5.0, 1.0, -0.1},
                                    PidPlusResponse{NAN, 1.0, 0.1}})
    EXPECT_THROW(pid_plus_gains_for_response(*robot, start_pose(), bad), ArgumentError);
}

}  // namespace
}  // namespace cdpr::control
