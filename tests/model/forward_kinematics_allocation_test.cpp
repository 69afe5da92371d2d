// Forward kinematics runs in the control loop (plant.sensing.source: encoders): once built, a
// solve allocates nothing, warm-started or from the default guess.
#include <gtest/gtest.h>

#include "cdpr/model/forward_kinematics.hpp"
#include "random_robot.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::model {
namespace {

using Allocation = test::AllocationTest;

TEST_F(Allocation, ForwardKinematicsSolveAllocatesNothing) {
  std::mt19937 rng(9);
  const RobotModel model(test::random_robot_description(rng, 8));
  ForwardKinematics fk(model);
  const PoseVector truth = test::random_pose_vector(rng);
  const VectorX lengths = cable_state(model, PlatformPose::from_vector(truth)).lengths;
  PoseVector warm = truth;
  warm.head<3>() += Vector3(0.02, -0.01, 0.03);
  const PlatformPose guess = PlatformPose::from_vector(warm);
  int converged = 0;
  const long count = test::allocations_during([&] {
    for (int k = 0; k < 5; ++k) {
      converged += fk.solve(lengths, guess).converged ? 1 : 0;
      converged += fk.solve(lengths, fk.default_guess(lengths)).converged ? 1 : 0;
    }
  });
  EXPECT_EQ(count, 0);
  EXPECT_EQ(converged, 10);
}

}  // namespace
}  // namespace cdpr::model
