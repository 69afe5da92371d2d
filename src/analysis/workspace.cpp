#include "cdpr/analysis/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "cdpr/core/error.hpp"
#include "cdpr/model/cable_interference.hpp"
#include "cdpr/model/dynamics.hpp"

namespace cdpr::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! One thread's share: poses [begin, end) into `points`, with its own preallocated data.
void analyse_block(const model::RobotModel& model, const WorkspaceGrid& grid,
                   const WorkspaceSettings& settings, long long begin, long long end,
                   std::vector<WorkspacePoint>& points) {
  CapacityMarginData data(model);
  tension::TensionDistributor distributor(model, settings.tension);
  model::DynamicsTerms dynamics;
  VectorX tensions(model.num_cables());
  for (long long index = begin; index < end; ++index) {
    WorkspacePoint& point = points[static_cast<std::size_t>(index)];
    const model::PlatformPose pose = model::PlatformPose::from_vector(grid.pose(index));
    try {
      model::compute_cable_state(model, pose, data.cables);
    } catch (const ArgumentError&) {  // a cable of zero length: W is undefined there
      point = {false, -std::numeric_limits<double>::infinity(), kNaN, kNaN, kNaN};
      continue;
    }
    model::compute_mass_and_gravity(model, pose, dynamics);
    const CapacityMarginResult margin = capacity_margin(
        model, data.cables.wrench_matrix, dynamics.gravity_wrench, settings.margin, data);
    point.feasible = margin.feasible;
    point.capacity_margin = margin.margin;
    point.min_static_tension = point.max_static_tension = kNaN;
    if (settings.static_tensions) {
      distributor.solve(data.cables.wrench_matrix, -dynamics.gravity_wrench, tensions);
      point.min_static_tension = tensions.minCoeff();
      point.max_static_tension = tensions.maxCoeff();
    }
    if (settings.min_cable_clearance) {
      point.cable_clearance = model::min_cable_clearance(data.cables, pose).distance;
      point.feasible = point.feasible && point.cable_clearance >= *settings.min_cable_clearance;
    }
  }
}

}  // namespace

int GridAxis::count() const {
  if (max == min) return 1;
  return static_cast<int>(std::floor((max - min) / step + 1e-9)) + 1;
}

long long WorkspaceGrid::size() const {
  long long n = 1;
  for (const GridAxis& axis : axes) n *= axis.count();
  return n;
}

PoseVector WorkspaceGrid::pose(long long index) const {
  PoseVector x;
  for (int k = 0; k < 6; ++k) {
    const int count = axes[static_cast<std::size_t>(k)].count();
    x[k] = axes[static_cast<std::size_t>(k)].value(static_cast<int>(index % count));
    index /= count;
  }
  return x;
}

void validate(const WorkspaceGrid& grid, long long max_poses) {
  double poses = 1.0;  // in floating point: the product may overflow an integer
  for (const GridAxis& axis : grid.axes) {
    if (!std::isfinite(axis.min) || !std::isfinite(axis.max) || !std::isfinite(axis.step))
      throw ArgumentError("workspace grid: axis bounds and steps must be finite");
    if (axis.max < axis.min) throw ArgumentError("workspace grid: an axis has max < min");
    if (axis.max > axis.min && !(axis.step > 0.0))
      throw ArgumentError("workspace grid: the step of a non-empty range must be positive");
    poses *= axis.max > axis.min ? std::floor((axis.max - axis.min) / axis.step + 1e-9) + 1.0 : 1.0;
  }
  if (poses > static_cast<double>(max_poses))
    throw ArgumentError("workspace grid: more poses than max_poses");
}

WorkspaceResult analyse_workspace(const model::RobotModel& model, const WorkspaceGrid& grid,
                                  const WorkspaceSettings& settings) {
  validate(settings.margin);
  validate(grid, settings.max_poses);
  if (settings.min_cable_clearance &&
      !(*settings.min_cable_clearance >= 0.0 && std::isfinite(*settings.min_cable_clearance)))
    throw ArgumentError("workspace: the minimum cable clearance must be finite and >= 0");
  WorkspaceResult result;
  result.grid = grid;
  const long long n = grid.size();
  result.points.resize(static_cast<std::size_t>(n));

  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const long long wanted = settings.threads > 0 ? settings.threads : hardware;
  result.threads = static_cast<int>(std::clamp(wanted, 1LL, std::max(1LL, n / 64 + 1)));
  if (result.threads == 1) {
    analyse_block(model, grid, settings, 0, n, result.points);
  } else {
    std::vector<std::thread> workers;
    for (int t = 0; t < result.threads; ++t) {
      const long long begin = n * t / result.threads, end = n * (t + 1) / result.threads;
      workers.emplace_back(analyse_block, std::cref(model), std::cref(grid), std::cref(settings),
                           begin, end, std::ref(result.points));
    }
    for (std::thread& w : workers) w.join();
  }

  // Extremes in grid order: the first pose wins a tie, whatever the threads.
  const auto margin = [&result](long long i) {
    return result.points[static_cast<std::size_t>(i)].capacity_margin;
  };
  for (long long i = 0; i < n; ++i) {
    const WorkspacePoint& p = result.points[static_cast<std::size_t>(i)];
    result.feasible += p.feasible ? 1 : 0;
    if (!std::isfinite(p.capacity_margin)) continue;
    if (result.smallest_margin < 0 || p.capacity_margin < margin(result.smallest_margin))
      result.smallest_margin = i;
    if (result.largest_margin < 0 || p.capacity_margin > margin(result.largest_margin))
      result.largest_margin = i;
    if (p.feasible && (result.smallest_feasible_margin < 0 ||
                       p.capacity_margin < margin(result.smallest_feasible_margin)))
      result.smallest_feasible_margin = i;
  }

  // Positions run fastest in the pose index (x, y, z before the angles): position = index mod
  // positions. A position counts when every one of its orientations is feasible.
  result.positions = 1;
  for (int k = 0; k < 3; ++k) result.positions *= grid.axes[static_cast<std::size_t>(k)].count();
  std::vector<char> all_feasible(static_cast<std::size_t>(result.positions), 1);
  for (long long i = 0; i < n; ++i)
    if (!result.points[static_cast<std::size_t>(i)].feasible)
      all_feasible[static_cast<std::size_t>(i % result.positions)] = 0;
  result.feasible_positions = std::count(all_feasible.begin(), all_feasible.end(), 1);
  return result;
}

}  // namespace cdpr::analysis
