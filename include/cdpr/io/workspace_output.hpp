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
//! max_static_tension, and min_cable_clearance (m) when `clearance_column` (the run had the
//! clearance criterion); one row per pose in grid order, numbers in shortest round-trip form.
std::string workspace_csv(const analysis::WorkspaceResult& result, bool clearance_column = false);

//! summary.json: the contract's poses, feasible, feasible_fraction, volume, then (with an
//! orientation grid) positions, feasible_positions, orientations_per_position, then the grid,
//! the settings, where the margin is smallest and largest, and the anchors (for the figures).
//! volume = feasible_positions × S³ with an orientation grid (a position counts when all its
//! orientations are feasible), feasible × S³ otherwise (the same thing).
std::string workspace_summary_json(const WorkspaceRun& run);

//! report.md: the summary in words.
std::string workspace_report_md(const WorkspaceRun& run);

//! Writes the three files into `dir` (created; each file atomically).
void write_workspace(const std::string& dir, const WorkspaceRun& run);

}  // namespace cdpr::io
