// The `trajectory` block of a scenario file: a line (start/goal), waypoints or a recorded CSV.
#include "scenario_trajectory.hpp"

#include <cmath>
#include <filesystem>
#include <utility>

#include "cdpr/io/scenario_limits.hpp"
#include "cdpr/io/trajectory_csv.hpp"
#include "cdpr/trajectory/sampled_trajectory.hpp"
#include "cdpr/trajectory/waypoint_trajectory.hpp"

namespace cdpr::io::detail {
namespace {

// The record and timeseries.csv hold every control sample (about 1 kB each with the CSV text).
constexpr double kMaxControlSamples = kMaxRunControlSamples;  // one limit for files and edits
constexpr int kMaxWaypoints = 10000;
// The CSV's interpolation may exceed a bound by this relative amount (rounding of recorded data).
constexpr double kBoundTolerance = 1e-9;

const std::string kPoseText = "a list of 6 finite numbers [x y z roll pitch yaw] (m, rad)";

// The trajectory field whose limit sets the run's length: the one whose tenfold value shortens
// the run most (the hold when it is longer than the motion). A too-long run is that field's
// error, so the message names what the user must change. `motion_of` plans the same form of
// trajectory with other bounds and returns its motion time (without the hold).
template <class MotionOf>
std::string longest_run_field(const trajectory::LineTrajectoryConfig& config, double motion,
                              MotionOf&& motion_of) {
  if (config.hold > motion) return "trajectory.hold";
  struct Candidate {
    const char* field;
    double trajectory::ProfileLimits::*limit;
    bool rotation;
  };
  const Candidate candidates[] = {
      {"trajectory.max_velocity", &trajectory::ProfileLimits::max_velocity, false},
      {"trajectory.max_acceleration", &trajectory::ProfileLimits::max_acceleration, false},
      {"trajectory.max_jerk", &trajectory::ProfileLimits::max_jerk, false},
      {"trajectory.max_angular_velocity", &trajectory::ProfileLimits::max_velocity, true},
      {"trajectory.max_angular_acceleration", &trajectory::ProfileLimits::max_acceleration, true},
      {"trajectory.max_angular_jerk", &trajectory::ProfileLimits::max_jerk, true},
  };
  std::string best = "trajectory.max_velocity";
  double best_motion = motion;
  for (const Candidate& c : candidates) {
    trajectory::LineTrajectoryConfig faster = config;
    trajectory::ProfileLimits& limits = c.rotation ? faster.rotation_limits : faster.limits;
    if (c.rotation && limits.max_velocity == 0.0) continue;  // unset: the linear limits apply
    limits.*c.limit *= 10.0;
    double shorter = motion;
    try {
      shorter = motion_of(faster);
    } catch (const ArgumentError&) {
      continue;
    }
    if (shorter < best_motion) best = c.field, best_motion = shorter;
  }
  return best;
}

// A finished reference must have a finite duration that the run can record. A run that is too
// long names the field to change: for planned forms (line, waypoints) the bound or hold that
// sets its length (`motion_of` re-plans with other bounds), for a recorded CSV the recording.
template <class MotionOf>
void check_duration(const YAML::Node& node, const trajectory::LineTrajectoryConfig& config,
                    double duration, double control_period, const std::string& file,
                    bool recorded, MotionOf&& motion_of) {
  if (!std::isfinite(duration))
    fail(node, "trajectory", "a motion of non-finite duration",
         "limits giving a finite motion time", file);
  const double samples = duration / control_period;
  if (samples <= kMaxControlSamples) return;
  const std::string field =
      recorded ? std::string(config.hold > duration - config.hold ? "trajectory.hold"
                                                                  : "trajectory.csv")
               : longest_run_field(config, duration - config.hold, motion_of);
  const std::string key = field.substr(field.find('.') + 1);
  const YAML::Node at = optional(node, key);
  fail(at.IsDefined() ? at : node, field,
       describe(at) + ", which makes a " + rounded(duration) + " s run (" +
           format_number(std::floor(samples)) + " control samples at control_period " +
           format_number(control_period) + " s)",
       "a value giving at most " + format_number(kMaxControlSamples) +
           " control samples (raise a limit, shorten the hold, or lengthen control_period)",
       file);
}

// Builds a planned reference; one the planner refuses (huge distances overflow the profile) is
// the file's error.
template <class Make>
std::shared_ptr<const trajectory::Trajectory> plan(const YAML::Node& node, const std::string& file,
                                                   Make&& make) {
  try {
    return std::forward<Make>(make)();
  } catch (const ArgumentError& error) {
    fail(node, "trajectory", std::string("a trajectory it cannot plan (") + error.what() + ")",
         "finite poses and limits giving a finite motion", file);
  }
}

std::vector<PoseVector> read_waypoints(const YAML::Node& node, const std::string& file) {
  const std::string expected =
      "a list of 2 to " + std::to_string(kMaxWaypoints) + " poses, each " + kPoseText;
  if (!node.IsSequence() || node.size() < 2 || node.size() > kMaxWaypoints)
    fail(node, "trajectory.waypoints", expected, file);
  std::vector<PoseVector> out;
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(read_vector6(node[i], index_path("trajectory.waypoints", i), file));
  return out;
}

std::string resolve_relative(const std::string& written, const std::string& base_dir) {
  const std::filesystem::path p(written);
  return (p.is_absolute() ? p : std::filesystem::path(base_dir) / p).lexically_normal().string();
}

// The recorded trajectory's interpolation must respect every bound the user gives.
void check_bounds(const YAML::Node& node, const trajectory::SampledTrajectory& reference,
                  const trajectory::LineTrajectoryConfig& bounds, bool angular_given,
                  const std::string& csv_path, const std::string& file) {
  const trajectory::PeakRates peak = reference.peak_rates();
  struct Check {
    const char* key;
    double value, time, limit;
    const char* unit;
  };
  const Check checks[] = {
      {"max_velocity", peak.linear_velocity, peak.linear_velocity_time, bounds.limits.max_velocity,
       "m/s"},
      {"max_acceleration", peak.linear_acceleration, peak.linear_acceleration_time,
       bounds.limits.max_acceleration, "m/s^2"},
      {"max_jerk", peak.linear_jerk, peak.linear_jerk_time, bounds.limits.max_jerk, "m/s^3"},
      {"max_angular_velocity", peak.angular_velocity, peak.angular_velocity_time,
       bounds.rotation_limits.max_velocity, "rad/s"},
      {"max_angular_acceleration", peak.angular_acceleration, peak.angular_acceleration_time,
       bounds.rotation_limits.max_acceleration, "rad/s^2"},
      {"max_angular_jerk", peak.angular_jerk, peak.angular_jerk_time,
       bounds.rotation_limits.max_jerk, "rad/s^3"},
  };
  for (std::size_t i = 0; i < std::size(checks); ++i) {
    const Check& c = checks[i];
    if (i >= 3 && !angular_given) break;
    if (c.value > c.limit * (1.0 + kBoundTolerance))
      fail(node, child_path("trajectory", c.key),
           csv_path + " interpolated reaches " + format_number(c.value) + " " + c.unit +
               " at t = " + format_number(c.time) + " s",
           "a recorded trajectory within " + format_number(c.limit) + " " + c.unit +
               " (slow it down, or raise the bound)",
           file);
  }
}

std::shared_ptr<const trajectory::Trajectory> read_csv_reference(
    const YAML::Node& csv, const std::string& file, const std::string& base_dir,
    const trajectory::LineTrajectoryConfig& bounds, bool angular_given, std::string& csv_path,
    trajectory::LineTrajectoryConfig& line) {
  const std::string written = read_string(csv, "trajectory.csv", file);
  if (written.empty() || written.find('\0') != std::string::npos)
    fail(csv, "trajectory.csv", "the path of a CSV file t,x,y,z,roll,pitch,yaw", file);
  csv_path = resolve_relative(written, base_dir);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(csv_path, ec))
    fail(csv, "trajectory.csv", describe(csv) + " (" + csv_path + ", no such file)",
         "an existing CSV file, relative to the scenario's folder", file);
  // Errors inside the CSV name the CSV file and its line.
  std::vector<trajectory::TimedPose> rows = load_trajectory_csv(csv_path);
  line.start = rows.front().pose;
  line.goal = rows.back().pose;
  auto reference =
      std::make_shared<const trajectory::SampledTrajectory>(std::move(rows), bounds.hold);
  check_bounds(csv, *reference, bounds, angular_given, csv_path, file);
  return reference;
}

}  // namespace

