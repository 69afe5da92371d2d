// Scenario files (contract: docs/interfaces.md "Scenario file"). Every field is read
// and range-checked here, so a run never starts from a half-valid file; the robot file is
// delegated to load_robot and keeps its own name in its errors.
#include "cdpr/io/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>

#include "cdpr/control/pid_plus_tuning.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/scenario_limits.hpp"
#include "plant_file.hpp"
#include "scenario_trajectory.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

using namespace detail;

namespace {
// A computed number in a message: 5 significant digits (16916.911964976898 → 16917).
std::string significant(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.5g", value);
  return text;
}
}  // namespace

constexpr long long kMinHorizon = 2;  // see read_mpc; the rule is io/scenario_limits.hpp's
// A pole p of the sampled loop is stable for p·T < 2 (the tension held over T overshoots beyond).
constexpr double kMaxPolePeriodProduct = 2.0;
constexpr double kMaxControlPeriod = 1.0;  // s
// Controller gains and the tension distribution's weights: they multiply errors or wrenches
// (products up to ~1e4 N) inside the laws and QPs; far beyond the shipped values (PID+ 7e4, SMC
// 40, weights 1) yet far below an overflow of what they multiply.
constexpr double kMaxGain = 1e12;
// The MPC's weights multiply squared errors (m², rad², N²) in its QP: beyond these the gradient
// overflows (the paper's pose weight is 6e9, its tension weight 2e-5).
constexpr double kMaxMpcWeight = 1e13;

// A gain: one number (that value on the whole diagonal) or a list of `n` numbers (the
// diagonal), every entry ≥ lower (> lower when strict).
// Every entry also at most `upper` (infinity: no upper bound).
VectorX read_gain(const YAML::Node& node, const std::string& field, const std::string& file,
                  Eigen::Index n, double lower, bool strict, const std::string& unit,
                  const std::string& size_meaning, double upper = kMaxGain) {
  const bool bounded = std::isfinite(upper);
  const std::string bound = bounded ? std::string("in ") + (strict ? "(" : "[") +
                                          format_number(lower) + ", " + format_number(upper) + "]"
                                    : std::string(strict ? "> " : ">= ") + format_number(lower);
  const std::string expected = "a number " + bound + " or a list of " + std::to_string(n) +
                               " numbers " + bound + " (" + size_meaning + "; " + unit + ")";
  const auto entry = [&](const YAML::Node& item, const std::string& item_field) {
    return bounded ? read_number_within(item, item_field, file, lower, strict, upper, unit)
                   : read_number_at_least(item, item_field, file, lower, strict, unit);
  };
  if (node.IsScalar()) return VectorX::Constant(n, entry(node, field));
  if (!node.IsSequence() || static_cast<Eigen::Index>(node.size()) != n)
    fail(node, field, expected, file);
  VectorX v(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto index = static_cast<std::size_t>(i);
    v[i] = entry(node[index], index_path(field, index));
  }
  return v;
}

Vector6 read_gain6(const YAML::Node& node, const std::string& field, const std::string& file,
                   double lower, bool strict, const std::string& unit, double upper = kMaxGain) {
  return read_gain(node, field, file, 6, lower, strict, unit, "one per pose coordinate", upper);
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

// A disturbance that starts at or after the run's last sample never acts: the run would silently
// be one without it, so it is the file's error.
void check_disturbances_within_run(const YAML::Node& node,
                                   const std::vector<sim::Disturbance>& disturbances,
                                   double run_end, const std::string& file) {
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    if (disturbances[i].start < run_end) continue;
    const YAML::Node start = node[i]["start"];
    fail(start, child_path(index_path("disturbances", i), "start"),
         format_number(disturbances[i].start) + " s",
         "a start before the run's end at t = " + rounded(run_end) +
             " s (trajectory motion + hold); a later disturbance would never act",
         file);
  }
}

// The optional divergence guard: {translation: m, rotation: rad}, both > 0.
void read_divergence(const YAML::Node& node, sim::SimulationConfig& config,
                     const std::string& file) {
  const std::string path = "divergence";
  check_keys(node, {"translation", "rotation"}, path, file);
  if (const YAML::Node t = optional(node, "translation"); t.IsDefined())
    config.divergence_translation =
        read_number_at_least(t, child_path(path, "translation"), file, 0.0, true, "m");
  if (const YAML::Node r = optional(node, "rotation"); r.IsDefined())
    config.divergence_rotation =
        read_number_at_least(r, child_path(path, "rotation"), file, 0.0, true, "rad");
}

