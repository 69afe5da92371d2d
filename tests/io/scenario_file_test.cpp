// Scenario files: the example loads with the paper's numbers; every malformed field is rejected
// with a one-line InputError that names the file, the field and (where known) the line.
#include "cdpr/io/scenario_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

namespace fs = std::filesystem;

// A scenario in block style, one field per line, so a test can replace exactly one line.
const char* const kBase = R"(robot: ../robots/robot.yaml
control_period: 0.001
trajectory:
  start: [2.0, -1.0, 4.0, 0, 0, 0]
  goal: [2.0, 0.0, 4.5, 0, 0, 0]
  max_velocity: 0.3
  max_acceleration: 0.3
  max_jerk: 1.0
  hold: 1.0
disturbances:
  - start: 2.0
    duration: 0.1
    wrench: [55, 55, 550, 0, 0, 0]
controllers:
  pid_plus:
    kp: 71400
    ki: 71400
    kd: 71400
  smc:
    ce: 2.0e-3
    cd: 36
    q: 40
    k: 0.2
    boundary_translation: 6.0e-4
    boundary_rotation: 0.5
  mpc:
    horizon: 20
    weight_pose: 6.0e9
    weight_velocity: 1.0e-2
    weight_tension: 2.0e-5
    max_tension_rate: 8.0e5
tension_distribution:
  wrench_weights: [1, 1, 1, 1, 1, 1]
)";

