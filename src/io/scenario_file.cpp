// Scenario files (contract: ../shared/spec/interfaces.md "Scenario file"). Every field is read
// and range-checked here, so a run never starts from a half-valid file; the robot file is
// delegated to load_robot and keeps its own name in its errors.
#include "cdpr/io/scenario_file.hpp"

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "cdpr/io/robot_file.hpp"
#include "plant_file.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

using namespace detail;

constexpr long long kMaxHorizon = 10000;  // beyond this the dense MPC QP is not meaningful
// The MPC's dense QP has m·horizon variables and two n×n matrices: 2000 variables is 64 MB.
constexpr long long kMaxMpcVariables = 2000;
// The record and timeseries.csv hold every control sample (about 1 kB each with the CSV text).
constexpr double kMaxControlSamples = 1e6;

// A gain: one number (that value on the whole diagonal) or a list of `n` numbers (the
// diagonal), every entry ≥ lower (> lower when strict).
VectorX read_gain(const YAML::Node& node, const std::string& field, const std::string& file,
                  Eigen::Index n, double lower, bool strict, const std::string& unit,
                  const std::string& size_meaning) {
  const std::string bound = std::string(strict ? "> " : ">= ") + format_number(lower);
  const std::string expected = "a number " + bound + " or a list of " + std::to_string(n) +
                               " numbers " + bound + " (" + size_meaning + "; " + unit + ")";
  if (node.IsScalar())
    return VectorX::Constant(n, read_number_at_least(node, field, file, lower, strict, unit));
  if (!node.IsSequence() || static_cast<Eigen::Index>(node.size()) != n)
    fail(node, field, expected, file);
  VectorX v(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto index = static_cast<std::size_t>(i);
    v[i] = read_number_at_least(node[index], index_path(field, index), file, lower, strict, unit);
  }
  return v;
}

Vector6 read_gain6(const YAML::Node& node, const std::string& field, const std::string& file,
                   double lower, bool strict, const std::string& unit) {
  return read_gain(node, field, file, 6, lower, strict, unit, "one per pose coordinate");
}

double read_positive(const YAML::Node& map, std::string_view key, const std::string& path,
                     const std::string& file, const std::string& unit) {
  const std::string field = child_path(path, key);
  const YAML::Node node = require(map, key, path, file, "a finite number > 0 (" + unit + ")");
  return read_number_at_least(node, field, file, 0.0, true, unit);
}

// The robot path as written, resolved against `base_dir` (absolute paths stay).
std::string resolve_robot_path(const YAML::Node& node, const std::string& scenario_path,
                               const std::string& base_dir) {
  const std::string written = read_string(node, "robot", scenario_path);
  if (written.empty())
    fail(node, "robot", "an empty path", "the path of a robot file (YAML)", scenario_path);
  if (written.find('\0') != std::string::npos)
    fail(node, "robot", "a path with a NUL byte", "the path of a robot file (YAML)", scenario_path);
  const std::filesystem::path robot(written);
  const std::filesystem::path resolved =
      robot.is_absolute() ? robot : std::filesystem::path(base_dir) / robot;
  return resolved.lexically_normal().string();
}

// The trajectory must be one LineTrajectory accepts, with a finite duration that the run can
// record: a config it refuses (huge distances overflow the profile) is the file's error.
void check_trajectory(const YAML::Node& node, const trajectory::LineTrajectoryConfig& config,
                      double control_period, const std::string& file) {
  double duration = 0.0;
  try {
    duration = trajectory::LineTrajectory(config).duration();
  } catch (const ArgumentError& error) {
    fail(node, "trajectory", std::string("a trajectory it cannot plan (") + error.what() + ")",
         "finite poses and limits giving a finite motion", file);
  }
  if (!std::isfinite(duration))
    fail(node, "trajectory", "a motion of non-finite duration",
         "limits giving a finite motion time", file);
  const double samples = duration / control_period;
  if (!(samples <= kMaxControlSamples))
    fail(node, "control_period",
         format_number(control_period) + " s for a " + format_number(duration) + " s run (" +
             format_number(std::floor(samples)) + " samples)",
         "at most " + format_number(kMaxControlSamples) +
             " control samples (trajectory duration / control_period)",
         file);
}

