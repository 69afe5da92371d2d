#pragma once
//! What a controller needs of a reference: a sample at any time.
#include "cdpr/core/types.hpp"

namespace cdpr::trajectory {

struct TrajectorySample;

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double duration() const = 0;  //!< s; sample() holds the end state after it
  virtual TrajectorySample sample(double t) const = 0;
};

}  // namespace cdpr::trajectory
