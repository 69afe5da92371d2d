// The scenario key `plant`: every field reaches the settings, every malformed one is refused with a
// one-line InputError naming the file and the field, and a run with it writes the cable tensions.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

const std::string kHead = R"(robot: ../robots/hephaestus_standin.yaml
control_period: 0.001
trajectory: {start: [2.0, -1.0, 4.0, 0, 0, 0], goal: [2.0, -1.0, 4.0, 0, 0, 0], max_velocity: 0.3, max_acceleration: 0.3, max_jerk: 1.0, hold: 0.2}
controllers:
  smc: {ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}
)";

const std::string kPlant = R"(plant:
  perturb: {mass_scale: 1.1, com_shift: [0.0, 0.02, 0.0], inertia_scale: 1.2, anchor_noise: 0.005}
  cables: {stiffness: 2.0e6, damping: 1000.0}
  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: 0.5, max_torque: 1000.0}
  sensing: {position_noise: 1.0e-5, orientation_noise: 1.0e-5}
  delay_steps: 1
  seed: 7
)";

Scenario parse(const std::string& text) {
  const std::string dir = std::filesystem::path(test::example_scenario()).parent_path().string();
  return parse_scenario(text, "as_built.yaml", dir);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantFile, EveryFieldReachesTheSettings) {
  const Scenario s = parse(kHead + kPlant);
  ASSERT_TRUE(s.plant.has_value());
  const sim::PlantSettings& p = *s.plant;
  ASSERT_TRUE(p.perturb && p.cables && p.winches && p.sensing);
  EXPECT_EQ(p.perturb->mass_scale, 1.1);
  EXPECT_EQ(p.perturb->com_shift, Vector3(0.0, 0.02, 0.0));
  EXPECT_EQ(p.perturb->inertia_scale, 1.2);
  EXPECT_EQ(p.perturb->anchor_noise, 0.005);
  EXPECT_EQ(p.cables->stiffness, VectorX::Constant(8, 2e6));
  EXPECT_EQ(p.cables->damping, 1000.0);
  EXPECT_EQ(p.winches->drum_radius, 0.05);
  EXPECT_EQ(p.winches->inertia, 0.01);
  EXPECT_EQ(p.winches->viscous_friction, 0.05);
  EXPECT_EQ(p.winches->coulomb_friction, 0.5);
  EXPECT_EQ(p.winches->max_torque, 1000.0);
  EXPECT_EQ(p.sensing->position_noise, 1e-5);
  EXPECT_EQ(p.sensing->orientation_noise, 1e-5);
  EXPECT_EQ(p.delay_steps, 1);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_FALSE(parse(kHead).plant.has_value());
}

TEST(PlantFile, MalformedFieldsAreRefusedByName) {
  const std::pair<std::string, std::string> cases[] = {
      {"plant: {cables: {stiffness: 2.0e6}}", "plant.winches"},
      {"plant: {winches: {drum_radius: 0.05, inertia: 0.01}}", "plant.cables"},
      {"plant: {cables: {stiffness: -1}, winches: {drum_radius: 0.05, inertia: 0.01}}",
       "plant.cables.stiffness"},
      {"plant: {cables: {stiffness: [1, 2]}, winches: {drum_radius: 0.05, inertia: 0.01}}",
       "plant.cables.stiffness"},
      {"plant: {delay_steps: 1.5}", "plant.delay_steps"},
      {"plant: {delay_steps: -1}", "plant.delay_steps"},
      {"plant: {seed: x}", "plant.seed"},
      {"plant: {sensing: {position_noise: -1}}", "plant.sensing.position_noise"},
      {"plant: {perturb: {mass_scale: 0}}", "plant.perturb.mass_scale"},
      {"plant: {robot: missing.yaml}", "plant.robot"},
      {"plant: {colour: red}", "plant.colour"},
  };
  for (const auto& [yaml, field] : cases) {
    const std::string message = error_of(kHead + yaml + "\n");
    EXPECT_NE(message.find("as_built.yaml"), std::string::npos) << yaml << " -> " << message;
    EXPECT_NE(message.find(field), std::string::npos) << yaml << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(PlantFile, ARunWithCablesWritesTheirTensions) {
  const Scenario s = parse(kHead + kPlant);
  const RunOutput run = run_scenario(s, "smc");
  ASSERT_EQ(run.result.status, sim::SimulationStatus::completed) << run.result.message;
  const std::string csv = timeseries_csv(run.result.record);
  EXPECT_NE(csv.find(",cable_tension_1,"), std::string::npos);
  EXPECT_NE(csv.find(",cable_tension_8\n"), std::string::npos);
  const std::string json = metrics_json(run.metrics, run.result, "smc");
  EXPECT_NE(json.find("\"max_cable_tension\""), std::string::npos);
  EXPECT_NE(json.find("\"min_cable_tension\""), std::string::npos);
  EXPECT_GE(run.metrics.min_cable_tension, 0.0);
  // Without plant, neither appears (the contract's outputs stay as they were).
  const RunOutput ideal = run_scenario(parse(kHead), "smc");
  EXPECT_EQ(timeseries_csv(ideal.result.record).find("cable_tension"), std::string::npos);
  EXPECT_EQ(metrics_json(ideal.metrics, ideal.result, "smc").find("cable_tension"),
            std::string::npos);
}

TEST(PlantFile, SaggingCablesReachThePlantAndTheTimeseries) {
  const std::string winches =
      "  winches: {drum_radius: 0.05, inertia: 0.01, viscous_friction: 0.05, coulomb_friction: "
      "0.5, max_torque: 1000.0}\n";
  const Scenario one =
      parse(kHead + "plant:\n  cables: {stiffness: 3.0e6, mass_per_length: 0.14}\n" + winches);
  EXPECT_EQ(one.plant->cables->mass_per_length, VectorX::Constant(8, 0.14));
  const Scenario each = parse(kHead +
                              "plant:\n  cables: {stiffness: 3.0e6, mass_per_length: [0.1, 0.2, "
                              "0.3, 0.4, 0.5, 0.6, 0.7, 0]}\n" +
                              winches);
  EXPECT_EQ(each.plant->cables->mass_per_length[6], 0.7);
  EXPECT_EQ(each.plant->cables->mass_per_length[7], 0.0);
  for (const char* bad : {"-0.1", "[0.1, 0.2]", "x"}) {
    const std::string message = error_of(
        kHead + "plant:\n  cables: {stiffness: 3.0e6, mass_per_length: " + bad + "}\n" + winches);
    EXPECT_NE(message.find("plant.cables.mass_per_length"), std::string::npos) << message;
  }
  const RunOutput run = run_scenario(one, "smc");
  ASSERT_EQ(run.result.status, sim::SimulationStatus::completed) << run.result.message;
  const std::string csv = timeseries_csv(run.result.record);
  EXPECT_NE(csv.find(",cable_tension_8,cable_sag_1,"), std::string::npos);
  EXPECT_NE(csv.find(",cable_sag_8\n"), std::string::npos);
  ASSERT_TRUE(run.result.record.has_cable_sags);
  EXPECT_GT(run.result.record.cable_sags.back().minCoeff(), 0.0);
  // Straight cables write no sag columns.
  const RunOutput straight = run_scenario(parse(kHead + kPlant), "smc");
  EXPECT_EQ(timeseries_csv(straight.result.record).find("cable_sag"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::io
