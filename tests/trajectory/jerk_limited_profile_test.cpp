// The jerk-limited profile against independent truths: limits on dense sampling, continuity,
// finite differences, the closed-form minimal times of each case and an exhaustive dynamic
// programme over grid jerk sequences that proves no faster motion exists.
#include "cdpr/trajectory/jerk_limited_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cdpr/core/error.hpp"

namespace cdpr::trajectory {
namespace {

enum class Case { both_limits, acceleration_not_reached, short_triangular, short_trapezoidal };

// Minimal time of a rest-to-rest move, written per case directly from the limits (not from the
// phase construction of the library): T = D/V + V/A + A/J, T = D/V + 2√(V/J),
// T = 4·(D/(2J))^{1/3} and T = A/J + √(A²/J² + 4D/A).
struct Expected {
  Case kind;
  double duration;
};
Expected closed_form(double D, const ProfileLimits& l) {
  const double V = l.max_velocity, A = l.max_acceleration, J = l.max_jerk;
  if (V >= A * A / J) {
    if (D >= V * (V / A + A / J)) return {Case::both_limits, D / V + V / A + A / J};
  } else if (D >= 2.0 * V * std::sqrt(V / J)) {
    return {Case::acceleration_not_reached, D / V + 2.0 * std::sqrt(V / J)};
  }
  if (D <= 2.0 * A * A * A / (J * J))
    return {Case::short_triangular, 4.0 * std::cbrt(D / (2.0 * J))};
  return {Case::short_trapezoidal, A / J + std::sqrt(A * A / (J * J) + 4.0 * D / A)};
}

// Every property a valid time-optimal profile must have, on dense sampling.
void check_profile(const JerkLimitedProfile& prof, const ProfileLimits& l) {
  const double V = l.max_velocity, A = l.max_acceleration, J = l.max_jerk;
  const double T = prof.duration(), D = prof.distance();
  const double tol_v = 1e-9 * std::max(1.0, V), tol_a = 1e-9 * std::max(1.0, A);
  const int n = 4000;
  double previous = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n;
    const ProfileSample s = prof.sample(t);
    ASSERT_LE(std::abs(s.velocity), V + tol_v) << "t " << t;
    ASSERT_GE(s.velocity, -tol_v) << "t " << t;
    ASSERT_LE(std::abs(s.acceleration), A + tol_a) << "t " << t;
    ASSERT_TRUE(s.jerk == J || s.jerk == -J || s.jerk == 0.0) << "jerk " << s.jerk;
    ASSERT_GE(s.position, previous - 1e-12 * std::max(1.0, D)) << "not monotone at t " << t;
    previous = s.position;
  }
  // End state: exactly at the goal and at rest, also after the end (clamped).
  for (double t : {T, T + 1.0, T + 1e6}) {
    const ProfileSample s = prof.sample(t);
    EXPECT_EQ(s.position, D);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  const ProfileSample before = prof.sample(-1.0);
  EXPECT_EQ(before.position, 0.0);
  EXPECT_EQ(before.velocity, 0.0);
  EXPECT_EQ(before.acceleration, 0.0);
  if (T == 0.0) return;

  // Continuity of position, velocity and acceleration across every phase boundary (and the ends).
  const double eps = 1e-9 * std::max(1.0, T);
  for (double tb : prof.phase_times()) {
    const double t_lo = tb - eps, t_hi = tb + eps, gap = t_hi - t_lo;  // gap as represented
    const ProfileSample lo = prof.sample(t_lo), hi = prof.sample(t_hi);
    const double slack = 1e-9;  // relative, for the rounding of the phase start states
    EXPECT_NEAR(lo.acceleration, hi.acceleration, gap * J * (1 + slack) + 1e-12 * std::max(1.0, A))
        << "a jumps at " << tb;
    EXPECT_NEAR(lo.velocity, hi.velocity, gap * A * (1 + slack) + 1e-12 * std::max(1.0, V))
        << "v jumps at " << tb;
    EXPECT_NEAR(lo.position, hi.position, gap * V * (1 + slack) + 1e-12 * std::max(1.0, D))
        << "p jumps at " << tb;
  }
  // Velocity is the derivative of position, acceleration of velocity, jerk of acceleration
  // (central differences; the bounds are the truncation errors with |p'''| ≤ J).
  const double h = 1e-4 * T;
  for (int i = 1; i < 400; ++i) {
    const double t = T * i / 400.0;
    const ProfileSample s = prof.sample(t), p = prof.sample(t + h), m = prof.sample(t - h);
    const double round = 1e-15 * std::max(1.0, D) / h;
    EXPECT_NEAR(s.velocity, (p.position - m.position) / (2.0 * h), J * h * h / 6.0 + 4.0 * round);
    EXPECT_NEAR(s.acceleration, (p.velocity - m.velocity) / (2.0 * h), J * h / 2.0 + 4.0 * round);
    const auto& tk = prof.phase_times();
    const bool inside_one_phase =
        std::none_of(tk.begin(), tk.end(), [&](double b) { return b > t - h && b < t + h; });
    if (inside_one_phase) {
      EXPECT_NEAR(s.jerk, (p.acceleration - m.acceleration) / (2.0 * h), 1e-6 * J + 4.0 * round);
    }
  }
}

TEST(JerkLimitedProfile, PaperMoveMatchesHandValues) {
  const ProfileLimits l{0.3, 0.3, 1.0};
  const double D = std::sqrt(1.0 * 1.0 + 0.5 * 0.5);  // (2,-1,4) → (2,0,4.5)
  const JerkLimitedProfile prof(D, l);
  // Both limits reached: 0.3/0.3 + 0.3/1 + 1.118/0.3.
  EXPECT_NEAR(prof.duration(), 1.0 + 0.3 + D / 0.3, 1e-12);
  EXPECT_NEAR(prof.duration(), 5.0268, 1e-4);
  EXPECT_DOUBLE_EQ(prof.peak_velocity(), 0.3);
  EXPECT_DOUBLE_EQ(prof.peak_acceleration(), 0.3);
  const auto& t = prof.phase_times();
  EXPECT_NEAR(t[1], 0.3, 1e-12);  // jerk up to a_max
  EXPECT_NEAR(t[2], 1.0, 1e-12);  // v = a_max²/(2J) + a_max·(t − 0.3) reaches V − 0.045
  EXPECT_NEAR(t[3], 1.3, 1e-12);  // at V
  EXPECT_NEAR(t[4] - t[3], D / 0.3 - 1.3, 1e-12);  // cruise
  // Halfway in time the profile is at half the distance (the S-curve is point-symmetric).
  EXPECT_NEAR(prof.sample(prof.duration() / 2).position, D / 2, 1e-12);
  EXPECT_NEAR(prof.sample(prof.duration() / 2).velocity, 0.3, 1e-12);
  // Phase 1 end by hand: p = J t³/6 = 0.0045, v = J t²/2 = 0.045, a = 0.3.
  const ProfileSample s1 = prof.sample(0.3);
  EXPECT_NEAR(s1.position, 0.0045, 1e-12);
  EXPECT_NEAR(s1.velocity, 0.045, 1e-12);
  EXPECT_NEAR(s1.acceleration, 0.3, 1e-12);
  check_profile(prof, l);
}

TEST(JerkLimitedProfile, ZeroDistanceIsAtRest) {
  const JerkLimitedProfile prof(0.0, {0.3, 0.3, 1.0});
  EXPECT_EQ(prof.duration(), 0.0);
  EXPECT_EQ(prof.peak_velocity(), 0.0);
  const ProfileSample s = prof.sample(0.5);
  EXPECT_EQ(s.position, 0.0);
  EXPECT_EQ(s.velocity, 0.0);
  EXPECT_EQ(s.jerk, 0.0);
}

TEST(JerkLimitedProfile, RejectsBadArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(JerkLimitedProfile(1.0, {0.0, 0.3, 1.0}), ArgumentError);
  EXPECT_THROW(JerkLimitedProfile(1.0, {0.3, -0.3, 1.0}), ArgumentError);
  EXPECT_THROW(JerkLimitedProfile(1.0, {0.3, 0.3, 0.0}), ArgumentError);
  EXPECT_THROW(JerkLimitedProfile(1.0, {nan, 0.3, 1.0}), ArgumentError);
  EXPECT_THROW(JerkLimitedProfile(-1.0, {0.3, 0.3, 1.0}), ArgumentError);
  EXPECT_THROW(JerkLimitedProfile(nan, {0.3, 0.3, 1.0}), ArgumentError);
}

// A battery over all cases, including each case boundary, against the closed-form minimal time.
TEST(JerkLimitedProfile, BatteryMatchesClosedFormMinimalTimes) {
  struct Item {
    double distance;
    ProfileLimits limits;
    Case kind;
  };
  const std::vector<Item> battery{
      {1.118, {0.3, 0.3, 1.0}, Case::both_limits},
      {10.0, {2.0, 1.0, 0.5}, Case::both_limits},
      {0.39, {0.3, 0.3, 1.0}, Case::both_limits},  // exactly at the cruise threshold V(V/A + A/J)
      {1.0, {0.05, 0.3, 1.0}, Case::acceleration_not_reached},
      {0.5, {0.2, 1.0, 2.0}, Case::acceleration_not_reached},
      {0.2, {0.3, 0.3, 1.0}, Case::short_trapezoidal},
      {0.3, {0.3, 0.3, 1.0}, Case::short_trapezoidal},
      {0.054, {0.3, 0.3, 1.0}, Case::short_triangular},  // at 2A³/J² the two short cases meet
      {0.01, {0.3, 0.3, 1.0}, Case::short_triangular},
      {1e-9, {0.3, 0.3, 1.0}, Case::short_triangular},
      {0.005, {0.05, 0.3, 1.0}, Case::short_triangular},
      {1000.0, {1.0, 5.0, 100.0}, Case::both_limits},
      {3.0, {1.5, 4.0, 2.0}, Case::acceleration_not_reached},
  };
  for (const Item& item : battery) {
    SCOPED_TRACE("D " + format_number(item.distance));
    const Expected expected = closed_form(item.distance, item.limits);
    EXPECT_EQ(static_cast<int>(expected.kind), static_cast<int>(item.kind));
    const JerkLimitedProfile prof(item.distance, item.limits);
    EXPECT_NEAR(prof.duration(), expected.duration, 1e-12 * std::max(1.0, expected.duration));
    // Which limits the profile reaches identifies the case independently of the formula.
    const bool v_reached = prof.peak_velocity() >= item.limits.max_velocity * (1 - 1e-12);
    const bool a_reached = prof.peak_acceleration() >= item.limits.max_acceleration * (1 - 1e-12);
    switch (item.kind) {
      case Case::both_limits:
        EXPECT_TRUE(v_reached && a_reached);
        break;
      case Case::acceleration_not_reached:
        EXPECT_TRUE(v_reached && !a_reached);
        break;
      case Case::short_triangular:
        EXPECT_FALSE(v_reached);
        break;
      case Case::short_trapezoidal:
        EXPECT_TRUE(!v_reached && a_reached);
        break;
    }
    check_profile(prof, item.limits);
  }
}

// Seeded sweep over log-uniform distances and limits: every property, and the closed form.
TEST(JerkLimitedProfile, RandomSweepCoversEveryCase) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-3.0, 2.0);
  int count[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 300; ++trial) {
    const ProfileLimits l{std::pow(10.0, u(rng)), std::pow(10.0, u(rng)), std::pow(10.0, u(rng))};
    const double D = std::pow(10.0, u(rng) + 0.5);
    const JerkLimitedProfile prof(D, l);
    const Expected expected = closed_form(D, l);
    ++count[static_cast<int>(expected.kind)];
    ASSERT_NEAR(prof.duration(), expected.duration, 1e-11 * expected.duration) << "trial " << trial;
    check_profile(prof, l);
    if (::testing::Test::HasFailure()) FAIL() << "trial " << trial;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GE(count[k], 10) << "case " << k << " barely covered";
}

// Brute-force optimality: the largest distance any motion can cover from rest to rest in N steps
// of h, over all jerk sequences in {−J, 0, +J} per step, by dynamic programming over the exact
// (a, v) grid. With a on the grid J·h·i and |Δa| ≤ J·h per step, a only changes sign at grid
// points, so checking |a| ≤ A and |v| ≤ V there is exact: every sequence is a feasible motion.
double max_distance_on_grid(const ProfileLimits& l, double h, int steps) {
  const double J = l.max_jerk;
  const int a_max = static_cast<int>(std::floor(l.max_acceleration / (J * h) + 1e-9));
  const int v_max = static_cast<int>(std::floor(l.max_velocity / (J * h * h / 2.0) + 1e-9));
  const int na = 2 * a_max + 1, nv = 2 * v_max + 1;
  const double minus_inf = -std::numeric_limits<double>::infinity();
  std::vector<double> best(static_cast<std::size_t>(na * nv), minus_inf), next(best.size());
  auto at = [&](int ia, int iv) {
    return static_cast<std::size_t>((ia + a_max) * nv + iv + v_max);
  };
  best[at(0, 0)] = 0.0;
  for (int k = 0; k < steps; ++k) {
    std::fill(next.begin(), next.end(), minus_inf);
    for (int ia = -a_max; ia <= a_max; ++ia)
      for (int iv = -v_max; iv <= v_max; ++iv) {
        const double p = best[at(ia, iv)];
        if (p == minus_inf) continue;
        for (int js = -1; js <= 1; ++js) {
          const int ia2 = ia + js, iv2 = iv + 2 * ia + js;  // v in units of J·h²/2
          if (std::abs(ia2) > a_max || std::abs(iv2) > v_max) continue;
          const double p2 = p + J * h * h * h * (iv / 2.0 + ia / 2.0 + js / 6.0);
          double& slot = next[at(ia2, iv2)];
          slot = std::max(slot, p2);
        }
      }
    best.swap(next);
  }
  return best[at(0, 0)];
}

TEST(JerkLimitedProfile, NoFasterMotionExistsOnAFineGrid) {
  // Limits and distances chosen so the optimal switching times lie on the grid h = 0.05 s; then
  // the profile itself is one of the enumerated sequences, and the question is whether any other
  // sequence reaches farther in the same time (it must not) or as far one step sooner.
  struct Item {
    double distance;
    ProfileLimits limits;
  };
  const double h = 0.05;
  const std::vector<Item> battery{
      {1.11, {0.3, 0.3, 1.0}},     // both limits, T = 5.0
      {0.064, {0.04, 0.3, 1.0}},   // a_max not reached, T = 2.0
      {0.03125, {0.3, 0.3, 1.0}},  // short triangular, T = 1.0
      {0.264, {0.3, 0.3, 1.0}},    // short trapezoidal, T = 2.2
  };
  for (const Item& item : battery) {
    SCOPED_TRACE("D " + format_number(item.distance));
    const JerkLimitedProfile prof(item.distance, item.limits);
    const int steps = static_cast<int>(std::lround(prof.duration() / h));
    ASSERT_NEAR(steps * h, prof.duration(), 1e-9) << "test item not grid aligned";
    const double reach = max_distance_on_grid(item.limits, h, steps);
    EXPECT_NEAR(reach, item.distance, 1e-9) << "a faster motion exists, or the profile is off-grid";
    EXPECT_LT(max_distance_on_grid(item.limits, h, steps - 1), item.distance - 1e-6);
    // And the search is sensitive: one step more reaches clearly farther.
    EXPECT_GT(max_distance_on_grid(item.limits, h, steps + 1), item.distance + 1e-6);
  }
}

}  // namespace
}  // namespace cdpr::trajectory
