// Defaults that used to fit only the paper's 1000 kg stand-in are scaled to the robot: the Kalman
// filter's noise model, the divergence guard and the ladder's rungs. On the paper's robots they
// keep today's values exactly (the shipped studies do not move); on a 10 kg robot they are its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "cdpr/control/mpc_observer.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/ladder.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

namespace fs = std::filesystem;

// The stand-in's geometry ×0.2, 10 kg, τ in [1, 200] N: anchors' bounding box 0.8 × 2.8 × 2.6 m
// (diagonal √15.24 = 3.904 m), attachments at |(0.1, 0.2, 0.1)| = 0.2449 m.
const char* const kSmallRobot = R"(name: standin-small
gravity: 9.81
platform:
  mass: 10.0
  com: [0.0, 0.1, 0.0]
  inertia: [0.16, 0.04, 0.16]
tension: {min: 1.0, max: 200.0}
cables:
  - {anchor: [0.0, -1.4, 2.6], attachment: [-0.1, -0.2, -0.1]}
  - {anchor: [0.8, -1.4, 2.6], attachment: [ 0.1, -0.2, -0.1]}
  - {anchor: [0.0,  1.4, 2.6], attachment: [-0.1,  0.2, -0.1]}
  - {anchor: [0.8,  1.4, 2.6], attachment: [ 0.1,  0.2, -0.1]}
  - {anchor: [0.0, -1.4, 0.0], attachment: [-0.1, -0.2,  0.1]}
  - {anchor: [0.8, -1.4, 0.0], attachment: [ 0.1, -0.2,  0.1]}
  - {anchor: [0.0,  1.4, 0.0], attachment: [-0.1,  0.2,  0.1]}
  - {anchor: [0.8,  1.4, 0.0], attachment: [ 0.1,  0.2,  0.1]}
)";

// The issue's case on the small robot: the paper's MPC with offset_free and no kalman values,
// 0.1 mm / 0.1 mrad pose noise, 2 ms delay, a true mass 10 % heavier.
const char* const kSmallScenario = R"(robot: robot.yaml
control_period: 0.001
trajectory:
  start: [0.4, -0.2, 0.8, 0.0, 0.0, 0.0]
  goal:  [0.4,  0.0, 0.9, 0.0, 0.0, 0.0]
  max_velocity: 0.06
  max_acceleration: 0.06
  max_jerk: 0.2
  hold: 1.0
controllers:
  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: 2.0e-5,
        max_tension_rate: 8.0e5, offset_free: true}
plant:
  perturb: {mass_scale: 1.1}
  sensing: {position_noise: 1.0e-4, orientation_noise: 1.0e-4}
  delay_steps: 2
  seed: 1
)";

constexpr double kSmallFrame = 3.9038442591886;      // √(0.8² + 2.8² + 2.6²), m
constexpr double kSmallPlatform = 0.24494897427832;  // √(0.1² + 0.2² + 0.1²), m

class ScaledDefaultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() / ("cdpr_scaled_defaults_" + std::to_string(::getpid()) +
                                         "_" + std::to_string(counter++));
    fs::create_directories(root_);
    std::ofstream(root_ / "robot.yaml") << kSmallRobot;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  std::string write(const std::string& text, const std::string& name = "s.yaml") {
    std::ofstream(root_ / name) << text;
    return (root_ / name).string();
  }
  fs::path root_;
};

TEST(RoundToOneDigit, AsAPersonWouldWriteIt) {
  EXPECT_EQ(control::round_to_one_digit(1962.0), 2000.0);
  EXPECT_EQ(control::round_to_one_digit(98.1), 100.0);
  EXPECT_EQ(control::round_to_one_digit(19.62), 20.0);
  EXPECT_EQ(control::round_to_one_digit(0.981), 1.0);
  EXPECT_EQ(control::round_to_one_digit(0.24), 0.2);
  EXPECT_EQ(control::round_to_one_digit(0.0), 0.0);
}

