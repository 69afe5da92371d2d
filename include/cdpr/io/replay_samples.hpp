#pragma once
//! Which samples of a run the replay page keeps: few enough for a small page, enough that linear
//! interpolation between kept samples stays within a tolerance of every recorded sample, and every
//! sample around a disturbance exactly.
#include <cstddef>
#include <vector>

#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"

namespace cdpr::io {

struct ReplaySampling {
  double position_tolerance = 1e-4;  //!< m, on each of x, y, z
  double angle_tolerance = 1e-4;     //!< rad, on each of roll, pitch, yaw
  double tension_tolerance = 10.0;   //!< N, on each cable's tension
  std::size_t max_stride = 40;       //!< at most this many samples apart (smooth playback)
  //! Samples this long before and after a disturbance are kept as well, s.
  double disturbance_margin = 0.02;
};

//! Indices into the record, increasing, first and last sample always included. Linear
//! interpolation of the pose between consecutive kept samples is within the tolerances at every
//! dropped sample, and of `tensions` (one vector per sample) likewise; every sample with t in
//! [start − margin, start + duration + margin] of a disturbance is kept.
std::vector<std::size_t> replay_sample_indices(const sim::Record& record,
                                               const std::vector<VectorX>& tensions,
                                               const std::vector<sim::Disturbance>& disturbances,
                                               const ReplaySampling& sampling = {});

}  // namespace cdpr::io
