#pragma once
//! Newton–Euler platform dynamics about the reference point (paper eqs. 1–2), world frame:
//!
//!   M(x)·ẍ + C(x, ẋ)·ẋ = g(x) + f,      ẍ = [p̈; ω̇_world]
//!
//!   M = [ m·I₃   −m·ĉ ]    C·ẋ = [ m·ω̂·ω̂·c ]    g = [ −m·g·e_z       ]
//!       [ m·ĉ     H   ]          [ ω̂·H·ω   ]        [ c × (−m·g·e_z) ]
//!
//! with c = R·c_platform (reference point → CoM, world frame), H = I_world + m·ĉ·ĉᵀ the inertia
//! about the reference point, I_world = R·I_com·Rᵀ.
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::model {

struct DynamicsTerms {
  Matrix6 mass_matrix = Matrix6::Zero();       //!< M(x)
  Matrix6 coriolis_matrix = Matrix6::Zero();   //!< C(x, ẋ) with C·ẋ = coriolis_wrench
  Vector6 coriolis_wrench = Vector6::Zero();   //!< C(x, ẋ)·ẋ
  Vector6 gravity_wrench = Vector6::Zero();    //!< g(x)
  Vector3 com_world = Vector3::Zero();         //!< c = R·c_platform, m
  Matrix3 inertia_ref_world = Matrix3::Zero();  //!< H, kg·m²
};

//! Fills all terms at a pose and twist (allocates nothing).
void compute_dynamics(const RobotModel& model, const PlatformPose& pose, const TwistVector& twist,
                      DynamicsTerms& terms);

//! Only M(x) and g(x) (they do not depend on the twist).
void compute_mass_and_gravity(const RobotModel& model, const PlatformPose& pose, DynamicsTerms& terms);

//! ẍ = M⁻¹·(g + f − C·ẋ), f the total external wrench at the reference point (cables + disturbance).
Vector6 forward_dynamics(const DynamicsTerms& terms, const Vector6& wrench);

}  // namespace cdpr::model
