#pragma once
#include "cdpr/core/types.hpp"

namespace cdpr::qp {

struct Settings {
  int max_iterations = 1000;            //!< active-set changes before Status::iteration_limit
  double feasibility_tolerance = 1e-9;  //!< relative constraint violation accepted as satisfied
  double regularization = 0.0;          //!< added to diag(H) (0: none); see DenseSolver docs
  bool compute_certificate = true;      //!< fill Result::kkt after every solve
};

}  // namespace cdpr::qp
