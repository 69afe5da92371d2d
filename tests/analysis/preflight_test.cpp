// The pre-flight check: static feasibility, tension slack, capacity margin and pose validity along
// a reference. Independent truths: the unique tensions W⁻¹f of a 6-cable robot, bisection on
// shrunken tension limits with the distributor, and direct checks of W τ = −g at the reported
// poses.
#include "cdpr/analysis/preflight.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "cdpr/analysis/capacity_margin.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "model/random_robot.hpp"
#include "support/matrix_compare.hpp"
#include "support/standin.hpp"

namespace cdpr::analysis {
namespace {

model::RobotModel standin_with_com(const Vector3& com) {
  model::RobotDescription d = test::standin_description();
  d.com_platform = com;
  return model::RobotModel(d);
}

// The distributor's static tensions at a pose: their case and ‖W τ + g‖ (N).
struct StaticSolution {
  tension::TensionCase kind;
  double wrench_error_N;
};

StaticSolution static_solution(const model::RobotModel& robot, const model::PlatformPose& pose) {
  const model::CableState cables = model::cable_state(robot, pose);
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(robot, pose, dynamics);
  tension::TensionDistributor distributor(robot);
  VectorX tau;
  const tension::TensionCase kind =
      distributor.solve(cables.wrench_matrix, -dynamics.gravity_wrench, tau).kind;
  return {kind, (cables.wrench_matrix * tau + dynamics.gravity_wrench).norm()};
}

// Is there a static tension distribution with every τ_i in [τmin_i + s, τmax_i − s] at this pose?
// Answered by the distributor on a robot with shrunken limits (a different QP than the margin's).
bool holds_with_slack(const model::RobotDescription& description, const model::PlatformPose& pose,
                      double slack_N) {
  model::RobotDescription shrunk = description;
  for (auto& c : shrunk.cables) {
    c.tension_min += slack_N;
    c.tension_max -= slack_N;
  }
  return static_solution(model::RobotModel(shrunk), pose).kind == tension::TensionCase::exact;
}

double slack_at(const model::RobotModel& robot, const model::PlatformPose& pose) {
  const model::CableState cables = model::cable_state(robot, pose);
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(robot, pose, dynamics);
  return static_tension_slack(robot, cables.wrench_matrix, -dynamics.gravity_wrench);
}

TEST(StaticTensionSlack, SixCablesEqualsTheMarginOfTheUniqueTensions) {
  // With m = 6 and W invertible the static tensions are unique, τ = W⁻¹(−g), so the capacity
  // margin is exactly min_i min(τ_i − τmin_i, τmax_i − τ_i), also when negative (infeasible).
  std::mt19937 rng(20240611);
  int checked = 0, negative = 0;
  for (int trial = 0; trial < 200 && checked < 40; ++trial) {
    const model::RobotModel robot(test::random_robot_description(rng, 6));
    const model::PlatformPose pose{test::uniform_vector(rng, -2.0, 2.0) + Vector3(0, 0, 5),
                                   test::random_rotation(rng)};
    const model::CableState cables = model::cable_state(robot, pose);
    Eigen::FullPivLU<Matrix6> lu(Matrix6(cables.wrench_matrix));
    if (lu.rcond() < 1e-6) continue;
    model::DynamicsTerms dynamics;
    model::compute_mass_and_gravity(robot, pose, dynamics);
    const Vector6 tau = lu.solve(-dynamics.gravity_wrench);
    const double expected =
        (tau - robot.tension_min()).cwiseMin(robot.tension_max() - tau).minCoeff();
    const double margin =
        static_tension_slack(robot, cables.wrench_matrix, -dynamics.gravity_wrench);
    EXPECT_NEAR(margin, expected, 1e-6 * std::max(1.0, std::abs(expected))) << "trial " << trial;
    ++checked;
    negative += expected < 0.0;
  }
  EXPECT_GE(checked, 40);
  EXPECT_GT(negative, 0);  // the sweep covers infeasible poses too
}

// s* is the largest feasible slack: feasible just below it, infeasible just above.
void expect_largest_slack(const model::RobotDescription& d, const model::PlatformPose& pose,
                          double margin, int trial) {
  EXPECT_TRUE(holds_with_slack(d, pose, margin - 1e-3 * std::max(1.0, margin))) << trial;
  EXPECT_FALSE(holds_with_slack(d, pose, margin + 1e-3 * std::max(1.0, margin))) << trial;
}

TEST(StaticTensionSlack, RedundantRobotsAgreeWithBisectionOnShrunkenLimits) {
  std::mt19937 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 3000 && checked < 6; ++trial) {
    const model::RobotDescription d =
        test::random_robot_description(rng, std::uniform_int_distribution<int>(7, 10)(rng));
    const model::RobotModel robot(d);
    const model::PlatformPose pose{test::uniform_vector(rng, -1.5, 1.5) + Vector3(0, 0, 5),
                                   Matrix3::Identity()};
    const double margin = slack_at(robot, pose);
    const double half_range = 0.5 * (robot.tension_max() - robot.tension_min()).minCoeff();
    if (!(margin > 1.0) || margin > half_range - 1.0) continue;
    expect_largest_slack(d, pose, margin, trial);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

TEST(StaticTensionSlack, StandInAtRandomPosesAgreesWithBisection) {
  // The 8-cable stand-in with random CoM offsets, masses and poses inside its frame.
  std::mt19937 rng(11);
  int checked = 0, infeasible = 0;
  for (int trial = 0; trial < 200 && checked < 30; ++trial) {
    model::RobotDescription d = test::standin_description();
    d.com_platform = test::uniform_vector(rng, -1.0, 1.0);
    d.mass = test::uniform(rng, 200.0, 3000.0);
    const model::RobotModel robot(d);
    const model::PlatformPose pose{
        Vector3(test::uniform(rng, 1.0, 3.0), test::uniform(rng, -4.0, 4.0),
                test::uniform(rng, 2.0, 10.0)),
        rotation_from_rpy(test::uniform_vector(rng, -0.3, 0.3))};
    const double margin = slack_at(robot, pose);
    if (margin < 0.0) {
      ++infeasible;  // then no distribution within the limits exists at all
      EXPECT_FALSE(holds_with_slack(d, pose, 0.0)) << trial;
      continue;
    }
    expect_largest_slack(d, pose, margin, trial);
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

TEST(Preflight, PaperScenarioIsOkWithAWideMargin) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 0.5, 0.0));
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const PreflightReport report = preflight(robot, reference, {});
  EXPECT_EQ(report.verdict, PreflightVerdict::ok) << report.summary();
  EXPECT_EQ(report.failure, PreflightFailure::none);
  // Every 10 ms plus both end points.
  EXPECT_EQ(report.samples, static_cast<int>(std::ceil(reference.duration() / 0.01)) + 1);
  EXPECT_NEAR(report.thin_margin_threshold, 0.05 * (14000.0 - 100.0), 1e-9);
  EXPECT_GT(report.tension_slack, 5000.0);
  // The reported minimum is a true capacity margin at the reported pose.
  const model::PlatformPose at = model::PlatformPose::from_vector(report.tension_slack_pose);
  EXPECT_NEAR(slack_at(robot, at), report.tension_slack, 1e-3);
  EXPECT_TRUE(holds_with_slack(robot.description(), at, report.tension_slack - 1.0));
  EXPECT_FALSE(holds_with_slack(robot.description(), at, report.tension_slack + 1.0));
  EXPECT_NE(report.summary().find("ok"), std::string::npos);
}

TEST(Preflight, PrintedComOffsetOfFiveMetresLeavesAThinMargin) {
  // The issue: "the paper's printed CoM offset of [0 5 0] m leaves the stand-in only about 270 N
  // of static margin on the paper's path". That is the min-norm tensions' headroom to τmax; the
  // capacity margin (any distribution) is smaller still, at the start pose.
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 5.0, 0.0));
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const PreflightReport report = preflight(robot, reference, {});
  ASSERT_EQ(report.verdict, PreflightVerdict::thin_margin) << report.summary();
  EXPECT_NEAR(report.min_norm_headroom, 270.0, 20.0);
  EXPECT_TRUE(report.min_norm_headroom_cable == 2 || report.min_norm_headroom_cable == 3)
      << "the upper cables on the +y tower carry the CoM moment";
  EXPECT_GT(report.tension_slack, 100.0);
  EXPECT_LT(report.tension_slack, report.min_norm_headroom);
  EXPECT_LT(report.tension_slack, report.thin_margin_threshold);
  EXPECT_NEAR(report.tension_slack_time, 0.0, 1e-12);
  const model::PlatformPose at = model::PlatformPose::from_vector(report.tension_slack_pose);
  EXPECT_TRUE(holds_with_slack(robot.description(), at, report.tension_slack - 1.0));
  EXPECT_FALSE(holds_with_slack(robot.description(), at, report.tension_slack + 1.0));
  const std::string line = report.summary();
  EXPECT_NE(line.find("thin static tension margin"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos);
  // The warning states the capacity margin and the headroom to τmax separately, each with its
  // own number (rounded for people: whole newtons, or 3 digits below 100 N).
  const auto number_after = [&line](const std::string& label) {
    const std::size_t found = line.find(label);
    return found == std::string::npos ? std::nan("") : std::stod(line.substr(found + label.size()));
  };
  const auto near = [](double printed, double value) {
    return std::abs(printed - value) <= std::max(0.5, 5e-3 * std::abs(value));
  };
  EXPECT_TRUE(near(number_after("capacity margin "), report.capacity_margin)) << line;
  EXPECT_TRUE(near(number_after("headroom to tension.max "), report.min_norm_headroom)) << line;
  EXPECT_TRUE(near(number_after("tension slack "), report.tension_slack)) << line;
}

// The capacity margin the pre-flight reports is `cdpr workspace`'s: analysis::capacity_margin at
// the reported pose, and no sample along the path has less.
TEST(Preflight, ReportsTheWorkspaceCapacityMarginMinimum) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 5.0, 0.0));
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const PreflightReport report = preflight(robot, reference, {});
  CapacityMarginData data(robot);
  const double at_pose =
      capacity_margin(robot, model::PlatformPose::from_vector(report.capacity_margin_pose), {},
                      data)
          .margin;
  EXPECT_DOUBLE_EQ(report.capacity_margin, at_pose);
  EXPECT_GT(report.capacity_margin, 0.0);
  for (double t = 0.0; t <= reference.duration(); t += 0.37) {
    const trajectory::TrajectorySample s = reference.sample(t);
    EXPECT_GE(capacity_margin(robot, {s.pose.head<3>(), s.rotation}, {}, data).margin,
              report.capacity_margin - 1e-9)
        << "t = " << t;
  }
}

