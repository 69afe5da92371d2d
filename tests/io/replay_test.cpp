// The replay page's data: decimation that keeps the pose within tolerance of every recorded
// sample and every sample at the disturbance, text that cannot break out of the data block, and
// the one place the tension source comes from.
#include "cdpr/io/replay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cdpr/core/error.hpp"
#include "support/paths.hpp"

namespace {
using cdpr::PoseVector;
using cdpr::VectorX;

constexpr double kPeriod = 1e-3;

//! A 6 s record at 1 kHz: a smooth swing, a sharp kick at the disturbance (2.0 s to 2.2 s) and
//! seeded noise on the tensions.
cdpr::sim::Record synthetic_record(int num_cables, std::size_t samples = 6001) {
  cdpr::sim::Record record;
  record.num_cables = num_cables;
  record.resize(samples);
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = kPeriod * static_cast<double>(k);
    const double kick =
        t > 2.0 ? 0.05 * std::exp(-(t - 2.0) / 0.05) * std::sin(60.0 * (t - 2.0)) : 0.0;
    record.time[k] = t;
    record.pose_ref[k] << 2.0, -1.0 + 0.2 * t, 4.0 + 0.1 * t, 0.0, 0.0, 0.0;
    record.pose[k] = record.pose_ref[k];
    record.pose[k][0] += kick + 0.01 * std::sin(3.0 * t);
    record.pose[k][5] = 0.02 * std::sin(2.0 * t) + kick;
    record.error_translation[k] = (record.pose_ref[k] - record.pose[k]).head<3>().norm();
    for (int i = 0; i < num_cables; ++i)
      record.tensions[k][i] = 5000.0 + 1000.0 * std::sin(t + i) + 8e4 * kick + noise(rng);
  }
  return record;
}

std::vector<cdpr::sim::Disturbance> the_gust() {
  cdpr::sim::Disturbance gust;
  gust.start = 2.0;
  gust.duration = 0.2;
  gust.wrench << 8000.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  return {gust};
}

