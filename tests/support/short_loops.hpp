#pragma once
//! Sanitizer builds run every test, but a closed loop there costs 10–50x its Release time. Built
//! with CDPR_TEST_SHORT_LOOPS (scripts/configure-sanitizer-tree.sh), the long closed-loop tests
//! run a shorter stretch of the same loop — the same code paths, memory and UB checks — and skip
//! only the checks of what happens late in the run; the Release build checks those in full.

namespace cdpr::test {

#ifdef CDPR_TEST_SHORT_LOOPS
inline constexpr bool kShortLoops = true;
#else
inline constexpr bool kShortLoops = false;
#endif

//! Duration (s) of a closed loop: `full` normally, `shortened` in a short-loop build.
inline double loop_seconds(double full, double shortened) { return kShortLoops ? shortened : full; }

}  // namespace cdpr::test
