#pragma once
//! The delay stage: what the controller sees at tick k is the measurement of tick k − d
//! (d = `delay_steps` control periods between a measurement and the tension it produces). Before
//! d measurements exist it sees the first one (the robot at rest at the start).
#include <vector>

#include "cdpr/control/controller.hpp"

namespace cdpr::sim {

class DelayLine {
 public:
  explicit DelayLine(int delay_steps);  //!< ≥ 0 (else ArgumentError)

  //! Fills the line with `first` (sizes every slot: push() allocates nothing afterwards).
  void reset(const control::PlatformState& first);
  //! Stores this tick's measurement and returns the one of `delay_steps` ticks ago.
  const control::PlatformState& push(const control::PlatformState& measurement);

  int delay_steps() const { return delay_steps_; }

 private:
  int delay_steps_;
  std::vector<control::PlatformState> slots_;  //!< ring of delay_steps + 1
  std::size_t newest_ = 0;
};

}  // namespace cdpr::sim
