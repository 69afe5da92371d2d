// The workspace files: with an orientation grid the volume counts positions feasible in every
// orientation, not poses (issue 22: one position × 4515 orientations printed 4.515 m³); the
// clearance column appears with the interference criterion only.
#include "cdpr/io/workspace_output.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/standin.hpp"

namespace cdpr::io {
namespace {

analysis::WorkspaceGrid one_position_many_orientations() {
  analysis::WorkspaceGrid grid;
  grid.axes = {analysis::GridAxis{2.0, 2.0, 0.1},  analysis::GridAxis{0.0, 0.0, 0.1},
               analysis::GridAxis{6.5, 6.5, 0.1},  analysis::GridAxis{-1.0, 1.0, 0.1},
               analysis::GridAxis{-1.0, 1.0, 0.1}, analysis::GridAxis{0.0, 0.0, 1.0}};
  return grid;
}

TEST(WorkspaceOutput, OrientationGridVolumeCountsPositionsNotPoses) {
  const model::RobotModel robot(test::standin_description());
  analysis::WorkspaceSettings settings;
  settings.static_tensions = false;
  WorkspaceRun run{&robot, "standin.yaml", settings,
                   analysis::analyse_workspace(robot, one_position_many_orientations(), settings)};
  const nlohmann::json j = nlohmann::json::parse(workspace_summary_json(run));
  EXPECT_EQ(j["poses"].get<long long>(), 21 * 21);
  EXPECT_GT(j["feasible"].get<long long>(), 0);  // some orientations hold, not all
  EXPECT_LT(j["feasible"].get<long long>(), 21 * 21);
  EXPECT_EQ(j["positions"].get<long long>(), 1);
  EXPECT_EQ(j["orientations_per_position"].get<long long>(), 21 * 21);
  // Not every orientation is feasible at the one position: no total-orientation volume.
  EXPECT_EQ(j["feasible_positions"].get<long long>(), 0);
  EXPECT_EQ(j["volume"].get<double>(), 0.0);
  const std::string md = workspace_report_md(run);
  EXPECT_NE(md.find("feasible volume: 0 m^3"), std::string::npos) << md;
  EXPECT_NE(md.find("feasible orientations:"), std::string::npos) << md;

  // A smaller orientation box that is feasible throughout: the one position counts, S³.
  analysis::WorkspaceGrid small = one_position_many_orientations();
  small.axes[3] = {-0.1, 0.1, 0.1};
  small.axes[4] = {-0.1, 0.1, 0.1};
  run.result = analysis::analyse_workspace(robot, small, settings);
  ASSERT_EQ(run.result.feasible, 9);
  const nlohmann::json k = nlohmann::json::parse(workspace_summary_json(run));
  EXPECT_EQ(k["feasible_positions"].get<long long>(), 1);
  EXPECT_NEAR(k["volume"].get<double>(), 0.1 * 0.1 * 0.1, 1e-15);
}

TEST(WorkspaceOutput, WithoutAnOrientationGridNothingChanges) {
  const model::RobotModel robot(test::standin_description());
  analysis::WorkspaceGrid grid;
  grid.axes = {analysis::GridAxis{1.0, 3.0, 0.5}, analysis::GridAxis{-2.0, 2.0, 0.5},
               analysis::GridAxis{4.0, 5.0, 0.5}, analysis::GridAxis{0.0, 0.0, 1.0},
               analysis::GridAxis{0.0, 0.0, 1.0}, analysis::GridAxis{0.0, 0.0, 1.0}};
  analysis::WorkspaceSettings settings;
  WorkspaceRun run{&robot, "standin.yaml", settings,
                   analysis::analyse_workspace(robot, grid, settings)};
  const nlohmann::json j = nlohmann::json::parse(workspace_summary_json(run));
  EXPECT_FALSE(j.contains("positions"));
  EXPECT_FALSE(j.contains("min_cable_clearance"));
  EXPECT_NEAR(j["volume"].get<double>(), j["feasible"].get<double>() * 0.125, 1e-12);
  const std::string csv = workspace_csv(run.result);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "x,y,z,roll,pitch,yaw,feasible,capacity_margin,min_static_tension,max_static_tension");
  // With the clearance criterion the column is there, one value per row.
  run.settings.min_cable_clearance = 0.05;
  run.result = analysis::analyse_workspace(robot, grid, run.settings);
  const std::string with = workspace_csv(run.result, true);
  EXPECT_EQ(with.substr(0, with.find('\n')),
            "x,y,z,roll,pitch,yaw,feasible,capacity_margin,min_static_tension,max_static_tension,"
            "min_cable_clearance");
  EXPECT_EQ(nlohmann::json::parse(workspace_summary_json(run))["min_cable_clearance"], 0.05);
}

}  // namespace
}  // namespace cdpr::io
