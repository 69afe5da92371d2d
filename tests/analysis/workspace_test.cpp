// Workspace grids: pose order, thread-count independence, and every pose's answer against the
// tension distributor that `cdpr inspect` uses (feasible ⇔ its exact case; the same tensions).
#include "cdpr/analysis/workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/standin.hpp"

namespace cdpr::analysis {
namespace {

WorkspaceGrid standin_grid(double step) {
  WorkspaceGrid grid;
  grid.axes = {GridAxis{-1.0, 5.0, step}, GridAxis{-8.0, 8.0, step}, GridAxis{-1.0, 14.0, step},
               GridAxis{0.05, 0.05, 1.0}, GridAxis{0.0, 0.0, 1.0},   GridAxis{-0.1, -0.1, 1.0}};
  return grid;
}

TEST(WorkspaceGrid, CountsAndOrdersPosesXFastest) {
  const GridAxis tenths{0.0, 1.0, 0.1};
  EXPECT_EQ(tenths.count(), 11);  // 1.0 / 0.1 is 9.999…: the end point still counts
  EXPECT_EQ((GridAxis{2.0, 2.0, 0.0}).count(), 1);
  WorkspaceGrid grid;
  grid.axes = {GridAxis{0.0, 2.0, 1.0}, GridAxis{0.0, 1.0, 1.0}, GridAxis{5.0, 5.0, 1.0},
               GridAxis{0.0, 0.0, 1.0}, GridAxis{0.0, 0.0, 1.0}, GridAxis{-0.5, 0.5, 0.5}};
  EXPECT_EQ(grid.size(), 3 * 2 * 3);
  EXPECT_DOUBLE_EQ(grid.pose(1)[0], 1.0);
  EXPECT_DOUBLE_EQ(grid.pose(3)[1], 1.0);
  EXPECT_DOUBLE_EQ(grid.pose(3)[0], 0.0);
  EXPECT_DOUBLE_EQ(grid.pose(6)[5], 0.0);
  EXPECT_DOUBLE_EQ(grid.pose(17)[5], 0.5);
  EXPECT_DOUBLE_EQ(grid.pose(17)[2], 5.0);
}

TEST(WorkspaceGrid, InvalidGridsThrow) {
  WorkspaceGrid grid = standin_grid(1.0);
  grid.axes[1] = {1.0, 0.0, 1.0};
  EXPECT_THROW(validate(grid, 1000000), ArgumentError);
  grid = standin_grid(0.0);
  EXPECT_THROW(validate(grid, 1000000), ArgumentError);
  grid = standin_grid(1e-4);
  EXPECT_THROW(validate(grid, 1000000), ArgumentError);
  grid = standin_grid(1.0);
  grid.axes[0].max = std::nan("");
  EXPECT_THROW(validate(grid, 1000000), ArgumentError);
  EXPECT_NO_THROW(validate(standin_grid(1.0), 1000000));
}

TEST(Workspace, SameBitsWhateverTheThreadCount) {
  const model::RobotModel robot(test::standin_description());
  const WorkspaceGrid grid = standin_grid(0.75);
  WorkspaceSettings settings;
  settings.threads = 1;
  const WorkspaceResult one = analyse_workspace(robot, grid, settings);
  for (int threads : {2, 3, 7}) {
    settings.threads = threads;
    const WorkspaceResult many = analyse_workspace(robot, grid, settings);
    EXPECT_EQ(many.threads, threads);
    ASSERT_EQ(many.points.size(), one.points.size());
    const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    for (std::size_t i = 0; i < one.points.size(); ++i) {
      const WorkspacePoint &a = one.points[i], &b = many.points[i];
      ASSERT_TRUE(a.feasible == b.feasible && same_bits(a.capacity_margin, b.capacity_margin) &&
                  same_bits(a.min_static_tension, b.min_static_tension) &&
                  same_bits(a.max_static_tension, b.max_static_tension))
          << threads << " threads, pose " << i;
    }
    EXPECT_EQ(many.feasible, one.feasible);
    EXPECT_EQ(many.smallest_margin, one.smallest_margin);
    EXPECT_EQ(many.largest_margin, one.largest_margin);
  }
}

TEST(Workspace, FeasibleAndStaticTensionsAreTheDistributorsAtEveryPose) {
  const model::RobotModel robot(test::standin_description());
  const WorkspaceGrid grid = standin_grid(1.0);
  const WorkspaceResult result = analyse_workspace(robot, grid, {});
  tension::TensionDistributor distributor(robot);
  model::CableState cables = model::make_cable_state(robot);
  model::DynamicsTerms dynamics;
  VectorX tau;
  long long feasible = 0, compared = 0;
  for (long long i = 0; i < grid.size(); ++i) {
    const WorkspacePoint& p = result.points[static_cast<std::size_t>(i)];
    const model::PlatformPose pose = model::PlatformPose::from_vector(grid.pose(i));
    model::compute_cable_state(robot, pose, cables);
    model::compute_mass_and_gravity(robot, pose, dynamics);
    const bool exact =
        distributor.solve(cables.wrench_matrix, -dynamics.gravity_wrench, tau).kind ==
        tension::TensionCase::exact;
    feasible += p.feasible;
    EXPECT_DOUBLE_EQ(p.min_static_tension, tau.minCoeff());
    EXPECT_DOUBLE_EQ(p.max_static_tension, tau.maxCoeff());
    if (std::abs(p.capacity_margin) < 1e-6 * 14000.0) continue;  // on the boundary
    ++compared;
    EXPECT_EQ(p.feasible, exact) << "pose " << i << ", margin " << p.capacity_margin;
  }
  EXPECT_EQ(result.feasible, feasible);
  EXPECT_GT(feasible, 50);
  EXPECT_LT(feasible, grid.size() - 50);
  EXPECT_GT(compared, grid.size() - 5);
  const auto margin = [&](long long i) {
    return result.points[static_cast<std::size_t>(i)].capacity_margin;
  };
  for (long long i = 0; i < grid.size(); ++i) {
    EXPECT_GE(margin(i), margin(result.smallest_margin));
    EXPECT_LE(margin(i), margin(result.largest_margin));
    if (result.points[static_cast<std::size_t>(i)].feasible) {
      EXPECT_GE(margin(i), margin(result.smallest_feasible_margin));
    }
  }
}

}  // namespace
}  // namespace cdpr::analysis