// A fresh folder with robots/robot.yaml (the example robot) and scenarios/.
class ScenarioFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() /
            ("cdpr_scenario_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(root_ / "robots");
    fs::create_directories(root_ / "scenarios");
    fs::copy_file(cdpr::test::example_robot(), root_ / "robots" / "robot.yaml");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string write(const std::string& text, const std::string& name = "s.yaml") {
    const fs::path path = root_ / "scenarios" / name;
    std::ofstream(path) << text;
    return path.string();
  }
  // kBase with the first occurrence of `from` replaced by `to`.
  static std::string edited(const std::string& from, const std::string& to) {
    std::string text = kBase;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the base scenario";
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  fs::path root_;
};

TEST_F(ScenarioFileTest, ExampleScenarioLoadsWithThePapersNumbers) {
  const Scenario sc = load_scenario(cdpr::test::example_scenario());
  EXPECT_EQ(sc.path, cdpr::test::example_scenario());
  EXPECT_TRUE(fs::equivalent(sc.robot_path, cdpr::test::example_robot()));
  ASSERT_TRUE(sc.robot);
  EXPECT_EQ(sc.robot->num_cables(), 8);
  EXPECT_DOUBLE_EQ(sc.robot->mass(), 1000.0);
  EXPECT_DOUBLE_EQ(sc.simulation.control_period, 0.001);

  PoseVector start, goal;
  start << 2.0, -1.0, 4.0, 0.0, 0.0, 0.0;
  goal << 2.0, 0.0, 4.5, 0.0, 0.0, 0.0;
  EXPECT_EQ(sc.trajectory.start, start);
  EXPECT_EQ(sc.trajectory.goal, goal);
  EXPECT_DOUBLE_EQ(sc.trajectory.limits.max_velocity, 0.3);
  EXPECT_DOUBLE_EQ(sc.trajectory.limits.max_acceleration, 0.3);
  EXPECT_DOUBLE_EQ(sc.trajectory.limits.max_jerk, 1.0);
  EXPECT_DOUBLE_EQ(sc.trajectory.hold, 1.0);
  EXPECT_EQ(sc.trajectory.rotation_limits.max_velocity, 0.0);  // unset: the linear limits apply
  // The reference it describes: 0.3/0.3 + 0.3/1 + 1.118/0.3 s of motion, then the 1 s hold.
  const trajectory::LineTrajectory traj(sc.trajectory);
  EXPECT_NEAR(traj.duration(), 1.3 + std::sqrt(1.25) / 0.3 + 1.0, 1e-12);

  ASSERT_EQ(sc.simulation.disturbances.size(), 1u);
  const sim::Disturbance& d = sc.simulation.disturbances[0];
  EXPECT_DOUBLE_EQ(d.start, 2.0);
  EXPECT_DOUBLE_EQ(d.duration, 0.1);
  Vector6 wrench;
  wrench << 55.0, 55.0, 550.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(d.wrench, wrench);

  ASSERT_TRUE(sc.pid_plus && sc.smc && sc.mpc);
  EXPECT_EQ(sc.pid_plus->kp, VectorX::Constant(8, 71400.0));
  EXPECT_EQ(sc.pid_plus->ki, VectorX::Constant(8, 71400.0));
  EXPECT_EQ(sc.pid_plus->kd, VectorX::Constant(8, 71400.0));
  EXPECT_EQ(sc.smc->ce, Vector6::Constant(2.0e-3));
  EXPECT_EQ(sc.smc->cd, Vector6::Constant(36.0));
  EXPECT_EQ(sc.smc->q, Vector6::Constant(40.0));
  EXPECT_EQ(sc.smc->k, Vector6::Constant(0.2));
  EXPECT_DOUBLE_EQ(sc.smc->boundary_translation, 6.0e-4);
  EXPECT_DOUBLE_EQ(sc.smc->boundary_rotation, 0.5);
  EXPECT_EQ(sc.mpc->horizon, 20);
  EXPECT_EQ(sc.mpc->weight_pose, Vector6::Constant(6.0e9));
  EXPECT_EQ(sc.mpc->weight_velocity, Vector6::Constant(1.0e-2));
  EXPECT_DOUBLE_EQ(sc.mpc->weight_tension, 2.0e-5);
  EXPECT_DOUBLE_EQ(sc.mpc->max_tension_rate, 8.0e5);
  EXPECT_EQ(sc.tension.wrench_weights, Vector6::Ones());
  EXPECT_EQ(sc.controller_names(), (std::vector<std::string>{"pid_plus", "smc", "mpc"}));
}

TEST_F(ScenarioFileTest, RobotPathIsRelativeToTheScenarioFolder) {
  const Scenario sc = load_scenario(write(kBase));
  EXPECT_EQ(fs::path(sc.robot_path), (root_ / "robots" / "robot.yaml").lexically_normal());
  // Also when the scenario is named by a relative path from another working directory.
  struct RestoreCwd {
    fs::path saved = fs::current_path();
    ~RestoreCwd() { fs::current_path(saved); }
  } restore;
  fs::current_path(root_);
  const Scenario rel = load_scenario("scenarios/s.yaml");
  EXPECT_EQ(rel.robot->num_cables(), 8);
  EXPECT_EQ(fs::path(rel.robot_path), fs::path("robots/robot.yaml"));
}

TEST_F(ScenarioFileTest, ListsGiveTheDiagonal) {
  std::string text = edited("    kp: 71400", "    kp: [1, 2, 3, 4, 5, 6, 7, 8]");
  text.replace(text.find("    ce: 2.0e-3"), 14, "    ce: [1, 2, 3, 4, 5, 6]");
  text.replace(text.find("    weight_pose: 6.0e9"), 22, "    weight_pose: [6, 6, 6, 1, 1, 1]");
  const Scenario sc = load_scenario(write(text));
  VectorX kp(8);
  kp << 1, 2, 3, 4, 5, 6, 7, 8;
  EXPECT_EQ(sc.pid_plus->kp, kp);
  Vector6 ce, wp;
  ce << 1, 2, 3, 4, 5, 6;
  wp << 6, 6, 6, 1, 1, 1;
  EXPECT_EQ(sc.smc->ce, ce);
  EXPECT_EQ(sc.mpc->weight_pose, wp);
}

TEST_F(ScenarioFileTest, OptionalSectionsMayBeAbsent) {
  std::string text = kBase;
  text = text.substr(0, text.find("disturbances:"));  // drop disturbances, controllers, tension
  const Scenario sc = load_scenario(write(text));
  EXPECT_TRUE(sc.simulation.disturbances.empty());
  EXPECT_TRUE(sc.controller_names().empty());
  EXPECT_EQ(sc.tension.wrench_weights, Vector6::Ones());

  // Only some controllers: the names follow the fixed order, and angular limits may be given.
  text +=
      "controllers:\n  mpc: {horizon: 5, weight_pose: 1, weight_velocity: 0, "
      "weight_tension: 1, max_tension_rate: 1}\n  smc: {ce: 1, cd: 1, q: 1, k: 1, "
      "boundary_translation: 1, boundary_rotation: 1}\n";
  text.replace(text.find("  hold: 1.0"), 11,
               "  hold: 0\n  max_angular_velocity: 0.2\n  max_angular_acceleration: 0.4\n"
               "  max_angular_jerk: 2");
  const Scenario some = load_scenario(write(text));
  EXPECT_EQ(some.controller_names(), (std::vector<std::string>{"smc", "mpc"}));
  EXPECT_EQ(some.mpc->weight_velocity, Vector6::Zero());
  EXPECT_DOUBLE_EQ(some.trajectory.rotation_limits.max_acceleration, 0.4);
  EXPECT_DOUBLE_EQ(some.trajectory.hold, 0.0);
}

struct Malformed {
  const char* from;
  const char* to;
  const char* field;  //!< InputError::field()
  int line;           //!< expected line, or 0 to skip the check
};

TEST_F(ScenarioFileTest, MalformedFieldsAreNamed) {
  const std::vector<Malformed> battery{
      {"control_period: 0.001", "control_period: 0", "control_period", 2},
      {"control_period: 0.001", "control_period: -1e-3", "control_period", 2},
      {"control_period: 0.001", "control_period: fast", "control_period", 2},
      {"  max_jerk: 1.0", "  max_jerk: 0", "trajectory.max_jerk", 8},
      {"  max_velocity: 0.3", "  max_velocity: \"0.3\"", "trajectory.max_velocity", 6},
      {"  max_acceleration: 0.3", "  max_acceleration: -0.3", "trajectory.max_acceleration", 7},
      {"  start: [2.0, -1.0, 4.0, 0, 0, 0]", "  start: [2.0, -1.0, 4.0, 0, 0]", "trajectory.start",
       4},
      {"  goal: [2.0, 0.0, 4.5, 0, 0, 0]", "  goal: [2.0, .nan, 4.5, 0, 0, 0]",
       "trajectory.goal[1]", 5},
      {"  hold: 1.0", "  hold: -1", "trajectory.hold", 9},
      {"  hold: 1.0", "  hold: 1.0\n  speed: 2", "trajectory.speed", 10},
      {"  hold: 1.0", "  hold: 1.0\n  max_angular_velocity: 1",
       "trajectory.max_angular_acceleration", 4},
      {"  max_jerk: 1.0\n", "", "trajectory.max_jerk", 4},
      {"    wrench: [55, 55, 550, 0, 0, 0]", "    wrench: [55, 55, 550, 0, 0]",
       "disturbances[0].wrench", 13},
      {"    wrench: [55, 55, 550, 0, 0, 0]", "    wrench: [55, 55, 550, 0, 0, inf]",
       "disturbances[0].wrench[5]", 13},
      {"    duration: 0.1", "    duration: 0", "disturbances[0].duration", 12},
      {"  - start: 2.0", "  - start: -0.5", "disturbances[0].start", 11},
      {"    duration: 0.1", "    duration: 0.1\n    magnitude: 3", "disturbances[0].magnitude", 13},
      {"disturbances:\n  - start: 2.0\n    duration: 0.1\n    wrench: [55, 55, 550, 0, 0, 0]\n",
       "disturbances: 3\n", "disturbances", 10},
      {"    kp: 71400", "    kp: [1, 2, 3]", "controllers.pid_plus.kp", 16},
      {"    kd: 71400", "    kd: -1", "controllers.pid_plus.kd", 18},
      {"    ki: 71400\n", "", "controllers.pid_plus.ki", 16},
      {"    ce: 2.0e-3", "    ce: [1, 2, 3, 4, 5]", "controllers.smc.ce", 20},
      {"    ce: 2.0e-3", "    ce: [1, 2, 3, 4, 5, -6]", "controllers.smc.ce[5]", 20},
      {"    q: 40", "    q: {a: 1}", "controllers.smc.q", 22},
      {"    boundary_rotation: 0.5", "    boundary_rotation: 0",
       "controllers.smc.boundary_rotation", 25},
      {"    horizon: 20", "    horizon: 2.5", "controllers.mpc.horizon", 27},
      {"    horizon: 20", "    horizon: 0", "controllers.mpc.horizon", 27},
      {"    weight_pose: 6.0e9", "    weight_pose: 0", "controllers.mpc.weight_pose", 28},
      {"    weight_velocity: 1.0e-2", "    weight_velocity: -1", "controllers.mpc.weight_velocity",
       29},
      {"    weight_tension: 2.0e-5\n", "", "controllers.mpc.weight_tension", 27},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 0", "controllers.mpc.max_tension_rate",
       31},
      {"  mpc:", "  lqr:", "controllers.lqr", 26},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    model: nonlinear",
       "controllers.mpc.model", 32},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    model: [ltv]",
       "controllers.mpc.model", 32},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    tension_reference: 0",
       "controllers.mpc.tension_reference", 32},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    weight_tension_rate: -1e-9",
       "controllers.mpc.weight_tension_rate", 32},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    weight_tension_rate: x",
       "controllers.mpc.weight_tension_rate", 32},
      {"    max_tension_rate: 8.0e5", "    max_tension_rate: 8.0e5\n    model_: ltv",
       "controllers.mpc.model_", 32},
      {"  wrench_weights: [1, 1, 1, 1, 1, 1]", "  wrench_weights: [1, 1, 1, 1, 1, 0]",
       "tension_distribution.wrench_weights[5]", 33},
      {"  wrench_weights: [1, 1, 1, 1, 1, 1]", "  wrench_weights: [1, 1, 1]",
       "tension_distribution.wrench_weights", 33},
      {"control_period: 0.001", "control_period: 0.001\ncontroler: 1", "controler", 3},
      {"robot: ../robots/robot.yaml", "robot: ../robots/nowhere.yaml", "robot", 1},
      {"robot: ../robots/robot.yaml", "robot: ../robots", "robot", 1},
      {"robot: ../robots/robot.yaml\n", "", "robot", 1},
      {"trajectory:\n  start: [2.0, -1.0, 4.0, 0, 0, 0]\n  goal: [2.0, 0.0, 4.5, 0, 0, 0]\n"
       "  max_velocity: 0.3\n  max_acceleration: 0.3\n  max_jerk: 1.0\n  hold: 1.0\n",
       "trajectory: [1, 2]\n", "trajectory", 3},
      {"  max_jerk: 1.0", "  max_jerk: [1.0", "YAML syntax", 0},
  };
  for (const Malformed& m : battery) {
    SCOPED_TRACE(std::string("'") + m.from + "' -> '" + m.to + "'");
    const std::string path = write(edited(m.from, m.to));
    try {
      load_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), m.field) << e.what();
      EXPECT_EQ(e.file(), path);
      if (m.line > 0) {
        EXPECT_EQ(e.line(), m.line) << e.what();
      }
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos);
      EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // starts with FILE
      EXPECT_NE(what.find(std::string(m.field) + ": "), std::string::npos) << what;
      if (std::string(m.field) != "YAML syntax") {
        EXPECT_NE(what.find("got "), std::string::npos) << what;
        EXPECT_NE(what.find("expected "), std::string::npos) << what;
      }
    }
  }
}

