// Per-step code allocates nothing after setup: the plant's period, the PID+ and SMC steps and a
// whole simulate() loop beyond its setup. The counting allocator of support/allocation_counter.hpp
// sees every heap allocation made while counting is on.
#include <gtest/gtest.h>

#include "cdpr/sim/rigid_plant.hpp"
#include "sim/paper_setup.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::sim {
namespace {

using Allocation = test::AllocationTest;

TEST_F(Allocation, CountingWorks) {
  EXPECT_GE(test::allocations_during([] {
              VectorX v(100);
              v.setZero();
            }),
            1);
}

TEST_F(Allocation, PlantAdvanceAllocatesNothing) {
  const auto model = test::standin_robot();
  RigidPlant plant(*model);
  plant.set_state(model::PlatformPose::from_vector(test::paper_trajectory().start),
                  TwistVector::Zero());
  const VectorX tensions = VectorX::Constant(8, 1500.0);
  const std::vector<Disturbance> gusts = test::paper_simulation().disturbances;
  EXPECT_EQ(test::allocations_during([&] {
              for (int k = 0; k < 20; ++k)
                plant.advance(1.99 + k * 1e-3, 1e-3, 10, tensions, gusts);
            }),
            0);
}

template <class C>
void expect_steps_allocate_nothing(C& controller) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const trajectory::TrajectorySample start = reference.sample(0.0);
  const control::PlatformState state0 =
      control::make_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero());
  controller.reset(0.0, state0, reference);
  VectorX tensions = VectorX::Zero(8);
  control::ControlDiagnostics diagnostics;
  controller.step(0.0, state0, reference, tensions, diagnostics);  // first step may size things
  EXPECT_EQ(
      test::allocations_during([&] {
        for (int k = 1; k < 50; ++k) {
          const trajectory::TrajectorySample s = reference.sample(k * 0.02);
          // Off the reference so every term is active.
          const model::PlatformPose pose{s.pose.head<3>() + Vector3(1e-3, -2e-3, 1e-3), s.rotation};
          const control::PlatformState state = control::make_state(pose, 0.9 * s.velocity);
          controller.step(k * 0.02, state, reference, tensions, diagnostics);
        }
      }),
      0)
      << controller.name();
}

TEST_F(Allocation, PidPlusStepAllocatesNothing) {
  control::PidPlusController controller(test::standin_robot(), test::paper_pid_plus_gains(8), 1e-3);
  expect_steps_allocate_nothing(controller);
}

TEST_F(Allocation, SlidingModeStepAllocatesNothing) {
  control::SlidingModeController controller(test::standin_robot(), test::paper_smc_gains(), 1e-3);
  expect_steps_allocate_nothing(controller);
}

TEST_F(Allocation, SimulateAllocatesOnlyInItsSetup) {
  // The allocations of a run do not grow with its length.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  control::SlidingModeController controller(model, test::paper_smc_gains(), 1e-3);
  auto run = [&](double duration) {
    SimulationConfig config = test::paper_simulation();
    config.duration = duration;
    return test::allocations_during([&] { simulate(*model, reference, controller, config); });
  };
  run(0.05);  // a warm-up: workspaces that grow once (inside the QP solver) have grown
  const long short_run = run(0.05);
  const long long_run = run(0.5);
  // Record::resize allocates two vectors per sample (tensions, length rates) up front: 2·450 more.
  EXPECT_EQ(long_run - short_run, 2 * 450);
}

}  // namespace
}  // namespace cdpr::sim
