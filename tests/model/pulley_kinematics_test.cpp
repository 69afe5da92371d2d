// Swivel pulleys (CASPR's base_rotating_pulley) against independent truths: the leaving point and
// arc found numerically by a root search on the rim of the explicitly built pulley plane, CASPR's
// closed form, finite differences of the lengths for W, and the ideal model as the radius → 0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cdpr/core/error.hpp"
#include "cdpr/model/kinematics.hpp"
#include "random_robot.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::model {
namespace {

using test::matrices_near;

constexpr double kStep = 1e-6;   // m or rad, central differences
constexpr double kFdTol = 1e-7;  // as the ideal model's finite-difference tests

// A random robot whose every cable enters a pulley: a radius of 2–30 cm and an entry direction
// that is either straight up (CAROCA's posts, wraps of 90°–180°) or roughly towards the middle of
// the frame (wraps below 90°).
RobotDescription random_pulley_robot(std::mt19937& rng) {
  RobotDescription d = test::random_robot_description(rng, test::random_cable_count(rng));
  for (CableDescription& c : d.cables) {
    PulleyDescription p;
    p.radius = test::uniform(rng, 0.02, 0.3);
    const Vector3 inward = (Vector3(0.0, 0.0, 5.0) - c.anchor_world).normalized();
    if (c.anchor_world.z() > 9.0 && test::uniform(rng, 0.0, 1.0) < 0.5)
      p.axis_world = Vector3::UnitZ();
    else
      p.axis_world = inward + 0.8 * test::uniform_vector(rng, -1.0, 1.0).normalized();
    p.axis_world *= test::uniform(rng, 0.5, 2.0);  // any length: the model normalises it
    c.pulley = p;
  }
  return d;
}

struct Independent {
  Vector3 leaving_point;
  double length;
  double wrap_angle;
};

// The same geometry built another way: the plane through the axis and the attachment, the rim
// parametrised from the entry point, and the leaving angle found by bisection on the tangency
// condition (B − C)·radial(φ) = R among the roots where the cable runs on towards B.
Independent by_root_search(const Vector3& entry, const Vector3& axis_any, double radius,
                           const Vector3& attachment) {
  const Vector3 v = axis_any.normalized();
  Vector3 e = (attachment - entry) - v * v.dot(attachment - entry);
  e.normalize();
  const Vector3 centre = entry + radius * e;
  const auto radial = [&](double phi) { return Vector3(-std::cos(phi) * e + std::sin(phi) * v); };
  const auto tangent = [&](double phi) { return Vector3(std::sin(phi) * e + std::cos(phi) * v); };
  const auto g = [&](double phi) { return (attachment - centre).dot(radial(phi)) - radius; };
  const int samples = 4000;
  const double two_pi = 2.0 * std::numbers::pi;
  for (int k = 0; k < samples; ++k) {
    double lo = two_pi * k / samples, hi = two_pi * (k + 1) / samples;
    if ((g(lo) > 0.0) == (g(hi) > 0.0)) continue;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((g(mid) > 0.0) == (g(lo) > 0.0) ? lo : hi) = mid;
    }
    const double phi = 0.5 * (lo + hi);
    const Vector3 leaving = centre + radius * radial(phi);
    if (tangent(phi).dot(attachment - leaving) <= 0.0) continue;  // the other tangent
    return {leaving, radius * phi + (attachment - leaving).norm(), phi};
  }
  ADD_FAILURE() << "no tangent point found";
  return {};
}

TEST(PulleyKinematics, LengthsAndLeavingPointsAgreeWithARootSearchOnTheRim) {
  std::mt19937 rng(101);
  int wraps_past_half_pi = 0;
  for (int k = 0; k < 30; ++k) {
    const RobotModel model(random_pulley_robot(rng));
    const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
    const CableState s = cable_state(model, pose);
    for (int i = 0; i < model.num_cables(); ++i) {
      const CableDescription& c = model.description().cables[static_cast<std::size_t>(i)];
      const Vector3 b = pose.position_world + pose.rotation * c.attachment_platform;
      const Independent truth =
          by_root_search(c.anchor_world, c.pulley.axis_world, c.pulley.radius, b);
      EXPECT_NEAR(s.lengths[i], truth.length, 1e-9) << "robot " << k << " cable " << i;
      EXPECT_NEAR(s.wrap_angles[i], truth.wrap_angle, 1e-9);
      EXPECT_TRUE(matrices_near(s.leaving_points_world.col(i), truth.leaving_point, 1e-9));
      // u from the attachment to the leaving point, W built from it.
      EXPECT_TRUE(
          matrices_near(s.unit_vectors.col(i), (truth.leaving_point - b).normalized(), 1e-9));
      wraps_past_half_pi += s.wrap_angles[i] > std::numbers::pi / 2 ? 1 : 0;
    }
  }
  EXPECT_GT(wraps_past_half_pi, 10);  // both families of wraps were exercised
}

