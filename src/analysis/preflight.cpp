#include "cdpr/analysis/preflight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cdpr/analysis/capacity_margin.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/model/cable_interference.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::analysis {

std::string_view to_string(PreflightVerdict verdict) {
  switch (verdict) {
    case PreflightVerdict::ok:
      return "ok";
    case PreflightVerdict::thin_margin:
      return "thin_margin";
    case PreflightVerdict::refused:
      return "refused";
  }
  return "unknown";
}

std::string_view to_string(PreflightFailure failure) {
  switch (failure) {
    case PreflightFailure::none:
      return "none";
    case PreflightFailure::reference_not_finite:
      return "reference_not_finite";
    case PreflightFailure::cable_length:
      return "cable_length";
    case PreflightFailure::euler_singularity:
      return "euler_singularity";
    case PreflightFailure::wrench_infeasible:
      return "wrench_infeasible";
    case PreflightFailure::cable_interference:
      return "cable_interference";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Messages round for people: 6 significant digits for times and poses; forces in whole newtons
// from 100 N up, below that 3 significant digits (a 0.3 N wrench error must not read "0 N").
std::string short_number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

std::string newtons(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(value) >= 100.0 ? "%.0f N" : "%.3g N", value);
  return buf;
}

std::string pose_text(const PoseVector& pose) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) s += (i ? " " : "") + short_number(pose[i]);
  return s + "]";
}

std::string cable_name(int index) { return "cables[" + std::to_string(index) + "]"; }

//! The tension-slack QP of one robot, built once. In units of T = max_i (τmax_i − τmin_i), with
//! z = [τ/T; s/T]:
//!   minimise ½(z_s − 1)² + ½δ‖z_τ‖²   s.t.  W z_τ = f/T,  z_τ − z_s ≥ τmin/T,  z_τ + z_s ≤ τmax/T.
//! The pull towards z_s = 1 (above any feasible s, which is at most half the range) makes z_s
//! the largest feasible slack; the tiny δ only makes H positive definite and moves the answer by
//! at most δ·‖z_τ‖²/(2(1 − z_s*)) ≈ 1e-8 of T (well below a newton).
class TensionSlack {
 public:
  explicit TensionSlack(const model::RobotModel& model, const qp::Settings& settings = {})
      : m_(model.num_cables()),
        scale_N_((model.tension_max() - model.tension_min()).maxCoeff()),
        solver_(m_ + 1, 2 * m_, 6, settings) {
    constexpr double kRegularization = 1e-9;
    problem_ = qp::Problem::zeros(m_ + 1, 2 * m_, 6);
    problem_.H.diagonal().head(m_).setConstant(kRegularization);
    problem_.H(m_, m_) = 1.0;
    problem_.g[m_] = -1.0;
    for (int i = 0; i < m_; ++i) {
      problem_.A(i, i) = 1.0;
      problem_.A(i, m_) = -1.0;
      problem_.lA[i] = model.tension_min()[i] / scale_N_;
      problem_.uA[i] = kInf;
      problem_.A(m_ + i, i) = 1.0;
      problem_.A(m_ + i, m_) = 1.0;
      problem_.lA[m_ + i] = -kInf;
      problem_.uA[m_ + i] = model.tension_max()[i] / scale_N_;
    }
  }

  //! s* in N; −inf when W τ = f has no solution, NaN when the solver fails.
  double solve(const Matrix6X& wrench_matrix, const Vector6& wrench) {
    problem_.Aeq.leftCols(m_) = wrench_matrix;
    problem_.beq = wrench / scale_N_;
    solver_.solve(problem_, result_);
    if (result_.status == qp::Status::infeasible) return -kInf;
    if (result_.status != qp::Status::solved || !result_.x.allFinite())
      return std::numeric_limits<double>::quiet_NaN();
    return result_.x[m_] * scale_N_;
  }

 private:
  int m_;
  double scale_N_;
  qp::DenseSolver solver_;
  qp::Problem problem_;
  qp::Result result_;
};

