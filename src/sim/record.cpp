#include "cdpr/sim/record.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cdpr/core/error.hpp"

namespace cdpr::sim {

void Record::reserve(std::size_t n) {
  time.reserve(n);
  pose.reserve(n);
  pose_ref.reserve(n);
  twist.reserve(n);
  error_translation.reserve(n);
  error_rotation.reserve(n);
  tensions.reserve(n);
  length_rates.reserve(n);
  diagnostics.reserve(n);
  control_time_us.reserve(n);
  if (has_cable_tensions) cable_tensions.reserve(n);
  if (has_cable_sags) cable_sags.reserve(n);
}

void Record::resize(std::size_t n) {
  const VectorX zero = VectorX::Zero(num_cables);
  time.resize(n, 0.0);
  pose.resize(n, PoseVector::Zero());
  pose_ref.resize(n, PoseVector::Zero());
  twist.resize(n, TwistVector::Zero());
  error_translation.resize(n, 0.0);
  error_rotation.resize(n, 0.0);
  tensions.resize(n, zero);
  length_rates.resize(n, zero);
  diagnostics.resize(n);
  control_time_us.resize(n, 0.0);
  if (has_cable_tensions) cable_tensions.resize(n, zero);
  if (has_cable_sags) cable_sags.resize(n, zero);
}

namespace {

// Kept apart from the contract's metrics: only an elastic plant records cable tensions.
void add_cable_tension_extremes(const Record& record, Metrics& metrics) {
  if (!record.has_cable_tensions || record.cable_tensions.empty()) return;
  metrics.has_cable_tensions = true;
  metrics.max_cable_tension = -std::numeric_limits<double>::infinity();
  metrics.min_cable_tension = std::numeric_limits<double>::infinity();
  for (const VectorX& t : record.cable_tensions) {
    metrics.max_cable_tension = std::max(metrics.max_cable_tension, t.maxCoeff());
    metrics.min_cable_tension = std::min(metrics.min_cable_tension, t.minCoeff());
  }
}

// Steps where some cable pulled beyond its τmax (the command stayed within it: the elastic cable
// did not), and steps where some cable went slack.
void add_cable_tension_limits(const Record& record, const CommandLimits& limits, Metrics& metrics) {
  if (!record.has_cable_tensions) return;
  const bool have_max = limits.tension_max.size() == record.num_cables;
  for (const VectorX& t : record.cable_tensions) {
    metrics.slack_cable_steps += t.size() > 0 && t.minCoeff() <= 0.0;
    if (have_max && t.size() == limits.tension_max.size())
      metrics.cable_over_max_steps += (t.array() > limits.tension_max.array()).any();
  }
}

void count_steps_on_limits(const Record& record, double control_period, const CommandLimits& limits,
                           Metrics& metrics) {
  const std::size_t n = record.size();
  const Eigen::Index m = record.tensions.front().size();
  metrics.has_rate_cap = limits.max_tension_rate > 0.0;
  if (limits.tension_min.size() == m && limits.tension_max.size() == m) {
    for (std::size_t k = 0; k < n; ++k) {
      const VectorX& tau = record.tensions[k];
      bool on_min = false, on_max = false;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double band = kOnLimitTolerance * std::abs(limits.tension_max[i]);
        on_min = on_min || tau[i] <= limits.tension_min[i] + band;
        on_max = on_max || tau[i] >= limits.tension_max[i] - band;
      }
      metrics.bound_steps += on_min || on_max;
      metrics.tension_max_steps += on_max;
    }
  }
  if (metrics.has_rate_cap) {
    const double cap = limits.max_tension_rate * control_period;  // N per step
    const double at_cap = cap - kOnLimitTolerance * cap;
    for (std::size_t k = 1; k < n; ++k)
      metrics.rate_limited_steps +=
          ((record.tensions[k] - record.tensions[k - 1]).cwiseAbs().array() >= at_cap).any();
  }
}

}  // namespace

CommandLimits command_limits(const model::RobotModel& model,
                             const control::Controller& controller) {
  return {model.tension_min(), model.tension_max(), controller.max_tension_rate()};
}