// #10 item 9: a wrench error of a few tenths of a newton was printed as "0 N". Heavier and heavier
// platforms at one pose until the best tensions miss the wrench by 0.2–0.4 N (bisection on the
// mass), then the refusal must print that error with its digits.
TEST(Preflight, SmallWrenchErrorsArePrintedWithTheirDigits) {
  model::RobotDescription d = test::standin_description();
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.goal = c.start;
  const trajectory::LineTrajectory reference(c);
  const model::PlatformPose pose = model::PlatformPose::from_vector(c.start);
  const auto error_for_mass = [&](double mass) {
    d.mass = mass;
    return static_solution(model::RobotModel(d), pose).wrench_error_N;
  };
  double lo = 1000.0, hi = 1e6;  // feasible / far beyond the limits
  ASSERT_LT(error_for_mass(lo), 1e-6);
  ASSERT_GT(error_for_mass(hi), 1.0);
  double error = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    error = error_for_mass(mid);
    if (error > 0.2 && error < 0.4) break;
    (error <= 0.2 ? lo : hi) = mid;
  }
  ASSERT_GT(error, 0.2);
  ASSERT_LT(error, 0.4);
  const model::RobotModel robot(d);
  const PreflightReport report = preflight(robot, reference, {});
  ASSERT_EQ(report.failure, PreflightFailure::wrench_infeasible) << report.summary();
  const std::string line = report.summary();
  EXPECT_EQ(line.find("wrench error of 0 N"), std::string::npos) << line;
  char expected[32];
  std::snprintf(expected, sizeof expected, "wrench error of %.3g N", error);
  EXPECT_NE(line.find(expected), std::string::npos) << line;
}

