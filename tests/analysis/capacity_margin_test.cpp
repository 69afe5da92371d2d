// The capacity margin (hyperplane shifting) against independent truths: an own simplex LP for
// feasibility and a brute-force facet enumeration (SVD normals, vertex supports) for the value,
// on seeded random robots with 6, 8 and 12 cables at random positions and orientations.
#include "cdpr/analysis/capacity_margin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "independent_solvers.hpp"
#include "model/random_robot.hpp"
#include "support/standin.hpp"

namespace cdpr::analysis {
namespace {

struct Counts {
  int feasible = 0, infeasible = 0;
};

// A random robot that surrounds its workspace, so that random poses are feasible and infeasible:
// 6 cables as a suspended hexapod (drawing points on a hexagon 10 m up, attachments paired on the
// platform), 8 or more with drawing points near the corners of a 10 m cube and the rest on its
// faces; random attachments, mass and tension limits.
model::RobotDescription surrounding_robot(std::mt19937& rng, int cables) {
  model::RobotDescription d = test::random_robot_description(rng, cables);
  d.mass = test::uniform(rng, 10.0, 300.0);
  d.com_platform =
      test::uniform_vector(rng, -0.1, 0.1) - Vector3(0.0, 0.0, cables == 6 ? 0.3 : 0.0);
  for (int i = 0; i < cables; ++i) {
    model::CableDescription& c = d.cables[static_cast<std::size_t>(i)];
    c.tension_max = c.tension_min + test::uniform(rng, 2000.0, 10000.0);
    if (cables == 6) {
      const double angle = std::numbers::pi / 3.0 * i + test::uniform(rng, -0.2, 0.2);
      const double platform_angle =
          std::numbers::pi / 3.0 * ((i + 1) / 2 * 2) + 0.3 * (i % 2 ? 1 : -1);
      c.anchor_world = Vector3(5.0 * std::cos(angle), 5.0 * std::sin(angle), 10.0);
      c.attachment_platform =
          Vector3(0.5 * std::cos(platform_angle), 0.5 * std::sin(platform_angle), 0.2);
    } else if (i < 8) {  // corner i of the cube to a corner of the platform box, plus noise
      const Vector3 corner(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0);
      c.anchor_world = Vector3(5.0 * corner.x(), 5.0 * corner.y(), 5.0 + 5.0 * corner.z()) +
                       test::uniform_vector(rng, -0.5, 0.5);
      // Crossed, as the stand-in: a top drawing point holds a bottom corner.
      c.attachment_platform =
          0.4 * Vector3(corner.x(), corner.y(), -corner.z()) + test::uniform_vector(rng, -0.1, 0.1);
    }
  }
  return d;
}

// One random robot of `cables` cables, `poses` random poses: margin vs enumeration (1e-6
// relative), sign vs the LP at every corner of the required set.
Counts check_random_robot(unsigned seed, int cables, int poses, const Vector6& w_min,
                          const Vector6& w_max, double moment_length) {
  std::mt19937 rng(seed);
  const model::RobotModel robot(surrounding_robot(rng, cables));
  CapacityMarginData data(robot);
  CapacityMarginSettings settings;
  settings.external_wrench_min = w_min;
  settings.external_wrench_max = w_max;
  settings.moment_length = moment_length;
  Counts counts;
  for (int k = 0; k < poses; ++k) {
    const Vector3 axis = test::uniform_vector(rng, -1.0, 1.0).normalized();
    const double spread = cables == 6 ? 1.5 : 2.5, tilt = cables == 6 ? 0.3 : 0.5;  // m, rad
    const model::PlatformPose pose{test::uniform_vector(rng, -spread, spread) + Vector3(0, 0, 5),
                                   rotation_from_vector(axis * test::uniform(rng, 0.0, tilt))};
    const CapacityMarginResult result = capacity_margin(robot, pose, settings, data);
    model::DynamicsTerms dynamics;
    model::compute_mass_and_gravity(robot, pose, dynamics);
    const Matrix6X& W = data.cables.wrench_matrix;
    const double expected =
        test::enumerated_capacity_margin(W, robot.tension_min(), robot.tension_max(),
                                         dynamics.gravity_wrench, w_min, w_max, moment_length);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", pose " + std::to_string(k));
    EXPECT_NEAR(result.margin, expected, 1e-6 * std::max(1.0, std::abs(expected)));
    EXPECT_EQ(result.feasible, result.margin >= 0.0);

    // Feasible for the whole box of external wrenches ⇔ feasible at each of its 64 corners.
    if (std::abs(expected) < 1e-6 * robot.tension_max().maxCoeff()) continue;  // on the boundary
    bool lp_feasible = true;
    for (int corner = 0; corner < 64 && lp_feasible; ++corner) {
      Vector6 w;
      for (int i = 0; i < 6; ++i) w[i] = (corner >> i & 1) ? w_max[i] : w_min[i];
      lp_feasible = test::is_wrench_feasible(W, robot.tension_min(), robot.tension_max(),
                                             -dynamics.gravity_wrench - w);
    }
    EXPECT_EQ(result.feasible, lp_feasible) << "margin " << result.margin;
    ++(lp_feasible ? counts.feasible : counts.infeasible);
  }
  return counts;
}

class CapacityMarginRandom : public ::testing::TestWithParam<int> {};

TEST_P(CapacityMarginRandom, GravityAloneMatchesEnumerationAndLp) {
  const int cables = GetParam();
  Counts total;
  const int poses = cables == 12 ? 4 : 12;  // the enumeration visits 2^m vertices per facet
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Counts c = check_random_robot(100 * static_cast<unsigned>(cables) + seed, cables, poses,
                                        Vector6::Zero(), Vector6::Zero(), 1.0);
    total.feasible += c.feasible;
    total.infeasible += c.infeasible;
  }
  // The sweep must see both answers, or the LP comparison proves nothing.
  EXPECT_GT(total.feasible, 0);
  EXPECT_GT(total.infeasible, 0);
  std::printf("[ counts   ] %d feasible, %d infeasible\n", total.feasible, total.infeasible);
}

