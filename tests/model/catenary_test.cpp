// The elastic catenary solver against independent truths: Irvine's closed form written the plain
// textbook way (forward map: given H, V0, where does the cable end?), a numerical integration of
// the equilibrium ODE, the vertical cable's closed form, the straight spring as w → 0, and a sag
// measured on the integrated shape.
#include "cdpr/model/catenary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cdpr/core/error.hpp"

namespace cdpr::model {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSteelWeight = 0.14 * 9.81;  // N/m, 6 mm steel
constexpr double kSteelEA = 3e6;              // N

// Irvine's closed form, plain: the end point (x, z) of a cable of length l0 with forces (H, V0).
Eigen::Vector2d textbook_end(double h, double v0, double l0, double w, double ea) {
  const double v1 = v0 + w * l0;
  const double x = h * l0 / ea + h / w * (std::asinh(v1 / h) - std::asinh(v0 / h));
  const double z = (v0 * l0 + 0.5 * w * l0 * l0) / ea +
                   (std::sqrt(h * h + v1 * v1) - std::sqrt(h * h + v0 * v0)) / w;
  return {x, z};
}

// RK4 on dx/ds = H/T·(1 + T/EA), dz/ds = V/T·(1 + T/EA), V = V0 + w·s: the shape, sampled.
std::vector<Eigen::Vector2d> integrated_shape(double h, double v0, double l0, double w, double ea,
                                              int steps) {
  auto f = [&](double s) {
    const double v = v0 + w * s, t = std::hypot(h, v);
    const double stretch = 1.0 + t / ea;
    return Eigen::Vector2d(h / t * stretch, v / t * stretch);
  };
  std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
  const double ds = l0 / steps;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int k = 0; k < steps; ++k) {
    const double s = k * ds;
    p += ds / 6.0 * (f(s) + 4.0 * f(s + 0.5 * ds) + f(s + ds));  // f has no state: Simpson
    points.push_back(p);
  }
  return points;
}

struct Span {
  Vector3 anchor, attachment;
  double length;  // unstrained, m
};

// Spans from nearly taut (L0 a hair over the chord) to deep sag (L0 = 3 chords), slopes from
// −85° to +85°, azimuths all round; steel, Dyneema-like and inextensible cables.
std::vector<Span> spans(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Span> out;
  const double slack[] = {-1e-3, -1e-5, 1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0};
  for (int k = 0; k < count; ++k) {
    const double chord = 0.5 + 20.0 * unit(rng);
    const double slope = (-85.0 + 170.0 * unit(rng)) * M_PI / 180.0;
    const double azimuth = 2.0 * M_PI * unit(rng);
    const Vector3 anchor(10.0 * unit(rng), 10.0 * unit(rng), 5.0 * unit(rng));
    const Vector3 dir(std::cos(slope) * std::cos(azimuth), std::cos(slope) * std::sin(azimuth),
                      std::sin(slope));
    out.push_back({anchor, anchor + chord * dir, chord * (1.0 + slack[k % 9])});
  }
  return out;
}

TEST(Catenary, EndForcesReproduceIrvinesClosedFormFromTautToDeepSag) {
  int solved = 0;
  for (const double ea : {kSteelEA, 3e5, kInf})
    for (const Span& sp : spans(7, 180)) {
      const CatenaryCable cable{kSteelWeight, ea};
      const CatenarySolution sol = solve_catenary(sp.anchor, sp.attachment, sp.length, cable);
      const Vector3 d = sp.attachment - sp.anchor;
      const double chord = d.norm();
      if (ea == kInf && sp.length <= chord) {
        EXPECT_EQ(sol.status, CatenaryStatus::too_short);
        continue;
      }
      ASSERT_EQ(sol.status, CatenaryStatus::converged) << sp.length / chord - 1.0 << " " << ea;
      const Eigen::Vector2d end = textbook_end(sol.forces.horizontal, sol.forces.vertical_anchor,
                                               sp.length, kSteelWeight, ea);
      EXPECT_NEAR(end.x(), std::hypot(d.x(), d.y()), 1e-6 * chord);
      EXPECT_NEAR(end.y(), d.z(), 1e-6 * chord);
      // The supports carry the cable's weight between them.
      const Vector3 total = sol.force_on_anchor + sol.force_on_attachment;
      EXPECT_NEAR(total.z(), -kSteelWeight * sp.length, 1e-9 * sol.tension_anchor);
      EXPECT_NEAR(std::hypot(total.x(), total.y()), 0.0, 1e-9 * sol.tension_anchor);
      ++solved;
    }
  EXPECT_GT(solved, 450);
}

