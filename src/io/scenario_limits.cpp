#include "cdpr/io/scenario_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cdpr/core/error.hpp"

namespace cdpr::io {

namespace {

constexpr long long kMinHorizon = 2;      // see scenario_file.cpp's read_mpc
constexpr long long kMaxHorizon = 10000;  // beyond this the dense MPC QP is not meaningful
// The MPC's dense QP has m·horizon variables and two n×n matrices: 2000 variables is 64 MB.
constexpr long long kMaxMpcVariables = 2000;

std::string rounded(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

long long max_mpc_horizon(int cables) {
  return std::min(kMaxHorizon, kMaxMpcVariables / std::max(1, cables));
}

std::string mpc_horizon_expectation(int cables) {
  // One rule, one message, whatever the value. At least 2: with the prediction's discretisation
  // the pose one step ahead does not depend on τ₀, so a 1-step horizon cannot act on the pose.
  return "an integer in [" + std::to_string(kMinHorizon) + ", " +
         std::to_string(max_mpc_horizon(cables)) + "] (steps; at least " +
         std::to_string(kMinHorizon) + " so that the tensions act on a predicted pose, at most " +
         std::to_string(kMaxMpcVariables) + "/m for m = " + std::to_string(cables) +
         " cables: the dense QP has m*horizon variables)";
}

void check_mpc_horizon(long long steps, int cables, const std::string& field,
                       const std::string& file) {
  if (steps < kMinHorizon || steps > max_mpc_horizon(cables))
    throw InputError(field, std::to_string(steps), mpc_horizon_expectation(cables), file);
}

void check_run_duration(double duration_s, double control_period_s, const std::string& field,
                        const std::string& file) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw InputError(field, format_number(duration_s), "a positive, finite number (s)", file);
  const double samples = duration_s / control_period_s;
  if (samples <= kMaxRunControlSamples) return;
  throw InputError(field,
                   format_number(duration_s) + ", which makes a " + rounded(duration_s) +
                       " s run (" + format_number(std::floor(samples)) +
                       " control samples at control_period " + format_number(control_period_s) +
                       " s)",
                   "a value giving at most " + format_number(kMaxRunControlSamples) +
                       " control samples (shorten it, or lengthen control_period)",
                   file);
}

}  // namespace cdpr::io
