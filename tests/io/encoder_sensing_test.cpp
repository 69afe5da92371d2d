// plant.sensing.source: encoders — the controllers see only cable lengths and the loop estimates
// the pose by forward kinematics. Checked against the loop that measures the pose: the same
// scenario (the paper's) with the same noise level on each sensor's own quantity, and against
// the true pose the plant has at each tick.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace cdpr::io {
namespace {

std::string scenario_text(const std::string& name) {
  std::ifstream in(test::source_dir() + "/scenarios/" + name + ".yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario with_plant(const std::string& name, const std::string& plant_block) {
  return parse_scenario(scenario_text(name) + "\n" + plant_block + "\n", name + "+plant.yaml",
                        test::source_dir() + "/scenarios");
}

// The largest distance between the pose the controller got and the true pose.
struct MeasurementError final : sim::TickObserver {
  double translation = 0.0, rotation = 0.0;
  void on_tick(const sim::Tick& tick) override {
    const PoseVector& truth = *tick.true_pose;
    translation =
        std::max(translation, (tick.measurement->pose.position_world - truth.head<3>()).norm());
    rotation = std::max(rotation, rotation_angle(tick.measurement->pose.rotation *
                                                 rotation_from_rpy(truth.tail<3>()).transpose()));
  }
};

TEST(EncoderSensing, PlantFileReadsTheSourceAndRefusesTheOtherSensorsNoise) {
  const Scenario s =
      with_plant("paper_disturbance", "plant: {sensing: {source: encoders, length_noise: 1.0e-5}}");
  ASSERT_TRUE(s.plant && s.plant->sensing);
  EXPECT_EQ(s.plant->sensing->source, sim::MeasurementSource::encoders);
  EXPECT_EQ(s.plant->sensing->length_noise, 1e-5);
  const Scenario p = with_plant("paper_disturbance", "plant: {sensing: {position_noise: 1.0e-5}}");
  EXPECT_EQ(p.plant->sensing->source, sim::MeasurementSource::pose);

  const auto message = [](const std::string& block) {
    try {
      with_plant("paper_disturbance", block);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("plant: {sensing: {source: tracker}}").find("plant.sensing.source"),
            std::string::npos);
  EXPECT_NE(message("plant: {sensing: {source: encoders, position_noise: 1.0e-5}}")
                .find("plant.sensing.position_noise"),
            std::string::npos);
  EXPECT_NE(message("plant: {sensing: {length_noise: 1.0e-5}}").find("plant.sensing.length_noise"),
            std::string::npos);
}

TEST(EncoderSensing, ExactEncodersOnTheRigidPlantGiveTheTruePose) {
  const Scenario s = with_plant("paper_disturbance", "plant: {sensing: {source: encoders}}");
  MeasurementError error;
  RunOptions options;
  options.observers.push_back(&error);
  const RunOutput run = run_scenario(s, "pid_plus", options);
  ASSERT_EQ(run.result.status, sim::SimulationStatus::completed) << run.result.message;
  EXPECT_LT(error.translation, 1e-9);
  EXPECT_LT(error.rotation, 1e-9);
}

TEST(EncoderSensing, ClosedLoopOnEncodersTracksWithinTwiceTheLoopMeasuredByPose) {
  // The same 10 µm on each sensor's quantity: the tracker's pose, the encoders' lengths.
  const Scenario by_pose =
      with_plant("paper_disturbance",
                 "plant: {sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}, seed: 3}");
  const Scenario by_encoders = with_plant(
      "paper_disturbance", "plant: {sensing: {source: encoders, length_noise: 1.0e-5}, seed: 3}");
  for (const std::string controller : {"pid_plus", "smc", "mpc"}) {
    SCOPED_TRACE(controller);
    const RunOutput pose = run_scenario(by_pose, controller);
    const RunOutput encoders = run_scenario(by_encoders, controller);
    ASSERT_EQ(pose.result.status, sim::SimulationStatus::completed) << pose.result.message;
    ASSERT_EQ(encoders.result.status, sim::SimulationStatus::completed) << encoders.result.message;
    EXPECT_LT(encoders.metrics.rms_translation_error, 2.0 * pose.metrics.rms_translation_error);
    EXPECT_LT(encoders.metrics.max_translation_error, 2.0 * pose.metrics.max_translation_error);
    EXPECT_LT(encoders.metrics.rms_rotation_error, 2.0 * pose.metrics.rms_rotation_error);
    RecordProperty(controller + "_rms_translation_pose_m",
                   format_number(pose.metrics.rms_translation_error));
    RecordProperty(controller + "_rms_translation_encoders_m",
                   format_number(encoders.metrics.rms_translation_error));
    RecordProperty(controller + "_max_translation_pose_m",
                   format_number(pose.metrics.max_translation_error));
    RecordProperty(controller + "_max_translation_encoders_m",
                   format_number(encoders.metrics.max_translation_error));
  }
}

TEST(EncoderSensing, ElasticCablesAreRefusedUntilTheStretchedLoopIsStable) {
  // With elastic cables the loop on stretch-compensated encoder lengths diverged within a second
  // on paper_as_built (docs/kinematics.md): the scenario is refused, not run wrong.
  std::string text = scenario_text("paper_as_built");
  const std::string pose_sensing = "sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}";
  const std::size_t at = text.find(pose_sensing);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, pose_sensing.size(), "sensing: {source: encoders, length_noise: 1.0e-5}");
  try {
    parse_scenario(text, "paper_as_built+encoders.yaml", test::source_dir() + "/scenarios");
    FAIL() << "an elastic plant with encoder sensing was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "plant.sensing.source");
  }
}

}  // namespace
}  // namespace cdpr::io