// Field and expected text of the InputError that loading `path` throws ("" when it loads).
std::pair<std::string, std::string> refusal(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const InputError& e) {
    return {e.field(), e.expected()};
  }
  return {};
}

// controllers.mpc.offset_free / estimator / kalman (docs/interfaces.md, "MPC options"): absent, the
// paper's MPC; offset_free alone brings the Kalman filter with its defaults; each bad value is
// named on its line.
TEST_F(ScenarioFileTest, MpcEstimatorOptions) {
  const std::string rate = "    max_tension_rate: 8.0e5";
  const Scenario paper = load_scenario(write(kBase));
  ASSERT_TRUE(paper.mpc.has_value());
  EXPECT_FALSE(paper.mpc->offset_free);
  EXPECT_EQ(paper.mpc->estimator, control::MpcEstimator::none);

  const Scenario offset_free =
      load_scenario(write(edited(rate, rate + "\n    offset_free: true"), "a.yaml"));
  EXPECT_TRUE(offset_free.mpc->offset_free);
  EXPECT_EQ(offset_free.mpc->estimator, control::MpcEstimator::kalman);
  EXPECT_EQ(offset_free.mpc->observer.position_noise,
            control::MpcObserverSettings{}.position_noise);

  const Scenario tuned = load_scenario(write(
      edited(rate, rate +
                       "\n    estimator: kalman\n    kalman: {position_noise: 1.0e-4, "
                       "orientation_noise: 2.0e-4, velocity_noise: 0.01, acceleration_noise: 0.5, "
                       "force_rate: 10, moment_rate: 20, initial_velocity_sigma: 0.002, "
                       "initial_force_sigma: 50, initial_moment_sigma: 40}"),
      "b.yaml"));
  EXPECT_FALSE(tuned.mpc->offset_free);
  EXPECT_EQ(tuned.mpc->estimator, control::MpcEstimator::kalman);
  const control::MpcObserverSettings& o = tuned.mpc->observer;
  EXPECT_EQ(o.position_noise, 1.0e-4);
  EXPECT_EQ(o.orientation_noise, 2.0e-4);
  EXPECT_EQ(o.velocity_noise, 0.01);
  EXPECT_EQ(o.acceleration_noise, 0.5);
  EXPECT_EQ(o.force_rate, 10.0);
  EXPECT_EQ(o.moment_rate, 20.0);
  EXPECT_EQ(o.initial_velocity_sigma, 0.002);
  EXPECT_EQ(o.initial_force_sigma, 50.0);
  EXPECT_EQ(o.initial_moment_sigma, 40.0);

  struct Bad {
    std::string from, to, field;
    int line;
  };
  const std::vector<Bad> battery{
      {rate, rate + "\n    offset_free: maybe", "controllers.mpc.offset_free", 32},
      {rate, rate + "\n    estimator: ekf", "controllers.mpc.estimator", 32},
      {rate, rate + "\n    offset_free: true\n    estimator: none", "controllers.mpc.estimator",
       33},
      {rate, rate + "\n    kalman: {force_rate: 1}", "controllers.mpc.kalman", 32},
      {rate, rate + "\n    estimator: kalman\n    kalman: {position_noise: 0}",
       "controllers.mpc.kalman.position_noise", 33},
      {rate, rate + "\n    estimator: kalman\n    kalman: {force_rate: -1}",
       "controllers.mpc.kalman.force_rate", 33},
      {rate, rate + "\n    estimator: kalman\n    kalman: {gain: 1}", "controllers.mpc.kalman.gain",
       33},
  };
  int k = 0;
  for (const Bad& m : battery) {
    SCOPED_TRACE(m.to);
    const std::string path = write(edited(m.from, m.to), "bad" + std::to_string(k++) + ".yaml");
    try {
      load_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), m.field) << e.what();
      EXPECT_EQ(e.line(), m.line) << e.what();
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos);
      EXPECT_NE(what.find("got "), std::string::npos) << what;
      EXPECT_NE(what.find("expected "), std::string::npos) << what;
    }
  }
}