TEST(KalmanDefaults, TheStandInKeepsTodaysAndALightRobotGetsItsOwn) {
  const Scenario standin = load_scenario(test::example_scenario());
  const control::MpcObserverSettings today;  // the struct's defaults: the shipped scenarios' values
  const control::MpcObserverSettings derived = control::observer_settings_for(*standin.robot);
  EXPECT_EQ(derived.force_rate, today.force_rate);    // 0.2 · 9810 N = 1962 → 2000
  EXPECT_EQ(derived.moment_rate, today.moment_rate);  // 0.2 · 9810 · 1.22 = 2403 → 2000
  EXPECT_EQ(derived.initial_force_sigma, today.initial_force_sigma);    // 98.1 → 100
  EXPECT_EQ(derived.initial_moment_sigma, today.initial_moment_sigma);  // 120 → 100
  EXPECT_EQ(derived.position_noise, today.position_noise);

  const model::RobotModel small(parse_robot_description(kSmallRobot));
  const control::MpcObserverSettings light = control::observer_settings_for(small);
  const double weight = 10.0 * 9.81;
  EXPECT_EQ(light.force_rate, 20.0);          // 0.2 · 98.1 = 19.6
  EXPECT_EQ(light.initial_force_sigma, 1.0);  // 0.981
  EXPECT_EQ(light.moment_rate, control::round_to_one_digit(0.2 * weight * kSmallPlatform));  // 4.8
  EXPECT_EQ(light.moment_rate, 5.0);
  EXPECT_EQ(light.initial_moment_sigma, 0.2);  // 0.24
}

TEST_F(ScaledDefaultsTest, KalmanValuesTheFileSetsAreKeptTheOthersScaled) {
  const Scenario derived = load_scenario(write(kSmallScenario));
  ASSERT_TRUE(derived.mpc);
  EXPECT_EQ(derived.mpc->observer.force_rate, 20.0);
  EXPECT_EQ(derived.mpc->observer.initial_force_sigma, 1.0);
  std::string text = kSmallScenario;
  const std::string key = "offset_free: true}";
  text.replace(text.find(key), key.size(),
               "offset_free: true, kalman: {force_rate: 2000.0, initial_force_sigma: 100.0}}");
  const Scenario set = load_scenario(write(text, "set.yaml"));
  EXPECT_EQ(set.mpc->observer.force_rate, 2000.0);
  EXPECT_EQ(set.mpc->observer.initial_force_sigma, 100.0);
  EXPECT_EQ(set.mpc->observer.moment_rate, 5.0);  // not set: scaled
}

TEST_F(ScaledDefaultsTest, OffsetFreeMpcWithDefaultsTracksALightRobot) {
  // The filter sized for 1000 kg (2000 N/√s on a 98 N weight) let d̂ swing with the noise: 224 mm
  // max error, "completed". Scaled to the weight the same MPC tracks within millimetres.
  const Scenario scenario = load_scenario(write(kSmallScenario));
  const RunOutput run = run_scenario(scenario, "mpc");
  ASSERT_EQ(run.result.status, sim::SimulationStatus::completed) << run.result.message;
  EXPECT_LT(run.metrics.max_translation_error, 0.015);
  EXPECT_LT(run.metrics.rms_translation_error, 0.006);
}

TEST_F(ScaledDefaultsTest, TheDivergenceGuardIsATenthOfTheFrameAtMostOneMetre) {
  const Scenario small = load_scenario(write(kSmallScenario));
  EXPECT_NEAR(small.simulation.divergence_translation, 0.1 * kSmallFrame, 1e-12);
  EXPECT_NEAR(sim::default_divergence_translation(*small.robot), 0.1 * kSmallFrame, 1e-12);
  EXPECT_EQ(small.simulation.divergence_rotation, 1.0);
  // The paper's robots (frames of 19.5 m and 18.6 m): 1 m, as before.
  EXPECT_EQ(load_scenario(test::example_scenario()).simulation.divergence_translation, 1.0);
  EXPECT_EQ(load_scenario(test::source_dir() + "/scenarios/cogiro.yaml")
                .simulation.divergence_translation,
            1.0);
  const Scenario set = load_scenario(
      write(std::string(kSmallScenario) + "divergence: {translation: 2.5}\n", "d.yaml"));
  EXPECT_EQ(set.simulation.divergence_translation, 2.5);
}

// Today's fixed rungs, which docs/ladder.md's numbers were measured with.
void expect_todays_rungs(const std::vector<LadderRung>& rungs, int cables) {
  ASSERT_EQ(rungs.size(), 5u);
  const sim::PlantSettings& noise = *rungs[2].scenario.plant;
  EXPECT_EQ(noise.sensing->position_noise, 1e-5);
  EXPECT_EQ(noise.sensing->orientation_noise, 1e-5);
  EXPECT_EQ(noise.sensing->velocity_cutoff, 50.0);
  const sim::PlantSettings& winches = *rungs[3].scenario.plant;
  EXPECT_EQ(winches.cables->stiffness, VectorX::Constant(cables, 2e6));
  EXPECT_EQ(winches.cables->damping, 2e3);
  EXPECT_EQ(winches.winches->drum_radius, 0.05);
  EXPECT_EQ(winches.winches->inertia, 0.01);
  EXPECT_EQ(winches.winches->viscous_friction, 0.05);
  EXPECT_EQ(winches.winches->coulomb_friction, 0.5);
  EXPECT_EQ(winches.winches->max_torque, 1000.0);
  const sim::PlantSettings& error = *rungs[4].scenario.plant;
  EXPECT_EQ(error.perturb->mass_scale, 1.1);
  EXPECT_EQ(error.perturb->com_shift, Vector3(0.0, 0.02, 0.0));
  EXPECT_EQ(error.perturb->inertia_scale, 1.2);
  EXPECT_EQ(error.perturb->anchor_noise, 0.005);
  EXPECT_EQ(rungs[1].scenario.plant->delay_steps, 1);
}

