#include "cdpr/sim/disturbance.hpp"

namespace cdpr::sim {

Vector6 disturbance_at(const std::vector<Disturbance>& disturbances, double t) {
  Vector6 wrench = Vector6::Zero();
  for (const Disturbance& d : disturbances)
    if (t >= d.start && t < d.start + d.duration) wrench += d.wrench;
  return wrench;
}

}  // namespace cdpr::sim