TEST_F(ScenarioFileTest, ADisturbanceAfterTheRunsEndIsRefused) {
  // hold 0: the run ends with the motion, 1.3 + sqrt(1.25)/0.3 = 5.027 s.
  const std::string no_hold = edited("  hold: 1.0", "  hold: 0");
  std::string late = no_hold;
  late.replace(late.find("  - start: 2.0"), 14, "  - start: 5.1");
  try {
    load_scenario(write(late));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "disturbances[0].start") << e.what();
    EXPECT_EQ(e.value(), "5.1 s");
    EXPECT_NE(e.expected().find("run's end at t = 5.02"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 11);
  }
  // Just before the end it still acts on the last samples, so it is accepted.
  std::string in_time = no_hold;
  in_time.replace(in_time.find("  - start: 2.0"), 14, "  - start: 5.0");
  EXPECT_DOUBLE_EQ(load_scenario(write(in_time)).simulation.disturbances[0].start, 5.0);
}

TEST_F(ScenarioFileTest, TheMpcVariantsAreReadAndDefaultToThePapersMpc) {
  const Scenario paper = load_scenario(write(kBase));
  ASSERT_TRUE(paper.mpc);
  const control::MpcSettings defaults;
  EXPECT_EQ(paper.mpc->prediction_model, control::MpcPredictionModel::lti);
  EXPECT_EQ(paper.mpc->tension_reference, control::MpcTensionReference::zero);
  EXPECT_EQ(paper.mpc->weight_tension_rate, 0.0);
  EXPECT_EQ(defaults.prediction_model, control::MpcPredictionModel::lti);
  EXPECT_EQ(defaults.tension_reference, control::MpcTensionReference::zero);
  EXPECT_EQ(defaults.weight_tension_rate, 0.0);
  const Scenario variant =
      load_scenario(write(edited("    max_tension_rate: 8.0e5",
                                 "    max_tension_rate: 8.0e5\n    model: ltv\n"
                                 "    tension_reference: static\n"
                                 "    weight_tension_rate: 2.5e-7")));
  ASSERT_TRUE(variant.mpc);
  EXPECT_EQ(variant.mpc->prediction_model, control::MpcPredictionModel::ltv);
  EXPECT_EQ(variant.mpc->tension_reference, control::MpcTensionReference::static_pose);
  EXPECT_EQ(variant.mpc->weight_tension_rate, 2.5e-7);
  // scenario.json echoes them (a study's folder says which MPC ran).
  const std::string echoed = scenario_json(variant, 5.0);
  EXPECT_NE(echoed.find("\"model\": \"ltv\""), std::string::npos) << echoed;
  EXPECT_NE(echoed.find("\"tension_reference\": \"static\""), std::string::npos) << echoed;
  EXPECT_NE(echoed.find("\"weight_tension_rate\": 2.5e-07"), std::string::npos) << echoed;
  const Scenario explicit_defaults =
      load_scenario(write(edited("    max_tension_rate: 8.0e5",
                                 "    max_tension_rate: 8.0e5\n    model: lti\n"
                                 "    tension_reference: zero\n"
                                 "    weight_tension_rate: 0")));
  EXPECT_EQ(explicit_defaults.mpc->prediction_model, control::MpcPredictionModel::lti);
  EXPECT_EQ(explicit_defaults.mpc->tension_reference, control::MpcTensionReference::zero);
  EXPECT_EQ(explicit_defaults.mpc->weight_tension_rate, 0.0);
}

