// Every numeric key of a scenario set to an absurd magnitude (±1e300, 1e-300, 0, 1e308 and
// seeded random powers of ten): the file is refused with an InputError naming that key, or the run
// ends with a status (completed or diverged) and its outputs can be written. Never another
// exception (the CLI's exit 1 with an internal message), a crash or a hang.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "cdpr/analysis/preflight.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/replay.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace cdpr::io {
namespace {

// Every key the scenario file knows that holds a number (docs/interfaces.md, docs/plant.md,
// docs/mpc.md), in one file: the line trajectory, a disturbance, the three controllers with the
// MPC's Kalman filter, the divergence guard, the tension distribution and the whole plant.
std::string full_scenario() {
  return "robot: " + test::example_robot() + R"(
control_period: 0.001
trajectory:
  start: [2.0, -1.0, 4.0, 0.0, 0.0, 0.0]
  goal:  [2.0,  0.0, 4.5, 0.0, 0.0, 0.1]
  max_velocity: 0.3
  max_acceleration: 0.3
  max_jerk: 1.0
  max_angular_velocity: 0.2
  max_angular_acceleration: 0.2
  max_angular_jerk: 1.0
  hold: 0.5
disturbances:
  - {start: 0.01, duration: 0.1, wrench: [55.0, 55.0, 550.0, 1.0, 1.0, 1.0]}
divergence: {translation: 1.0, rotation: 1.0}
tension_distribution: {wrench_weights: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
controllers:
  pid_plus: {kp: 71400.0, ki: 71400.0, kd: 71400.0}
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
  mpc:
    horizon: 10
    weight_pose: 6.0e9
    weight_velocity: 1.0e-2
    weight_tension: 2.0e-5
    max_tension_rate: 8.0e5
    weight_tension_rate: 1.0e-6
    estimator: kalman
    kalman: {position_noise: 1.0e-4, orientation_noise: 1.0e-4, velocity_noise: 1.0e-3,
             acceleration_noise: 1.0, force_rate: 200.0, moment_rate: 200.0,
             initial_velocity_sigma: 0.1, initial_force_sigma: 100.0, initial_moment_sigma: 10.0}
plant:
  perturb: {mass_scale: 1.1, com_shift: [0.0, 0.02, 0.0], inertia_scale: 1.2, anchor_noise: 0.005}
  cables: {stiffness: 2.0e6, damping: 2.0e3}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5,
            max_torque: 1000.0, coulomb_velocity: 0.01}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5, velocity_cutoff: 50.0}
  delay_steps: 1
  seed: 1
)";
}

// The PID+ response form replaces kp, ki, kd (the two forms exclude each other).
std::string response_form_scenario() {
  std::string text = full_scenario();
  const std::string gains = "{kp: 71400.0, ki: 71400.0, kd: 71400.0}";
  text.replace(text.find(gains), gains.size(),
               "{natural_frequency: 6.0, damping_ratio: 0.9, integral_ratio: 0.2}");
  return text;
}

struct NumericKey {
  std::string path;                           //!< "plant.winches.inertia", "trajectory.goal[2]"
  std::function<YAML::Node(YAML::Node)> get;  //!< the node in a clone of the document
};

void collect(const YAML::Node& node, const std::string& path,
             const std::function<YAML::Node(YAML::Node)>& get, std::vector<NumericKey>& out) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      collect(
          entry.second, path.empty() ? key : path + "." + key,
          [get, key](YAML::Node root) { return get(root)[key]; }, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect(
          node[i], path + "[" + std::to_string(i) + "]",
          [get, i](YAML::Node root) { return get(root)[i]; }, out);
  } else if (node.IsScalar()) {
    double value = 0.0;
    if (YAML::convert<double>::decode(node, value)) out.push_back({path, get});
  }
}

std::vector<NumericKey> numeric_keys(const YAML::Node& document) {
  std::vector<NumericKey> keys;
  collect(
      document, "", [](YAML::Node root) { return root; }, keys);
  return keys;
}

// What `cdpr simulate` does with a loaded scenario, short: pre-flight, the run (50 ticks), the
// texts of every output. Returns "" when that ends as the CLI's exit 0, 2 or 3, else what went
// wrong.
std::string run_like_the_cli(const Scenario& loaded) {
  Scenario scenario = loaded;
  scenario.simulation.duration =
      std::min(test::loop_seconds(0.05, 0.02), scenario.make_reference()->duration());
  try {
    const analysis::PreflightReport preflight =
        analysis::preflight(*scenario.robot, *scenario.make_reference(), scenario.tension);
    if (preflight.verdict == analysis::PreflightVerdict::refused) return "";  // exit 2
    std::vector<RunOutput> runs;
    for (const std::string& name : scenario.controller_names()) {
      runs.push_back(run_scenario(scenario, name));
      (void)timeseries_csv(runs.back().result.record);
      (void)metrics_json(runs.back().metrics, runs.back().result, runs.back().controller);
    }
    // The replay page (≈ 1 MB of text) dominates under the sanitizers, where the page's writer
    // keeps its own tests; the Release build writes it for every variant.
    if (!test::kShortLoops) {
      std::vector<ReplayRun> replay;
      for (const RunOutput& run : runs) replay.push_back(replay_run(run));
      (void)replay_html(scenario, replay);
    }
  } catch (const InputError&) {
    return "";  // exit 2
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void sweep(const std::string& text, const std::vector<double>& values, std::uint64_t seed) {
  const std::string base_dir = std::filesystem::path(test::example_robot()).parent_path().string();
  const YAML::Node document = YAML::Load(text);
  const std::vector<NumericKey> keys = numeric_keys(document);
  ASSERT_GT(keys.size(), 60u);
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::bernoulli_distribution negative(0.5);
  for (const NumericKey& key : keys) {
    std::vector<double> tried = values;
    // Seeded magnitudes anywhere in the double range, of either sign.
    for (int k = 0; k < (test::kShortLoops ? 1 : 4); ++k)
      tried.push_back((negative(random) ? -1.0 : 1.0) * std::pow(10.0, exponent(random)));
    for (const double value : tried) {
      YAML::Node variant = YAML::Clone(document);
      YAML::Node target = key.get(variant);
      target = format_number(value);
      YAML::Emitter emitter;
      emitter << variant;
      const std::string label = key.path + " = " + format_number(value);
      std::string failure;
      try {
        const Scenario scenario = parse_scenario(emitter.c_str(), "sweep.yaml", base_dir);
        failure = run_like_the_cli(scenario);
      } catch (const InputError& e) {
        // Refused: the message must name the key (or, for a value that only breaks a rule
        // between keys, at least a field of the file).
        EXPECT_FALSE(e.field().empty()) << label << ": " << e.what();
      } catch (const std::exception& e) {
        failure = e.what();
      }
      EXPECT_EQ(failure, "") << label;
    }
  }
}

TEST(ScenarioMagnitudeSweep, EveryNumericKeyIsRefusedOrRunsToAStatus) {
  sweep(full_scenario(), {1e300, -1e300, 1e-300, 0.0, 1e308}, 27);
}

TEST(ScenarioMagnitudeSweep, PidPlusResponseFormKeysToo) {
  sweep(response_form_scenario(), {1e300, -1e300, 1e-300, 0.0, 1e308}, 10);
}

}  // namespace
}  // namespace cdpr::io
