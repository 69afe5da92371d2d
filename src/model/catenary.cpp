#include "cdpr/model/catenary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::model {
namespace {

// A horizontal span below this fraction of the cable's size is a vertical chord: H = 0 exactly.
constexpr double kVerticalSpan = 1e-13;
// Newton stops when the end point is this close to the attachment, relative to L0 + chord (a
// few rounding units: a nearly taut inextensible cable turns 1e-13 of end point into 1 % of
// tension), or when its step no longer changes the forces.
constexpr double kEndPointTolerance = 1e-15;
constexpr double kStepTolerance = 1e-15;
// An iterate that no step improves is accepted when already this close (rounding floor).
constexpr double kStagnationTolerance = 1e-12;

double compliance(const CatenaryCable& cable) { return 1.0 / cable.stiffness; }  // 0 when EA = ∞

// The end point of the cable of length s and its Jacobian ∂(x, z)/∂(H, V0), for H > 0, w > 0.
// Every difference that cancels as w → 0 is rewritten without the cancellation:
//   (T1 − T0)/w = s·(V0 + V1)/(T0 + T1),
//   asinh(V1/H) − asinh(V0/H) = asinh((V1·T0 − V0·T1)/H²) = asinh(w·s·q/H²),
//   q = (H² + T0·T1 − V0·V1)/(T0 + T1), with T0·T1 − V0·V1 = H²(H² + V0² + V1²)/(T0·T1 + V0·V1)
//   when V0·V1 ≥ 0 (both ends on the same side of the lowest point).
struct EndPoint {
  double x, z;
  double dx_dh, dx_dv, dz_dh, dz_dv;
};

EndPoint end_point(double h, double v0, double s, double w, double c) {
  const double v1 = v0 + w * s;
  const double t0 = std::hypot(h, v0), t1 = std::hypot(h, v1);
  const double dt_over_w = s * (v0 + v1) / (t0 + t1);
  const double h2 = h * h;
  double q_over_h2;  // q/H²
  double q;
  if (v0 * v1 >= 0.0) {
    const double p_over_h2 = (h2 + v0 * v0 + v1 * v1) / (t0 * t1 + v0 * v1);
    q_over_h2 = (1.0 + p_over_h2) / (t0 + t1);
    q = h2 * q_over_h2;
  } else {
    q = (h2 + t0 * t1 - v0 * v1) / (t0 + t1);
    q_over_h2 = q / h2;
  }
  const double arc = std::asinh(w * s * q_over_h2) / w;  // (asinh(V1/H) − asinh(V0/H))/w
  EndPoint e;
  e.x = h * s * c + h * arc;
  e.z = (v0 + 0.5 * w * s) * s * c + dt_over_w;
  const double t0t1 = t0 * t1;
  e.dx_dh = s * c + arc - s * q / t0t1;
  e.dx_dv = -h * dt_over_w / t0t1;
  e.dz_dh = e.dx_dv;
  e.dz_dv = s * c + s * q / t0t1;
  return e;
}

// z(L0) of the vertical cable (H = 0): the straight hanging cable, or two legs meeting below.
double vertical_end(double v0, double s, double w, double c) {
  return (v0 + 0.5 * w * s) * s * c + (std::abs(v0 + w * s) - std::abs(v0)) / w;
}

void check_arguments(const Vector3& anchor, const Vector3& attachment, double length,
                     const CatenaryCable& cable) {
  if (!anchor.allFinite() || !attachment.allFinite())
    throw ArgumentError("solve_catenary: anchor and attachment must be finite (m)");
  if (!(length > 0.0) || !std::isfinite(length))
    throw ArgumentError("solve_catenary: the unstrained length must be finite and > 0 (m)");
  if (!(cable.weight_per_length >= 0.0) || !std::isfinite(cable.weight_per_length))
    throw ArgumentError("solve_catenary: the weight per length must be finite and >= 0 (N/m)");
  if (!(cable.stiffness > 0.0))
    throw ArgumentError("solve_catenary: the stiffness EA must be > 0 (N; inf: inextensible)");
}

void fill_ends(const Vector3& anchor, const Vector3& attachment, double length, double w,
               CatenarySolution& sol) {
  Vector3 e(attachment.x() - anchor.x(), attachment.y() - anchor.y(), 0.0);
  const double span = e.norm();
  if (span > 0.0) e /= span;
  const double h = sol.forces.horizontal, v0 = sol.forces.vertical_anchor;
  const double v1 = v0 + w * length;
  sol.force_on_anchor = h * e + Vector3(0.0, 0.0, v0);
  sol.force_on_attachment = -(h * e + Vector3(0.0, 0.0, v1));
  sol.tension_anchor = std::hypot(h, v0);
  sol.tension_attachment = std::hypot(h, v1);
}

}  // namespace

