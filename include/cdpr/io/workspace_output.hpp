#pragma once
//! The files of `cdpr workspace`: workspace.csv, summary.json and report.md (docs/workspace.md).
#include <string>

#include "cdpr/analysis/workspace.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

//! What the files say besides the result: the robot and the settings it was computed with.
struct WorkspaceRun {
  const model::RobotModel* robot = nullptr;
  std::string robot_file;
  analysis::WorkspaceSettings settings;
  analysis::WorkspaceResult result;
};

//! workspace.csv: x, y, z, roll, pitch, yaw, feasible (0/1), capacity_margin, min_static_tension,
//! max_static_tension; one row per pose in grid order, numbers in shortest round-trip form.
std::string workspace_csv(const analysis::WorkspaceResult& result);

//! summary.json: the contract's poses, feasible, feasible_fraction, volume, then the grid, the
//! settings, where the margin is smallest and largest, and the anchors (for the figures).
std::string workspace_summary_json(const WorkspaceRun& run);

//! report.md: the summary in words.
std::string workspace_report_md(const WorkspaceRun& run);

//! Writes the three files into `dir` (created; each file atomically).
void write_workspace(const std::string& dir, const WorkspaceRun& run);

}  // namespace cdpr::io
