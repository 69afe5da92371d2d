#pragma once
//! Static tensions with sagging cables: the tension distribution of eqs. 6–8 when each cable is an
//! elastic catenary (model/catenary.hpp), so that it pulls the platform along its tangent at the
//! attachment, not along the chord, and pulls its anchor harder (or softer) than the platform by
//! about its weight times the rise (docs/geometry.md).
//!
//! Fixed point: W from the cables' attachment directions → min-norm tensions τ (the distributor)
//! → for each cable the unstrained length whose catenary pulls with τ_i → its new direction;
//! until the directions stop moving. With weightless cables it is the straight distribution.
#include "cdpr/model/catenary.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::tension {

struct SaggingCables {
  VectorX mass_per_length;  //!< kg per unstrained metre, one per cable, ≥ 0
  VectorX stiffness;        //!< EA, N, one per cable, > 0 (+∞: inextensible)
};

struct SaggingStatics {
  VectorX attachment_tensions;  //!< N, where each cable pulls the platform (the τ of W·τ)
  VectorX anchor_tensions;      //!< N, at each cable's fixed end
  VectorX unstrained_lengths;   //!< L0, m: what the winch must have paid out
  VectorX sags;                 //!< m, each cable's largest distance from its chord
  Matrix6X wrench_matrix;       //!< columns [d_i; (R·b_i) × d_i], d_i the attachment tangents
  std::vector<model::CatenaryForces> forces;  //!< each cable's (H, V0), a warm start
  TensionResult distribution;                 //!< of the last distribution
  bool converged = false;  //!< directions settled and every cable found its length
  int iterations = 0;
};

//! The static tensions that make the cables hold `wrench` (N, N·m, world frame at the reference
//! point; −g for the platform's weight) at `pose`. Throws ArgumentError for vectors of the wrong
//! size or invalid cable numbers.
SaggingStatics sagging_static_tensions(const model::RobotModel& robot,
                                       const model::PlatformPose& pose, const SaggingCables& cables,
                                       const Vector6& wrench, TensionDistributor& distributor);

}  // namespace cdpr::tension