// Zero gravity and τmin = 0: τ = 0 holds the platform anywhere, so only the geometric checks
// can refuse a task.
model::RobotDescription weightless_standin() {
  model::RobotDescription d = test::standin_description();
  d.gravity = 0.0;
  for (auto& c : d.cables) c.tension_min = 0.0;
  return d;
}

// A reference from the paper's start to `goal`, with the paper's limits.
trajectory::LineTrajectory paper_line_to(const PoseVector& goal) {
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.goal = goal;
  return trajectory::LineTrajectory(c);
}

void expect_first_failure_time(const model::RobotModel& robot, const trajectory::Trajectory& ref,
                               const PreflightReport& report) {
  // The failing pose is the reference at the failing time, and 10 ms earlier it was feasible.
  const trajectory::TrajectorySample s = ref.sample(report.failure_time);
  EXPECT_TRUE(test::matrices_near(s.pose, report.failure_pose, 1e-12, false));
  ASSERT_GT(report.failure_time, 0.0);
  const trajectory::TrajectorySample before = ref.sample(report.failure_time - 0.01);
  EXPECT_TRUE(holds_with_slack(robot.description(), {before.pose.head<3>(), before.rotation}, 0.0));
  EXPECT_FALSE(holds_with_slack(robot.description(), {s.pose.head<3>(), s.rotation}, 0.0));
}

