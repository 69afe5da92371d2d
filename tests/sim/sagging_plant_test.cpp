// The elastic plant with sagging cables against independent truths: the platform's equilibrium
// under the catenaries' end forces (computed here from the plant's unstrained lengths), the
// weightless limit against the straight plant, the exact straight code path at mass 0, the
// tension gap between a cable's ends and the sag of its shape.
#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/model/catenary.hpp"
#include "cdpr/sim/elastic_plant.hpp"
#include "sim/paper_setup.hpp"

namespace cdpr::sim {
namespace {

CableSettings sagging_cables(double mass_per_length, double ea = 3e6, double damping = 0.0) {
  CableSettings c;
  c.stiffness = VectorX::Constant(8, ea);
  c.damping = damping;
  c.mass_per_length = VectorX::Constant(8, mass_per_length);
  return c;
}

WinchSettings winch() {
  WinchSettings w;
  w.drum_radius = 0.05;
  w.inertia = 0.01;
  return w;
}

model::PlatformPose start_pose() { return {Vector3(2.0, -1.0, 4.0), Matrix3::Identity()}; }

// The wrench of the cables on the platform, each cable's catenary solved here from scratch.
Vector6 catenary_wrench(const model::RobotModel& robot, const model::PlatformPose& pose,
                        const VectorX& l0, double mass_per_length, double ea) {
  Vector6 w = Vector6::Zero();
  for (int i = 0; i < robot.num_cables(); ++i) {
    const Vector3 b = pose.rotation * robot.attachments_platform().col(i);
    const model::CatenarySolution sol =
        model::solve_catenary(robot.anchors_world().col(i), pose.position_world + b, l0[i],
                              {mass_per_length * robot.gravity(), ea});
    EXPECT_EQ(sol.status, model::CatenaryStatus::converged);
    w.head<3>() += sol.force_on_attachment;
    w.tail<3>() += b.cross(sol.force_on_attachment);
  }
  return w;
}

TEST(SaggingPlant, AtRestTheCatenaryEndForcesBalanceTheWeight) {
  const auto model = test::standin_robot();
  const double weight = model->mass() * model->gravity();
  for (const double mass : {0.14, 2.0}) {
    ElasticPlant plant(*model, sagging_cables(mass), winch());
    plant.set_state(start_pose(), TwistVector::Zero());
    ASSERT_TRUE(plant.sagging());
    const VectorX l0 = plant.unstretched_lengths();
    const Vector6 cables = catenary_wrench(*model, start_pose(), l0, mass, 3e6);
    Vector6 expected = Vector6::Zero();
    expected[2] = weight;  // the cables hold the weight, no moment about the CoM at the origin
    model::DynamicsTerms dyn;
    model::compute_mass_and_gravity(*model, start_pose(), dyn);
    EXPECT_LT((cables + dyn.gravity_wrench).norm(), 1e-3 * weight) << mass;
    // The straight cables' W with the same tensions does not balance it when the cable is heavy:
    // the force acts along the tangent, not the chord.
    const model::CableState c = model::cable_state(*model, start_pose());
    if (mass >= 2.0) {
      EXPECT_GT((c.wrench_matrix * plant.cable_tensions() + dyn.gravity_wrench).norm(),
                1e-3 * weight);
    }
    // Held by the drums at the anchor-end tensions, it stays put.
    VectorX torques(8);
    for (int i = 0; i < 8; ++i) {
      const double t = plant.anchor_tensions()[i];
      torques[i] = 0.05 * t * (1.0 + t / (2.0 * 3e6));
    }
    for (int k = 0; k < 200; ++k) plant.advance(k * 1e-3, 1e-3, 1, torques, {});
    EXPECT_LT((plant.pose().position_world - start_pose().position_world).norm(), 1e-7) << mass;
    EXPECT_EQ(plant.catenary_failures(), 0);
  }
}

TEST(SaggingPlant, EndTensionsDifferByTheWeightAndTheCablesSag) {
  const auto model = test::standin_robot();
  const double mass = 0.5, w = mass * model->gravity();
  ElasticPlant plant(*model, sagging_cables(mass, 1e12), winch());  // nearly inextensible
  plant.set_state(start_pose(), TwistVector::Zero());
  const model::CableState c = model::cable_state(*model, start_pose());
  for (int i = 0; i < 8; ++i) {
    const double rise = -c.vectors_world(2, i);  // attachment z − anchor z
    EXPECT_NEAR(plant.cable_tensions()[i] - plant.anchor_tensions()[i], w * rise,
                1e-6 * plant.anchor_tensions()[i]);
    // A shallow catenary's sag: about w·cos(slope)·chord²/(8·T).
    const double chord = c.lengths[i],
                 cos_slope = std::hypot(c.vectors_world(0, i), c.vectors_world(1, i)) / chord;
    const double mean = 0.5 * (plant.cable_tensions()[i] + plant.anchor_tensions()[i]);
    // (the parabola's error is of the order of sag/chord)
    EXPECT_NEAR(plant.cable_sags()[i], w * cos_slope * chord * chord / (8.0 * mean),
                2.0 * plant.cable_sags()[i] * plant.cable_sags()[i] / chord + 1e-9);
    EXPECT_GT(plant.cable_sags()[i], 0.0);
  }
}

// A run with torques off the holding ones: the platform moves, cables stretch and relax.
template <class Plant>
void shake(Plant& plant, int periods) {
  VectorX torques = 0.05 * plant.cable_tensions();
  for (int k = 0; k < periods; ++k) {
    VectorX u = torques;
    for (int i = 0; i < 8; ++i) u[i] *= 1.0 + 0.2 * std::sin(0.05 * k * (i + 1));
    plant.advance(k * 1e-3, 1e-3, 2, u, {});
  }
}

TEST(SaggingPlant, WeightlessLimitReproducesTheStraightPlant) {
  const auto model = test::standin_robot();
  CableSettings straight = sagging_cables(0.0, 2e6, 2e3);
  straight.mass_per_length = VectorX();
  CableSettings light = sagging_cables(1e-12, 2e6, 2e3);
  WinchSettings wi = winch();
  wi.viscous_friction = 0.05;
  wi.coulomb_friction = 0.5;
  ElasticPlant a(*model, straight, wi), b(*model, light, wi);
  a.set_state(start_pose(), TwistVector::Zero());
  b.set_state(start_pose(), TwistVector::Zero());
  ASSERT_FALSE(a.sagging());
  ASSERT_TRUE(b.sagging());
  EXPECT_NEAR((a.unstretched_lengths() - b.unstretched_lengths()).norm(), 0.0, 1e-9);
  shake(a, 300);
  shake(b, 300);
  EXPECT_GT((a.pose().position_world - start_pose().position_world).norm(), 1e-3);
  EXPECT_NEAR((a.pose().position_world - b.pose().position_world).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a.pose().rotation - b.pose().rotation).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a.twist() - b.twist()).norm(), 0.0, 1e-9 * (1.0 + a.twist().norm()));
  EXPECT_NEAR((a.cable_tensions() - b.cable_tensions()).norm(), 0.0,
              1e-9 * a.cable_tensions().norm());
  EXPECT_EQ(b.catenary_failures(), 0);
}

