#include "cdpr/sim/delay_line.hpp"

#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::sim {

DelayLine::DelayLine(int delay_steps) : delay_steps_(delay_steps) {
  if (delay_steps_ < 0)
    throw ArgumentError("DelayLine: delay_steps must be >= 0, got " + std::to_string(delay_steps));
}

void DelayLine::reset(const control::PlatformState& first) {
  slots_.assign(static_cast<std::size_t>(delay_steps_) + 1, first);
  newest_ = 0;
}

const control::PlatformState& DelayLine::push(const control::PlatformState& measurement) {
  const std::size_t n = slots_.size();
  if (n == 0) throw ArgumentError("DelayLine::push before reset");
  newest_ = (newest_ + 1) % n;
  slots_[newest_] = measurement;  // same sizes as at reset: no allocation
  // The oldest slot is the one after the newest in the ring: d pushes ago.
  return slots_[(newest_ + 1) % n];
}

}  // namespace cdpr::sim