std::string_view to_string(CatenaryStatus s) {
  switch (s) {
    case CatenaryStatus::converged:
      return "converged";
    case CatenaryStatus::slack:
      return "slack";
    case CatenaryStatus::too_short:
      return "too_short";
    case CatenaryStatus::not_converged:
      return "not_converged";
  }
  return "not_converged";
}

Eigen::Vector2d catenary_point(const CatenaryForces& f, double s, const CatenaryCable& cable) {
  const double w = cable.weight_per_length, c = compliance(cable);
  const double h = f.horizontal, v0 = f.vertical_anchor;
  if (w == 0.0) {
    const double t = std::hypot(h, v0);
    if (t == 0.0) return Eigen::Vector2d::Zero();
    return Eigen::Vector2d(s * h * (1.0 / t + c), s * v0 * (1.0 / t + c));
  }
  if (h == 0.0) return Eigen::Vector2d(0.0, vertical_end(v0, s, w, c));
  const EndPoint e = end_point(h, v0, s, w, c);
  return Eigen::Vector2d(e.x, e.z);
}

CatenarySolution solve_catenary(const Vector3& anchor, const Vector3& attachment,
                                double unstrained_length, const CatenaryCable& cable,
                                const CatenaryForces& guess, int max_iterations) {
  check_arguments(anchor, attachment, unstrained_length, cable);
  const double l0 = unstrained_length, w = cable.weight_per_length, c = compliance(cable);
  const Vector3 d = attachment - anchor;
  const double span = std::hypot(d.x(), d.y()), rise = d.z();
  const double chord = std::hypot(span, rise);
  CatenarySolution sol;
  if (w == 0.0) {  // straight: a spring that never pushes
    if (chord > l0 && c == 0.0) {
      sol.status = CatenaryStatus::too_short;
      return sol;
    }
    const double t = chord > l0 ? (chord - l0) / (l0 * c) : 0.0;
    sol.status = chord > l0 ? CatenaryStatus::converged : CatenaryStatus::slack;
    sol.forces = {t * span / chord, t * rise / chord};
    fill_ends(anchor, attachment, l0, w, sol);
    return sol;
  }
  const double scale = l0 + chord;
  if (span <= kVerticalSpan * scale) {
    // z(V0) is piecewise linear and increasing: the three regimes are V0 ≥ 0 (hanging up from
    // the anchor), V1 ≤ 0 (hanging down from it) and the two legs between.
    const double a = w * l0;
    const double top = vertical_end(0.0, l0, w, c), bottom = vertical_end(-a, l0, w, c);
    double v0;
    if (rise > top || rise < bottom) {
      if (c == 0.0) {
        sol.status = CatenaryStatus::too_short;
        return sol;
      }
      v0 = (rise - (rise > top ? l0 : -l0)) / (l0 * c) - 0.5 * a;
    } else {
      v0 = rise / (l0 * c + 2.0 / w) - 0.5 * a;
    }
    sol.forces = {0.0, v0};
    sol.status = CatenaryStatus::converged;
    fill_ends(anchor, attachment, l0, w, sol);
    return sol;
  }
  if (chord >= l0 && c == 0.0) {
    sol.status = CatenaryStatus::too_short;
    return sol;
  }
  double h = guess.horizontal, v0 = guess.vertical_anchor;
  if (!(h > 0.0) || !std::isfinite(h) || !std::isfinite(v0)) {
    // The straight elastic cable's tension, or the parabolic sag's λ (Peyrot & Goulois), whichever
    // pulls harder.
    const double straight = chord > l0 ? (chord - l0) / (l0 * c) : 0.0;
    const double ratio = (l0 * l0 - rise * rise) / (span * span) - 1.0;
    const double lambda = chord < l0 ? std::max(std::sqrt(3.0 * std::max(ratio, 0.0)), 1e-6) : 0.2;
    const double h_sag = w * span / (2.0 * lambda);
    const double h_straight = straight * span / chord;
    if (h_straight > h_sag) {
      h = h_straight;
      v0 = straight * rise / chord - 0.5 * w * l0;
    } else {
      h = h_sag;
      v0 = 0.5 * w * (rise / std::tanh(lambda) - l0);
    }
  }
  EndPoint e = end_point(h, v0, l0, w, c);
  double rx = e.x - span, rz = e.z - rise;
  double residual = std::hypot(rx, rz);
  const double tolerance = kEndPointTolerance * scale;
  sol.status = CatenaryStatus::not_converged;
  int it = 0;
  for (; it < max_iterations && residual > tolerance; ++it) {
    const double det = e.dx_dh * e.dz_dv - e.dx_dv * e.dz_dh;
    const double dh = -(e.dz_dv * rx - e.dx_dv * rz) / det;
    const double dv = -(-e.dz_dh * rx + e.dx_dh * rz) / det;
    if (!std::isfinite(dh) || !std::isfinite(dv)) break;
    if (std::abs(dh) + std::abs(dv) <= kStepTolerance * (h + std::abs(v0) + w * l0)) {
      residual = 0.0;  // at the rounding floor: the forces are as good as they get
      break;
    }
    // H stays positive: a step that would cross zero goes a tenth of the way instead.
    double alpha = dh < -0.9 * h ? -0.9 * h / dh : 1.0;
    bool improved = false;
    for (int k = 0; k < 40; ++k, alpha *= 0.5) {
      const double hn = h + alpha * dh, vn = v0 + alpha * dv;
      const EndPoint en = end_point(hn, vn, l0, w, c);
      const double rn = std::hypot(en.x - span, en.z - rise);
      if (rn < residual) {
        h = hn;
        v0 = vn;
        e = en;
        rx = e.x - span;
        rz = e.z - rise;
        residual = rn;
        improved = true;
        break;
      }
    }
    if (!improved) break;  // rounding floor: no step helps
  }
  sol.iterations = it;
  if (residual <= tolerance || residual <= kStagnationTolerance * scale)
    sol.status = CatenaryStatus::converged;
  sol.forces = {h, v0};
  fill_ends(anchor, attachment, l0, w, sol);
  return sol;
}

