#pragma once
//! What `cdpr fk` prints (docs/interfaces.md, "Toward the robot"): the contract's keys `pose`,
//! `residual`, `converged`, `iterations`, `covariance`, then `status`, `condition_number` and
//! the per-cable `residuals` (m).
#include <string>

#include "cdpr/model/forward_kinematics.hpp"

namespace cdpr::io {

std::string forward_kinematics_json(const model::ForwardKinematicsResult& result);

}  // namespace cdpr::io
