// The per-step model functions allocate nothing once their outputs are sized. Proven by counting
// every malloc/calloc/realloc of the process (glibc: the replacements forward to __libc_*).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "random_robot.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define CDPR_NO_MALLOC_HOOK 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
#define CDPR_NO_MALLOC_HOOK 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

#ifndef CDPR_NO_MALLOC_HOOK
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_realloc(p, size);
}
}
#endif

namespace cdpr::model {
namespace {

template <class F>
long allocations_during(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

TEST(Allocation, CounterSeesHeapAllocations) {
#ifdef CDPR_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc counting needs glibc without sanitizers";
#endif
  // The check itself must be able to fail.
  EXPECT_GT(allocations_during([] {
              VectorX v(1000);
              v.setZero();
              ASSERT_EQ(v.size(), 1000);
            }),
            0);
}

TEST(Allocation, PerStepModelFunctionsAllocateNothing) {
#ifdef CDPR_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc counting needs glibc without sanitizers";
#endif
  std::mt19937 rng(5);
  const RobotModel model(test::random_robot_description(rng, 12));
  CableState state = make_cable_state(model);
  DynamicsTerms terms;
  VectorX rates(model.num_cables());
  const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
  TwistVector twist;
  twist << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  Vector6 accel = Vector6::Zero();
  const long count = allocations_during([&] {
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

}  // namespace
}  // namespace cdpr::model
