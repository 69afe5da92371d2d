// solve() must not touch the heap for problems of the constructed size. Proof: this program
// replaces the C allocator entry points (malloc, calloc, realloc, memalign family), which
// operator new and Eigen's aligned allocator both end in, and counts calls while armed.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>

#include "cdpr/qp/dense_solver.hpp"
#include "qp_problems.hpp"

namespace {
volatile bool g_counting = false;
volatile long g_allocations = 0;
// Not inlined, so that a debugger can break on it to find an offending allocation.
[[gnu::noinline]] void allocation_seen() { g_allocations = g_allocations + 1; }
inline void count() {
  if (g_counting) allocation_seen();
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}

namespace cdpr::qp {
namespace {

long allocations_during(const auto& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations;
}

TEST(DenseSolverNoAllocation, TheCounterSeesEigenAndNewAllocations) {
  // Positive control: without it a broken counter would make the real test pass vacuously.
  EXPECT_GE(allocations_during([] {
              VectorX v(100);
              v.setOnes();
              EXPECT_EQ(v.sum(), 100.0);
            }),
            1);
  EXPECT_GE(allocations_during([] {
              int* volatile p = new int(3);
              delete p;
            }),
            1);
}

TEST(DenseSolverNoAllocation, MpcLikeSolvesAllocateNothing) {
  test::MpcLikeQp mpc = test::mpc_like_qp(5);
  DenseSolver solver(160, 160, 0);  // compute_certificate on: the certificate is included
  Result res;
  ASSERT_EQ(solver.solve(mpc.problem, res), Status::solved);  // sizes the result once
  ActiveSet guess = solver.active_set();
  test::advance_mpc(mpc, res.x);
  EXPECT_EQ(allocations_during([&] { solver.solve(mpc.problem, res); }), 0);
  EXPECT_EQ(res.status, Status::solved);
  EXPECT_EQ(allocations_during([&] { solver.solve(mpc.problem, guess, res); }), 0);
  EXPECT_EQ(res.status, Status::solved);
}

TEST(DenseSolverNoAllocation, TensionSolvesAllocateNothing) {
  const test::TensionQp t = test::tension_qp(2, true);
  DenseSolver exact(8, 0, 6), fallback(8, 0, 0);
  Result a, b;
  exact.solve(t.exact, a);
  fallback.solve(t.fallback, b);
  EXPECT_EQ(allocations_during([&] {
              exact.solve(t.exact, a);
              fallback.solve(t.fallback, b);
            }),
            0);
  EXPECT_TRUE(a.solved());
  EXPECT_TRUE(b.solved());
}

TEST(DenseSolverNoAllocation, InfeasibleAndFailedSolvesAllocateNothing) {
  test::PlantedOptions o;
  o.n = 20;
  o.m = 30;
  o.p = 3;
  const auto planted = test::planted_qp(4, o);
  Problem pr = planted.problem;
  DenseSolver solver(20, 30, 3);
  Result res;
  solver.solve(pr, res);
  pr.lA(0) = pr.uA(0) + 1.0;
  pr.lA(0) = test::kInf;  // keep it a valid, infeasible problem: a·x ≥ huge
  pr.lA(0) = 1e6;
  pr.uA(0) = test::kInf;
  pr.lb.setConstant(-1.0);
  pr.ub.setConstant(1.0);
  EXPECT_EQ(allocations_during([&] { solver.solve(pr, res); }), 0);
  EXPECT_EQ(res.status, Status::infeasible);
  pr.H(0, 0) = -1.0;
  EXPECT_EQ(allocations_during([&] { solver.solve(pr, res); }), 0);
  EXPECT_EQ(res.status, Status::numerical_failure);
}

}  // namespace
}  // namespace cdpr::qp