TEST(ReplaySamples, InterpolationOfTheKeptSamplesStaysWithinToleranceEverywhere) {
  const cdpr::sim::Record record = synthetic_record(8);
  const cdpr::io::ReplaySampling sampling;
  const auto kept = cdpr::io::replay_sample_indices(record, record.tensions, the_gust(), sampling);
  ASSERT_GE(kept.size(), 2u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), record.size() - 1);
  // Far fewer samples than the record, but never further apart than the stride.
  EXPECT_LT(kept.size(), record.size() / 4);
  for (std::size_t s = 1; s < kept.size(); ++s) {
    ASSERT_GT(kept[s], kept[s - 1]);
    EXPECT_LE(kept[s] - kept[s - 1], sampling.max_stride);
  }
  // What the page does (linear interpolation in time), re-done here for every recorded sample.
  std::size_t segment = 0;
  double worst_position = 0.0, worst_angle = 0.0, worst_tension = 0.0;
  for (std::size_t k = 0; k < record.size(); ++k) {
    while (kept[segment + 1] < k) ++segment;
    const std::size_t a = kept[segment], b = kept[segment + 1];
    const double s = (record.time[k] - record.time[a]) / (record.time[b] - record.time[a]);
    const PoseVector pose = (1.0 - s) * record.pose[a] + s * record.pose[b];
    const VectorX tension = (1.0 - s) * record.tensions[a] + s * record.tensions[b];
    worst_position =
        std::max(worst_position, (pose - record.pose[k]).head<3>().cwiseAbs().maxCoeff());
    worst_angle = std::max(worst_angle, (pose - record.pose[k]).tail<3>().cwiseAbs().maxCoeff());
    worst_tension = std::max(worst_tension, (tension - record.tensions[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst_position, sampling.position_tolerance * (1 + 1e-9));
  EXPECT_LE(worst_angle, sampling.angle_tolerance * (1 + 1e-9));
  EXPECT_LE(worst_tension, sampling.tension_tolerance * (1 + 1e-9));
}

TEST(ReplaySamples, KeepsEverySampleAroundTheDisturbance) {
  const cdpr::sim::Record record = synthetic_record(8);
  const cdpr::io::ReplaySampling sampling;
  const auto kept = cdpr::io::replay_sample_indices(record, record.tensions, the_gust(), sampling);
  std::vector<bool> is_kept(record.size(), false);
  for (std::size_t k : kept) is_kept[k] = true;
  int inside = 0;
  for (std::size_t k = 0; k < record.size(); ++k) {
    const double t = record.time[k];
    if (t >= 2.0 - sampling.disturbance_margin && t <= 2.2 + sampling.disturbance_margin) {
      EXPECT_TRUE(is_kept[k]) << "t = " << t;
      ++inside;
    }
  }
  EXPECT_GE(inside, 239);
  // Without the disturbance the same smooth stretch before it is thinned out.
  const auto thin = cdpr::io::replay_sample_indices(record, record.tensions, {}, sampling);
  EXPECT_LT(thin.size(), kept.size());
}

TEST(ReplaySamples, RefusesATensionSourceOfAnotherLength) {
  const cdpr::sim::Record record = synthetic_record(8, 100);
  const std::vector<VectorX> short_source(99, VectorX::Zero(8));
  EXPECT_THROW((void)cdpr::io::replay_sample_indices(record, short_source, {}),
               cdpr::ArgumentError);
}

//! The JSON of the page's data block, read back the way a browser finds the end of the element.
nlohmann::json data_block(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cdpr-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t start = begin + open.size();
  const std::size_t end = html.find("</script", start);  // the HTML parser ends the element here
  return nlohmann::json::parse(html.substr(start, end - start));
}

struct ReplayPage : ::testing::Test {
  void SetUp() override {
    scenario = cdpr::io::load_scenario(cdpr::test::example_scenario());
    cdpr::model::RobotDescription description = scenario.robot->description();
    description.name = hostile;
    scenario.robot = std::make_shared<const cdpr::model::RobotModel>(description);
    scenario.path = "a <b>scenario</b> & \"quotes\".yaml";
    result.record = synthetic_record(scenario.robot->num_cables());
    result.stop_time = result.record.time.back();
  }
  const std::string hostile = "</script><img src=x onerror=alert(1)>";
  cdpr::io::Scenario scenario;
  cdpr::sim::SimulationResult result;
};

TEST_F(ReplayPage, HostileTextStaysInsideTheDataBlockAndComesBackExactly) {
  cdpr::io::ReplayRun run;
  run.controller = "<b>pid</b>";
  run.result = &result;
  const std::string html = cdpr::io::replay_html(scenario, {run});
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  const nlohmann::json data = data_block(html);
  EXPECT_EQ(data["robot"]["name"], hostile);
  EXPECT_EQ(data["scenario"]["file"], scenario.path);
  EXPECT_EQ(data["runs"][0]["controller"], "<b>pid</b>");
}

TEST_F(ReplayPage, CarriesTheRecordedPosesAndTheCommandedTensionsByDefault) {
  cdpr::io::ReplayRun run;
  run.controller = "pid_plus";
  run.result = &result;
  const nlohmann::json data = data_block(cdpr::io::replay_html(scenario, {run}));
  EXPECT_EQ(data["tension_source"], "commanded tensions");
  const auto& r = data["runs"][0];
  const std::size_t n = r["t"].size();
  const int m = scenario.robot->num_cables();
  ASSERT_EQ(r["pose"].size(), 6 * n);
  ASSERT_EQ(r["tension"].size(), m * n);
  for (std::size_t s = 0; s < n; ++s) {
    const double t = r["t"][s].get<double>();
    const auto k = static_cast<std::size_t>(std::lround(t / kPeriod));
    ASSERT_NEAR(result.record.time[k], t, 1e-9);
    for (int c = 0; c < 6; ++c)
      EXPECT_NEAR(r["pose"][6 * s + c].get<double>(), result.record.pose[k][c], 5e-7);
    for (int i = 0; i < m; ++i)
      EXPECT_NEAR(r["tension"][m * s + i].get<double>(), result.record.tensions[k][i], 5e-3);
  }
  const auto& anchors = data["robot"]["anchors"];
  ASSERT_EQ(anchors.size(), 3u * m);
  EXPECT_NEAR(anchors[3].get<double>(), scenario.robot->anchors_world()(0, 1), 1e-6);
}

TEST_F(ReplayPage, ColoursByTheCableTensionsWhenGiven) {
  std::vector<VectorX> cable(result.record.size(),
                             VectorX::Constant(scenario.robot->num_cables(), 777.0));
  cdpr::io::ReplayRun run;
  run.controller = "mpc";
  run.result = &result;
  run.cable_tensions = &cable;
  const nlohmann::json data = data_block(cdpr::io::replay_html(scenario, {run}));
  EXPECT_EQ(data["tension_source"], "cable tensions");
  for (const auto& v : data["runs"][0]["tension"]) EXPECT_EQ(v.get<double>(), 777.0);
  cable.pop_back();
  EXPECT_THROW((void)cdpr::io::replay_html(scenario, {run}), cdpr::ArgumentError);
}

TEST_F(ReplayPage, ASixSecondRunIsSmall) {
  cdpr::io::ReplayRun run;
  run.controller = "pid_plus";
  run.result = &result;
  const std::string html = cdpr::io::replay_html(scenario, {run, run, run});
  const std::string one = cdpr::io::replay_html(scenario, {run});
  // three.js itself is about 0.85 MB; each run's data adds a small part of that.
  EXPECT_LT(html.size(), 2'000'000u);
  EXPECT_LT(html.size() - one.size(), 2 * 250'000u);
  EXPECT_THROW((void)cdpr::io::replay_html(scenario, {}), cdpr::ArgumentError);
}

}  // namespace

namespace {

TEST_F(ReplayPage, TheLegendSitsBesideTheViewAndNamesItsSourceOnce) {
  // The issue: the colour bar read "cable tension, cable tensions" and the legend covered the 3D
  // view (it was positioned over it). The legend is now a panel before the view in one row.
  cdpr::io::ReplayRun run;
  run.controller = "mpc";
  run.result = &result;
  const std::string html = cdpr::io::replay_html(scenario, {run});
  EXPECT_EQ(html.find("cable tension, <span id=\"tension-source\">"), std::string::npos);
  EXPECT_NE(html.find("colour: <span id=\"tension-source\">"), std::string::npos);
  const std::size_t main = html.find("<div id=\"main\">"), hud = html.find("<div id=\"hud\">"),
                    view = html.find("<div id=\"view\">");
  ASSERT_NE(main, std::string::npos);
  EXPECT_LT(main, hud);
  EXPECT_LT(hud, view);  // a sibling before the view, not a child over it
  EXPECT_EQ(html.find("#hud { position: absolute"), std::string::npos);
  // The tension plot's axis reaches the run's own largest tension, not only 1.05·τmax.
  EXPECT_NE(html.find("Math.max(tensionHigh, run.tensionPeak)"), std::string::npos);
}

}  // namespace