TEST_P(CapacityMarginRandom, ExternalWrenchBoxAndMomentLengthMatchEnumerationAndLp) {
  const int cables = GetParam();
  Vector6 w_max;
  w_max << 55.0, 55.0, 550.0, 20.0, 10.0, 5.0;  // the paper's gust, and some moment
  if (cables == 6) w_max *= 0.1;                // a suspended hexapod resists far less
  const Vector6 w_min = -0.5 * w_max;
  const int poses = cables == 12 ? 3 : 8;
  Counts total;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Counts c = check_random_robot(7000 + 100 * static_cast<unsigned>(cables) + seed, cables,
                                        poses, w_min, w_max, 0.4);
    total.feasible += c.feasible;
    total.infeasible += c.infeasible;
  }
  EXPECT_GT(total.feasible, 0);
  EXPECT_GT(total.infeasible, 0);
  std::printf("[ counts   ] %d feasible, %d infeasible\n", total.feasible, total.infeasible);
}

INSTANTIATE_TEST_SUITE_P(Cables, CapacityMarginRandom, ::testing::Values(6, 8, 12));

// The stand-in robot at its centre holds 1 t: feasible, and the distributor agrees.
TEST(CapacityMargin, StandinCentreIsFeasibleLikeTheDistributor) {
  const model::RobotModel robot(test::standin_description());
  CapacityMarginData data(robot);
  const model::PlatformPose pose{Vector3(2.0, 0.0, 6.5), Matrix3::Identity()};
  const CapacityMarginResult r = capacity_margin(robot, pose, {}, data);
  EXPECT_TRUE(r.feasible);
  EXPECT_GT(r.margin, 100.0);
  EXPECT_EQ(r.facets, test::rank_five_column_sets(data.cables.wrench_matrix));
  tension::TensionDistributor distributor(robot);
  VectorX tau;
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(robot, pose, dynamics);
  EXPECT_EQ(distributor.solve(data.cables.wrench_matrix, -dynamics.gravity_wrench, tau).kind,
            tension::TensionCase::exact);
}

