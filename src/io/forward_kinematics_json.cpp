#include "cdpr/io/forward_kinematics_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace cdpr::io {

std::string forward_kinematics_json(const model::ForwardKinematicsResult& result) {
  nlohmann::ordered_json out;
  // A value that is not finite (a guess on an anchor) prints as null, never as bad JSON.
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json pose = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) pose.push_back(number(result.pose_vector[i]));
  out["pose"] = pose;
  out["residual"] = number(result.max_residual);
  out["converged"] = result.converged;
  out["iterations"] = result.iterations;
  nlohmann::ordered_json covariance = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (int j = 0; j < 6; ++j) row.push_back(number(result.covariance(i, j)));
    covariance.push_back(row);
  }
  out["covariance"] = covariance;
  out["status"] = std::string(model::to_string(result.status));
  out["condition_number"] = number(result.condition_number);
  nlohmann::ordered_json residuals = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < result.residuals.size(); ++i)
    residuals.push_back(number(result.residuals[i]));
  out["residuals"] = residuals;
  return out.dump(2);
}

}  // namespace cdpr::io
