#pragma once
//! One sagging cable: Irvine's elastic catenary between a fixed end (the anchor, or wherever the
//! cable leaves the frame) and the platform's attachment point, quasi-static
//! (docs/geometry.md). It knows nothing of robots beyond these two points.
//!
//! The cable has unstrained length L0 (m), weight w = ρ·g per unstrained metre (N/m) and axial
//! stiffness EA (N; +∞ = inextensible). s ∈ [0, L0] runs along the unstrained cable from the anchor
//! (s = 0) to the attachment (s = L0). In the vertical plane through both ends, with x the
//! horizontal distance from the anchor towards the attachment and z up, the tension vector (the
//! pull of the cable beyond s on the cable before s) is (H, V(s)) with V(s) = V0 + w·s, and
//!
//!   dx/ds = H/T·(1 + T/EA),  dz/ds = V/T·(1 + T/EA),  T = √(H² + V²),
//!
//! whose integrals are Irvine's closed form (catenary_point). The cable pulls the anchor with
//! H·e + V0·ẑ and the attachment with −(H·e + V1·ẑ), V1 = V0 + w·L0, e the horizontal unit vector
//! from the anchor to the attachment.
#include "cdpr/core/types.hpp"

namespace cdpr::model {

//! What a cable is made of.
struct CatenaryCable {
  double weight_per_length = 0.0;  //!< w = mass per unstrained metre × g, N/m, ≥ 0
  double stiffness = 0.0;          //!< EA, N, > 0; +∞: inextensible
};

enum class CatenaryStatus {
  converged,      //!< the end point matches the attachment to the tolerance
  slack,          //!< weightless and no longer than the chord: no tension at all
  too_short,      //!< inextensible and shorter than the chord: no shape exists (forces unset)
  not_converged,  //!< the iteration budget ran out; the forces are the last iterate's
};

std::string_view to_string(CatenaryStatus s);

//! The two unknowns of the end-force problem; also the warm start of the next solve.
struct CatenaryForces {
  double horizontal = 0.0;       //!< H, N, ≥ 0, constant along the cable
  double vertical_anchor = 0.0;  //!< V0, N: the tension's vertical component at the anchor end
};

//! A solve of one cable between two points, world frame (z up), SI units.
struct CatenarySolution {
  CatenaryForces forces;
  CatenaryStatus status = CatenaryStatus::not_converged;
  int iterations = 0;
  Vector3 force_on_anchor = Vector3::Zero();      //!< N
  Vector3 force_on_attachment = Vector3::Zero();  //!< N
  double tension_anchor = 0.0;                    //!< N, |force_on_anchor|
  double tension_attachment = 0.0;                //!< N, |force_on_attachment|
};

//! The point (x, z) (m, in the cable's plane, from the anchor) at unstrained arc length s of the
//! cable with end forces `f`: Irvine's closed form, written so that w → 0 loses no precision.
//! H must be > 0 unless w = 0 (then the cable is straight along (H, V0)).
Eigen::Vector2d catenary_point(const CatenaryForces& f, double s, const CatenaryCable& cable);

//! Solves for the end forces that take the cable of unstrained length L0 (m, > 0) from `anchor`
//! to `attachment` (m): Newton on (H, V0) with the analytic Jacobian of Irvine's equations,
//! started from `guess` when guess.horizontal > 0 (the last solution, for a warm start) and from
//! a parabolic-sag estimate otherwise, with at most `max_iterations` Newton steps. A vertical
//! chord (no horizontal span) is solved in closed form: the straight hanging cable, or the
//! H → 0 limit of the catenary (two vertical legs meeting below) when it is longer than the
//! chord. Allocates nothing. Throws ArgumentError for non-finite points, L0 ≤ 0, w < 0 or EA ≤ 0.
CatenarySolution solve_catenary(const Vector3& anchor, const Vector3& attachment,
                                double unstrained_length, const CatenaryCable& cable,
                                const CatenaryForces& guess = {}, int max_iterations = 60);

//! The cable's largest distance from its chord (m), measured in its vertical plane, for a solved
//! cable: at the point where its tangent is parallel to the chord (clamped to the cable's ends).
double catenary_sag(const Vector3& anchor, const Vector3& attachment, double unstrained_length,
                    const CatenaryCable& cable, const CatenaryForces& forces);

//! The unit tangent at the attachment, pointing from the attachment into the cable (the
//! direction in which the cable pulls the platform), of a solution with nonzero tension.
Vector3 attachment_direction(const CatenarySolution& solution);

//! The unstrained length L0 (m) for which the cable from `anchor` to `attachment` pulls the
//! attachment with tension `tension_attachment` (N, > 0) on the taut branch (the shorter of the
//! two lengths a heavy cable has for one tension). `solution` receives the cable's solve there.
//! Returns false (and the length of least attachment tension) when the tension is below what the
//! cable's own weight needs, or when the iteration does not converge.
bool unstrained_length_for_tension(const Vector3& anchor, const Vector3& attachment,
                                   double tension_attachment, const CatenaryCable& cable,
                                   double& unstrained_length, CatenarySolution& solution);

}  // namespace cdpr::model