TEST(Catenary, SolverInvertsTheClosedFormForGivenEndForces) {
  // Forward truth: pick H, V0, L0, place the attachment where the textbook form says; the solver,
  // started cold, must find the same forces.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double l0 = 1.0 + 30.0 * unit(rng);
    const double w = kSteelWeight;
    const double h = std::pow(10.0, -0.5 + 4.0 * unit(rng));  // 0.3 N (deep sag) .. 3 kN
    const double v0 = -w * l0 + (2.0 * unit(rng) - 0.5) * 3.0 * h;
    const double ea = k % 2 ? kSteelEA : 1e5;
    const Eigen::Vector2d end = textbook_end(h, v0, l0, w, ea);
    const double azimuth = 2.0 * M_PI * unit(rng);
    const Vector3 anchor(1.0, -2.0, 3.0);
    const Vector3 attachment =
        anchor + Vector3(end.x() * std::cos(azimuth), end.x() * std::sin(azimuth), end.y());
    const CatenarySolution sol = solve_catenary(anchor, attachment, l0, {w, ea});
    ASSERT_EQ(sol.status, CatenaryStatus::converged) << h << " " << v0 << " " << l0;
    const double scale = std::hypot(h, v0) + w * l0;
    EXPECT_NEAR(sol.forces.horizontal, h, 1e-6 * scale) << h << " " << v0 << " " << l0;
    EXPECT_NEAR(sol.forces.vertical_anchor, v0, 1e-6 * scale) << h << " " << v0 << " " << l0;
  }
}

TEST(Catenary, IntegratedShapeEndsAtTheAttachment) {
  for (const Span& sp : spans(21, 45)) {
    const CatenaryCable cable{kSteelWeight, kSteelEA};
    const CatenarySolution sol = solve_catenary(sp.anchor, sp.attachment, sp.length, cable);
    ASSERT_EQ(sol.status, CatenaryStatus::converged);
    const auto shape = integrated_shape(sol.forces.horizontal, sol.forces.vertical_anchor,
                                        sp.length, kSteelWeight, kSteelEA, 4000);
    const Vector3 d = sp.attachment - sp.anchor;
    EXPECT_NEAR(shape.back().x(), std::hypot(d.x(), d.y()), 1e-8 * d.norm());
    EXPECT_NEAR(shape.back().y(), d.z(), 1e-8 * d.norm());
    // The closed-form point inside the cable lies on the integrated shape too.
    const Eigen::Vector2d mid = catenary_point(sol.forces, 0.5 * sp.length, cable);
    EXPECT_NEAR((mid - shape[2000]).norm(), 0.0, 1e-8 * d.norm());
  }
}

TEST(Catenary, UpperEndTensionExceedsTheLowerByWeightTimesRise) {
  for (const Span& sp : spans(5, 60)) {
    const double rise = sp.attachment.z() - sp.anchor.z();
    // Inextensible: T(attachment) − T(anchor) = w·Δz exactly (dT/dz = w).
    const CatenaryCable rigid{kSteelWeight, kInf};
    const Span longer{sp.anchor, sp.attachment, (sp.attachment - sp.anchor).norm() * 1.01};
    const CatenarySolution a =
        solve_catenary(longer.anchor, longer.attachment, longer.length, rigid);
    ASSERT_EQ(a.status, CatenaryStatus::converged);
    EXPECT_NEAR(a.tension_attachment - a.tension_anchor, kSteelWeight * rise,
                1e-9 * (a.tension_anchor + kSteelWeight * sp.length));
    // Elastic: the weight per stretched metre is w/(1 + T/EA), so the difference falls short of
    // w·Δz by w·(V0·L0 + w·L0²/2)/EA (Irvine's z equation).
    const CatenaryCable steel{kSteelWeight, 3e4};
    const CatenarySolution b = solve_catenary(sp.anchor, sp.attachment, sp.length, steel);
    ASSERT_EQ(b.status, CatenaryStatus::converged);
    const double l0 = sp.length, v0 = b.forces.vertical_anchor;
    const double shortfall = kSteelWeight * (v0 * l0 + 0.5 * kSteelWeight * l0 * l0) / 3e4;
    EXPECT_NEAR(b.tension_attachment - b.tension_anchor, kSteelWeight * rise - shortfall,
                1e-9 * (b.tension_anchor + kSteelWeight * l0));
  }
}

