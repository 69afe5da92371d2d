#pragma once
//! Linear MPC of the paper (Section 3.2): the decision variables are the cable tensions over the
//! horizon, so redundancy resolution, tension limits and tension-rate limits live in one QP.
//! (Implementation and documentation: see src/control/mpc*.cpp and docs/mpc.md.)
#include <memory>

#include "cdpr/control/controller.hpp"

namespace cdpr::control {

struct MpcSettings {
  int horizon = 20;                                  //!< N
  Vector6 weight_pose = Vector6::Constant(6.0e9);    //!< diagonal of K_Y on pose errors
  Vector6 weight_velocity = Vector6::Constant(1e-2);  //!< diagonal of K_Y on velocity errors
  double weight_tension = 2.0e-5;                    //!< K_U = weight_tension · I
  double max_tension_rate = 8.0e5;                   //!< |τ̇_i| ≤ this, N/s
  qp::Settings qp;
};

}  // namespace cdpr::control
