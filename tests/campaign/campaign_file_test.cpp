// The campaign file: numbering, random draws, variants and the errors of bad files.
#include "cdpr/io/campaign_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {
namespace fs = std::filesystem;

std::string data_dir() { return test::source_dir() + "/tests/campaign/data"; }

// A campaign file beside the tiny scenario (so its relative path works), removed at the end.
class CampaignText {
 public:
  explicit CampaignText(const std::string& body)
      : path_(data_dir() + "/.campaign-test-" +
              std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml") {
    std::ofstream(path_) << "scenario: tiny_scenario.yaml\n" << body;
  }
  ~CampaignText() { fs::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(CampaignFile, RunsAreTheGridTimesSamplesTimesControllersInTheDocumentedOrder) {
  const Campaign c = load_campaign(data_dir() + "/tiny_campaign.yaml");
  ASSERT_EQ(c.grid_size(), 2u);
  ASSERT_EQ(c.run_count(), 2u * 3u * 2u);
  std::set<std::tuple<std::size_t, std::size_t, std::string>> seen;
  for (std::size_t run = 0; run < c.run_count(); ++run) {
    const RunSpec s = c.run_spec(run);
    EXPECT_EQ(s.controller, c.controllers[run % 2]);
    EXPECT_EQ(s.sample, (run / 2) % 3);
    EXPECT_EQ(s.grid_index, run / 6);
    EXPECT_EQ(s.values[0], s.grid_index == 0 ? "0.2" : "0.4");
    EXPECT_EQ(s.values[3], "20.0 20.0 100.0 0.0 0.0 5.0");
    seen.insert({s.grid_index, s.sample, s.controller});
  }
  EXPECT_EQ(seen.size(), c.run_count());  // every combination exactly once
  EXPECT_THROW((void)c.run_spec(c.run_count()), ArgumentError);
}

TEST(CampaignFile, DrawsDependOnTheSampleOnlySoControllersAndGridPointsShareThem) {
  const Campaign c = load_campaign(data_dir() + "/tiny_campaign.yaml");
  std::map<std::size_t, std::string> mass_of_sample;
  for (std::size_t run = 0; run < c.run_count(); ++run) {
    const RunSpec s = c.run_spec(run);
    const auto [it, inserted] = mass_of_sample.emplace(s.sample, s.values[1]);
    EXPECT_EQ(it->second, s.values[1]) << "run " << run;
  }
  std::set<std::string> distinct;
  for (const auto& [sample, v] : mass_of_sample) distinct.insert(v);
  EXPECT_EQ(distinct.size(), 3u);
}

TEST(CampaignFile, UniformNormalAndChoiceDrawsHaveTheirDistributions) {
  const CampaignText file(
      "controllers: [pid_plus]\nseed: 11\nsamples: 4000\nvary:\n"
      "  plant.perturb.mass_scale: {uniform: [0.8, 1.2]}\n"
      "  plant.perturb.inertia_scale: {normal: [1.0, 0.05]}\n"
      "  plant.delay_steps: {choice: [0, 1, 2, 3]}\n");
  const Campaign c = load_campaign(file.path());
  const std::size_t n = c.run_count();
  double su = 0, sn = 0, snn = 0, umin = 1e9, umax = -1e9;
  std::map<std::string, int> counts;
  for (std::size_t run = 0; run < n; ++run) {
    const RunSpec s = c.run_spec(run);
    const double u = std::stod(s.values[0]), g = std::stod(s.values[1]);
    su += u, sn += g, snn += g * g;
    umin = std::min(umin, u), umax = std::max(umax, u);
    ++counts[s.values[2]];
  }
  const double dn = static_cast<double>(n);
  // Uniform on [0.8, 1.2]: mean 1, std 0.4/sqrt(12); 5-sigma bounds on the sample mean.
  EXPECT_NEAR(su / dn, 1.0, 5.0 * 0.4 / std::sqrt(12.0 * dn));
  EXPECT_GE(umin, 0.8);
  EXPECT_LT(umax, 1.2);
  EXPECT_LT(umin, 0.801);
  EXPECT_GT(umax, 1.199);
  const double mean = sn / dn, var = snn / dn - mean * mean;
  EXPECT_NEAR(mean, 1.0, 5.0 * 0.05 / std::sqrt(dn));
  EXPECT_NEAR(std::sqrt(var), 0.05, 0.05 * 5.0 / std::sqrt(2.0 * dn));
  ASSERT_EQ(counts.size(), 4u);
  for (const auto& [value, count] : counts)  // binomial(4000, 1/4): std ≈ 27
    EXPECT_NEAR(count, 1000, 5 * 27.4) << value;
}

TEST(CampaignFile, TheVariantScenarioCarriesEveryValueExactlyAndItsOwnPlantSeed) {
  const Campaign c = load_campaign(data_dir() + "/tiny_campaign.yaml");
  std::set<std::uint64_t> seeds;
  for (const std::size_t run : {0u, 3u, 11u}) {
    const RunSpec spec = c.run_spec(run);
    const Scenario s = parse_scenario(c.variant_scenario_yaml(run), "variant", c.scenario_dir());
    EXPECT_EQ(s.trajectory.limits.max_velocity, std::stod(spec.values[0]));
    ASSERT_TRUE(s.plant && s.plant->perturb);
    EXPECT_EQ(s.plant->perturb->mass_scale, std::stod(spec.values[1]));  // bit-for-bit
    EXPECT_EQ(s.plant->perturb->com_shift.y(), spec.values[2] == "0.0 0.01 0.0" ? 0.01 : 0.0);
    seeds.insert(s.plant->seed);
  }
  EXPECT_EQ(seeds.size(), 3u);  // samples 0, 1, 2 → three plant seeds
  // Runs 0 and 1 are one sample under two controllers: one plant, one seed.
  const Scenario a = parse_scenario(c.variant_scenario_yaml(0), "a", c.scenario_dir());
  const Scenario b = parse_scenario(c.variant_scenario_yaml(1), "b", c.scenario_dir());
  EXPECT_EQ(a.plant->seed, b.plant->seed);
}

struct BadCase {
  std::string body, field, expected;
};

TEST(CampaignFile, BadFilesGiveOneLineNamingTheFieldAndTheExpectation) {
  const std::vector<BadCase> cases = {
      {"seed: 1\nsurprise: 2\n", "surprise", "one of"},
      {"seed: -1\n", "seed", ">= 0"},
      {"samples: 3\n", "seed", "integer"},
      {"seed: 1\nsamples: 0\n", "samples", "1 .. 1e7"},
      // Too big for one folder: refused before any run list is built (not std::bad_alloc).
      {"seed: 1\nsamples: 100000000\n", "samples", "1 .. 1e7"},
      {"seed: 1\nsamples: 6000000\n", "samples", "at most 1e7 runs"},  // x 2 controllers
      {"seed: 1\nsamples: 1000\nvary:\n  trajectory.max_velocity: {values: [0.1, 0.2]}\n"
       "  trajectory.hold: {values: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}\n"
       "  trajectory.max_jerk: {values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,"
       " 17, 18, 19, 20, 21, 22, 23, 24, 25, 26]}\n"
       "  trajectory.max_acceleration: {values: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9,"
       " 1.0]}\n",
       "vary.trajectory.max_acceleration", "at most 1e7 runs"},
      {"seed: 1\ncontrollers: [pid_plus, lqr]\n", "controllers[1]", "configures"},
      {"seed: 1\nvary:\n  plant.perturb.mass_scale: {uniform: [1.2, 0.8]}\n",
       "vary.plant.perturb.mass_scale.uniform", "low <= high"},
      {"seed: 1\nvary:\n  plant.perturb.mass_scale: {between: [1, 2]}\n",
       "vary.plant.perturb.mass_scale", "one of"},
      {"seed: 1\nvary:\n  disturbances.4.wrench: {values: [[1, 2, 3, 4, 5, 6]]}\n",
       "vary.disturbances.4.wrench", "index"},
      {"seed: 1\nvary:\n  trajectory.max_velocityy: {values: [0.2]}\n", "trajectory.max_velocityy",
       "in the scenario of run 0"},
      {"seed: 1\nvary:\n  trajectory.max_velocity: {values: [-1.0]}\n", "trajectory.max_velocity",
       "trajectory.max_velocity = -1.0"},
  };
  for (const BadCase& bad : cases) {
    const CampaignText file(bad.body);
    try {
      (void)load_campaign(file.path());
      ADD_FAILURE() << "accepted: " << bad.body;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.path()), std::string::npos) << what;
      EXPECT_NE(what.find(bad.field), std::string::npos) << what;
      EXPECT_NE(what.find(bad.expected), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(CampaignFile, ErrorsAboutAVaryPathOrTheScenarioPathGiveTheirLineInTheCampaignFile) {
  // Line 1 is "scenario: tiny_scenario.yaml" (CampaignText), the body starts at line 2.
  const std::vector<std::tuple<std::string, int, std::string>> cases = {
      {"seed: 1\nvary:\n  trajectory.max_velocityy: {values: [0.2]}\n", 4,
       "trajectory.max_velocityy"},
      {"seed: 1\nvary:\n  plant.delay_steps: {values: [0]}\n  trajectory.max_velocity: "
       "{values: [-1.0]}\n",
       5, "trajectory.max_velocity"},
      {"seed: 1\nvary:\n  trajectory.max_velocity: {values: [0.2]}\n"
       "  disturbances.0.wrench: {values: [[1, 2, 3]]}\n",
       5, "disturbances[0].wrench"},
      {"seed: 1\nvary:\n  trajectory.max_velocity: {values: [0.2]}\n"
       "  disturbances.4.wrench: {values: [[1, 2, 3, 4, 5, 6]]}\n",
       5, "vary.disturbances.4.wrench"},
  };
  for (const auto& [body, line, field] : cases) {
    const CampaignText file(body);
    try {
      (void)load_campaign(file.path());
      ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file.path() + ":" + std::to_string(line) + ": " + field + ": ", 0), 0u)
          << what;
    }
  }
  // A misspelled scenario path: the campaign's line 1, not the missing file's name alone.
  const fs::path missing =
      fs::temp_directory_path() / ("cdpr-campaign-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(missing) << "# a campaign\nscenario: tiny_scenari.yaml\nseed: 1\n";
  try {
    (void)load_campaign(missing.string());
    ADD_FAILURE() << "accepted a missing scenario";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(missing.string() + ":2: scenario: got tiny_scenari.yaml", 0), 0u) << what;
    EXPECT_NE(what.find("no such file"), std::string::npos) << what;
  }
  fs::remove(missing);
}

TEST(CampaignFile, TheIdentityChangesWithWhatChangesTheRunsAndOnlyWithThat) {
  // A campaign, its scenario and its robot in a folder of their own.
  const fs::path dir = fs::temp_directory_path() / ("cdpr-identity-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string scenario;
  {
    std::ifstream in(data_dir() + "/tiny_scenario.yaml");
    scenario.assign(std::istreambuf_iterator<char>(in), {});
  }
  scenario.replace(scenario.find("../../../robots/cogiro.yaml"), 27, "robot.yaml");
  std::ofstream(dir / "scenario.yaml") << scenario;
  fs::copy_file(test::source_dir() + "/robots/cogiro.yaml", dir / "robot.yaml");
  const std::string body =
      "scenario: scenario.yaml\nseed: 7\nsamples: 3\nvary:\n"
      "  plant.perturb.mass_scale: {uniform: [0.9, 1.1]}\n";
  const auto identity_of = [&](const std::string& text) {
    std::ofstream(dir / "campaign.yaml", std::ios::trunc) << text;
    return load_campaign((dir / "campaign.yaml").string()).identity();
  };
  const std::string original = identity_of(body);
  EXPECT_EQ(identity_of("# a comment\n" + body), original);  // formatting is not the campaign
  EXPECT_NE(identity_of(std::string(body).replace(body.find("seed: 7"), 7, "seed: 8")), original);
  EXPECT_NE(identity_of(std::string(body).replace(body.find("samples: 3"), 10, "samples: 4")),
            original);
  EXPECT_NE(identity_of(std::string(body).replace(body.find("1.1]"), 3, "1.2")), original);
  // The robot file the scenario names is part of it.
  std::string robot;
  {
    std::ifstream in(dir / "robot.yaml");
    robot.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir / "robot.yaml", std::ios::trunc) << robot << "\n# edited\n";
  EXPECT_NE(identity_of(body), original);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cdpr::io
