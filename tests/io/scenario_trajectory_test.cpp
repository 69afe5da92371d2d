// The trajectory block's other forms: waypoints (two of them = today's line, bit for bit) and a
// recorded CSV (one-line errors for unsorted times, NaN, too few rows; refused beyond its bounds).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/trajectory_csv.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

namespace fs = std::filesystem;

const std::string kRobot = cdpr::test::example_robot();

std::string scenario_with(const std::string& trajectory_block) {
  return "robot: " + kRobot + "\ncontrol_period: 0.001\ntrajectory:\n" + trajectory_block +
         "controllers:\n  smc: {ce: 2.0e-3, cd: 36, q: 40, k: 0.2, boundary_translation: 6.0e-4, "
         "boundary_rotation: 0.5}\n";
}

const std::string kBounds = "  max_velocity: 0.3\n  max_acceleration: 0.3\n  max_jerk: 1.0\n";

std::string error_of(const std::string& yaml, const std::string& dir = ".") {
  try {
    (void)parse_scenario(yaml, "s.yaml", dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

std::string csv_error(const std::string& text) {
  try {
    (void)parse_trajectory_csv(text, "task.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(ScenarioTrajectory, TwoWaypointsAreTodaysLineBitForBit) {
  const Scenario line = parse_scenario(
      scenario_with("  start: [2.0, -1.0, 4.0, 0, 0, 0.1]\n  goal: [2.0, 0.0, 4.5, 0, 0.05, 0]\n" +
                    kBounds + "  hold: 1.0\n"),
      "a.yaml", ".");
  const Scenario two = parse_scenario(
      scenario_with("  waypoints: [[2.0, -1.0, 4.0, 0, 0, 0.1], [2.0, 0.0, 4.5, 0, 0.05, 0]]\n" +
                    kBounds + "  hold: 1.0\n"),
      "b.yaml", ".");
  ASSERT_TRUE(line.reference && two.reference);
  EXPECT_EQ(two.trajectory.start, line.trajectory.start);
  EXPECT_EQ(two.trajectory.goal, line.trajectory.goal);
  EXPECT_EQ(two.reference->duration(), line.reference->duration());
  const trajectory::LineTrajectory today(line.trajectory);
  for (int i = 0; i <= 700; ++i) {
    const double t = line.reference->duration() * i / 600.0;
    const trajectory::TrajectorySample a = today.sample(t), b = two.reference->sample(t);
    EXPECT_TRUE(a.pose == b.pose && a.velocity == b.velocity && a.acceleration == b.acceleration &&
                a.rotation == b.rotation)
        << "t " << t;
  }
}

TEST(ScenarioTrajectory, WaypointsPassThroughEveryPose) {
  const Scenario s = parse_scenario(
      scenario_with(
          "  waypoints: [[2, -1, 4, 0, 0, 0], [2, 0, 4.5, 0, 0, 0], [1.5, 0, 4, 0, 0, 0]]\n" +
          kBounds),
      "w.yaml", ".");
  ASSERT_EQ(s.waypoints.size(), 3U);
  const std::vector<double> arrivals = s.reference->knot_times();
  ASSERT_EQ(arrivals.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) {
    const trajectory::TrajectorySample at = s.reference->sample(arrivals[k]);
    EXPECT_LT((at.pose - s.waypoints[k]).norm(), 1e-12) << k;
    EXPECT_EQ(at.velocity.norm(), 0.0) << k;
  }
}

TEST(ScenarioTrajectory, WaypointErrorsNameTheField) {
  EXPECT_NE(error_of(scenario_with("  waypoints: [[2, -1, 4, 0, 0, 0]]\n" + kBounds))
                .find("trajectory.waypoints: got a list of 1 item"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_with("  waypoints: [[2, -1, 4, 0, 0, 0], [2, 0, 4, 0, .nan, 0]]\n" +
                                   kBounds))
                .find("trajectory.waypoints[1][4]"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_with("  start: [2, -1, 4, 0, 0, 0]\n  waypoints: [[2, -1, 4, 0, 0, "
                                   "0], [2, 0, 4, 0, 0, 0]]\n" +
                                   kBounds))
                .find("expected exactly one way to give the path"),
            std::string::npos);
}

TEST(ScenarioTrajectory, CsvErrorsAreOneLineWithFileLineAndColumn) {
  const std::string header = "t,x,y,z,roll,pitch,yaw\n";
  EXPECT_EQ(csv_error(header + "0,2,-1,4,0,0,0\n1,2,0,4,0,0,0\n0.5,2,0,4,0,0,0\n"),
            "task.csv:4: t: got 0.5; expected a time after the previous row's t = 1 s (line 3): "
            "times must strictly increase");
  EXPECT_EQ(csv_error(header + "0,2,-1,4,0,0,0\n1,2,nan,4,0,0,0\n"),
            "task.csv:3: y: got nan; expected a finite number (m)");
  EXPECT_EQ(csv_error(header + "0,2,-1,4,0,0,0\n"),
            "task.csv:2: rows: got 1 data rows; expected at least 2 timed poses after the header");
  EXPECT_EQ(csv_error("time,x,y,z\n0,1,2,3\n"),
            "task.csv:1: header: got time,x,y,z; expected the header t,x,y,z,roll,pitch,yaw");
  EXPECT_EQ(
      csv_error(header + "0,2,-1,4,0,0\n"),
      "task.csv:2: row: got 6 values; expected 7 comma-separated numbers t,x,y,z,roll,pitch,yaw");
  EXPECT_EQ(csv_error(""),
            "task.csv:1: header: got nothing; expected the header t,x,y,z,roll,pitch,yaw");
  // Comments and blank lines are skipped; CRLF files read.
  EXPECT_EQ(parse_trajectory_csv("# recorded\r\n" + header + "\n0,2,-1,4,0,0,0\r\n1,2,0,4,0,0,0\n")
                .size(),
            2U);
}

class CsvScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cdpr_csv_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string dir() const { return dir_.string(); }
  void write_csv(const std::string& text) { std::ofstream(dir_ / "task.csv") << text; }
  fs::path dir_;
};

TEST_F(CsvScenario, LoadsAndChecksTheBounds) {
  write_csv("t,x,y,z,roll,pitch,yaw\n10,2,-1,4,0,0,0\n16,2,-0.6,4.2,0,0,0.05\n22,2,0,4.5,0,0,0\n");
  const Scenario s = parse_scenario(scenario_with("  csv: task.csv\n" + kBounds + "  hold: 0.5\n"),
                                    "s.yaml", dir());
  EXPECT_EQ(s.trajectory_csv, (dir_ / "task.csv").lexically_normal().string());
  EXPECT_DOUBLE_EQ(s.reference->duration(), 12.5);  // times shifted to start at 0, then the hold
  EXPECT_LT((s.reference->sample(6.0).pose.head<3>() - Vector3(2, -0.6, 4.2)).norm(), 1e-12);

  // The same task in 0.4 s per leg is faster than the bounds allow: refused with where and why.
  write_csv("t,x,y,z,roll,pitch,yaw\n0,2,-1,4,0,0,0\n0.4,2,-0.6,4.2,0,0,0\n0.8,2,0,4.5,0,0,0\n");
  const std::string error = error_of(scenario_with("  csv: task.csv\n" + kBounds), dir());
  EXPECT_NE(error.find("s.yaml:4: trajectory.max_velocity: got "), std::string::npos) << error;
  EXPECT_NE(error.find("m/s at t = "), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);

  // Errors inside the CSV name the CSV.
  write_csv("t,x,y,z,roll,pitch,yaw\n0,2,-1,4,0,0,0\n");
  EXPECT_NE(error_of(scenario_with("  csv: task.csv\n" + kBounds), dir()).find("task.csv:2: rows"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_with("  csv: missing.csv\n" + kBounds), dir())
                .find("trajectory.csv: got missing.csv"),
            std::string::npos);
}

}  // namespace
}  // namespace cdpr::io
