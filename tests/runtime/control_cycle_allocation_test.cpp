// The loop body of `cdpr run` allocates nothing after start(): decode, the controller's step, the
// safety checks, encode — for the MPC and PID+, on measurements of a plant following the paper;
// with encoders only, forward kinematics too.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/runtime/controller_runner.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "support/allocation_counter.hpp"
#include "support/paths.hpp"

namespace cdpr::runtime {
namespace {

using ControlCycleAllocation = test::AllocationTest;

TEST_F(ControlCycleAllocation, TheLoopBodyAllocatesNothing) {
  const io::Scenario scenario = io::load_scenario(test::example_scenario());
  const auto reference = scenario.make_reference();
  const std::pair<const char*, std::uint16_t> cases[] = {
      {"mpc", kHasPose},
      {"pid_plus", kHasPose},
      {"pid_plus", kHasPose | kHasEncoders},  // with winch encoders
      {"mpc", kHasEncoders}};                 // encoders alone: the pose by forward kinematics
  const model::CableState home =
      model::cable_state(*scenario.robot, model::PlatformPose::from_vector(reference->sample(0.0).pose));
  for (const auto& [name, flags] : cases) {
    SCOPED_TRACE(std::string(name) + " flags " + std::to_string(flags));
    auto controller = io::make_controller(scenario, name);
    ControlCycle cycle(*controller, *reference, scenario.robot, scenario.simulation);
    sim::RigidPlant plant(*scenario.robot);
    const trajectory::TrajectorySample start = reference->sample(0.0);
    plant.set_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero());
    Measurement measurement;
    measurement.flags = flags;
    measurement.cable_count = 8;
    std::array<std::byte, kMaxPacketSize> wire{};
    Command command;
    VectorX tau = VectorX::Zero(8);
    measurement.pose = plant.pose().to_vector();
    ASSERT_TRUE(cycle.start(measurement));
    long total = 0;
    for (int k = 0; k < 200; ++k) {
      measurement.sequence = static_cast<std::uint32_t>(k);
      measurement.time = 1e-3 * k;
      measurement.pose = plant.pose().to_vector();
      measurement.twist = plant.twist();
      const model::CableState now = model::cable_state(*scenario.robot, plant.pose());
      const VectorX rates = -now.wrench_matrix.transpose() * plant.twist();
      for (int i = 0; i < 8; ++i) {
        measurement.encoders[i] = now.lengths(i) - home.lengths(i);
        measurement.encoder_rates[i] = rates(i);
      }
      CycleOutcome outcome = CycleOutcome::command;
      total += test::allocations_during([&] {
        const std::size_t n = encode(measurement, wire);
        Measurement received;
        decode(std::span<const std::byte>(wire.data(), n), received);
        outcome = cycle.step(received, command);
        encode(command, wire);
      });
      ASSERT_EQ(outcome, CycleOutcome::command) << cycle.cause();
      for (int i = 0; i < 8; ++i) tau(i) = command.tensions[i];
      plant.advance(1e-3 * k, 1e-3, 10, tau, {});
    }
    EXPECT_EQ(total, 0);
  }
}

}  // namespace
}  // namespace cdpr::runtime
