#pragma once
//! The wrench-feasible workspace on a grid of poses: for each pose its capacity margin
//! (capacity_margin.hpp), whether it is feasible, and the min-norm static tensions that
//! `cdpr inspect` reports there (tension::TensionDistributor's exact case).
//!
//! Threads split the grid into contiguous blocks; every pose's result lands in its own slot, so
//! the output is the same whatever the thread count.
#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "cdpr/analysis/capacity_margin.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::analysis {

//! Values min, min + step, … up to max (inclusive within 1e-9 of a step); step > 0, or a single
//! value when min == max.
struct GridAxis {
  double min = 0.0;
  double max = 0.0;
  double step = 1.0;

  int count() const;
  double value(int index) const { return min + step * index; }
};

//! Axes x, y, z (m, world frame) and roll, pitch, yaw (rad, docs/conventions.md). The pose index
//! runs x fastest, then y, z, roll, pitch, yaw.
struct WorkspaceGrid {
  std::array<GridAxis, 6> axes;

  long long size() const;
  PoseVector pose(long long index) const;
};

//! Throws cdpr::ArgumentError on a non-finite axis, max < min, a non-positive step with
//! max > min, or more than `max_poses` poses.
void validate(const WorkspaceGrid& grid, long long max_poses);

struct WorkspaceSettings {
  CapacityMarginSettings margin;
  tension::TensionSettings tension;  //!< of the static tensions (inspect's defaults)
  int threads = 0;                   //!< 0: std::thread::hardware_concurrency()
  bool static_tensions = true;       //!< false: skip the tension QP (margin and feasibility only)
  long long max_poses = 50'000'000;  //!< larger grids are refused (memory)
  //! The interference criterion (`--clearance D`): when set, every pose's least cable–cable
  //! distance is computed (model/cable_interference.hpp) and a pose is feasible only when it is
  //! ≥ this (m, ≥ 0) besides wrench feasibility.
  std::optional<double> min_cable_clearance;
};

struct WorkspacePoint {
  //! capacity_margin ≥ 0 (and, with the clearance criterion, cable_clearance ≥ the minimum)
  bool feasible = false;
  double capacity_margin = 0.0;  //!< N, −∞ where W is undefined (a cable of zero length)
  //! Extremes of the min-norm static tensions (N), as `cdpr inspect`'s static_tensions; NaN when
  //! not computed or W undefined.
  double min_static_tension = 0.0;
  double max_static_tension = 0.0;
  //! m, the least distance between two cable segments; NaN when not computed (no clearance
  //! criterion) or W undefined, +∞ when no pair is checked (every pair shares an end point).
  double cable_clearance = std::numeric_limits<double>::quiet_NaN();
};

struct WorkspaceResult {
  WorkspaceGrid grid;
  std::vector<WorkspacePoint> points;       //!< one per grid pose, in grid order
  long long feasible = 0;                   //!< count
  long long smallest_margin = -1;           //!< index of the smallest finite margin, −1 if none
  long long largest_margin = -1;            //!< index of the largest margin, −1 if none
  long long smallest_feasible_margin = -1;  //!< the thinnest feasible pose, −1 if none
  int threads = 1;                          //!< threads used
  //! The grid's positions (x·y·z counts) and those where every orientation of the grid is
  //! feasible (the total-orientation workspace); equal to poses and feasible without an
  //! orientation grid.
  long long positions = 0;
  long long feasible_positions = 0;
};

//! Analyses every pose of the grid. Throws cdpr::ArgumentError on invalid settings or grid.
WorkspaceResult analyse_workspace(const model::RobotModel& model, const WorkspaceGrid& grid,
                                  const WorkspaceSettings& settings = {});

}  // namespace cdpr::analysis
