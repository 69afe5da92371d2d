#pragma once
//! Cable–cable interference: the exact minimum distance between straight cable segments, each
//! from its attachment point B_i = p + R·b_i to where it leaves the frame (its drawing point, or
//! its pulley's leaving point), world frame. The arc on a pulley is not a segment here.
//!
//! Two cables that share an end point by design (one drawing point for several cables, NIST
//! RoboCrane; one attachment point for several, CAROCA) touch there whatever the pose: such pairs
//! are left out, since only their collinear overlap could be a further contact.
#include <limits>

#include "cdpr/model/kinematics.hpp"

namespace cdpr::model {

//! Closest points of the segments P(s) = p0 + s·(p1 − p0), Q(t) = q0 + t·(q1 − q0), s, t in [0, 1].
struct SegmentDistance {
  double distance = 0.0;  //!< m, |P(s) − Q(t)| minimised over the two segments
  double s = 0.0;         //!< parameter of the closest point on the first segment
  double t = 0.0;         //!< on the second
};

//! Exact (up to rounding) for any segments, parallel and degenerate (zero-length) ones included.
SegmentDistance segment_distance(const Vector3& p0, const Vector3& p1, const Vector3& q0,
                                 const Vector3& q1) noexcept;

//! The closest pair of cables at one pose (0-based cables; −1 and +∞ when no pair is checked).
struct CableClearance {
  double distance = std::numeric_limits<double>::infinity();  //!< m
  int first = -1;
  int second = -1;  //!< > first
};

//! Over every pair of cables of `state` (filled by compute_cable_state at `pose`) except those
//! sharing an end point; allocates nothing.
CableClearance min_cable_clearance(const CableState& state, const PlatformPose& pose) noexcept;

//! Which side of each other two cables are on: the signed distance of their lines,
//! (L_i − B_i) × (L_j − B_j) · (B_j − B_i) / |(L_i − B_i) × (L_j − B_j)|. It changes sign when the
//! cables pass through each other, which is how a crossing between two samples is caught; 0
//! (within 1e-9 m, or parallel lines) has no side. Also tells whether both closest points are
//! strictly inside their segments (a sign change with a closest point at an end is the lines
//! crossing beyond the cables: no contact).
struct CablePairSide {
  int side = 0;           //!< −1, 0 or +1
  bool interior = false;  //!< closest points strictly inside both segments
};
CablePairSide cable_pair_side(const CableState& state, const PlatformPose& pose, int i,
                              int j) noexcept;

//! True when cables i and j share an end point (excluded from the checks above).
bool cables_share_end(const CableState& state, const PlatformPose& pose, int i, int j) noexcept;

}  // namespace cdpr::model