// CASPR's BaseRotatingPulleyAttachment.ComputePulleyLeavingLocation, transcribed: valid for wraps
// up to π (it takes the arc from acos).
TEST(PulleyKinematics, AgreesWithCasprsClosedForm) {
  std::mt19937 rng(202);
  int compared = 0;
  for (int k = 0; k < 30; ++k) {
    const RobotModel model(random_pulley_robot(rng));
    const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
    const CableState s = cable_state(model, pose);
    for (int i = 0; i < model.num_cables(); ++i) {
      const CableDescription& c = model.description().cables[static_cast<std::size_t>(i)];
      const Vector3 r_B = pose.position_world + pose.rotation * c.attachment_platform;
      const Vector3& r_F = c.anchor_world;
      const Vector3& v_F = c.pulley.axis_world;
      const double R = c.pulley.radius;
      const Vector3 n_plane = v_F.cross(r_B - r_F);
      const Vector3 n_unit = n_plane.normalized();
      const Vector3 v_FC = n_plane.cross(v_F);
      const Vector3 r_C = r_F + R * v_FC / v_FC.norm();
      const double rho = R / (r_B - r_C).norm();
      const Vector3 r_A = r_C + rho * rho * (r_B - r_C) -
                          rho * std::sqrt(1.0 - rho * rho) * n_unit.cross(r_B - r_C);
      const double arc = R * std::acos((r_F - r_C).normalized().dot((r_A - r_C).normalized()));
      if (s.wrap_angles[i] > std::numbers::pi - 1e-3) continue;  // beyond acos's range
      ++compared;
      EXPECT_TRUE(matrices_near(s.leaving_points_world.col(i), r_A, 1e-9));
      EXPECT_NEAR(s.lengths[i], arc + (r_B - r_A).norm(), 1e-9);
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(PulleyKinematics, WrapPastHalfATurnIsMeasuredOnTheRim) {
  // Entering upwards at the origin, centre at x = R; the attachment below, between the entry
  // line and the centre: the cable goes over the top and down past the far side (θ > π).
  const double R = 0.1;
  PulleyWrap wrap;
  ASSERT_TRUE(wrap_pulley(Vector3::Zero(), Vector3::UnitZ(), R, Vector3(0.05, 0.0, -5.0), wrap));
  const Independent truth =
      by_root_search(Vector3::Zero(), Vector3::UnitZ(), R, Vector3(0.05, 0.0, -5.0));
  EXPECT_GT(wrap.wrap_angle, std::numbers::pi);
  EXPECT_NEAR(wrap.wrap_angle, truth.wrap_angle, 1e-12);
  EXPECT_TRUE(matrices_near(wrap.leaving_point, truth.leaving_point, 1e-12));
  // Straight on along the axis: no wrap; inside the rim: undefined.
  ASSERT_TRUE(wrap_pulley(Vector3::Zero(), Vector3::UnitZ(), R, Vector3(0.0, 0.0, 3.0), wrap));
  EXPECT_NEAR(wrap.wrap_angle, 0.0, 1e-15);
  EXPECT_NEAR(wrap.straight_length, 3.0, 1e-15);
  EXPECT_FALSE(wrap_pulley(Vector3::Zero(), Vector3::UnitZ(), R, Vector3(0.1, 0.0, 0.05), wrap));
}

TEST(PulleyKinematics, WrenchMatrixIsMinusTheLengthGradient) {
  std::mt19937 rng(303);
  for (int k = 0; k < 25; ++k) {
    const RobotModel model(random_pulley_robot(rng));
    const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
    const CableState s = cable_state(model, pose);
    for (int j = 0; j < 6; ++j) {
      PlatformPose plus = pose, minus = pose;
      if (j < 3) {
        plus.position_world[j] += kStep;
        minus.position_world[j] -= kStep;
      } else {
        const Vector3 dphi = kStep * Vector3::Unit(j - 3);
        plus.rotation = rotation_from_vector(dphi) * pose.rotation;
        minus.rotation = rotation_from_vector(-dphi) * pose.rotation;
      }
      const VectorX dl =
          (cable_state(model, plus).lengths - cable_state(model, minus).lengths) / (2 * kStep);
      EXPECT_TRUE(matrices_near(dl, (-s.wrench_matrix.row(j)).transpose(), kFdTol))
          << "robot " << k << " direction " << j;
    }
  }
}

TEST(PulleyKinematics, VanishingRadiusIsTheIdealModel) {
  std::mt19937 rng(404);
  for (int k = 0; k < 20; ++k) {
    RobotDescription with = random_pulley_robot(rng);
    RobotDescription without = with;
    for (CableDescription& c : with.cables) c.pulley.radius = 1e-13;
    for (CableDescription& c : without.cables) c.pulley = {};
    const RobotModel a(with), b(without);
    EXPECT_TRUE(a.has_pulleys());
    EXPECT_FALSE(b.has_pulleys());
    const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
    const CableState sa = cable_state(a, pose), sb = cable_state(b, pose);
    EXPECT_TRUE(matrices_near(sa.lengths, sb.lengths, 1e-12));
    EXPECT_TRUE(matrices_near(sa.wrench_matrix, sb.wrench_matrix, 1e-12));
    EXPECT_TRUE(matrices_near(sa.leaving_points_world, b.anchors_world(), 1e-12));
  }
}

TEST(PulleyKinematics, AttachmentInsideThePulleyIsRefused) {
  std::mt19937 rng(505);
  RobotDescription d = random_pulley_robot(rng);
  d.cables[0].pulley.radius = 0.5;
  d.cables[0].pulley.axis_world = Vector3::UnitZ();
  const RobotModel model(d);
  // Put attachment 0 half a radius from the entry point, in the pulley's plane.
  PlatformPose pose;
  pose.position_world =
      d.cables[0].anchor_world + Vector3(0.25, 0.0, 0.0) - d.cables[0].attachment_platform;
  EXPECT_THROW(cable_state(model, pose), ArgumentError);
}

TEST(PulleyKinematics, RobotModelRefusesBadPulleys) {
  std::mt19937 rng(606);
  RobotDescription d = random_pulley_robot(rng);
  d.cables[2].pulley.radius = -0.1;  // 0 is "no pulley"
  EXPECT_THROW(RobotModel{d}, InputError);
  d.cables[2].pulley.radius = std::nan("");
  EXPECT_THROW(RobotModel{d}, InputError);
  d.cables[2].pulley.radius = 0.1;
  d.cables[2].pulley.axis_world = Vector3::Zero();
  EXPECT_THROW(RobotModel{d}, InputError);
}

}  // namespace
}  // namespace cdpr::model
