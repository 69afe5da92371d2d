#pragma once
//! Counts the heap allocations of a piece of code, for the tests that prove per-step code
//! allocates nothing. The counting allocator (support/allocation_counter.cpp) replaces the C
//! allocator entry points for the whole program — malloc, calloc, realloc, aligned_alloc,
//! memalign and posix_memalign, which operator new and Eigen's allocators all end in — so
//! tests/CMakeLists.txt compiles it into each test program that has an *allocation_test.cpp, and
//! into no other.
#include <gtest/gtest.h>

namespace cdpr::test {

//! False where the counter cannot interpose (not glibc, or a sanitizer owns malloc).
bool allocation_counting_available();
void start_counting_allocations();
//! Stops counting and returns the allocations made on any thread since the start.
long stop_counting_allocations();

//! Heap allocations made while `body` runs.
template <class F>
long allocations_during(F&& body) {
  start_counting_allocations();
  body();
  return stop_counting_allocations();
}

//! Fixture of the allocation tests: skips (rather than passing vacuously) where nothing counts.
//! `using Suite = test::AllocationTest;` keeps a suite's name for TEST_F.
class AllocationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!allocation_counting_available())
      GTEST_SKIP() << "counting heap allocations needs glibc without sanitizers";
  }
};

}  // namespace cdpr::test
