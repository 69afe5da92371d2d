#pragma once
//! The time series of a closed-loop run, one row per control sample, and its metrics.
#include <cstddef>
#include <vector>

#include "cdpr/control/controller.hpp"

namespace cdpr::sim {

struct Record {
  int num_cables = 0;
  std::vector<double> time;               //!< t_k, s
  std::vector<PoseVector> pose;           //!< true pose at t_k (Euler view of R)
  std::vector<PoseVector> pose_ref;       //!< reference pose at t_k
  std::vector<TwistVector> twist;         //!< true [ṗ; ω] at t_k
  std::vector<double> error_translation;  //!< e_trans = ‖p_ref − p‖, m
  std::vector<double> error_rotation;     //!< e_rot = angle of R_ref·Rᵀ, rad
  std::vector<VectorX> tensions;          //!< τ(k) applied over [t_k, t_k+1), N
  std::vector<VectorX> length_rates;      //!< l̇(k) = −W(x_k)ᵀẋ_k, m/s
  std::vector<control::ControlDiagnostics> diagnostics;
  std::vector<double> control_time_us;  //!< wall time of controller.step, µs
  //! With an elastic plant only (else empty): the tension of each cable at the platform at t_k, N.
  bool has_cable_tensions = false;
  std::vector<VectorX> cable_tensions;
  //! With sagging cables only (else empty): each cable's largest distance from its chord, m.
  bool has_cable_sags = false;
  std::vector<VectorX> cable_sags;

  std::size_t size() const { return time.size(); }
  void reserve(std::size_t n);
  //! Makes the record n samples long, every tensions/length_rates entry sized num_cables (set
  //! num_cables and has_cable_tensions first), so a run fills it in place without allocating per
  //! sample.
  void resize(std::size_t n);
};

struct TimeStatistics {
  double median = 0.0, p99 = 0.0, max = 0.0;  //!< µs
};

//! How often the controller hit the tension limits instead of doing what it computed.
struct SaturationCounts {
  std::size_t samples = 0;           //!< control steps in the record
  std::size_t tension_fallback = 0;  //!< steps whose tension distribution was not exact
                                     //!< (TensionCase fallback or failed: Wτ ≠ f)
  std::size_t clipped = 0;           //!< steps where the safety net clipped τ into the limits
  std::size_t saturated = 0;         //!< steps with either of the two
  //! saturated / samples (0 for no samples).
  double saturated_fraction() const;
};

//! The contract's metrics (docs/interfaces.md, "metrics.json").
struct Metrics {
  double max_translation_error = 0.0, rms_translation_error = 0.0;  //!< m
  double max_rotation_error = 0.0, rms_rotation_error = 0.0;        //!< rad
  double max_tension = 0.0, min_tension = 0.0;                      //!< N
  double max_tension_rate = 0.0;      //!< max_k,i |τ_i(k) − τ_i(k−1)| / T, N/s (k ≥ 1)
  double max_rms_tension_rate = 0.0;  //!< max_i RMS_k of that rate, N/s
  double energy = 0.0;                //!< Σ_k |l̇(k)ᵀτ(k)|·T, J
  //! Extremes of the cable tensions at the platform (N), when the record has them.
  bool has_cable_tensions = false;
  double max_cable_tension = 0.0, min_cable_tension = 0.0;
  TimeStatistics control_time_us;
  SaturationCounts saturation;
};

Metrics compute_metrics(const Record& record, double control_period);

//! Median (mean of the two middle values for an even count), p99 by nearest rank (the
//! ⌈0.99·n⌉-th smallest sample) and max; all zero for no samples.
TimeStatistics time_statistics(std::vector<double> samples_us);

}  // namespace cdpr::sim
