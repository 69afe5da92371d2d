#pragma once
//! The SO(3) piece of the plants' Runge–Kutta–Munthe-Kaas integrators.
#include "cdpr/core/types.hpp"

namespace cdpr::sim {

//! dexp⁻¹ of SO(3) in the left-trivialised form used above: with R(t) = exp(θ̂(t))·R₀ and
//! Ṙ = ω̂·R, θ̇ = dexp⁻¹_θ(ω) = ω − ½ θ×ω + (1 − (|θ|/2)·cot(|θ|/2))/|θ|² · θ×(θ×ω).
Vector3 dexp_inverse(const Vector3& theta, const Vector3& omega);

}  // namespace cdpr::sim
