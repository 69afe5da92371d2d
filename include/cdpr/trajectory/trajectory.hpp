#pragma once
//! What a controller needs of a reference: a sample at any time.
#include <vector>

#include "cdpr/core/types.hpp"
#include "cdpr/trajectory/trajectory_sample.hpp"

namespace cdpr::trajectory {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double duration() const = 0;  //!< s; sample() holds the end state after it
  virtual TrajectorySample sample(double t) const = 0;
  //! Times (s) where the reference has a pose a check must see exactly (waypoints, recorded
  //! samples), besides any regular sampling; none by default.
  virtual std::vector<double> knot_times() const { return {}; }
};

}  // namespace cdpr::trajectory