TEST_F(ScenarioFileTest, OneHorizonRuleWithOneMessage) {
  // m = 8: at most 2000/8 = 250 steps; at least 2 (the pose one step ahead ignores τ₀).
  std::string expected;
  for (const char* bad : {"0", "1", "251", "500", "2.5", "-3"}) {
    SCOPED_TRACE(bad);
    const auto [field, text] =
        refusal(write(edited("    horizon: 20", std::string("    horizon: ") + bad)));
    EXPECT_EQ(field, "controllers.mpc.horizon");
    if (expected.empty()) expected = text;
    EXPECT_EQ(text, expected);
  }
  EXPECT_NE(expected.find("[2, 250]"), std::string::npos) << expected;
  EXPECT_EQ(load_scenario(write(edited("    horizon: 20", "    horizon: 2"))).mpc->horizon, 2);
  EXPECT_EQ(load_scenario(write(edited("    horizon: 20", "    horizon: 250"))).mpc->horizon, 250);
}

TEST_F(ScenarioFileTest, ATooLongRunNamesTheFieldThatMakesItLong) {
  // 1.118 m at 1e-4 m/s: about 11000 s, 1.1e7 samples at 1 ms.
  const std::string slow = write(edited("  max_velocity: 0.3", "  max_velocity: 1e-4"));
  try {
    load_scenario(slow);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "trajectory.max_velocity") << e.what();
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.value().rfind("1e-4, which makes a 11181.4 s run", 0), 0u) << e.what();
  }
  EXPECT_EQ(refusal(write(edited("  hold: 1.0", "  hold: 2000"))).first, "trajectory.hold");
  EXPECT_EQ(refusal(write(edited("  max_jerk: 1.0", "  max_jerk: 1e-9"))).first,
            "trajectory.max_jerk");
}

