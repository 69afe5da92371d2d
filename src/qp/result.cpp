#include "cdpr/qp/result.hpp"

#include <algorithm>

namespace cdpr::qp {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::solved:
      return "solved";
    case Status::infeasible:
      return "infeasible";
    case Status::iteration_limit:
      return "iteration_limit";
    case Status::numerical_failure:
      return "numerical_failure";
    case Status::not_solved:
      return "not_solved";
  }
  return "unknown";
}

double KktCertificate::max_relative() const {
  return std::max({stationarity / scale_dual, primal_residual / scale_primal,
                   dual_residual / scale_dual, complementarity / (scale_primal * scale_dual)});
}

}  // namespace cdpr::qp
