#include "cdpr/io/replay_samples.hpp"

#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::io {
namespace {

//! Whether linear interpolation between samples a and b reproduces every sample in between.
bool interpolates_within(const sim::Record& record, const std::vector<VectorX>& tensions,
                         std::size_t a, std::size_t b, const ReplaySampling& sampling) {
  const double ta = record.time[a], tb = record.time[b];
  for (std::size_t k = a + 1; k < b; ++k) {
    const double s = (record.time[k] - ta) / (tb - ta);
    const PoseVector pose = record.pose[a] + s * (record.pose[b] - record.pose[a]);
    const PoseVector miss = (pose - record.pose[k]).cwiseAbs();
    if (miss.head<3>().maxCoeff() > sampling.position_tolerance) return false;
    if (miss.tail<3>().maxCoeff() > sampling.angle_tolerance) return false;
    const VectorX tension = tensions[a] + s * (tensions[b] - tensions[a]);
    if ((tension - tensions[k]).cwiseAbs().maxCoeff() > sampling.tension_tolerance) return false;
  }
  return true;
}

}  // namespace

std::vector<std::size_t> replay_sample_indices(const sim::Record& record,
                                               const std::vector<VectorX>& tensions,
                                               const std::vector<sim::Disturbance>& disturbances,
                                               const ReplaySampling& sampling) {
  const std::size_t n = record.size();
  if (tensions.size() != n || record.pose.size() != n)
    throw ArgumentError("replay_sample_indices: tensions and poses need one entry per sample");
  if (sampling.max_stride < 1) throw ArgumentError("replay_sample_indices: max_stride < 1");
  std::vector<std::size_t> kept;
  if (n == 0) return kept;
  std::vector<bool> forced(n, false);
  for (std::size_t k = 0; k < n; ++k)
    for (const sim::Disturbance& d : disturbances)
      if (record.time[k] >= d.start - sampling.disturbance_margin &&
          record.time[k] <= d.start + d.duration + sampling.disturbance_margin)
        forced[k] = true;

  kept.push_back(0);
  std::size_t i = 0;
  while (i + 1 < n) {
    // Grow the step from i while interpolation still holds; never jump over a forced sample.
    std::size_t best = i + 1;
    const std::size_t limit = std::min(n - 1, i + sampling.max_stride);
    if (!forced[i + 1]) {
      for (std::size_t j = i + 2; j <= limit; ++j) {
        if (!interpolates_within(record, tensions, i, j, sampling)) break;
        best = j;
        if (forced[j]) break;
      }
    }
    kept.push_back(best);
    i = best;
  }
  return kept;
}

}  // namespace cdpr::io