TEST_F(ScaledDefaultsTest, LadderRungsKeepThePaperRobotsValuesAndScaleToALightOne) {
  expect_todays_rungs(ladder_rungs(load_scenario(test::example_scenario())), 8);
  expect_todays_rungs(ladder_rungs(load_scenario(test::source_dir() + "/scenarios/cogiro.yaml")),
                      8);

  const std::vector<LadderRung> small = ladder_rungs(load_scenario(write(kSmallScenario)));
  const sim::PlantSettings& winches = *small[3].scenario.plant;
  EXPECT_EQ(winches.cables->stiffness[0], 400.0 * 200.0);  // 0.25 % stretch at τmax = 200 N
  EXPECT_NEAR(winches.cables->damping, 80.0, 1e-12);       // EA · 1 ms
  EXPECT_NEAR(winches.winches->inertia, 0.05 * 10.0 * 0.05 * 0.05, 1e-15);     // J/r² = 0.5 kg
  EXPECT_NEAR(winches.winches->coulomb_friction, 0.01 * 200.0 * 0.05, 1e-15);  // 2 N of cable
  EXPECT_NEAR(small[2].scenario.plant->sensing->position_noise, 1e-6 * kSmallFrame, 1e-15);
  EXPECT_NEAR(small[4].scenario.plant->perturb->anchor_noise, 5e-4 * kSmallFrame, 1e-15);
  EXPECT_NEAR(small[4].scenario.plant->perturb->com_shift.y(), 0.02 * kSmallPlatform, 1e-15);
  EXPECT_NE(small[3].description.find("EA 8e+04 N"), std::string::npos) << small[3].description;
}

TEST_F(ScaledDefaultsTest, TheShippedRungsFileIsTheDefaultAndAUserCanChangeIt) {
  const LadderRules shipped =
      load_ladder_rules(test::source_dir() + "/scenarios/ladder_rungs.yaml");
  const Scenario standin = load_scenario(test::example_scenario());
  const Scenario small = load_scenario(write(kSmallScenario));
  for (const Scenario* s : {&standin, &small}) {
    const std::vector<LadderRung> a = ladder_rungs(*s, shipped), b = ladder_rungs(*s);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].description, b[k].description);
    EXPECT_EQ(a[3].scenario.plant->winches->inertia, b[3].scenario.plant->winches->inertia);
    EXPECT_EQ(a[4].scenario.plant->perturb->anchor_noise,
              b[4].scenario.plant->perturb->anchor_noise);
  }
  const std::string edited = write(
      "rules:\n  winches: {stiffness_max: 1.0e+5}\n  delay: {delay_steps: 3}\n", "rungs.yaml");
  const LadderRules rules = load_ladder_rules(edited);
  EXPECT_EQ(rules.stiffness_max, 1e5);
  EXPECT_EQ(rules.delay_steps, 3);
  EXPECT_EQ(rules.inertia_max, LadderRules{}.inertia_max);
  EXPECT_EQ(ladder_rungs(standin, rules)[3].scenario.plant->cables->stiffness[0], 1e5);
  try {
    load_ladder_rules(write("rules:\n  winches: {drum_radius: -1}\n", "bad.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rules.winches.drum_radius") << e.what();
  }
  try {
    load_ladder_rules(write("rules:\n  winch: {}\n", "typo.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rules.winch") << e.what();
  }
}

TEST(LadderNames, ScenariosOfTheSameFileNameGetUniqueNames) {
  std::vector<Scenario> scenarios(4);
  scenarios[0].path = "a/s.yaml";
  scenarios[1].path = "b/s.yaml";
  scenarios[2].path = "c/s-2.yaml";  // the name the second one would take
  scenarios[3].path = "t.yaml";
  const std::vector<std::string> names = ladder_scenario_names(scenarios);
  EXPECT_EQ(names, (std::vector<std::string>{"s", "s-2", "s-2-2", "t"}));
}

}  // namespace
}  // namespace cdpr::io