TEST(Preflight, GoalAboveTheTopAnchorsIsRefusedWhereItBecomesInfeasible) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 0.5, 0.0));
  PoseVector goal;
  goal << 2.0, 0.0, 16.0, 0.0, 0.0, 0.0;  // drawing points are at z = 13 m and 0
  const trajectory::LineTrajectory reference = paper_line_to(goal);
  const PreflightReport report = preflight(robot, reference, {});
  ASSERT_EQ(report.verdict, PreflightVerdict::refused);
  EXPECT_EQ(report.failure, PreflightFailure::wrench_infeasible);
  EXPECT_LT(report.failure_time, reference.duration());
  EXPECT_GT(report.failure_pose[2], 4.0);
  EXPECT_LT(report.failure_pose[2], 13.0);
  expect_first_failure_time(robot, reference, report);
  const std::string line = report.summary();
  EXPECT_NE(line.find("refused at t = "), std::string::npos) << line;
  EXPECT_NE(line.find("infeasible"), std::string::npos) << line;
}

TEST(Preflight, GoalOutsideTheAnchorBoxIsRefused) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 0.5, 0.0));
  PoseVector goal;
  goal << 9.0, 0.0, 4.0, 0.0, 0.0, 0.0;  // drawing points span x ∈ [0, 4] m
  const trajectory::LineTrajectory reference = paper_line_to(goal);
  const PreflightReport report = preflight(robot, reference, {});
  ASSERT_EQ(report.verdict, PreflightVerdict::refused);
  EXPECT_EQ(report.failure, PreflightFailure::wrench_infeasible);
  EXPECT_LT(report.failure_pose[0], 9.0);
  expect_first_failure_time(robot, reference, report);
}

TEST(Preflight, PitchAtNinetyDegreesIsRefusedAsEulerSingularity) {
  const model::RobotModel robot(weightless_standin());
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.goal = c.start;
  c.goal[4] = std::numbers::pi / 2.0;
  const trajectory::LineTrajectory reference(c);
  const PreflightReport report = preflight(robot, reference, {});
  ASSERT_EQ(report.verdict, PreflightVerdict::refused) << report.summary();
  EXPECT_EQ(report.failure, PreflightFailure::euler_singularity) << report.summary();
  EXPECT_LE(std::abs(std::cos(report.failure_pose[4])), 1e-2);
  // The previous sample was still clear of the threshold.
  EXPECT_GT(std::abs(std::cos(reference.sample(report.failure_time - 0.01).pose[4])), 1e-2);
}