TEST(Catenary, VerticalCableHangsStraightAndNearlyVerticalTendsToIt) {
  const CatenaryCable cable{kSteelWeight, kSteelEA};
  const Vector3 anchor(0.0, 0.0, 10.0);
  const double drop = 8.0, l0 = 7.99;
  const CatenarySolution v = solve_catenary(anchor, anchor - Vector3(0, 0, drop), l0, cable);
  ASSERT_EQ(v.status, CatenaryStatus::converged);
  // Mean tension EA·strain, ± half the weight at the ends.
  const double mean = kSteelEA * (drop - l0) / l0;
  EXPECT_NEAR(v.tension_attachment, mean - 0.5 * kSteelWeight * l0, 1e-9 * mean);
  EXPECT_NEAR(v.tension_anchor, mean + 0.5 * kSteelWeight * l0, 1e-9 * mean);
  EXPECT_NEAR(v.force_on_attachment.z(), v.tension_attachment, 1e-12 * mean);
  for (const double offset : {1e-3, 1e-6, 1e-9}) {
    const CatenarySolution n =
        solve_catenary(anchor, anchor + Vector3(offset, 0.0, -drop), l0, cable);
    ASSERT_EQ(n.status, CatenaryStatus::converged) << offset;
    EXPECT_NEAR(n.tension_attachment, v.tension_attachment, 1e-4 * mean + 1e-3 * offset * mean);
  }
  // Longer than the drop: the H → 0 limit, two legs meeting below (a − b = drop, a + b = L0).
  const double loose = 12.0;
  const CatenarySolution u = solve_catenary(anchor, anchor - Vector3(0, 0, drop), loose, cable);
  ASSERT_EQ(u.status, CatenaryStatus::converged);
  const double stretch = 1.0 + kSteelWeight * loose / (2.0 * kSteelEA);
  const double a = 0.5 * (loose + drop / stretch), b = 0.5 * (loose - drop / stretch);
  EXPECT_NEAR(u.tension_anchor, kSteelWeight * a, 1e-9 * kSteelWeight * loose);
  EXPECT_NEAR(u.tension_attachment, kSteelWeight * b, 1e-9 * kSteelWeight * loose);
  EXPECT_LT(u.force_on_attachment.z(), 0.0);  // the lower leg hangs from the attachment
  const CatenarySolution un =
      solve_catenary(anchor, anchor + Vector3(1e-6, 0, -drop), loose, cable);
  ASSERT_EQ(un.status, CatenaryStatus::converged);
  EXPECT_NEAR(un.tension_attachment, u.tension_attachment, 1e-4 * u.tension_attachment);
}

TEST(Catenary, WeightlessLimitIsTheStraightSpring) {
  for (const Span& sp : spans(9, 40)) {
    const double chord = (sp.attachment - sp.anchor).norm();
    const double l0 = chord / (1.0 + 1e-3);  // 3 kN on 3 MN
    const CatenarySolution s =
        solve_catenary(sp.anchor, sp.attachment, l0, {1e-12 * 9.81, kSteelEA});
    ASSERT_EQ(s.status, CatenaryStatus::converged);
    const double spring = kSteelEA * (chord - l0) / l0;
    EXPECT_NEAR(s.tension_attachment, spring, 1e-9 * spring);
    const Vector3 u = (sp.anchor - sp.attachment) / chord;
    EXPECT_NEAR((attachment_direction(s) - u).norm(), 0.0, 1e-9);
    const CatenarySolution zero = solve_catenary(sp.anchor, sp.attachment, l0, {0.0, kSteelEA});
    EXPECT_NEAR(zero.tension_attachment, spring, 1e-9 * spring);
    const CatenarySolution slack =
        solve_catenary(sp.anchor, sp.attachment, chord * 1.1, {0.0, kSteelEA});
    EXPECT_EQ(slack.status, CatenaryStatus::slack);
    EXPECT_EQ(slack.tension_attachment, 0.0);
  }
}

