// The C API (include/cdpr/c/cdpr.h) against the C++ library it wraps: the same numbers, statuses
// instead of exceptions, messages that name the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cdpr/c/cdpr.h"
#include "cdpr/core/rotation.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/paths.hpp"

namespace cdpr {
namespace {

struct ControllerHandle {
  cdpr_controller* c = nullptr;
  ~ControllerHandle() { cdpr_controller_destroy(c); }
};

TEST(CApi, VersionIsTheProjects) { EXPECT_STREQ(cdpr_version(), CDPR_VERSION_EXPECTED); }

TEST(CApi, CreateFailsWithAStatusAndAMessage) {
  char error[256] = "untouched";
  cdpr_controller* c = reinterpret_cast<cdpr_controller*>(0x1);
  EXPECT_EQ(cdpr_controller_create("/nonexistent/scenario.yaml", "mpc", &c, error, sizeof error),
            CDPR_ERROR_INPUT);
  EXPECT_EQ(c, nullptr);
  EXPECT_NE(std::string(error).find("/nonexistent/scenario.yaml"), std::string::npos) << error;

  EXPECT_EQ(
      cdpr_controller_create(test::example_scenario().c_str(), "lqr", &c, error, sizeof error),
      CDPR_ERROR_INPUT);
  EXPECT_NE(std::string(error).find("lqr"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("pid_plus"), std::string::npos) << error;

  // A short buffer is truncated and terminated, never overrun.
  char tiny[8];
  tiny[7] = 'x';
  EXPECT_NE(cdpr_controller_create(nullptr, "mpc", &c, tiny, sizeof tiny), CDPR_OK);
  EXPECT_EQ(tiny[7], '\0');
  // No buffer at all is fine.
  EXPECT_NE(cdpr_controller_create(nullptr, "mpc", &c, nullptr, 0), CDPR_OK);
}

TEST(CApi, NullHandlesAreRefusedNotDereferenced) {
  double state[12] = {0}, tensions[8];
  EXPECT_EQ(cdpr_controller_step(nullptr, 0.0, state, tensions), CDPR_ERROR_ARGUMENT);
  EXPECT_EQ(cdpr_controller_cable_count(nullptr), 0);
  EXPECT_EQ(cdpr_controller_period(nullptr), 0.0);
  cdpr_controller_destroy(nullptr);
  EXPECT_EQ(cdpr_plant_advance(nullptr, 0.0, tensions), CDPR_ERROR_ARGUMENT);
  EXPECT_EQ(cdpr_robot_static_tensions(nullptr, state, tensions), CDPR_ERROR_ARGUMENT);
}

TEST(CApi, SizesAndPeriodAreTheScenarios) {
  const io::Scenario scenario = io::load_scenario(test::example_scenario());
  ControllerHandle h;
  char error[256];
  ASSERT_EQ(
      cdpr_controller_create(test::example_scenario().c_str(), "smc", &h.c, error, sizeof error),
      CDPR_OK)
      << error;
  EXPECT_EQ(cdpr_controller_cable_count(h.c), scenario.robot->num_cables());
  EXPECT_EQ(cdpr_controller_period(h.c), scenario.simulation.control_period);
  EXPECT_EQ(cdpr_controller_duration(h.c), scenario.make_reference()->duration());
}

// state[6..11] is the time derivative of [x y z roll pitch yaw]: the step must equal the C++
// controller given the twist ω = T(rpy)·d(rpy)/dt, over seeded random states, for every
// controller (each C++ twin reset the way cdpr_controller_create resets: at the start, at rest).
TEST(CApi, StepEqualsTheLibraryControllerOnTheEulerRateState) {
  const io::Scenario scenario = io::load_scenario(test::example_scenario());
  const auto reference = scenario.make_reference();
  const trajectory::TrajectorySample start = reference->sample(0.0);
  std::mt19937_64 rng(2512);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::string name : {"pid_plus", "smc", "mpc"}) {
    SCOPED_TRACE(name);
    ControllerHandle h;
    char error[256];
    ASSERT_EQ(cdpr_controller_create(test::example_scenario().c_str(), name.c_str(), &h.c, error,
                                     sizeof error),
              CDPR_OK)
        << error;
    auto twin = io::make_controller(scenario, name);
    twin->reset(0.0,
                control::make_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero()),
                *reference);
    const int m = scenario.robot->num_cables();
    VectorX expected(m);
    std::vector<double> got(m);
    control::ControlDiagnostics diagnostics;
    for (int k = 0; k < 20; ++k) {
      const double t = 0.001 * k;
      const trajectory::TrajectorySample ref = reference->sample(t);
      double state[12];
      for (int i = 0; i < 6; ++i) {
        state[i] = ref.pose(i) + (i < 3 ? 0.002 : 0.01) * u(rng);
        state[6 + i] = 0.05 * u(rng);
      }
      PoseVector x;
      for (int i = 0; i < 6; ++i) x(i) = state[i];
      const Vector3 rates(state[9], state[10], state[11]);
      TwistVector twist;
      twist << state[6], state[7], state[8], angular_velocity_from_rpy_rates(x.tail<3>()) * rates;
      control::PlatformState s = control::make_state(model::PlatformPose::from_vector(x), twist);
      s.pose_vector = x;  // the caller's angles as given, not their round trip through R
      twin->step(t, s, *reference, expected, diagnostics);
      ASSERT_EQ(cdpr_controller_step(h.c, t, state, got.data()), CDPR_OK)
          << cdpr_controller_last_error(h.c);
      for (int i = 0; i < m; ++i) EXPECT_EQ(got[i], expected(i)) << "k " << k << " cable " << i;
    }
  }
}

TEST(CApi, StepRefusesNonFiniteAndSingularStates) {
  ControllerHandle h;
  char error[256];
  ASSERT_EQ(
      cdpr_controller_create(test::example_scenario().c_str(), "mpc", &h.c, error, sizeof error),
      CDPR_OK);
  double state[12] = {2.0, -1.0, 4.0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double tensions[8];
  state[7] = std::nan("");
  EXPECT_EQ(cdpr_controller_step(h.c, 0.0, state, tensions), CDPR_ERROR_ARGUMENT);
  EXPECT_NE(std::string(cdpr_controller_last_error(h.c)).find("finite"), std::string::npos);
  state[7] = 0.0;
  state[4] = std::numbers::pi / 2;
  EXPECT_EQ(cdpr_controller_step(h.c, 0.0, state, tensions), CDPR_ERROR_ARGUMENT);
  EXPECT_NE(std::string(cdpr_controller_last_error(h.c)).find("pitch"), std::string::npos);
  state[4] = 0.0;
  EXPECT_EQ(cdpr_controller_step(h.c, 0.0, state, tensions), CDPR_OK);
  EXPECT_STREQ(cdpr_controller_last_error(h.c), "");
}

// The static tensions hold the platform: W·τ = −g(x) within the limits, checked with the C++
// kinematics and dynamics at seeded random poses near the paper's path.
TEST(CApi, StaticTensionsBalanceGravityWithinTheLimits) {
  cdpr_robot* r = nullptr;
  char error[256];
  ASSERT_EQ(cdpr_robot_load(test::example_robot().c_str(), &r, error, sizeof error), CDPR_OK)
      << error;
  const model::RobotModel robot = io::load_robot(test::example_robot());
  ASSERT_EQ(cdpr_robot_cable_count(r), robot.num_cables());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> tau(robot.num_cables());
  for (int k = 0; k < 20; ++k) {
    const double pose[6] = {2.0 + 0.2 * u(rng), -0.5 + 0.4 * u(rng), 4.2 + 0.2 * u(rng),
                            0.02 * u(rng),      0.02 * u(rng),       0.02 * u(rng)};
    ASSERT_EQ(cdpr_robot_static_tensions(r, pose, tau.data()), CDPR_OK) << cdpr_robot_last_error(r);
    PoseVector x;
    for (int i = 0; i < 6; ++i) x(i) = pose[i];
    const model::PlatformPose p = model::PlatformPose::from_vector(x);
    const model::CableState cables = model::cable_state(robot, p);
    model::DynamicsTerms dyn;
    model::compute_mass_and_gravity(robot, p, dyn);
    const VectorX t = Eigen::Map<const VectorX>(tau.data(), robot.num_cables());
    EXPECT_LT((cables.wrench_matrix * t + dyn.gravity_wrench).norm(),
              1e-6 * dyn.gravity_wrench.norm());
    EXPECT_GE(t.minCoeff(), robot.tension_min().minCoeff() - 1e-9);
    EXPECT_LE(t.maxCoeff(), robot.tension_max().maxCoeff() + 1e-9);
  }
  const double outside[6] = {2.0, -1.0, 40.0, 0, 0, 0};  // far above the frame: cannot hold
  EXPECT_EQ(cdpr_robot_static_tensions(r, outside, tau.data()), CDPR_ERROR_NUMERICAL);
  EXPECT_NE(std::string(cdpr_robot_last_error(r)), "");
  cdpr_robot_destroy(r);
}

// Forward kinematics through the C API returns the pose whose lengths were given (the C++
// kinematics computes them), cold and warm started, with the library's covariance; bad input is
// a status.
TEST(CApi, ForwardKinematicsRecoversThePoseFromItsLengths) {
  cdpr_robot* r = nullptr;
  char error[256];
  ASSERT_EQ(cdpr_robot_load(test::example_robot().c_str(), &r, error, sizeof error), CDPR_OK)
      << error;
  const model::RobotModel robot = io::load_robot(test::example_robot());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> lengths(robot.num_cables());
  for (int k = 0; k < 20; ++k) {
    PoseVector x;
    x << 2.0 + 0.5 * u(rng), -0.5 + 1.0 * u(rng), 4.2 + 0.5 * u(rng), 0.05 * u(rng),
        0.05 * u(rng), 0.05 * u(rng);
    const VectorX l = model::cable_state(robot, model::PlatformPose::from_vector(x)).lengths;
    for (int i = 0; i < robot.num_cables(); ++i) lengths[i] = l(i);
    double pose[6], residual = -1.0, covariance[36];
    ASSERT_EQ(cdpr_robot_forward_kinematics(r, lengths.data(), nullptr, pose, &residual, covariance),
              CDPR_OK)
        << cdpr_robot_last_error(r);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(pose[i], x(i), 1e-9) << "pose[" << i << "]";
    EXPECT_LT(residual, 1e-9);
    for (int i = 0; i < 6; ++i) EXPECT_GT(covariance[7 * i], 0.0);  // a positive diagonal
    const double guess[6] = {x(0) + 0.01, x(1) - 0.01, x(2), 0, 0, 0};
    ASSERT_EQ(cdpr_robot_forward_kinematics(r, lengths.data(), guess, pose, nullptr, nullptr),
              CDPR_OK);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(pose[i], x(i), 1e-9);
  }
  double pose[6];
  lengths[0] = std::nan("");
  EXPECT_EQ(cdpr_robot_forward_kinematics(r, lengths.data(), nullptr, pose, nullptr, nullptr),
            CDPR_ERROR_ARGUMENT);
  EXPECT_NE(std::string(cdpr_robot_last_error(r)), "");
  EXPECT_EQ(cdpr_robot_forward_kinematics(nullptr, lengths.data(), nullptr, pose, nullptr, nullptr),
            CDPR_ERROR_ARGUMENT);
  cdpr_robot_destroy(r);
}

TEST(CApi, PlantRefusesUseBeforeReset) {
  cdpr_plant* p = nullptr;
  char error[256];
  ASSERT_EQ(cdpr_plant_create(test::example_scenario().c_str(), &p, error, sizeof error), CDPR_OK)
      << error;
  double tensions[8] = {0};
  cdpr_state s;
  EXPECT_EQ(cdpr_plant_advance(p, 0.0, tensions), CDPR_ERROR_ARGUMENT);
  EXPECT_EQ(cdpr_plant_measure(p, 0.0, &s), CDPR_ERROR_ARGUMENT);
  EXPECT_NE(std::string(cdpr_plant_last_error(p)).find("reset"), std::string::npos);
  ASSERT_EQ(cdpr_plant_reset(p, &s), CDPR_OK);
  EXPECT_EQ(s.cable_length_changes, nullptr);  // the ideal plant has no winches
  EXPECT_EQ(s.position[2], 4.0);               // the paper's start
  cdpr_plant_destroy(p);
}

}  // namespace
}  // namespace cdpr
