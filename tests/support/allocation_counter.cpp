// The counting allocator behind support/allocation_counter.hpp. It defines malloc and friends, so
// it must be linked into a program at most once (one interposer per program): tests/CMakeLists.txt
// adds it to the test programs with an allocation test, not to the shared support library.
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>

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

// Not inlined, so that a debugger can break on it to find an offending allocation.
[[gnu::noinline]] void allocation_seen() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) allocation_seen();
}
}  // namespace

#ifndef CDPR_NO_MALLOC_HOOK
// glibc lets a program interpose its allocator and exports the real one as __libc_*.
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
  return *out ? 0 : ENOMEM;
}
}
#endif

namespace cdpr::test {

bool allocation_counting_available() {
#ifdef CDPR_NO_MALLOC_HOOK
  return false;
#else
  return true;
#endif
}

void start_counting_allocations() {
  g_allocations.store(0);
  g_counting.store(true);
}

long stop_counting_allocations() {
  g_counting.store(false);
  return g_allocations.load();
}

}  // namespace cdpr::test