#include <algorithm>
#include <random>

#include "cdpr/model/cable_interference.hpp"

namespace cdpr::analysis {
namespace {

// The least distance between two cables at a pose: points sampled along one segment, each
// projected onto the other (independent of the closed-form segment distance); within half a
// sample spacing of the truth. Pairs that share an end point are skipped.
constexpr int kSamples = 4000;

double point_segment_distance(const Vector3& p, const Vector3& a, const Vector3& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

double sampled_clearance(const model::RobotModel& robot, const PoseVector& x, double& spacing) {
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  const int m = robot.num_cables();
  double best = INFINITY;
  spacing = 0.0;
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      const Vector3 ai = robot.anchors_world().col(i), aj = robot.anchors_world().col(j);
      const Vector3 bi = pose.position_world + pose.rotation * robot.attachments_platform().col(i);
      const Vector3 bj = pose.position_world + pose.rotation * robot.attachments_platform().col(j);
      if ((ai - aj).norm() < 1e-9 || (bi - bj).norm() < 1e-9) continue;
      spacing = std::max(spacing, (ai - bi).norm() / kSamples);
      for (int s = 0; s <= kSamples; ++s)
        best =
            std::min(best, point_segment_distance(bi + (ai - bi) * (s / double(kSamples)), bj, aj));
    }
  return best;
}

TEST(WorkspaceClearance, RemovesExactlyThePosesWhereTwoCablesComeTooClose) {
  // The stand-in with cables[0] and cables[1]'s drawing points swapped: those two cables cross
  // between the tower and the platform. Pitched 0.05 rad, they pass a few mm to cm apart.
  model::RobotDescription d = test::standin_description();
  std::swap(d.cables[0].anchor_world, d.cables[1].anchor_world);
  const model::RobotModel robot(d);
  WorkspaceGrid grid;
  grid.axes = {GridAxis{1.0, 3.0, 1.0}, GridAxis{-3.0, 3.0, 1.5},  GridAxis{3.0, 7.0, 2.0},
               GridAxis{0.0, 0.0, 1.0}, GridAxis{0.05, 0.05, 1.0}, GridAxis{0.0, 0.0, 1.0}};
  WorkspaceSettings plain;
  plain.threads = 1;
  plain.static_tensions = false;
  WorkspaceSettings with = plain;
  const double minimum = 0.02;
  with.min_cable_clearance = minimum;
  const WorkspaceResult a = analyse_workspace(robot, grid, plain);
  const WorkspaceResult b = analyse_workspace(robot, grid, with);
  int removed = 0, checked = 0;
  for (long long i = 0; i < grid.size(); ++i) {
    const WorkspacePoint &p = a.points[std::size_t(i)], &q = b.points[std::size_t(i)];
    EXPECT_TRUE(std::isnan(p.cable_clearance));  // not computed without the criterion
    EXPECT_EQ(q.capacity_margin, p.capacity_margin);
    removed += p.feasible && !q.feasible;
    EXPECT_FALSE(q.feasible && !p.feasible);
    double spacing = 0.0;
    const double sampled = sampled_clearance(robot, grid.pose(i), spacing);
    // The exact distance is at most the sampled one and within the sampling's resolution.
    EXPECT_LE(q.cable_clearance, sampled + 1e-12);
    EXPECT_GE(q.cable_clearance, sampled - spacing);
    if (std::abs(sampled - minimum) < spacing) continue;  // too close to call by sampling
    ++checked;
    EXPECT_EQ(q.feasible, p.feasible && sampled >= minimum) << "pose " << i;
  }
  EXPECT_GT(checked, grid.size() / 2);
  EXPECT_GT(removed, 0);  // the known crossing does remove feasible poses
  EXPECT_EQ(b.feasible, a.feasible - removed);
}

TEST(WorkspaceOrientationGrid, CountsPositionsFeasibleInEveryOrientation) {
  const model::RobotModel robot(test::standin_description());
  WorkspaceGrid grid;
  grid.axes = {GridAxis{1.0, 3.0, 1.0},     GridAxis{-2.0, 2.0, 2.0}, GridAxis{4.0, 6.0, 2.0},
               GridAxis{-0.05, 0.05, 0.05}, GridAxis{0.0, 0.0, 1.0},  GridAxis{-0.05, 0.05, 0.05}};
  WorkspaceSettings settings;
  settings.static_tensions = false;
  const WorkspaceResult r = analyse_workspace(robot, grid, settings);
  EXPECT_EQ(r.positions, 3 * 3 * 2);
  // Independently: a position counts when each of its 9 orientations is feasible.
  long long expected = 0;
  for (int ix = 0; ix < 3; ++ix)
    for (int iy = 0; iy < 3; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        bool all = true;
        for (long long i = 0; i < grid.size(); ++i) {
          const PoseVector x = grid.pose(i);
          if (x[0] == grid.axes[0].value(ix) && x[1] == grid.axes[1].value(iy) &&
              x[2] == grid.axes[2].value(iz))
            all = all && r.points[std::size_t(i)].feasible;
        }
        expected += all;
      }
  EXPECT_EQ(r.feasible_positions, expected);
  EXPECT_GT(r.feasible_positions, 0);
  EXPECT_LT(r.feasible_positions, r.positions);  // both kinds of positions occur
  EXPECT_LE(r.feasible_positions * 9, r.feasible);
}

}  // namespace
}  // namespace cdpr::analysis
