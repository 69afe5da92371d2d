// The sagging plant's period allocates nothing after setup: the catenary solves are in place.
#include <gtest/gtest.h>

#include "cdpr/sim/elastic_plant.hpp"
#include "sim/paper_setup.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::sim {
namespace {

using SaggingAllocation = test::AllocationTest;

TEST_F(SaggingAllocation, AdvanceAllocatesNothing) {
  const auto model = test::standin_robot();
  CableSettings cables;
  cables.stiffness = VectorX::Constant(8, 3e6);
  cables.damping = 2e3;
  cables.mass_per_length = VectorX::Constant(8, 0.14);
  ElasticPlant plant(*model, cables, WinchSettings{});
  plant.set_state(model::PlatformPose{Vector3(2.0, -1.0, 4.0), Matrix3::Identity()},
                  TwistVector::Zero());
  const VectorX torques = 0.05 * plant.anchor_tensions();
  plant.advance(0.0, 1e-3, 1, torques, {});
  EXPECT_EQ(test::allocations_during([&] {
              for (int k = 1; k < 20; ++k) plant.advance(k * 1e-3, 1e-3, 1, torques, {});
            }),
            0);
}

}  // namespace
}  // namespace cdpr::sim