TEST(Catenary, SagIsTheLargestDistanceOfTheIntegratedShapeFromItsChord) {
  for (const Span& sp : spans(13, 45)) {
    const CatenaryCable cable{kSteelWeight, kSteelEA};
    const CatenarySolution sol = solve_catenary(sp.anchor, sp.attachment, sp.length, cable);
    ASSERT_EQ(sol.status, CatenaryStatus::converged);
    const Vector3 d = sp.attachment - sp.anchor;
    const double span = std::hypot(d.x(), d.y()), chord = d.norm();
    const auto shape = integrated_shape(sol.forces.horizontal, sol.forces.vertical_anchor,
                                        sp.length, kSteelWeight, kSteelEA, 20000);
    double largest = 0.0;
    for (const auto& p : shape)
      largest = std::max(largest, std::abs(-d.z() * p.x() + span * p.y()) / chord);
    const double sag = catenary_sag(sp.anchor, sp.attachment, sp.length, cable, sol.forces);
    // The sampled maximum is at most (L0/20000)²·curvature below the true one.
    EXPECT_NEAR(sag, largest, 1e-6 * chord + 1e-7) << sp.length / chord;
    EXPECT_GE(sag, largest - 1e-12);
  }
  // A shallow level span: the parabola's w·c²/(8H).
  const CatenaryCable cable{kSteelWeight, kInf};
  const CatenarySolution s = solve_catenary({0, 0, 0}, {10, 0, 0}, 10.001, cable);
  const double sag = catenary_sag({0, 0, 0}, {10, 0, 0}, 10.001, cable, s.forces);
  EXPECT_NEAR(sag, kSteelWeight * 100.0 / (8.0 * s.forces.horizontal), 1e-3 * sag);
}

TEST(Catenary, UnstrainedLengthForTensionRoundTrips) {
  for (const Span& sp : spans(17, 45))
    for (const double ea : {kSteelEA, kInf})
      for (const double tau : {5.0, 200.0, 5000.0}) {
        const CatenaryCable cable{kSteelWeight, ea};
        double l0 = 0.0;
        CatenarySolution sol;
        const bool ok =
            unstrained_length_for_tension(sp.anchor, sp.attachment, tau, cable, l0, sol);
        if (!ok) continue;  // a tension below what the cable's weight needs (5 N, long spans)
        // 1e-8: a taut rigid cable is ill-conditioned (dT/dL0 ~ 1e8 N/m).
        EXPECT_NEAR(sol.tension_attachment, tau, 1e-8 * tau);
        const CatenarySolution again = solve_catenary(sp.anchor, sp.attachment, l0, cable);
        EXPECT_NEAR(again.tension_attachment, tau, 1e-6 * tau);
      }
  // A tension a 10 m level steel span cannot have: its weight alone pulls harder.
  double l0 = 0.0;
  CatenarySolution sol;
  EXPECT_FALSE(
      unstrained_length_for_tension({0, 0, 0}, {10, 0, 0}, 1.0, {kSteelWeight, kSteelEA}, l0, sol));
}

TEST(Catenary, RejectsBadArguments) {
  const CatenaryCable cable{kSteelWeight, kSteelEA};
  EXPECT_THROW(solve_catenary({0, 0, 0}, {1, 0, 0}, 0.0, cable), ArgumentError);
  EXPECT_THROW(solve_catenary({0, 0, 0}, {1, 0, 0}, 1.0, {-1.0, 1.0}), ArgumentError);
  EXPECT_THROW(solve_catenary({0, 0, 0}, {1, 0, 0}, 1.0, {1.0, 0.0}), ArgumentError);
  EXPECT_THROW(solve_catenary({0, 0, NAN}, {1, 0, 0}, 1.0, cable), ArgumentError);
}

}  // namespace
}  // namespace cdpr::model