trajectory::LineTrajectoryConfig read_trajectory(const YAML::Node& node, const std::string& file) {
  const std::string path = "trajectory";
  check_keys(node,
             {"start", "goal", "max_velocity", "max_acceleration", "max_jerk", "hold",
              "max_angular_velocity", "max_angular_acceleration", "max_angular_jerk"},
             path, file);
  trajectory::LineTrajectoryConfig c;
  const std::string pose_text = "a list of 6 finite numbers [x y z roll pitch yaw] (m, rad)";
  c.start = read_vector6(require(node, "start", path, file, pose_text), "trajectory.start", file);
  c.goal = read_vector6(require(node, "goal", path, file, pose_text), "trajectory.goal", file);
  c.limits.max_velocity = read_positive(node, "max_velocity", path, file, "m/s");
  c.limits.max_acceleration = read_positive(node, "max_acceleration", path, file, "m/s^2");
  c.limits.max_jerk = read_positive(node, "max_jerk", path, file, "m/s^3");
  if (const YAML::Node hold = optional(node, "hold"); hold.IsDefined())
    c.hold = read_number_at_least(hold, "trajectory.hold", file, 0.0, false, "s");

  // The limits of a pure rotation: all three or none (then the linear limits' numbers apply).
  const YAML::Node w = optional(node, "max_angular_velocity");
  const YAML::Node dw = optional(node, "max_angular_acceleration");
  const YAML::Node ddw = optional(node, "max_angular_jerk");
  const int given = static_cast<int>(w.IsDefined()) + static_cast<int>(dw.IsDefined()) +
                    static_cast<int>(ddw.IsDefined());
  if (given > 0 && given < 3) {
    const char* missing = !w.IsDefined()    ? "max_angular_velocity"
                          : !dw.IsDefined() ? "max_angular_acceleration"
                                            : "max_angular_jerk";
    fail(node, child_path(path, missing), "nothing",
         "all three angular limits or none (they go together)", file);
  }
  if (given == 3) {
    c.rotation_limits.max_velocity =
        read_positive(node, "max_angular_velocity", path, file, "rad/s");
    c.rotation_limits.max_acceleration =
        read_positive(node, "max_angular_acceleration", path, file, "rad/s^2");
    c.rotation_limits.max_jerk = read_positive(node, "max_angular_jerk", path, file, "rad/s^3");
  }
  return c;
}

std::vector<sim::Disturbance> read_disturbances(const YAML::Node& node, const std::string& file) {
  std::vector<sim::Disturbance> out;
  if (node.IsNull()) return out;  // "disturbances:" with nothing: none
  if (!node.IsSequence())
    fail(node, "disturbances", "a list of {start, duration, wrench} maps", file);
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = index_path("disturbances", i);
    const YAML::Node item = node[i];
    check_keys(item, {"start", "duration", "wrench"}, path, file);
    sim::Disturbance d;
    const YAML::Node start = require(item, "start", path, file, "a finite number >= 0 (s)");
    d.start = read_number_at_least(start, child_path(path, "start"), file, 0.0, false, "s");
    d.duration = read_positive(item, "duration", path, file, "s");
    const YAML::Node wrench =
        require(item, "wrench", path, file, "a list of 6 finite numbers [N N N N*m N*m N*m]");
    d.wrench = read_vector6(wrench, child_path(path, "wrench"), file);
    out.push_back(d);
  }
  return out;
}

control::PidPlusGains read_pid_plus(const YAML::Node& node, const std::string& file,
                                    Eigen::Index cables) {
  const std::string path = "controllers.pid_plus";
  check_keys(node, {"kp", "ki", "kd"}, path, file);
  const std::string per_cable = "one per cable, m = " + std::to_string(cables);
  auto gain = [&](std::string_view key, const std::string& unit) {
    const YAML::Node n =
        require(node, key, path, file,
                "a number >= 0 or a list of " + std::to_string(cables) + " (" + unit + ")");
    return read_gain(n, child_path(path, key), file, cables, 0.0, false, unit, per_cable);
  };
  control::PidPlusGains g;
  g.kp = gain("kp", "N/m");
  g.ki = gain("ki", "N/(m*s)");
  g.kd = gain("kd", "N*s/m");
  return g;
}

control::SlidingModeGains read_smc(const YAML::Node& node, const std::string& file) {
  const std::string path = "controllers.smc";
  check_keys(node, {"ce", "cd", "q", "k", "boundary_translation", "boundary_rotation"}, path, file);
  auto gain = [&](std::string_view key, const std::string& unit) {
    const YAML::Node n =
        require(node, key, path, file, "a number >= 0 or a list of 6 (" + unit + ")");
    return read_gain6(n, child_path(path, key), file, 0.0, false, unit);
  };
  control::SlidingModeGains g;
  g.ce = gain("ce", "s");
  g.cd = gain("cd", "1/s");
  g.q = gain("q", "1/s^2");
  g.k = gain("k", "m/s^2, rad/s^2");
  // sat(s/Δ) divides by the boundary widths.
  g.boundary_translation = read_positive(node, "boundary_translation", path, file, "m");
  g.boundary_rotation = read_positive(node, "boundary_rotation", path, file, "rad");
  return g;
}