void validate(const PreflightSettings& s) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (!positive(s.sample_period))
    throw ArgumentError("preflight: sample_period must be positive and finite");
  if (s.max_samples < 2) throw ArgumentError("preflight: max_samples must be at least 2");
  if (!non_negative(s.min_cable_length) || !non_negative(s.min_cos_pitch) ||
      !non_negative(s.thin_margin_fraction) || !positive(s.wrench_tolerance) ||
      !non_negative(s.min_cable_clearance))
    throw ArgumentError("preflight: thresholds must be finite and non-negative");
}

}  // namespace

double static_tension_slack(const model::RobotModel& model, const Matrix6X& wrench_matrix,
                            const Vector6& wrench) {
  if (wrench_matrix.cols() != model.num_cables())
    throw ArgumentError("static_tension_slack: W must be 6 x num_cables");
  TensionSlack slack(model);
  return slack.solve(wrench_matrix, wrench);
}

std::string PreflightReport::summary() const {
  switch (verdict) {
    case PreflightVerdict::refused:
      return "refused at t = " + short_number(failure_time) +
             " s, pose [x y z roll pitch yaw] = " + pose_text(failure_pose) + ": " + failure_reason;
    case PreflightVerdict::thin_margin:
      return "thin static tension margin: tension slack " + newtons(tension_slack) +
             " (threshold " + newtons(thin_margin_threshold) +
             ") at t = " + short_number(tension_slack_time) + " s, pose " +
             pose_text(tension_slack_pose) + "; capacity margin " + newtons(capacity_margin) +
             " (t = " + short_number(capacity_margin_time) + " s); headroom to tension.max " +
             newtons(min_norm_headroom) + " (min-norm tensions, " +
             cable_name(min_norm_headroom_cable) + ", t = " + short_number(min_norm_headroom_time) +
             " s)";
    case PreflightVerdict::ok:
      break;
  }
  return "ok: tension slack " + newtons(tension_slack) + " (threshold " +
         newtons(thin_margin_threshold) + "), capacity margin " + newtons(capacity_margin) +
         " over " + std::to_string(samples) + " poses";
}