TimeStatistics time_statistics(std::vector<double> samples_us) {
  TimeStatistics stats;
  const std::size_t n = samples_us.size();
  if (n == 0) return stats;
  std::sort(samples_us.begin(), samples_us.end());
  stats.median = n % 2 == 1 ? samples_us[n / 2] : 0.5 * (samples_us[n / 2 - 1] + samples_us[n / 2]);
  // Nearest rank: the smallest sample with at least 99 % of the samples at or below it. Integer
  // arithmetic, so that n = 100 gives rank 99 exactly (0.99·100 in floating point is 99.000…01).
  const std::size_t rank = std::max<std::size_t>(1, (99 * n + 99) / 100);
  stats.p99 = samples_us[rank - 1];
  stats.max = samples_us.back();
  return stats;
}

double SaturationCounts::saturated_fraction() const {
  return samples == 0 ? 0.0 : static_cast<double>(saturated) / static_cast<double>(samples);
}

namespace {

SaturationCounts count_saturation(const std::vector<control::ControlDiagnostics>& diagnostics) {
  SaturationCounts counts;
  counts.samples = diagnostics.size();
  for (const control::ControlDiagnostics& d : diagnostics) {
    const bool fell_back = d.tension_case != tension::TensionCase::exact;
    counts.tension_fallback += fell_back;
    counts.clipped += d.clipped;
    counts.saturated += fell_back || d.clipped;
  }
  return counts;
}

}  // namespace

Metrics compute_metrics(const Record& record, double control_period, const CommandLimits& limits) {
  if (!(control_period > 0.0) || !std::isfinite(control_period))
    throw ArgumentError("compute_metrics: control_period must be positive, got " +
                        format_number(control_period));
  Metrics metrics;
  const std::size_t n = record.size();
  if (n == 0) return metrics;
  if (record.error_translation.size() != n || record.error_rotation.size() != n ||
      record.tensions.size() != n || record.length_rates.size() != n ||
      record.diagnostics.size() != n)
    throw ArgumentError("compute_metrics: the record's series have different lengths");

  double sum_trans2 = 0.0, sum_rot2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    metrics.max_translation_error =
        std::max(metrics.max_translation_error, record.error_translation[k]);
    metrics.max_rotation_error = std::max(metrics.max_rotation_error, record.error_rotation[k]);
    sum_trans2 += record.error_translation[k] * record.error_translation[k];
    sum_rot2 += record.error_rotation[k] * record.error_rotation[k];
  }
  metrics.rms_translation_error = std::sqrt(sum_trans2 / static_cast<double>(n));
  metrics.rms_rotation_error = std::sqrt(sum_rot2 / static_cast<double>(n));

  const Eigen::Index m = record.tensions.front().size();
  if (m == 0) throw ArgumentError("compute_metrics: the record has no cables");
  metrics.max_tension = -std::numeric_limits<double>::infinity();
  metrics.min_tension = std::numeric_limits<double>::infinity();
  VectorX sum_rate2 = VectorX::Zero(m);
  double energy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const VectorX& tau = record.tensions[k];
    if (tau.size() != m || record.length_rates[k].size() != m)
      throw ArgumentError("compute_metrics: sample " + std::to_string(k) +
                          " has the wrong number of cables");
    metrics.max_tension = std::max(metrics.max_tension, tau.maxCoeff());
    metrics.min_tension = std::min(metrics.min_tension, tau.minCoeff());
    energy += std::abs(record.length_rates[k].dot(tau)) * control_period;
    if (k >= 1) {
      for (Eigen::Index i = 0; i < m; ++i) {
        const double rate = std::abs(tau[i] - record.tensions[k - 1][i]) / control_period;
        metrics.max_tension_rate = std::max(metrics.max_tension_rate, rate);
        sum_rate2[i] += rate * rate;
      }
    }
  }
  metrics.energy = energy;
  if (n >= 2)
    metrics.max_rms_tension_rate = std::sqrt(sum_rate2.maxCoeff() / static_cast<double>(n - 1));
  metrics.control_time_us = time_statistics(record.control_time_us);
  metrics.saturation = count_saturation(record.diagnostics);
  add_cable_tension_extremes(record, metrics);
  count_steps_on_limits(record, control_period, limits, metrics);
  add_cable_tension_limits(record, limits, metrics);
  return metrics;
}

}  // namespace cdpr::sim