TEST(Preflight, ZeroLengthCableIsRefusedNamingTheCable) {
  // Cable 5's drawing point moved onto where its attachment point is at the goal.
  model::RobotDescription d = weightless_standin();
  const trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  d.cables[5].anchor_world = c.goal.head<3>() + d.cables[5].attachment_platform;
  const model::RobotModel robot(d);
  const trajectory::LineTrajectory reference(c);
  PreflightSettings settings;
  settings.min_cable_length = 0.05;
  const PreflightReport report = preflight(robot, reference, {}, settings);
  ASSERT_EQ(report.verdict, PreflightVerdict::refused) << report.summary();
  ASSERT_EQ(report.failure, PreflightFailure::cable_length) << report.summary();
  EXPECT_EQ(report.failure_cable, 5);
  const model::PlatformPose at = model::PlatformPose::from_vector(report.failure_pose);
  const double length =
      (d.cables[5].anchor_world - at.position_world - at.rotation * d.cables[5].attachment_platform)
          .norm();
  EXPECT_LE(length, 0.05);
  EXPECT_NE(report.summary().find("cables[5]"), std::string::npos) << report.summary();
}

// A reference whose pose at one knot time (between two 10 ms grid samples) is above the top
// drawing points, where no tension holds the platform: only a check of the knot sees it.
class KnotSpike final : public trajectory::Trajectory {
 public:
  explicit KnotSpike(bool report_knot) : report_knot_(report_knot) {}
  double duration() const override { return 0.1; }
  trajectory::TrajectorySample sample(double t) const override {
    trajectory::TrajectorySample s;
    s.pose = test::paper_trajectory().start;
    if (t == kKnot) s.pose[2] = 20.0;  // above the 13 m towers
    return s;
  }
  std::vector<double> knot_times() const override {
    return report_knot_ ? std::vector<double>{kKnot} : std::vector<double>{};
  }
  static constexpr double kKnot = 0.045;

 private:
  bool report_knot_;
};

TEST(Preflight, KnotTimesOfTheReferenceAreCheckedBetweenGridSamples) {
  const auto robot = test::standin_robot();
  EXPECT_NE(preflight(*robot, KnotSpike(false), {}).verdict, PreflightVerdict::refused);
  const PreflightReport report = preflight(*robot, KnotSpike(true), {});
  ASSERT_EQ(report.verdict, PreflightVerdict::refused) << report.summary();
  EXPECT_EQ(report.failure, PreflightFailure::wrench_infeasible);
  EXPECT_EQ(report.failure_time, KnotSpike::kKnot);
  EXPECT_EQ(report.samples, 6);  // 0, 10, 20, 30, 40 ms and the knot
}

TEST(Preflight, LongReferencesAreSampledWithinTheBudget) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 0.5, 0.0));
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.hold = 1e6;  // s: 1e8 samples at 10 ms
  const trajectory::LineTrajectory reference(c);
  PreflightSettings settings;
  settings.max_samples = 500;
  const PreflightReport report = preflight(robot, reference, {}, settings);
  EXPECT_EQ(report.verdict, PreflightVerdict::ok);
  EXPECT_EQ(report.samples, 500);
}

TEST(Preflight, InvalidSettingsThrow) {
  const model::RobotModel robot = standin_with_com(Vector3(0.0, 0.5, 0.0));
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  PreflightSettings s;
  s.sample_period = 0.0;
  EXPECT_THROW(preflight(robot, reference, {}, s), ArgumentError);
  s = {};
  s.min_cos_pitch = std::nan("");
  EXPECT_THROW(preflight(robot, reference, {}, s), ArgumentError);
  s = {};
  s.max_samples = 1;
  EXPECT_THROW(preflight(robot, reference, {}, s), ArgumentError);
}

}  // namespace
}  // namespace cdpr::analysis

