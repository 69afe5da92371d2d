// The safe stop (runtime/safe_stop.hpp) on the paper's robot: its first command holds the
// platform's weight, and its ramp brings a moving platform to rest on the plan's end, within the
// tension limits — with measurements (closed loop) and without (the robot went silent).
#include "cdpr/runtime/safe_stop.hpp"

#include <gtest/gtest.h>

#include "cdpr/sim/rigid_plant.hpp"
#include "support/standin.hpp"

namespace cdpr::runtime {
namespace {

struct Outcome {
  double final_speed = 0.0, final_angular_speed = 0.0, distance_to_plan_end = 0.0;
  double min_tension = 1e300, max_tension = -1e300;
  bool feasible = false;
  double ramp = 0.0;
};

Outcome stop_from_motion(bool measured) {
  const auto robot = test::standin_robot();
  sim::RigidPlant plant(*robot);
  const model::PlatformPose start{Vector3(2.0, -0.5, 4.25), Matrix3::Identity()};
  TwistVector v0;
  v0 << 0.0, 0.27, 0.13, 0.0, 0.0, 0.02;  // about the paper path's cruise speed
  plant.set_state(start, v0);
  SafeStop stop(robot, SafeStopSettings{});
  const double period = 1e-3;
  VectorX tau(robot->num_cables());
  double t = 1.7;
  stop.begin(t, start, v0, tau);
  Outcome out;
  out.ramp = stop.ramp_duration();
  control::PlatformState state;
  while (!stop.finished(t)) {
    out.min_tension = std::min(out.min_tension, tau.minCoeff());
    out.max_tension = std::max(out.max_tension, tau.maxCoeff());
    plant.advance(t, period, 10, tau, {});
    t += period;
    state = control::make_state(plant.pose(), plant.twist());
    stop.command(t, measured ? &state : nullptr, tau);
  }
  model::PlatformPose end;
  TwistVector end_twist;
  Vector6 accel;
  stop.plan(t, end, end_twist, accel);
  EXPECT_EQ(end_twist, TwistVector::Zero());
  out.final_speed = plant.twist().head<3>().norm();
  out.final_angular_speed = plant.twist().tail<3>().norm();
  out.distance_to_plan_end = (plant.pose().position_world - end.position_world).norm();
  out.feasible = stop.feasible();
  return out;
}

TEST(SafeStop, FirstCommandHoldsTheWeightAtTheLastGoodPose) {
  const auto robot = test::standin_robot();
  SafeStop stop(robot, SafeStopSettings{});
  const model::PlatformPose pose{Vector3(2.1, -0.3, 4.3), rotation_from_rpy(Vector3(0.01, 0, 0))};
  TwistVector v;
  v << 0.1, 0.2, 0.0, 0, 0, 0;
  VectorX tau;
  stop.begin(0.0, pose, v, tau);
  const model::CableState cables = model::cable_state(*robot, pose);
  model::DynamicsTerms dyn;
  model::compute_mass_and_gravity(*robot, pose, dyn);
  EXPECT_LT((cables.wrench_matrix * tau + dyn.gravity_wrench).norm(),
            1e-6 * dyn.gravity_wrench.norm());
  // Ramp length: the speed over the deceleration (0.224 m/s at 0.3 m/s²), at least T_min.
  EXPECT_NEAR(stop.ramp_duration(), std::hypot(0.1, 0.2) / 0.3, 1e-12);
}

TEST(SafeStop, ClosedLoopRampBringsTheMovingPlatformToRest) {
  const Outcome o = stop_from_motion(true);
  EXPECT_NEAR(o.ramp, std::hypot(0.27, 0.13) / 0.3, 1e-12);
  EXPECT_LT(o.final_speed, 1e-3);
  EXPECT_LT(o.final_angular_speed, 1e-3);
  EXPECT_LT(o.distance_to_plan_end, 2e-3);
  EXPECT_TRUE(o.feasible);
  const auto robot = test::standin_robot();
  EXPECT_GE(o.min_tension, robot->tension_min().minCoeff());
  EXPECT_LE(o.max_tension, robot->tension_max().maxCoeff());
}

TEST(SafeStop, OpenLoopRampStopsThePlatformWhenNothingIsMeasured) {
  // The plant is the model: the plan's inverse dynamics alone decelerate it. Nothing damps the
  // rest left by integration error, so after the 0.5 s hold a few mm/s remain (measured 8 mm/s of
  // 300): 97 % of the speed is gone.
  const Outcome o = stop_from_motion(false);
  EXPECT_LT(o.final_speed, 0.05 * std::hypot(0.27, 0.13));
  EXPECT_LT(o.distance_to_plan_end, 0.01);
  EXPECT_TRUE(o.feasible);
}

}  // namespace
}  // namespace cdpr::runtime