TEST_F(ScenarioFileTest, DivergenceBoundIsSettable) {
  const Scenario defaults = load_scenario(write(kBase));
  EXPECT_DOUBLE_EQ(defaults.simulation.divergence_translation, 1.0);
  EXPECT_DOUBLE_EQ(defaults.simulation.divergence_rotation, 1.0);
  const Scenario set =
      load_scenario(write(std::string(kBase) + "divergence: {translation: 0.25, rotation: 0.5}\n"));
  EXPECT_DOUBLE_EQ(set.simulation.divergence_translation, 0.25);
  EXPECT_DOUBLE_EQ(set.simulation.divergence_rotation, 0.5);
  EXPECT_EQ(refusal(write(std::string(kBase) + "divergence: {translation: 0}\n")).first,
            "divergence.translation");
  EXPECT_EQ(refusal(write(std::string(kBase) + "divergence: {angle: 1}\n")).first,
            "divergence.angle");
}

TEST_F(ScenarioFileTest, PidPlusFromANaturalFrequencyAndDampingRatio) {
  const std::string pid = "  pid_plus:\n    kp: 71400\n    ki: 71400\n    kd: 71400\n";
  const auto with = [&](const std::string& gains) {
    std::string text = kBase;
    text.replace(text.find(pid), pid.size(), "  pid_plus: " + gains + "\n");
    return write(text);
  };
  const Scenario sc = load_scenario(with("{natural_frequency: 2.0, damping_ratio: 0.7}"));
  ASSERT_TRUE(sc.pid_plus && sc.pid_plus_response);
  EXPECT_DOUBLE_EQ(sc.pid_plus_response->integral_ratio, 0.1);  // the default
  // The same conversion as the library's, at the trajectory's start pose.
  const control::PidPlusGains expected = control::pid_plus_gains_for_response(
      *sc.robot, model::PlatformPose::from_vector(sc.trajectory.start), *sc.pid_plus_response);
  EXPECT_EQ(sc.pid_plus->kp, expected.kp);
  EXPECT_EQ(sc.pid_plus->ki, expected.ki);
  EXPECT_EQ(sc.pid_plus->kd, expected.kd);

  // Too fast for 1 ms: the fastest pole passes 2/T; the message gives the largest that fits.
  const auto [fast_field, fast_expected] =
      refusal(with("{natural_frequency: 20.0, damping_ratio: 0.7}"));
  EXPECT_EQ(fast_field, "controllers.pid_plus.natural_frequency");
  EXPECT_NE(fast_expected.find("at most "), std::string::npos) << fast_expected;
  EXPECT_EQ(
      refusal(with("{natural_frequency: 2.0, damping_ratio: 0.5, integral_ratio: 1.0}")).first,
      "controllers.pid_plus.integral_ratio");  // r must stay below 2ζ
  EXPECT_EQ(refusal(with("{natural_frequency: 2.0, damping_ratio: 0.7, kp: 1}")).first,
            "controllers.pid_plus.kp");  // one form or the other
  EXPECT_EQ(refusal(with("{natural_frequency: 2.0}")).first, "controllers.pid_plus.damping_ratio");
}

TEST_F(ScenarioFileTest, ErrorsInsideTheRobotFileNameTheRobotFile) {
  const fs::path robot = root_ / "robots" / "robot.yaml";
  std::string text;
  {
    std::ifstream in(robot);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("mass: 1000.0"), 12, "mass: -1");
  std::ofstream(robot) << text;
  try {
    load_scenario(write(kBase));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "platform.mass") << e.what();
    EXPECT_TRUE(fs::equivalent(e.file(), robot)) << e.what();
  }
}

TEST_F(ScenarioFileTest, MissingOrEmptyScenarioFile) {
  const std::string missing = (root_ / "scenarios" / "none.yaml").string();
  try {
    load_scenario(missing);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
  }
  EXPECT_THROW(load_scenario(write("")), InputError);
  EXPECT_THROW(load_scenario(write("- 1\n- 2\n")), InputError);
}

}  // namespace
}  // namespace cdpr::io