namespace cdpr::analysis {
namespace {

// The stand-in with the drawing points of cables[0] and cables[1] swapped (the user's mistake of
// issue 22): the two cables cross between the tower and the platform. On the paper's path with
// the platform pitched by 0.05 rad they pass ≈ 7 mm apart; the unswapped stand-in's closest
// cables there are ≈ 44 mm apart (both measured with `cdpr inspect`).
model::RobotDescription swapped_standin() {
  model::RobotDescription d = test::standin_description();
  std::swap(d.cables[0].anchor_world, d.cables[1].anchor_world);
  return d;
}

trajectory::LineTrajectoryConfig pitched_paper_path(double pitch_start, double pitch_goal) {
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.start[4] = pitch_start;
  c.goal[4] = pitch_goal;
  return c;
}

TEST(PreflightInterference, SwappedAnchorsAreRefusedNamingThePairAndTheTime) {
  const trajectory::LineTrajectory reference(pitched_paper_path(0.05, 0.05));
  PreflightSettings settings;
  settings.min_cable_clearance = 0.02;
  settings.refuse_interference = true;  // as a scenario with `clearance`
  const PreflightReport swapped =
      preflight(model::RobotModel(swapped_standin()), reference, {}, settings);
  ASSERT_EQ(swapped.verdict, PreflightVerdict::refused) << swapped.summary();
  EXPECT_EQ(swapped.failure, PreflightFailure::cable_interference);
  EXPECT_EQ(swapped.failure_cable, 0);
  EXPECT_EQ(swapped.failure_other_cable, 1);
  EXPECT_NE(swapped.summary().find("cables[0] and cables[1]"), std::string::npos)
      << swapped.summary();
  EXPECT_NE(swapped.summary().find("t = "), std::string::npos);
  EXPECT_LT(swapped.min_cable_clearance, 0.02);
  // The robot as designed passes the same check on the same path.
  const PreflightReport designed =
      preflight(model::RobotModel(test::standin_description()), reference, {}, settings);
  EXPECT_NE(designed.failure, PreflightFailure::cable_interference) << designed.summary();
  EXPECT_GT(designed.min_cable_clearance, 0.02);
  // Without a clearance the swapped robot on this path is not refused: its cables stay 7 mm
  // apart on one side of each other.
  PreflightSettings zero;
  zero.refuse_interference = true;
  EXPECT_NE(preflight(model::RobotModel(swapped_standin()), reference, {}, zero).failure,
            PreflightFailure::cable_interference);
}

TEST(PreflightInterference, CablesPassingThroughEachOtherAreRefusedEvenWithoutClearance) {
  // Pitch from −0.05 to +0.05 rad: the stand-in's cables[0] and cables[4] (one tower corner's
  // top and ground cables) touch at pitch 0 and change sides: they would have to pass through
  // each other. No sample needs to land on the touching instant.
  const trajectory::LineTrajectory reference(pitched_paper_path(-0.05, 0.05));
  PreflightSettings zero;  // clearance 0, as a scenario with `clearance: 0`
  zero.refuse_interference = true;
  const PreflightReport report =
      preflight(model::RobotModel(test::standin_description()), reference, {}, zero);
  ASSERT_EQ(report.verdict, PreflightVerdict::refused) << report.summary();
  EXPECT_EQ(report.failure, PreflightFailure::cable_interference);
  EXPECT_NE(report.summary().find("cross each other"), std::string::npos) << report.summary();
  // Where the pitch changes sign.
  const double pitch_before = reference.sample(report.failure_time - 0.01).pose[4];
  EXPECT_LE(pitch_before * report.failure_pose[4], 0.0);
  // A path that stays on one side passes.
  EXPECT_NE(preflight(model::RobotModel(test::standin_description()),
                      trajectory::LineTrajectory(pitched_paper_path(0.02, 0.05)), {}, zero)
                .failure,
            PreflightFailure::cable_interference);
  // Without `clearance` (the library's default) the same finding is a warning naming the pair.
  const PreflightReport warned =
      preflight(model::RobotModel(test::standin_description()), reference, {});
  EXPECT_NE(warned.failure, PreflightFailure::cable_interference);
  EXPECT_NE(warned.interference_warning.find("cross each other"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::analysis