ScenarioTrajectory read_scenario_trajectory(const YAML::Node& node, const std::string& file,
                                            const std::string& base_dir, double control_period) {
  const std::string path = "trajectory";
  check_keys(node,
             {"start", "goal", "waypoints", "csv", "max_velocity", "max_acceleration", "max_jerk",
              "hold", "max_angular_velocity", "max_angular_acceleration", "max_angular_jerk"},
             path, file);
  ScenarioTrajectory out;
  trajectory::LineTrajectoryConfig& c = out.line;

  const YAML::Node waypoints = optional(node, "waypoints");
  const YAML::Node csv = optional(node, "csv");
  const YAML::Node start = optional(node, "start");
  const YAML::Node goal = optional(node, "goal");
  const int forms = static_cast<int>(waypoints.IsDefined()) + static_cast<int>(csv.IsDefined()) +
                    static_cast<int>(start.IsDefined() || goal.IsDefined());
  if (forms > 1)
    fail(node, path, "more than one of start/goal, waypoints, csv",
         "exactly one way to give the path: start and goal, waypoints, or csv", file);
  if (!waypoints.IsDefined() && !csv.IsDefined()) {
    c.start = read_vector6(require(node, "start", path, file, kPoseText), "trajectory.start", file);
    c.goal = read_vector6(require(node, "goal", path, file, kPoseText), "trajectory.goal", file);
  }
  if (waypoints.IsDefined()) {
    out.waypoints = read_waypoints(waypoints, file);
    c.start = out.waypoints.front();
    c.goal = out.waypoints.back();
  }

  const auto positive = [&](std::string_view key, const std::string& unit) {
    const YAML::Node n = require(node, key, path, file, "a finite number > 0 (" + unit + ")");
    return read_number_at_least(n, child_path(path, key), file, 0.0, true, unit);
  };
  c.limits.max_velocity = positive("max_velocity", "m/s");
  c.limits.max_acceleration = positive("max_acceleration", "m/s^2");
  c.limits.max_jerk = positive("max_jerk", "m/s^3");
  if (const YAML::Node hold = optional(node, "hold"); hold.IsDefined())
    c.hold = read_number_at_least(hold, "trajectory.hold", file, 0.0, false, "s");

  // The limits of a pure rotation (or, for a CSV, of every rotation): all three or none.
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
    c.rotation_limits.max_velocity = positive("max_angular_velocity", "rad/s");
    c.rotation_limits.max_acceleration = positive("max_angular_acceleration", "rad/s^2");
    c.rotation_limits.max_jerk = positive("max_angular_jerk", "rad/s^3");
  }

  const auto waypoint_config = [&](const trajectory::LineTrajectoryConfig& bounds) {
    trajectory::WaypointTrajectoryConfig config;
    config.waypoints = out.waypoints;
    config.limits = bounds.limits;
    config.rotation_limits = bounds.rotation_limits;
    config.hold = bounds.hold;
    return config;
  };
  // The motion time (without the hold) of the same form planned with other bounds.
  const auto motion_of = [&](const trajectory::LineTrajectoryConfig& bounds) {
    if (waypoints.IsDefined())
      return trajectory::WaypointTrajectory(waypoint_config(bounds)).duration() - bounds.hold;
    return trajectory::LineTrajectory(bounds).motion_duration();
  };
  if (csv.IsDefined()) {
    out.reference = read_csv_reference(csv, file, base_dir, c, given == 3, out.csv_path, c);
  } else if (waypoints.IsDefined()) {
    out.reference = plan(node, file, [&] {
      return std::make_shared<const trajectory::WaypointTrajectory>(waypoint_config(c));
    });
  } else {
    out.reference =
        plan(node, file, [&] { return std::make_shared<const trajectory::LineTrajectory>(c); });
  }
  check_duration(node, c, out.reference->duration(), control_period, file, csv.IsDefined(),
                 motion_of);
  return out;
}

}  // namespace cdpr::io::detail
