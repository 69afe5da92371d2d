// cdpr_controller_step (both state forms), cdpr_robot_static_tensions and a warm-started
// cdpr_robot_forward_kinematics allocate nothing: the
// counting allocator sees the shared library's heap use too (it binds to this program's malloc).
#include <gtest/gtest.h>

#include <vector>

#include "cdpr/c/cdpr.h"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/paths.hpp"

namespace cdpr {
namespace {

using CApiAllocation = test::AllocationTest;

TEST_F(CApiAllocation, CountingSeesTheLibrarysAllocations) {
  // create allocates (it loads a file): proves the counter sees inside libcdpr_c.
  cdpr_controller* c = nullptr;
  char error[256];
  const long n = test::allocations_during([&] {
    cdpr_controller_create(test::example_scenario().c_str(), "mpc", &c, error, sizeof error);
  });
  EXPECT_GT(n, 0);
  cdpr_controller_destroy(c);
}

TEST_F(CApiAllocation, ControllerStepsAndStaticTensionsAllocateNothing) {
  char error[256];
  cdpr_plant* plant = nullptr;
  ASSERT_EQ(cdpr_plant_create(test::example_scenario().c_str(), &plant, error, sizeof error),
            CDPR_OK);
  cdpr_robot* robot = nullptr;
  ASSERT_EQ(cdpr_robot_load(test::example_robot().c_str(), &robot, error, sizeof error), CDPR_OK);
  for (const char* name : {"pid_plus", "smc", "mpc"}) {
    SCOPED_TRACE(name);
    cdpr_controller* c = nullptr;
    ASSERT_EQ(
        cdpr_controller_create(test::example_scenario().c_str(), name, &c, error, sizeof error),
        CDPR_OK);
    std::vector<double> tensions(cdpr_controller_cable_count(c));
    cdpr_state s;
    ASSERT_EQ(cdpr_plant_reset(plant, &s), CDPR_OK);
    const model::RobotModel model = io::load_robot(test::example_robot());
    std::vector<double> lengths(model.num_cables());
    double fk_pose[6];
    long total = 0;
    for (int k = 0; k < 300; ++k) {  // through the disturbance-free motion start
      const double t = k * cdpr_controller_period(c);
      ASSERT_EQ(cdpr_plant_measure(plant, t, &s), CDPR_OK);
      double pose[6], twist[6], state[12];
      cdpr_plant_true_state(plant, pose, twist);
      for (int i = 0; i < 6; ++i) state[i] = pose[i], state[6 + i] = twist[i];  // ≈ rates near 0
      PoseVector x;
      for (int i = 0; i < 6; ++i) x(i) = pose[i];
      const VectorX l = model::cable_state(model, model::PlatformPose::from_vector(x)).lengths;
      for (int i = 0; i < model.num_cables(); ++i) lengths[i] = l(i);
      // From the very first step on (no warm-up).
      total += test::allocations_during([&] {
        cdpr_controller_step_state(c, t, &s, tensions.data());
        cdpr_controller_step(c, t, state, tensions.data());
        cdpr_robot_static_tensions(robot, pose, tensions.data());
        cdpr_robot_forward_kinematics(robot, lengths.data(), pose, fk_pose, nullptr, nullptr);
      });
      ASSERT_EQ(cdpr_plant_advance(plant, t, tensions.data()), CDPR_OK);
    }
    EXPECT_EQ(total, 0);
    cdpr_controller_destroy(c);
  }
  cdpr_robot_destroy(robot);
  cdpr_plant_destroy(plant);
}

}  // namespace
}  // namespace cdpr