PreflightReport preflight(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          const tension::TensionSettings& tension,
                          const PreflightSettings& settings) {
  validate(settings);
  const int m = model.num_cables();
  const double duration = reference.duration();
  if (!(duration >= 0.0) || !std::isfinite(duration))
    throw ArgumentError("preflight: the reference duration must be finite and >= 0");

  PreflightReport report;
  report.thin_margin_threshold =
      settings.thin_margin_fraction * (model.tension_max() - model.tension_min()).minCoeff();
  report.tension_slack = kInf;
  report.capacity_margin = kInf;
  report.min_norm_headroom = kInf;
  report.min_cable_length = kInf;
  report.min_cable_clearance = kInf;

  // Sample times 0, dt, 2dt, … and the end point; a long reference gets a coarser step.
  const double steps_wanted = std::ceil(duration / settings.sample_period);
  const long long steps = std::max(1LL, std::min(static_cast<long long>(steps_wanted),
                                                 static_cast<long long>(settings.max_samples) - 1));
  const double dt = steps_wanted <= static_cast<double>(steps)
                        ? settings.sample_period
                        : duration / static_cast<double>(steps);

  tension::TensionDistributor distributor(model, tension);
  TensionSlack slack(model, tension.qp);
  CapacityMarginData capacity(model);
  model::CableState cables = model::make_cable_state(model);
  model::DynamicsTerms dynamics;
  VectorX tensions(m);

  const auto refuse = [&](PreflightFailure failure, double t, const PoseVector& pose, int cable,
                          std::string reason) {
    report.verdict = PreflightVerdict::refused;
    report.failure = failure;
    report.failure_time = t;
    report.failure_pose = pose;
    report.failure_cable = cable;
    report.failure_reason = std::move(reason);
    return report;
  };

  // The side of every pair of cables at the previous sample, to catch crossings between samples.
  std::vector<model::CablePairSide> previous_sides(static_cast<std::size_t>(m * (m - 1) / 2));
  bool have_previous_sides = false;

  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(steps) + 1);
  for (long long k = 0; k <= steps; ++k)
    times.push_back(k == steps ? duration : std::min(duration, static_cast<double>(k) * dt));
  // Waypoints and recorded samples are checked exactly, not only the grid around them.
  const std::vector<double> knots = reference.knot_times();
  if (!knots.empty()) {
    for (const double t : knots)
      if (t >= 0.0 && t <= duration) times.push_back(t);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
  }

  for (const double t : times) {
    const trajectory::TrajectorySample ref = reference.sample(t);
    ++report.samples;
    if (!ref.pose.allFinite() || !ref.rotation.allFinite())
      return refuse(PreflightFailure::reference_not_finite, t, ref.pose, -1,
                    "the reference pose is not finite");

    // Euler singularity: pitch of the contract's R = Rz·Ry·Rx.
    const double cos_pitch = std::abs(std::cos(ref.pose[4]));
    report.min_cos_pitch = std::min(report.min_cos_pitch, cos_pitch);
    if (!(cos_pitch > settings.min_cos_pitch))
      return refuse(
          PreflightFailure::euler_singularity, t, ref.pose, -1,
          "the pitch is at the Euler-angle singularity (|cos pitch| = " + short_number(cos_pitch) +
              ", needs > " + short_number(settings.min_cos_pitch) + ")");

    // Cable lengths, computed here so that a zero length is a finding, not an exception.
    const model::PlatformPose pose{ref.pose.head<3>(), ref.rotation};
    for (int i = 0; i < m; ++i) {
      double length = 0.0;
      if (model.pulley_radii()[i] > 0.0) {
        // Over a pulley: the straight part from the leaving point; undefined inside the pulley.
        const Vector3 attachment =
            pose.position_world + pose.rotation * model.attachments_platform().col(i);
        model::PulleyWrap wrap;
        length = model::wrap_pulley(model.anchors_world().col(i), model.pulley_axes_world().col(i),
                                    model.pulley_radii()[i], attachment, wrap)
                     ? wrap.straight_length
                     : 0.0;
      } else {
        const Vector3 cable_vector = model.anchors_world().col(i) - pose.position_world -
                                     pose.rotation * model.attachments_platform().col(i);
        length = cable_vector.norm();
      }
      report.min_cable_length = std::min(report.min_cable_length, length);
      if (!(length > settings.min_cable_length))
        return refuse(PreflightFailure::cable_length, t, ref.pose, i,
                      cable_name(i) + " has length " + short_number(length) + " m (needs > " +
                          short_number(settings.min_cable_length) +
                          " m): its attachment point reaches its drawing point");
    }

    model::compute_cable_state(model, pose, cables);
    // Interference: the closest pair now, and any pair whose cables passed through each other
    // since the previous sample.
    const model::CableClearance clearance = model::min_cable_clearance(cables, pose);
    if (clearance.distance < report.min_cable_clearance) {
      report.min_cable_clearance = clearance.distance;
      report.closest_cables[0] = clearance.first;
      report.closest_cables[1] = clearance.second;
      report.min_cable_clearance_time = t;
    }
    // Returns true when the finding refuses the task (`report` then says why).
    const auto interference = [&](int i, int j, const std::string& what) {
      const std::string reason = cable_name(i) + " and " + cable_name(j) + " " + what;
      if (!settings.refuse_interference) {
        if (report.interference_warning.empty())
          report.interference_warning =
              "at t = " + short_number(t) + " s, pose " + pose_text(ref.pose) + ": " + reason;
        return false;
      }
      report.failure_other_cable = j;
      refuse(PreflightFailure::cable_interference, t, ref.pose, i, reason);
      return true;
    };
    std::size_t pair = 0;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j, ++pair) {
        if (model::cables_share_end(cables, pose, i, j)) continue;
        const model::CablePairSide side = model::cable_pair_side(cables, pose, i, j);
        model::CablePairSide& before = previous_sides[pair];
        if (side.side == 0) continue;  // touching or parallel now: keep the last side seen
        if (have_previous_sides && side.interior && before.interior && before.side == -side.side &&
            interference(i, j,
                         "cross each other (they passed through each other since the previous "
                         "sample)"))
          return report;
        before = side;
      }
    have_previous_sides = true;
    if (clearance.first >= 0 && clearance.distance < settings.min_cable_clearance &&
        interference(clearance.first, clearance.second,
                     "come " + short_number(clearance.distance) +
                         " m close (needs a clearance of at least " +
                         short_number(settings.min_cable_clearance) + " m)"))
      return report;

    // Static wrench feasibility, with the distributor the controllers use: W τ = −g.
    model::compute_mass_and_gravity(model, pose, dynamics);
    const Vector6 holding_wrench = -dynamics.gravity_wrench;
    if (!holding_wrench.allFinite())  // m·g overflows for absurd masses (1e308 kg)
      return refuse(PreflightFailure::wrench_infeasible, t, ref.pose, -1,
                    "the platform's weight is not a finite number (mass " +
                        short_number(model.mass()) + " kg, gravity " +
                        short_number(model.gravity()) + " m/s^2)");
    const tension::TensionResult result =
        distributor.solve(cables.wrench_matrix, holding_wrench, tensions);
    const double wrench_error = (cables.wrench_matrix * tensions - holding_wrench).norm();
    const double wrench_scale = std::max(1.0, holding_wrench.norm());
    if (result.kind != tension::TensionCase::exact ||
        !(wrench_error <= settings.wrench_tolerance * wrench_scale)) {
      std::string reason =
          "the static wrench is infeasible: no cable tensions within the limits [" +
          newtons(model.tension_min().minCoeff()) + ", " + newtons(model.tension_max().maxCoeff()) +
          "] hold the platform at rest (the best tensions leave a wrench error of " +
          newtons(wrench_error) + "; holding the platform needs " + newtons(wrench_scale) + ")";
      if (result.kind == tension::TensionCase::failed)
        reason += " (tension solver: " + std::string(qp::to_string(result.status)) + ")";
      return refuse(PreflightFailure::wrench_infeasible, t, ref.pose, -1, reason);
    }

    Eigen::Index cable = 0;
    const double headroom = (model.tension_max() - tensions).minCoeff(&cable);
    if (headroom < report.min_norm_headroom) {
      report.min_norm_headroom = headroom;
      report.min_norm_headroom_time = t;
      report.min_norm_headroom_cable = static_cast<int>(cable);
    }
    // The distributor found exact tensions, so s* ≥ 0 up to rounding; a solver failure of the
    // slack QP (NaN) only loses the slack at this sample, never the feasibility verdict.
    const double slack_N = slack.solve(cables.wrench_matrix, holding_wrench);
    if (!std::isnan(slack_N) && std::max(slack_N, 0.0) < report.tension_slack) {
      report.tension_slack = std::max(slack_N, 0.0);
      report.tension_slack_time = t;
      report.tension_slack_pose = ref.pose;
    }
    const double margin = capacity_margin(model, cables.wrench_matrix, dynamics.gravity_wrench,
                                          CapacityMarginSettings{}, capacity)
                              .margin;
    if (margin < report.capacity_margin) {
      report.capacity_margin = margin;
      report.capacity_margin_time = t;
      report.capacity_margin_pose = ref.pose;
    }
  }

  if (!std::isfinite(report.tension_slack)) report.tension_slack = 0.0;  // no slack known
  if (!std::isfinite(report.capacity_margin)) report.capacity_margin = 0.0;
  report.verdict = report.tension_slack < report.thin_margin_threshold
                       ? PreflightVerdict::thin_margin
                       : PreflightVerdict::ok;
  return report;
}

}  // namespace cdpr::analysis
