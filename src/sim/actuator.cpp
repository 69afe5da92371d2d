#include "cdpr/sim/actuator.hpp"

#include <algorithm>
#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::sim {

WinchDrive::WinchDrive(double drum_radius, double max_torque)
    : drum_radius_(drum_radius), max_torque_(max_torque) {
  if (!(drum_radius_ > 0.0) || !std::isfinite(drum_radius_) || !(max_torque_ > 0.0))
    throw ArgumentError("WinchDrive: drum radius and max torque must be > 0, got " +
                        format_number(drum_radius_) + " m and " + format_number(max_torque_) +
                        " N*m");
}

void WinchDrive::apply(const VectorX& command, VectorX& input) {
  input.resize(command.size());
  for (Eigen::Index i = 0; i < command.size(); ++i)
    input[i] = std::clamp(drum_radius_ * command[i], -max_torque_, max_torque_);
}

}  // namespace cdpr::sim
