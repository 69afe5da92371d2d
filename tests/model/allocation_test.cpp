// The per-step model functions allocate nothing once their outputs are sized. Proven by counting
// every heap allocation of the process (support/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/model/cable_interference.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "random_robot.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::model {
namespace {

using Allocation = test::AllocationTest;

TEST_F(Allocation, CounterSeesHeapAllocations) {
  // The check itself must be able to fail.
  EXPECT_GT(test::allocations_during([] {
              VectorX v(1000);
              v.setZero();
              ASSERT_EQ(v.size(), 1000);
            }),
            0);
}

TEST_F(Allocation, PerStepModelFunctionsAllocateNothing) {
  std::mt19937 rng(5);
  const RobotModel model(test::random_robot_description(rng, 12));
  CableState state = make_cable_state(model);
  DynamicsTerms terms;
  VectorX rates(model.num_cables());
  const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
  TwistVector twist;
  twist << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  Vector6 accel = Vector6::Zero();
  const long count = test::allocations_during([&] {
    for (int k = 0; k < 10; ++k) {
      compute_cable_state(model, pose, state);
      cable_length_rates(state, twist, rates);
      compute_dynamics(model, pose, twist, terms);
      accel += forward_dynamics(terms, Vector6::Constant(10.0));
    }
  });
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(accel.allFinite());
}

TEST_F(Allocation, PulleyKinematicsAndClearanceAllocateNothing) {
  std::mt19937 rng(6);
  RobotDescription d = test::random_robot_description(rng, 8);
  for (CableDescription& c : d.cables) c.pulley = {0.1, Vector3(0.0, 0.0, 1.0)};
  const RobotModel model(d);
  CableState state = make_cable_state(model);
  const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
  double clearance = 0.0;
  const long count = test::allocations_during([&] {
    for (int k = 0; k < 10; ++k) {
      compute_cable_state(model, pose, state);
      clearance += min_cable_clearance(state, pose).distance;
    }
  });
  EXPECT_EQ(count, 0);
  EXPECT_GT(state.wrap_angles.minCoeff(), 0.0);  // the pulley path ran
  EXPECT_TRUE(std::isfinite(clearance));
}

}  // namespace
}  // namespace cdpr::model