double catenary_sag(const Vector3& anchor, const Vector3& attachment, double unstrained_length,
                    const CatenaryCable& cable, const CatenaryForces& forces) {
  const Vector3 d = attachment - anchor;
  const double span = std::hypot(d.x(), d.y()), rise = d.z();
  const double chord = std::hypot(span, rise);
  const double w = cable.weight_per_length;
  if (w == 0.0 || forces.horizontal == 0.0 || span == 0.0 || chord == 0.0) return 0.0;
  // d(distance)/ds ∝ n·(H, V(s)) changes sign once, where V/H is the chord's slope.
  const double s = std::clamp((forces.horizontal * rise / span - forces.vertical_anchor) / w, 0.0,
                              unstrained_length);
  const Eigen::Vector2d p = catenary_point(forces, s, cable);
  return std::abs(-rise * p.x() + span * p.y()) / chord;
}

Vector3 attachment_direction(const CatenarySolution& solution) {
  return solution.force_on_attachment / solution.tension_attachment;
}

bool unstrained_length_for_tension(const Vector3& anchor, const Vector3& attachment,
                                   double tension_attachment, const CatenaryCable& cable,
                                   double& unstrained_length, CatenarySolution& solution) {
  if (!(tension_attachment > 0.0) || !std::isfinite(tension_attachment))
    throw ArgumentError("unstrained_length_for_tension: the tension must be finite and > 0 (N)");
  const Vector3 d = attachment - anchor;
  const double span = std::hypot(d.x(), d.y()), chord = d.norm();
  if (!(chord > 0.0)) throw ArgumentError("unstrained_length_for_tension: zero-length chord");
  const double w = cable.weight_per_length, c = compliance(cable), tau = tension_attachment;
  const double straight = chord / (1.0 + tau * c);
  if (w == 0.0) {  // T = EA·(l − l0)/l0 exactly; an inextensible cable holds any tension at l0 = l
    unstrained_length = straight;
    if (c > 0.0) {
      solution = solve_catenary(anchor, attachment, straight, cable);
    } else {
      solution = CatenarySolution{};
      solution.status = CatenaryStatus::converged;
      solution.forces = {tau * span / chord, tau * d.z() / chord};
      fill_ends(anchor, attachment, straight, w, solution);
    }
    return true;
  }
  // Newton on T1(L0) = τ with dT1/dL0 from the implicit function theorem, kept inside a bracket
  // [short, long] of the taut branch (T1 decreases there; past its minimum it rises again).
  const double floor = c == 0.0 ? chord * (1.0 + 1e-12) : 0.0;  // shorter: no shape
  double shorter = floor, longer = std::numeric_limits<double>::infinity();
  double l0 = std::max(straight + w * w * span * span * chord / (24.0 * tau * tau),
                       c == 0.0 ? chord * (1.0 + 1e-9) : 0.0);
  double best_length = l0, best_tension = std::numeric_limits<double>::infinity();
  CatenaryForces warm{};
  for (int it = 0; it < 200; ++it) {
    solution = solve_catenary(anchor, attachment, l0, cable, warm);
    if (solution.status == CatenaryStatus::too_short) {
      shorter = l0;
      l0 = std::isfinite(longer) ? 0.5 * (shorter + longer) : l0 * (1.0 + 1e-6);
      continue;
    }
    warm = solution.forces;
    const double t1 = solution.tension_attachment;
    if (t1 < best_tension) {
      best_tension = t1;
      best_length = l0;
    }
    // 1e-10: dT/dL0 ≈ EA/L0, so a rounding step of L0 moves T by ~1e-12·EA.
    if (std::abs(t1 - tau) <= 1e-10 * tau && solution.status == CatenaryStatus::converged) {
      unstrained_length = l0;
      return true;
    }
    double slope = -std::numeric_limits<double>::infinity();
    const double h = solution.forces.horizontal;
    if (h > 0.0) {
      const EndPoint e = end_point(h, solution.forces.vertical_anchor, l0, w, c);
      const double v1 = solution.forces.vertical_anchor + w * l0;
      const double bx = (c + 1.0 / t1) * h, bz = (c + 1.0 / t1) * v1;  // ∂(x, z)/∂L0
      const double det = e.dx_dh * e.dz_dv - e.dx_dv * e.dz_dh;
      const double dh = -(e.dz_dv * bx - e.dx_dv * bz) / det;
      const double dv = -(-e.dz_dh * bx + e.dx_dh * bz) / det;
      slope = (h * dh + v1 * (dv + w)) / t1;
    }
    if (slope >= 0.0 || t1 < tau) {
      longer = std::min(longer, l0);  // too long, or past the taut branch
    } else {
      shorter = std::max(shorter, l0);
    }
    double next = slope < 0.0 ? l0 - (t1 - tau) / slope : 0.5 * (shorter + longer);
    if (!(next > shorter && next < longer))
      next = std::isfinite(longer) ? 0.5 * (shorter + longer) : 2.0 * l0;
    if (std::isfinite(longer) && longer - shorter <= 1e-15 * longer) {
      if (std::abs(t1 - tau) <= 1e-8 * tau && solution.status == CatenaryStatus::converged) {
        unstrained_length = l0;
        return true;
      }
      break;
    }
    l0 = next;
  }
  unstrained_length = best_length;
  solution = solve_catenary(anchor, attachment, best_length, cable);
  return false;
}

}  // namespace cdpr::model
