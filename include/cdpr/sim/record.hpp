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

//! What a run's tension commands are held against for Metrics::bound_steps and
//! Metrics::rate_limited_steps.
struct CommandLimits {
  VectorX tension_min, tension_max;  //!< N, per cable; empty: bound_steps is not counted
  double max_tension_rate = 0.0;     //!< N/s, the controller's cap on |τ̇_i|; 0: none
};

//! The limits of `model` and `controller` (Controller::max_tension_rate).
CommandLimits command_limits(const model::RobotModel& model, const control::Controller& controller);

//! Relative closeness to a limit that counts as "on" it: 1e-9·τmax for the tension bounds, 1e-9 of
//! the rate cap for |Δτ| (docs/interfaces.md, Part 3).
inline constexpr double kOnLimitTolerance = 1e-9;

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
  //! Steps k where some command τ_i(k) is within kOnLimitTolerance·τmax_i of τmin_i or τmax_i: a
  //! controller (the MPC above all) can sit on its bounds without falling back or clipping.
  std::size_t bound_steps = 0;
  //! The steps of bound_steps with some command on τmax (the others are on τmin only, where a
  //! minimum-tension redundancy resolution puts slack-side cables on purpose).
  std::size_t tension_max_steps = 0;
  //! Steps k ≥ 1 where some |τ_i(k) − τ_i(k−1)| is within kOnLimitTolerance of the rate cap
  //! max_tension_rate·T; 0 for a controller without a cap.
  std::size_t rate_limited_steps = 0;
  bool has_rate_cap = false;  //!< the limits had a rate cap
  //! Steps where some cable's tension at the platform exceeded its τmax_i, and where some cable
  //! was slack (tension ≤ 0), when the record has cable tensions.
  std::size_t cable_over_max_steps = 0, slack_cable_steps = 0;
};

//! The metrics of a run; bound_steps and rate_limited_steps are counted against `limits` (left at
//! 0 when its vectors are empty / its rate is 0).
Metrics compute_metrics(const Record& record, double control_period,
                        const CommandLimits& limits = {});

//! Median (mean of the two middle values for an even count), p99 by nearest rank (the
//! ⌈0.99·n⌉-th smallest sample) and max; all zero for no samples.
TimeStatistics time_statistics(std::vector<double> samples_us);

}  // namespace cdpr::sim
