#pragma once
//! The MPC's cost terms beyond the paper's (private to the MPC; docs/mpc.md). Each adds its part
//! of ½UᵀHU + gᵀU + const to H and g, U = [τ_0; …; τ_{N−1}], and returns its constant, so that
//! MpcController::cost() stays J exactly.
#include "cdpr/core/types.hpp"

namespace cdpr::control::detail {

//! `tension_reference: static`: K_U·Σ_k ‖τ_k − τ_ref,k‖² in place of K_U·Σ_k ‖τ_k‖² (the paper's
//! term, already in H): g −= 2·K_U·τ_ref; returns K_U·‖τ_ref‖². `reference` stacks τ_ref,k (N·m).
double add_tension_reference(double weight_tension, const VectorX& reference, VectorX& gradient);

//! `weight_tension_rate` w_r: w_r·Σ_{k=0}^{N−1} ‖τ_k − τ_{k−1}‖², τ_{−1} = `previous` (the last
//! applied tension, m). With the first-difference matrix D (I on the diagonal blocks, −I below)
//! it is w_r·‖D·U − [τ_{−1}; 0]‖²: H += 2·w_r·DᵀD (diagonal blocks 2·I, the last I; off-diagonal
//! blocks −I, times 2·w_r), g_0 −= 2·w_r·τ_{−1}; returns w_r·‖τ_{−1}‖².
double add_tension_rate(double weight, int horizon, const VectorX& previous, MatrixX& hessian,
                        VectorX& gradient);

}  // namespace cdpr::control::detail