TEST(SaggingPlant, ZeroMassIsTheStraightCodePathExactly) {
  const auto model = test::standin_robot();
  CableSettings none = sagging_cables(0.0, 2e6, 2e3);
  none.mass_per_length = VectorX();
  ElasticPlant a(*model, none, winch()), b(*model, sagging_cables(0.0, 2e6, 2e3), winch());
  EXPECT_FALSE(b.sagging());
  a.set_state(start_pose(), TwistVector::Zero());
  b.set_state(start_pose(), TwistVector::Zero());
  shake(a, 100);
  shake(b, 100);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.pose().position_world[i], b.pose().position_world[i]);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a.cable_tensions()[i], b.cable_tensions()[i]);
}

TEST(SaggingPlant, GivenTensionsAreTheAttachmentTensions) {
  const auto model = test::standin_robot();
  ElasticPlant plant(*model, sagging_cables(0.3), winch());
  plant.set_state_with_tensions(start_pose(), TwistVector::Zero(), VectorX::Constant(8, 500.0));
  const VectorX l0 = plant.unstretched_lengths();
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(plant.cable_tensions()[i], 500.0, 1e-6) << i;
    // The catenary solved here from the plant's unstrained length agrees.
    const Vector3 b = model->attachments_platform().col(i) + start_pose().position_world;
    const model::CatenarySolution sol = model::solve_catenary(model->anchors_world().col(i), b,
                                                              l0[i], {0.3 * model->gravity(), 3e6});
    EXPECT_NEAR(sol.tension_attachment, 500.0, 1e-6) << i;
    EXPECT_NEAR(sol.tension_anchor, plant.anchor_tensions()[i], 1e-6) << i;
  }
}

TEST(SaggingPlant, ThrownUpTheCablesGoSlackAndTheSolverKeepsUp) {
  // Thrown upwards at 2 m/s: the lower cables lose their stretch and hang (a heavy cable never
  // pushes and never drops to zero: it pulls with its weight's share), then tighten again.
  const auto model = test::standin_robot();
  ElasticPlant plant(*model, sagging_cables(0.14, 3e6, 2e3), winch());
  plant.set_state(start_pose(), TwistVector::Zero());
  const VectorX torques = 0.05 * plant.anchor_tensions();
  TwistVector upward = TwistVector::Zero();
  upward[2] = 2.0;
  plant.set_state_with_tensions(start_pose(), upward, plant.cable_tensions());
  double least = 1e30, deepest = 0.0;
  for (int k = 0; k < 300; ++k) {
    plant.advance(k * 1e-3, 1e-3, 2, torques, {});
    ASSERT_TRUE(plant.state_is_finite()) << k;
    least = std::min(least, plant.cable_tensions().minCoeff());
    deepest = std::max(deepest, plant.cable_sags().maxCoeff());
  }
  EXPECT_EQ(plant.catenary_failures(), 0);
  EXPECT_GE(least, 0.0);
  EXPECT_LT(least, 50.0);   // some cable went (nearly) slack
  EXPECT_GT(deepest, 0.2);  // and hung deep
}

TEST(SaggingPlant, RejectsBadMassPerLength) {
  const auto model = test::standin_robot();
  CableSettings c = sagging_cables(0.1);
  c.mass_per_length[3] = -1.0;
  EXPECT_THROW(ElasticPlant(*model, c, winch()), ArgumentError);
  c.mass_per_length = VectorX::Constant(7, 0.1);
  EXPECT_THROW(ElasticPlant(*model, c, winch()), ArgumentError);
}

}  // namespace
}  // namespace cdpr::sim