control::MpcSettings read_mpc(const YAML::Node& node, const std::string& file) {
  const std::string path = "controllers.mpc";
  check_keys(node,
             {"horizon", "weight_pose", "weight_velocity", "weight_tension", "max_tension_rate"},
             path, file);
  control::MpcSettings s;
  const std::string horizon_text = "an integer in [1, " + std::to_string(kMaxHorizon) + "] (steps)";
  const YAML::Node horizon = require(node, "horizon", path, file, horizon_text);
  const std::string horizon_field = child_path(path, "horizon");
  long long steps = 0;
  try {
    steps = read_integer(horizon, horizon_field, file);
  } catch (const InputError&) {
    fail(horizon, horizon_field, horizon_text, file);
  }
  if (steps < 1 || steps > kMaxHorizon) fail(horizon, horizon_field, horizon_text, file);
  s.horizon = static_cast<int>(steps);
  s.weight_pose =
      read_gain6(require(node, "weight_pose", path, file, "a number > 0 or a list of 6"),
                 child_path(path, "weight_pose"), file, 0.0, true, "on pose errors");
  s.weight_velocity =
      read_gain6(require(node, "weight_velocity", path, file, "a number >= 0 or a list of 6"),
                 child_path(path, "weight_velocity"), file, 0.0, false, "on velocity errors");
  s.weight_tension = read_positive(node, "weight_tension", path, file, "1/N^2");
  s.max_tension_rate = read_positive(node, "max_tension_rate", path, file, "N/s");
  return s;
}

Scenario parse_root(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  if (!root.IsDefined() || root.IsNull())
    throw InputError("", "an empty document",
                     "a scenario (a map with keys robot, control_period, trajectory, ...)", file,
                     1);
  check_keys(root,
             {"robot", "control_period", "trajectory", "disturbances", "controllers",
              "tension_distribution", "plant"},
             "", file);
  Scenario sc;
  sc.path = file;

  const YAML::Node robot = require(root, "robot", "", file, "the path of a robot file (YAML)");
  sc.robot_path = resolve_robot_path(robot, file, base_dir);
  // A missing robot file is the scenario's error (the path is written there); errors inside
  // the robot file name the robot file.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(sc.robot_path, ec))
    fail(robot, "robot",
         describe(robot) + " (" + sc.robot_path +
             (std::filesystem::exists(sc.robot_path, ec) ? ", not a file)" : ", no such file)"),
         "an existing robot file (YAML), relative to the scenario's folder", file);

  const YAML::Node period = require(root, "control_period", "", file, "a finite number > 0 (s)");
  sc.simulation.control_period =
      read_number_at_least(period, "control_period", file, 0.0, true, "s");

  const YAML::Node trajectory_node =
      require(root, "trajectory", "", file, "a map with start, goal, max_velocity, ...");
  sc.trajectory = read_trajectory(trajectory_node, file);
  check_trajectory(trajectory_node, sc.trajectory, sc.simulation.control_period, file);
  if (const YAML::Node d = optional(root, "disturbances"); d.IsDefined())
    sc.simulation.disturbances = read_disturbances(d, file);

  if (const YAML::Node t = optional(root, "tension_distribution"); t.IsDefined()) {
    check_keys(t, {"wrench_weights"}, "tension_distribution", file);
    const YAML::Node w = require(t, "wrench_weights", "tension_distribution", file,
                                 "a number > 0 or a list of 6 numbers > 0");
    sc.tension.wrench_weights =
        read_gain6(w, "tension_distribution.wrench_weights", file, 0.0, true, "P of eq. 9");
  }

  // Loaded before the controllers: the PID+ gains need the number of cables m.
  sc.robot = std::make_shared<const model::RobotModel>(load_robot(sc.robot_path));
  if (const YAML::Node p = optional(root, "plant"); p.IsDefined())
    sc.plant = read_plant(p, file, base_dir, *sc.robot, sc.plant_robot_path);

  if (const YAML::Node c = optional(root, "controllers"); c.IsDefined()) {
    check_keys(c, {"pid_plus", "smc", "mpc"}, "controllers", file);
    if (const YAML::Node n = optional(c, "pid_plus"); n.IsDefined())
      sc.pid_plus = read_pid_plus(n, file, sc.robot->num_cables());
    if (const YAML::Node n = optional(c, "smc"); n.IsDefined()) sc.smc = read_smc(n, file);
    if (const YAML::Node n = optional(c, "mpc"); n.IsDefined()) {
      sc.mpc = read_mpc(n, file);
      const long long cables = sc.robot->num_cables();
      if (sc.mpc->horizon * cables > kMaxMpcVariables) {
        const YAML::Node horizon = optional(n, "horizon");
        fail(horizon, "controllers.mpc.horizon",
             "an integer in [1, " + std::to_string(kMaxMpcVariables / cables) + "] for m = " +
                 std::to_string(cables) + " cables (the dense MPC QP has m*horizon variables, " +
                 "at most " + std::to_string(kMaxMpcVariables) + ")",
             file);
      }
    }
  }
  return sc;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const std::string text = read_text_file(path, "scenario file (YAML)");
  return parse_scenario(text, path, std::filesystem::path(path).parent_path().string());
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& file_name,
                        const std::string& base_dir) {
  return guard_yaml(file_name, [&] {
    return parse_root(parse_document(yaml_text, file_name), file_name, base_dir);
  });
}

}  // namespace cdpr::io
