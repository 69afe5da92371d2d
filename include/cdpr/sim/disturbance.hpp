#pragma once
//! External wrenches on the platform (the paper's disturbance-rejection test).
#include <vector>

#include "cdpr/core/types.hpp"

namespace cdpr::sim {

//! A wrench at the platform reference point, world frame, over [start, start + duration).
struct Disturbance {
  double start = 0.0;                //!< s
  double duration = 0.0;             //!< s
  Vector6 wrench = Vector6::Zero();  //!< [N; N·m]
};

//! Disturbance wrench at time t (sum of the active ones).
Vector6 disturbance_at(const std::vector<Disturbance>& disturbances, double t);

}  // namespace cdpr::sim
