#pragma once
//! Pre-flight check of a task before any simulation: can the robot hold the platform at rest at
//! every pose of the reference, with how much tension to spare, and is every pose valid?
//!
//! The reference is sampled every `sample_period` s from 0 to its duration, both end points
//! included. At each sample pose x(t):
//!   - every cable length l_i > min_cable_length (an attachment point on its drawing point is a
//!     collision with the frame and makes W undefined);
//!   - no two cable segments closer than min_cable_clearance (model/cable_interference.hpp), and
//!     no two cables passing through each other between consecutive samples (the sign of their
//!     lines' signed distance flips with the closest points inside both): crossing cables are
//!     refused even with clearance 0 — when refuse_interference (a scenario with `clearance`),
//!     otherwise only reported in interference_warning;
//!   - |cos pitch| > min_cos_pitch (the controllers' Euler-rate maps are singular at ±90°);
//!   - static wrench feasibility: the min-norm tensions of tension::TensionDistributor, i.e. the
//!     tensions the wrench-based controllers start from, satisfy W τ = −g within the limits
//!     (exact case of paper eqs. 6–8); otherwise the task is refused there.
//!
//! Two margins, both minimised over the samples:
//!   - capacity margin (N): analysis::capacity_margin(), the signed distance from the holding
//!     wrench −g to the nearest facet of the available wrench set {W τ : τmin ≤ τ ≤ τmax}, moments
//!     divided by 1 m — the number `cdpr workspace` maps;
//!   - tension slack (N): s*(x) = max { s : W τ = −g, τmin + s ≤ τ ≤ τmax − s }, the largest
//!     distance from both limits that any static tension distribution can keep; s* < 0 exactly
//!     when the static wrench is infeasible. One small QP per sample (variables [τ; s], see
//!     preflight.cpp). The margin of the min-norm tensions themselves, min_i min(τ_i − τmin_i,
//!     τmax_i − τ_i), would be 0 at nearly every pose (minimising ‖τ‖ pushes some cables onto
//!     τmin), so it cannot decide "thin"; s* can.
//! The report also gives the min-norm tensions' headroom to τmax, min_i (τmax_i − τ_i), the number
//! the scenario notes quote ("about 270 N" for the paper's printed CoM offset [0 5 0] m).
//!
//! Verdict: refused when a check fails (first failing sample); thin_margin when the smallest
//! tension slack is below `thin_margin_fraction` of the smallest tension range min_i (τmax_i −
//! τmin_i) — default 5 %, 695 N on the stand-in robot; ok otherwise.
#include <string>

#include "cdpr/model/robot_model.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::analysis {

struct PreflightSettings {
  double sample_period = 0.01;     //!< s between samples of the reference
  int max_samples = 100000;        //!< longer references are sampled more coarsely
  double min_cable_length = 1e-3;  //!< m; a cable at most this long is refused
  double min_cos_pitch = 1e-2;  //!< |cos pitch| at or below this is refused (≈ 0.57° off ±90°)
  //! m; two cables closer than this are refused (the scenario's `clearance`, default 0).
  double min_cable_clearance = 0.0;
  //! false (default): an interference finding is only reported
  //! (PreflightReport::interference_warning), not refused — what a scenario without a
  //! `clearance` key gets, because the shipped stand-in's own cables touch (docs/geometry.md).
  bool refuse_interference = false;
  double thin_margin_fraction = 0.05;  //!< of min_i (τmax_i − τmin_i): below it, thin_margin
  //! Relative wrench error ‖Wτ + g‖ / max(1, ‖g‖) above which a distributor answer is not exact.
  double wrench_tolerance = 1e-6;
};

enum class PreflightVerdict {
  ok,           //!< every check passes with margin
  thin_margin,  //!< feasible, but the static capacity margin is below the threshold
  refused,      //!< a check fails: the task cannot be done as given
};

enum class PreflightFailure {
  none,
  reference_not_finite,  //!< the reference pose is NaN/inf
  cable_length,          //!< a cable is (nearly) zero-length
  euler_singularity,     //!< |cos pitch| ≤ min_cos_pitch
  wrench_infeasible,     //!< no tensions within the limits hold the platform at rest
  cable_interference,    //!< two cables closer than the clearance, or crossing each other
};

std::string_view to_string(PreflightVerdict verdict);
std::string_view to_string(PreflightFailure failure);

struct PreflightReport {
  PreflightVerdict verdict = PreflightVerdict::ok;
  PreflightFailure failure = PreflightFailure::none;
  int samples = 0;  //!< poses checked (up to and including the failing one when refused)

  // Where and why it was refused (verdict refused only).
  double failure_time = 0.0;  //!< s
  PoseVector failure_pose = PoseVector::Zero();
  int failure_cable = -1;      //!< 0-based cable, when one cable is to blame
  int failure_other_cable = -1;  //!< 0-based, the second cable of a cable_interference
  std::string failure_reason;  //!< what fails, one line without the time/pose

  // Tension slack s* (N): its minimum over the samples, where it occurs, the threshold.
  double tension_slack = 0.0;
  double tension_slack_time = 0.0;
  PoseVector tension_slack_pose = PoseVector::Zero();
  double thin_margin_threshold = 0.0;  //!< N, compared with tension_slack

  // Capacity margin (N, hyperplane shifting, as `cdpr workspace`): minimum and where.
  double capacity_margin = 0.0;
  double capacity_margin_time = 0.0;
  PoseVector capacity_margin_pose = PoseVector::Zero();

  // The min-norm tensions: smallest headroom to τmax (N), where, which cable (0-based).
  double min_norm_headroom = 0.0;
  double min_norm_headroom_time = 0.0;
  int min_norm_headroom_cable = -1;

  // Geometry seen over the samples.
  double min_cable_length = 0.0;  //!< m
  double min_cos_pitch = 1.0;
  //! m, the least distance between two cables over the samples (+∞ when no pair is checked) and
  //! the pair (0-based, −1 when none) and time.
  double min_cable_clearance = 0.0;
  int closest_cables[2] = {-1, -1};
  double min_cable_clearance_time = 0.0;
  //! The first interference finding when refuse_interference is false ("" when none): the same
  //! text a refusal would give, with the time.
  std::string interference_warning;

  //! One line for a user: "refused at t = 1.2 s, pose [...]: ..." / "thin static tension margin
  //! ..." / "ok: ...". No file name: the caller prefixes it.
  std::string summary() const;
};

//! Runs the checks along `reference`. `tension` are the scenario's distributor settings (the
//! wrench weights of the fallback do not change the exact case; the QP settings are used).
//! Throws cdpr::ArgumentError on invalid settings (non-positive period, negative thresholds).
PreflightReport preflight(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          const tension::TensionSettings& tension,
                          const PreflightSettings& settings = {});

//! Tension slack s* (N) at one pose given its wrench matrix W (6×m) and the wrench the cables
//! must produce (−g for rest); −inf when W τ = f has no solution at all (rank-deficient W with f
//! outside its range), NaN when the QP fails.
double static_tension_slack(const model::RobotModel& model, const Matrix6X& wrench_matrix,
                            const Vector6& wrench);

}  // namespace cdpr::analysis
