#pragma once
//! What a controller needs of a reference: a sample at any time.
#include "cdpr/core/types.hpp"
#include "cdpr/trajectory/trajectory_sample.hpp"

namespace cdpr::trajectory {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double duration() const = 0;  //!< s; sample() holds the end state after it
  virtual TrajectorySample sample(double t) const = 0;
};

}  // namespace cdpr::trajectory