// PID+ as the wanted response of its softest mode (control/pid_plus_tuning.hpp), converted with
// the robot's M and W at the trajectory's start pose.
control::PidPlusResponse read_pid_plus_response(const YAML::Node& node, const std::string& file) {
  const std::string path = "controllers.pid_plus";
  control::PidPlusResponse r;
  r.natural_frequency = read_positive(node, "natural_frequency", path, file, "rad/s");
  r.damping_ratio = read_positive(node, "damping_ratio", path, file, "dimensionless");
  if (const YAML::Node n = optional(node, "integral_ratio"); n.IsDefined()) {
    const std::string field = child_path(path, "integral_ratio");
    r.integral_ratio = read_number_at_least(n, field, file, 0.0, false, "dimensionless");
    // Routh–Hurwitz of s³ + 2ζω s² + ω² s + rω³: stable only for r < 2ζ.
    if (!(r.integral_ratio < 2.0 * r.damping_ratio))
      fail(n, field,
           "a number in [0, 2*damping_ratio) = [0, " + format_number(2.0 * r.damping_ratio) +
               ") (above it the integral action destabilises the loop)",
           file);
  }
  return r;
}

void read_pid_plus(const YAML::Node& node, const std::string& file, const model::RobotModel& robot,
                   const PoseVector& start, double control_period, Scenario& sc) {
  const std::string path = "controllers.pid_plus";
  check_keys(node, {"kp", "ki", "kd", "natural_frequency", "damping_ratio", "integral_ratio"}, path,
             file);
  const bool response_form = optional(node, "natural_frequency").IsDefined() ||
                             optional(node, "damping_ratio").IsDefined() ||
                             optional(node, "integral_ratio").IsDefined();
  if (response_form) {
    for (const char* key : {"kp", "ki", "kd"})
      if (const YAML::Node n = optional(node, key); n.IsDefined())
        fail(n, child_path(path, key), "a gain beside natural_frequency/damping_ratio",
             "either kp, ki, kd or natural_frequency, damping_ratio[, integral_ratio]", file);
    sc.pid_plus_response = read_pid_plus_response(node, file);
    const model::PlatformPose pose = model::PlatformPose::from_vector(start);
    double pole = 0.0;
    try {
      sc.pid_plus = control::pid_plus_gains_for_response(robot, pose, *sc.pid_plus_response);
      pole = control::fastest_pole(robot, pose, *sc.pid_plus);
    } catch (const ArgumentError& error) {
      fail(node, path, std::string("a response it cannot convert (") + error.what() + ")",
           "a start pose where every cable has a positive length and W is of full rank", file);
    }
    // The fastest pole is linear in ω_n: the largest ω_n the sampled loop can follow.
    const double omega = sc.pid_plus_response->natural_frequency;
    if (!(pole * control_period < kMaxPolePeriodProduct)) {
      const double omega_max = omega * kMaxPolePeriodProduct / (pole * control_period);
      // Computed values in 5 significant digits (a person reads them); the file's own verbatim.
      fail(optional(node, "natural_frequency"), child_path(path, "natural_frequency"),
           format_number(omega) + " rad/s, whose fastest pole is " + significant(pole) +
               " 1/s on this robot",
           "at most " + significant(omega_max) + " rad/s for damping_ratio " +
               format_number(sc.pid_plus_response->damping_ratio) + " at control_period " +
               format_number(control_period) + " s (the fastest pole must stay below 2/" +
               "control_period; see docs/gains.md)",
           file);
    }
    return;
  }
  const Eigen::Index cables = robot.num_cables();
  const std::string per_cable = "one per cable, m = " + std::to_string(cables);
  auto gain = [&](std::string_view key, const std::string& unit) {
    const YAML::Node n =
        require(node, key, path, file,
                "a number >= 0 or a list of " + std::to_string(cables) + " (" + unit +
                    "), or natural_frequency and damping_ratio instead of kp, ki, kd");
    return read_gain(n, child_path(path, key), file, cables, 0.0, false, unit, per_cable);
  };
  control::PidPlusGains g;
  g.kp = gain("kp", "N/m");
  g.ki = gain("ki", "N/(m*s)");
  g.kd = gain("kd", "N*s/m");
  sc.pid_plus = g;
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

// The optional offset_free / estimator / kalman keys (docs/interfaces.md "MPC options").
// offset_free needs d̂, so it implies estimator: kalman unless the file says otherwise (then it is
// an error).
void read_mpc_estimator(const YAML::Node& node, const std::string& file,
                        const model::RobotModel& robot, control::MpcSettings& s) {
  const std::string path = "controllers.mpc";
  const YAML::Node offset_free = optional(node, "offset_free");
  if (offset_free.IsDefined())
    s.offset_free = read_bool(offset_free, child_path(path, "offset_free"), file);
  const YAML::Node estimator = optional(node, "estimator");
  if (estimator.IsDefined()) {
    const std::string field = child_path(path, "estimator");
    const std::string expected = "none or kalman";
    if (!estimator.IsScalar()) fail(estimator, field, expected, file);
    const std::string kind = estimator.Scalar();
    if (kind == "none")
      s.estimator = control::MpcEstimator::none;
    else if (kind == "kalman")
      s.estimator = control::MpcEstimator::kalman;
    else
      fail(estimator, field, expected, file);
    if (s.offset_free && s.estimator == control::MpcEstimator::none)
      fail(estimator, field, "none with offset_free: true",
           "kalman (offset_free needs the observer's disturbance estimate)", file);
  } else if (s.offset_free) {
    s.estimator = control::MpcEstimator::kalman;
  }
  // What the file does not set is scaled to the robot (docs/gains.md, "Kalman filter defaults").
  s.observer = control::observer_settings_for(robot);
  const YAML::Node kalman = optional(node, "kalman");
  if (!kalman.IsDefined()) return;
  const std::string kpath = child_path(path, "kalman");
  if (s.estimator != control::MpcEstimator::kalman)
    fail(kalman, kpath, "noise settings without a Kalman filter",
         "estimator: kalman (or offset_free: true) beside it", file);
  check_keys(
      kalman,
      {"position_noise", "orientation_noise", "velocity_noise", "acceleration_noise", "force_rate",
       "moment_rate", "initial_velocity_sigma", "initial_force_sigma", "initial_moment_sigma"},
      kpath, file);
  control::MpcObserverSettings& o = s.observer;
  // The filter works with variances σ²: a σ beyond these ranges squares to an overflow or to
  // nothing, and the estimate (then the pose the MPC predicts from) stops being a number.
  const auto read = [&](std::string_view key, double& value, double lower, double upper,
                        const char* unit) {
    if (const YAML::Node n = optional(kalman, key); n.IsDefined())
      value = read_number_within(n, child_path(kpath, key), file, lower, false, upper, unit);
  };
  read("position_noise", o.position_noise, 1e-9, 1.0, "m, sigma of the measured position");
  read("orientation_noise", o.orientation_noise, 1e-9, 1.0,
       "rad, sigma of the measured orientation");
  read("velocity_noise", o.velocity_noise, 0.0, 1e3, "m/s and rad/s; 0: the twist is not measured");
  if (o.velocity_noise != 0.0 && o.velocity_noise < 1e-9)
    fail(optional(kalman, "velocity_noise"), child_path(kpath, "velocity_noise"),
         "0 (the twist is not measured) or a finite number in [1e-09, 1000] (m/s and rad/s)", file);
  read("acceleration_noise", o.acceleration_noise, 0.0, 1e4, "m/s^2 and rad/s^2");
  read("force_rate", o.force_rate, 0.0, 1e7, "N/sqrt(s)");
  read("moment_rate", o.moment_rate, 0.0, 1e7, "N*m/sqrt(s)");
  read("initial_velocity_sigma", o.initial_velocity_sigma, 1e-9, 1e3, "m/s and rad/s");
  read("initial_force_sigma", o.initial_force_sigma, 1e-6, 1e7, "N");
  read("initial_moment_sigma", o.initial_moment_sigma, 1e-6, 1e7, "N*m");
}

control::MpcSettings read_mpc(const YAML::Node& node, const std::string& file,
                              const model::RobotModel& robot, bool as_built) {
  const long long cables = robot.num_cables();
  const std::string path = "controllers.mpc";
  check_keys(
      node,
      {"horizon", "weight_pose", "weight_velocity", "weight_tension", "max_tension_rate", "model",
       "tension_reference", "weight_tension_rate", "offset_free", "estimator", "kalman", "profile"},
      path, file);
  control::MpcSettings s;
  // With `profile: as_built` the required keys may be left to the profile (io::make_controller
  // derives them); a key given is read and checked as always.
  const auto given = [&](const char* key) { return !as_built || node[key].IsDefined(); };
  const long long max_horizon = max_mpc_horizon(static_cast<int>(cables));
  const std::string horizon_text =
      mpc_horizon_expectation(static_cast<int>(cables));  // shared with Python's setter
  if (given("horizon")) {
    const YAML::Node horizon = require(node, "horizon", path, file, horizon_text);
    const std::string horizon_field = child_path(path, "horizon");
    long long steps = 0;
    try {
      steps = read_integer(horizon, horizon_field, file);
    } catch (const InputError&) {
      fail(horizon, horizon_field, horizon_text, file);
    }
    if (steps < kMinHorizon || steps > max_horizon)
      fail(horizon, horizon_field, horizon_text, file);
    s.horizon = static_cast<int>(steps);
  }
  if (given("weight_pose"))
    s.weight_pose = read_gain6(require(node, "weight_pose", path, file, "a number > 0 or a list of 6"),
                               child_path(path, "weight_pose"), file, 0.0, true, "on pose errors",
                               kMaxMpcWeight);
  if (given("weight_velocity"))
    s.weight_velocity = read_gain6(
        require(node, "weight_velocity", path, file, "a number >= 0 or a list of 6"),
        child_path(path, "weight_velocity"), file, 0.0, false, "on velocity errors", kMaxMpcWeight);
  if (given("weight_tension"))
    s.weight_tension = read_number_within(
        require(node, "weight_tension", path, file, "a finite number > 0 (1/N^2)"),
        child_path(path, "weight_tension"), file, 0.0, true, kMaxMpcWeight, "1/N^2");
  if (given("max_tension_rate"))
    s.max_tension_rate = read_positive(node, "max_tension_rate", path, file, "N/s");
  // The MPC variants (docs/mpc.md); absent keys keep the paper's MPC.
  if (const YAML::Node model = optional(node, "model"); model.IsDefined()) {
    const std::string field = child_path(path, "model");
    const std::string expected = "lti or ltv (the prediction model over the horizon)";
    const std::string text = model.IsScalar() ? model.Scalar() : std::string();
    if (text == "lti")
      s.prediction_model = control::MpcPredictionModel::lti;
    else if (text == "ltv")
      s.prediction_model = control::MpcPredictionModel::ltv;
    else
      fail(model, field, expected, file);
  }
  if (const YAML::Node reference = optional(node, "tension_reference"); reference.IsDefined()) {
    const std::string field = child_path(path, "tension_reference");
    const std::string expected =
        "zero, static or dynamic (what the tension penalty weight_tension measures tau from)";
    const std::string text = reference.IsScalar() ? reference.Scalar() : std::string();
    if (text == "zero")
      s.tension_reference = control::MpcTensionReference::zero;
    else if (text == "static")
      s.tension_reference = control::MpcTensionReference::static_pose;
    else if (text == "dynamic")
      s.tension_reference = control::MpcTensionReference::dynamic;
    else
      fail(reference, field, expected, file);
  }
  if (const YAML::Node rate = optional(node, "weight_tension_rate"); rate.IsDefined())
    s.weight_tension_rate =
        read_number_within(rate, child_path(path, "weight_tension_rate"), file, 0.0, false,
                           kMaxMpcWeight, "1/N^2, on tension changes");
  // The profile's observer is a Kalman filter, so its `kalman:` keys are allowed beside it.
  if (as_built) s.estimator = control::MpcEstimator::kalman;
  read_mpc_estimator(node, file, robot, s);
  return s;
}

Scenario parse_root(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  if (!root.IsDefined() || root.IsNull())
    throw InputError("", "an empty document",
                     "a scenario (a map with keys robot, control_period, trajectory, ...)", file,
                     1);
  check_keys(root,
             {"robot", "control_period", "trajectory", "disturbances", "controllers",
              "tension_distribution", "divergence", "plant", "clearance"},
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

  const YAML::Node period =
      require(root, "control_period", "", file, "a finite number in (0, 1] (s)");
  // Beyond a second the discrete laws and the plant's held input mean nothing (and the MPC's
  // prediction over it overflows).
  sc.simulation.control_period =
      read_number_within(period, "control_period", file, 0.0, true, kMaxControlPeriod, "s");

  const YAML::Node trajectory_node = require(root, "trajectory", "", file,
                                             "a map with start and goal (or waypoints, or csv), "
                                             "max_velocity, ...");
  ScenarioTrajectory trajectory =
      read_scenario_trajectory(trajectory_node, file, base_dir, sc.simulation.control_period);
  sc.trajectory = trajectory.line;
  sc.waypoints = std::move(trajectory.waypoints);
  sc.trajectory_csv = std::move(trajectory.csv_path);
  sc.reference = std::move(trajectory.reference);
  const double run_end = sc.reference->duration();
  if (const YAML::Node d = optional(root, "disturbances"); d.IsDefined()) {
    sc.simulation.disturbances = read_disturbances(d, file);
    check_disturbances_within_run(d, sc.simulation.disturbances, run_end, file);
  }

  if (const YAML::Node c = optional(root, "clearance"); c.IsDefined()) {
    sc.clearance = read_number_at_least(c, "clearance", file, 0.0, false, "m");
    sc.clearance_given = true;
  }
  if (const YAML::Node t = optional(root, "tension_distribution"); t.IsDefined()) {
    check_keys(t, {"wrench_weights"}, "tension_distribution", file);
    const YAML::Node w = require(t, "wrench_weights", "tension_distribution", file,
                                 "a number > 0 or a list of 6 numbers > 0");
    sc.tension.wrench_weights =
        read_gain6(w, "tension_distribution.wrench_weights", file, 0.0, true, "P of eq. 9");
  }

  // Loaded before the controllers: the PID+ gains need the number of cables m.
  sc.robot = std::make_shared<const model::RobotModel>(load_robot(sc.robot_path));
  // The guard's default is scaled to the robot's frame (sim::default_divergence_translation);
  // the file's values win.
  sc.simulation.divergence_translation = sim::default_divergence_translation(*sc.robot);
  if (const YAML::Node d = optional(root, "divergence"); d.IsDefined())
    read_divergence(d, sc.simulation, file);
  if (const YAML::Node p = optional(root, "plant"); p.IsDefined())
    sc.plant = read_plant(p, file, base_dir, *sc.robot, sc.plant_robot_path);

  if (const YAML::Node c = optional(root, "controllers"); c.IsDefined()) {
    check_keys(c, {"pid_plus", "smc", "mpc"}, "controllers", file);
    if (const YAML::Node n = optional(c, "pid_plus"); n.IsDefined())
      read_pid_plus(n, file, *sc.robot, sc.trajectory.start, sc.simulation.control_period, sc);
    if (const YAML::Node n = optional(c, "smc"); n.IsDefined()) sc.smc = read_smc(n, file);
    if (const YAML::Node n = optional(c, "mpc"); n.IsDefined()) {
      if (const YAML::Node profile = optional(n, "profile"); profile.IsDefined()) {
        if (!profile.IsScalar() || profile.Scalar() != "as_built")
          fail(profile, "controllers.mpc.profile", "as_built (or no profile: the paper's MPC)",
               file);
        sc.mpc_as_built = true;
        for (const auto& entry : n) {
          const std::string key = entry.first.as<std::string>();
          if (key == "kalman" && entry.second.IsMap()) {
            for (const auto& sub : entry.second)
              sc.mpc_explicit_keys.push_back("kalman." + sub.first.as<std::string>());
          } else if (key != "profile") {
            sc.mpc_explicit_keys.push_back(key);
          }
        }
      }
      sc.mpc = read_mpc(n, file, *sc.robot, sc.mpc_as_built);
    }
  }
  return sc;
}

}  // namespace

std::shared_ptr<const trajectory::Trajectory> Scenario::make_reference() const {
  if (reference) return reference;
  return std::make_shared<const trajectory::LineTrajectory>(trajectory);
}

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
