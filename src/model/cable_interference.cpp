#include "cdpr/model/cable_interference.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cdpr::model {
namespace {

// End points closer than this are the same point (a shared drawing or attachment point).
constexpr double kSharedPoint_m = 1e-9;

Vector3 attachment_point(const CableState& state, const PlatformPose& pose, int i) {
  return pose.position_world + state.attachments_world.col(i);
}

}  // namespace

// Minimise |d0 + s·u − t·v|² over the unit square (d0 = p0 − q0, u = p1 − p0, v = q1 − q0). The
// function is a convex quadratic; its minimum is the interior stationary point when the lines
// are not parallel and that point is inside, otherwise on one of the four edges. Each edge is a
// 1-D convex quadratic minimised by clamping, so the minimum over the four edges (plus the
// interior candidate) is exact, parallel segments included.
SegmentDistance segment_distance(const Vector3& p0, const Vector3& p1, const Vector3& q0,
                                 const Vector3& q1) noexcept {
  const Vector3 u = p1 - p0;
  const Vector3 v = q1 - q0;
  const Vector3 d0 = p0 - q0;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(d0), e = v.dot(d0);
  SegmentDistance best{std::numeric_limits<double>::infinity(), 0.0, 0.0};
  const auto consider = [&](double s, double t) {
    const double distance = (d0 + s * u - t * v).norm();
    if (distance < best.distance) best = {distance, s, t};
  };
  const auto clamp01 = [](double x) { return std::clamp(x, 0.0, 1.0); };
  const double det = a * c - b * b;
  // Not parallel (relative to the lengths): the stationary point s = (b·e − c·d)/det, t = (a·e −
  // b·d)/det.
  if (det > 1e-14 * a * c) {
    const double s = (b * e - c * d) / det;
    const double t = (a * e - b * d) / det;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
      consider(s, t);
      return best;
    }
  }
  // Edges s = 0 and s = 1 (t free), t = 0 and t = 1 (s free).
  for (const double s : {0.0, 1.0}) consider(s, c > 0.0 ? clamp01((e + s * b) / c) : 0.0);
  for (const double t : {0.0, 1.0}) consider(a > 0.0 ? clamp01((t * b - d) / a) : 0.0, t);
  return best;
}

bool cables_share_end(const CableState& state, const PlatformPose& pose, int i, int j) noexcept {
  return (state.leaving_points_world.col(i) - state.leaving_points_world.col(j)).norm() <=
             kSharedPoint_m ||
         (attachment_point(state, pose, i) - attachment_point(state, pose, j)).norm() <=
             kSharedPoint_m;
}

CableClearance min_cable_clearance(const CableState& state, const PlatformPose& pose) noexcept {
  CableClearance out;
  const int m = static_cast<int>(state.lengths.size());
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      if (cables_share_end(state, pose, i, j)) continue;
      const double distance =
          segment_distance(attachment_point(state, pose, i), state.leaving_points_world.col(i),
                           attachment_point(state, pose, j), state.leaving_points_world.col(j))
              .distance;
      if (distance < out.distance) out = {distance, i, j};
    }
  return out;
}

CablePairSide cable_pair_side(const CableState& state, const PlatformPose& pose, int i,
                              int j) noexcept {
  const Vector3 bi = attachment_point(state, pose, i);
  const Vector3 bj = attachment_point(state, pose, j);
  const SegmentDistance closest = segment_distance(bi, state.leaving_points_world.col(i), bj,
                                                   state.leaving_points_world.col(j));
  CablePairSide side;
  const Vector3 normal = state.vectors_world.col(i).cross(state.vectors_world.col(j));
  const double normal_norm = normal.norm();
  if (normal_norm > 0.0) {
    const double signed_distance = normal.dot(bj - bi) / normal_norm;
    side.side = signed_distance > kSharedPoint_m ? 1 : (signed_distance < -kSharedPoint_m ? -1 : 0);
  }
  side.interior = closest.s > 0.0 && closest.s < 1.0 && closest.t > 0.0 && closest.t < 1.0;
  return side;
}

}  // namespace cdpr::model