// A gust bigger than the margin makes a feasible pose infeasible: the margin drops by the
// support of the box, exactly (the nearest facet with the box is checked by enumeration above).
TEST(CapacityMargin, ExternalWrenchBoxOnlyLowersTheMargin) {
  const model::RobotModel robot(test::standin_description());
  CapacityMarginData data(robot);
  const model::PlatformPose pose{Vector3(2.0, 0.0, 6.5), Matrix3::Identity()};
  const double alone = capacity_margin(robot, pose, {}, data).margin;
  CapacityMarginSettings gust;
  gust.external_wrench_max << 55.0, 55.0, 550.0, 0.0, 0.0, 0.0;
  const double with_gust = capacity_margin(robot, pose, gust, data).margin;
  EXPECT_LT(with_gust, alone);
  EXPECT_GE(with_gust, alone - gust.external_wrench_max.norm() - 1e-9);
  CapacityMarginSettings huge;
  huge.external_wrench_min = Vector6::Constant(-1e6);
  huge.external_wrench_max = Vector6::Constant(1e6);
  EXPECT_FALSE(capacity_margin(robot, pose, huge, data).feasible);
}

// Degenerate column sets: two identical columns make every set containing both rank 4; those are
// skipped, the rest still give the enumeration's margin. W of rank 4 has no facet: −∞.
TEST(CapacityMargin, DegenerateColumnSetsAreSkipped) {
  std::mt19937 rng(5);
  const model::RobotModel robot(test::random_robot_description(rng, 8));
  CapacityMarginData data(robot);
  const model::PlatformPose pose{Vector3(0.0, 0.0, 5.0), Matrix3::Identity()};
  model::CableState cables = model::cable_state(robot, pose);
  Matrix6X W = cables.wrench_matrix;
  W.col(3) = W.col(1);
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(robot, pose, dynamics);
  const CapacityMarginResult r = capacity_margin(robot, W, dynamics.gravity_wrench, {}, data);
  EXPECT_EQ(r.facets, 56 - 20);  // C(6, 3) sets hold both copies
  const double expected = test::enumerated_capacity_margin(
      W, robot.tension_min(), robot.tension_max(), dynamics.gravity_wrench, Vector6::Zero(),
      Vector6::Zero(), 1.0);
  EXPECT_NEAR(r.margin, expected, 1e-6 * std::max(1.0, std::abs(expected)));

  Matrix6X low_rank = W;
  for (int j = 0; j < 8; ++j) low_rank.col(j) = W.col(j % 4);  // rank 4
  const CapacityMarginResult none =
      capacity_margin(robot, low_rank, dynamics.gravity_wrench, {}, data);
  EXPECT_EQ(none.facets, 0);
  EXPECT_EQ(none.margin, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(none.feasible);
}

TEST(CapacityMargin, RejectsInvalidSettings) {
  const model::RobotModel robot(test::standin_description());
  CapacityMarginData data(robot);
  const model::PlatformPose pose{Vector3(2.0, 0.0, 6.5), Matrix3::Identity()};
  CapacityMarginSettings s;
  s.moment_length = 0.0;
  EXPECT_THROW(validate(s), ArgumentError);
  s = {};
  s.external_wrench_min[2] = 1.0;  // min > max
  EXPECT_THROW(validate(s), ArgumentError);
  const Matrix6X wrong(6, 3);
  EXPECT_THROW(capacity_margin(robot, wrong, Vector6::Zero(), {}, data), ArgumentError);
  (void)pose;
}

}  // namespace
}  // namespace cdpr::analysis
