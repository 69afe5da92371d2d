#include "cdpr/sim/elastic_plant.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/cable_ends.hpp"
#include "cdpr/sim/dexp.hpp"
#include "cdpr/tension/sagging_statics.hpp"

namespace cdpr::sim {

namespace {

void check_settings(const model::RobotModel& model, const CableSettings& c,
                    const WinchSettings& w) {
  if (c.stiffness.size() != model.num_cables() || !c.stiffness.allFinite() ||
      !(c.stiffness.array() > 0.0).all())
    throw ArgumentError("ElasticPlant: stiffness needs " + std::to_string(model.num_cables()) +
                        " finite values > 0 (EA, N)");
  if (c.mass_per_length.size() != 0 &&
      (c.mass_per_length.size() != model.num_cables() || !c.mass_per_length.allFinite() ||
       (c.mass_per_length.array() < 0.0).any()))
    throw ArgumentError("ElasticPlant: mass_per_length needs " +
                        std::to_string(model.num_cables()) + " finite values >= 0 (kg/m)");
  if (!(c.damping >= 0.0) || !std::isfinite(c.damping))
    throw ArgumentError("ElasticPlant: damping must be finite and >= 0 (N*s)");
  const bool positive = w.drum_radius > 0.0 && w.inertia > 0.0 && w.max_torque > 0.0 &&
                        w.coulomb_velocity > 0.0 && std::isfinite(w.drum_radius) &&
                        std::isfinite(w.inertia) && std::isfinite(w.coulomb_velocity);
  const bool non_negative = w.viscous_friction >= 0.0 && w.coulomb_friction >= 0.0 &&
                            std::isfinite(w.viscous_friction) && std::isfinite(w.coulomb_friction);
  if (!positive || !non_negative)
    throw ArgumentError(
        "ElasticPlant: drum radius, inertia, max torque and the Coulomb smoothing must be > 0, "
        "frictions >= 0");
}

}  // namespace

ElasticPlant::ElasticPlant(const model::RobotModel& model, CableSettings cables,
                           WinchSettings winches)
    : model_(model),
      cables_settings_(std::move(cables)),
      winch_(winches),
      distributor_(model),
      cables_(model::make_cable_state(model)) {
  check_settings(model_, cables_settings_, winch_);
  const int m = model_.num_cables();
  for (VectorX* v :
       {&angle_, &rate_, &free_length_at_zero_, &tensions_, &encoder_changes_, &encoder_rates_,
        &length_rates_, &tensions_work_, &drum_force_, &stage_angle_, &stage_rate_})
    *v = VectorX::Zero(m);
  for (int s = 0; s < 4; ++s) {
    k_angle_[s] = VectorX::Zero(m);
    k_rate_[s] = VectorX::Zero(m);
  }
  zero_torques_ = VectorX::Zero(m);
  sags_ = VectorX::Zero(m);
  anchor_tensions_ = VectorX::Zero(m);
  anchor_work_ = VectorX::Zero(m);
  const VectorX& mass = cables_settings_.mass_per_length;
  sagging_ = mass.size() == m && (mass.array() > 0.0).any();
  if (sagging_) {
    for (Eigen::Index i = 0; i < m; ++i)
      catenary_cables_.push_back({mass[i] * model_.gravity(), cables_settings_.stiffness[i]});
    catenary_forces_.assign(static_cast<std::size_t>(m), {});
  }
  // ρ: the largest distance of an attachment point from the CoM; I_min: the smallest principal
  // inertia about the CoM. 1/m + ρ²/I_min bounds the platform's compliance seen by one cable.
  double rho = 0.0;
  for (Eigen::Index i = 0; i < m; ++i)
    rho = std::max(rho, (model_.attachments_platform().col(i) - model_.com_platform()).norm());
  const double inertia_min = Eigen::SelfAdjointEigenSolver<Matrix3>(model_.inertia_com_platform())
                                 .eigenvalues()
                                 .minCoeff();
  platform_compliance_ = 1.0 / model_.mass() + rho * rho / inertia_min;
}

void ElasticPlant::set_state(const model::PlatformPose& pose, const TwistVector& twist) {
  model::compute_cable_state(model_, pose, cables_);
  model::compute_mass_and_gravity(model_, pose, dynamics_);
  if (sagging_) {
    // The catenaries' own statics: lengths whose end forces, along their tangents, hold the weight.
    const tension::SaggingStatics statics = tension::sagging_static_tensions(
        model_, pose, {cables_settings_.mass_per_length, cables_settings_.stiffness},
        -dynamics_.gravity_wrench, distributor_);
    pose_ = pose;
    twist_ = twist;
    free_length_at_zero_ = statics.unstrained_lengths;
    catenary_forces_ = statics.forces;
    angle_.setZero();
    rate_.setZero();
    refresh_outputs();
    return;
  }
  VectorX holding(model_.num_cables());
  distributor_.solve(cables_.wrench_matrix, -dynamics_.gravity_wrench, holding);
  set_state_with_tensions(pose, twist, holding);
}

void ElasticPlant::set_state_with_tensions(const model::PlatformPose& pose,
                                           const TwistVector& twist, const VectorX& tensions) {
  if (tensions.size() != model_.num_cables() || !tensions.allFinite() ||
      (tensions.array() < 0.0).any())
    throw ArgumentError("ElasticPlant: holding tensions need one finite value >= 0 per cable");
  pose_ = pose;
  twist_ = twist;
  model::compute_cable_state(model_, pose, cables_);
  if (sagging_) {
    // The length whose catenary pulls the attachment with the given tension; a zero tension
    // leaves the cable as long as its chord.
    for (Eigen::Index i = 0; i < tensions.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      model::CatenarySolution sol;
      double l0 = cables_.lengths[i];
      if (tensions[i] > 0.0)
        model::unstrained_length_for_tension(model::cable_fixed_end(pose, cables_, i),
                                             model::cable_attachment_end(pose, cables_, i),
                                             tensions[i], catenary_cables_[k], l0, sol);
      free_length_at_zero_[i] = l0;
      catenary_forces_[k] = {};
    }
    angle_.setZero();
    rate_.setZero();
    refresh_outputs();
    return;
  }
  // T = EA·(l − l0)/l0  ⇔  l0 = l / (1 + T/EA).
  free_length_at_zero_ = cables_.lengths.cwiseQuotient(
      VectorX::Ones(tensions.size()) + tensions.cwiseQuotient(cables_settings_.stiffness));
  angle_.setZero();
  rate_.setZero();
  refresh_outputs();
}

VectorX ElasticPlant::unstretched_lengths() const {
  return free_length_at_zero_ - winch_.drum_radius * angle_;
}

void ElasticPlant::derivative(const model::PlatformPose& pose, const TwistVector& twist,
                              const VectorX& angle, const VectorX& rate, const VectorX& torques,
                              const Vector6& external_wrench, Vector6& acceleration,
                              VectorX& angular_acceleration) {
  model::compute_cable_state(model_, pose, cables_);
  model::compute_dynamics(model_, pose, twist, dynamics_);
  model::cable_length_rates(cables_, twist, length_rates_);
  const double r = winch_.drum_radius;
  if (sagging_) {
    acceleration = model::forward_dynamics(
        dynamics_, sagging_cable_wrench(pose, angle, rate) + external_wrench);
    for (Eigen::Index i = 0; i < angle.size(); ++i) {
      const double friction =
          winch_.viscous_friction * rate[i] +
          winch_.coulomb_friction * std::tanh(rate[i] / winch_.coulomb_velocity);
      angular_acceleration[i] = (torques[i] - r * drum_force_[i] - friction) / winch_.inertia;
    }
    return;
  }
  for (Eigen::Index i = 0; i < angle.size(); ++i) {
    const double ea = cables_settings_.stiffness[i];
    const double l0 = free_length_at_zero_[i] - r * angle[i];
    const double stretch = cables_.lengths[i] - l0;
    double tension = 0.0, drum = 0.0;
    if (stretch > 0.0 && l0 > 0.0) {
      const double spring = ea * stretch / l0;
      const double damping = cables_settings_.damping / l0 * (length_rates_[i] + r * rate[i]);
      if (spring + damping > 0.0) {  // a cable never pushes
        tension = spring + damping;
        drum = spring * (1.0 + spring / (2.0 * ea)) + damping;
      }
    }
    tensions_work_[i] = tension;
    drum_force_[i] = drum;
  }
  acceleration =
      model::forward_dynamics(dynamics_, cables_.wrench_matrix * tensions_work_ + external_wrench);
  for (Eigen::Index i = 0; i < angle.size(); ++i) {
    const double friction = winch_.viscous_friction * rate[i] +
                            winch_.coulomb_friction * std::tanh(rate[i] / winch_.coulomb_velocity);
    angular_acceleration[i] = (torques[i] - r * drum_force_[i] - friction) / winch_.inertia;
  }
}

Vector6 ElasticPlant::sagging_cable_wrench(const model::PlatformPose& pose, const VectorX& angle,
                                           const VectorX& rate) {
  const double r = winch_.drum_radius;
  Vector6 wrench = Vector6::Zero();
  for (Eigen::Index i = 0; i < angle.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double ea = cables_settings_.stiffness[i];
    const double l0 = free_length_at_zero_[i] - r * angle[i];
    const Vector3 fixed = model::cable_fixed_end(pose, cables_, i);
    const Vector3 attachment = model::cable_attachment_end(pose, cables_, i);
    double tension = 0.0, drum = 0.0, anchor = 0.0;
    Vector3 direction = cables_.unit_vectors.col(i);
    if (!fixed.allFinite() || !attachment.allFinite() || !std::isfinite(l0)) {
      tension = drum = anchor = std::numeric_limits<double>::quiet_NaN();  // the guard stops it
    } else if (l0 > 0.0) {
      const model::CatenarySolution sol = model::solve_catenary(
          fixed, attachment, l0, catenary_cables_[k], catenary_forces_[k], kCatenaryIterations);
      if (sol.status == model::CatenaryStatus::not_converged) ++catenary_failures_;
      if (std::isfinite(sol.forces.horizontal) && std::isfinite(sol.forces.vertical_anchor))
        catenary_forces_[k] = sol.forces;
      const double damping = cables_.lengths[i] > l0
                                 ? cables_settings_.damping / l0 * (length_rates_[i] + r * rate[i])
                                 : 0.0;
      anchor = sol.tension_anchor;
      tension = std::max(0.0, sol.tension_attachment + damping);
      drum = std::max(0.0, anchor * (1.0 + anchor / (2.0 * ea)) + damping);
      if (sol.tension_attachment > 0.0) direction = model::attachment_direction(sol);
    }
    tensions_work_[i] = tension;
    drum_force_[i] = drum;
    anchor_work_[i] = anchor;
    const Vector3 force = tension * direction;
    wrench.head<3>() += force;
    wrench.tail<3>() += cables_.attachments_world.col(i).cross(force);
  }
  return wrench;
}

void ElasticPlant::step(double h, const VectorX& torques, const Vector6& external_wrench) {
  // RKMK4 as in RigidPlant::step, the drum angles and rates riding along as plain RK4 states.
  static constexpr double kNode[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kWeight[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  const Vector3 p0 = pose_.position_world;
  const Matrix3 r0 = pose_.rotation;
  const TwistVector v0 = twist_;
  Vector3 pd[4], th[4];
  Vector6 a[4];
  model::PlatformPose stage_pose = pose_;
  TwistVector stage_twist = v0;
  for (int s = 0; s < 4; ++s) {
    Vector3 theta = Vector3::Zero();
    if (s > 0) {
      const double c = kNode[s] * h;
      theta = c * th[s - 1];
      stage_pose.position_world = p0 + c * pd[s - 1];
      stage_pose.rotation = rotation_from_vector(theta) * r0;
      stage_twist = v0 + c * a[s - 1];
      stage_angle_ = angle_ + c * k_angle_[s - 1];
      stage_rate_ = rate_ + c * k_rate_[s - 1];
    } else {
      stage_angle_ = angle_;
      stage_rate_ = rate_;
    }
    derivative(stage_pose, stage_twist, stage_angle_, stage_rate_, torques, external_wrench, a[s],
               k_rate_[s]);
    pd[s] = stage_twist.head<3>();
    th[s] = s == 0 ? Vector3(stage_twist.tail<3>()) : dexp_inverse(theta, stage_twist.tail<3>());
    k_angle_[s] = stage_rate_;
  }
  Vector3 dp = Vector3::Zero(), dtheta = Vector3::Zero();
  Vector6 dv = Vector6::Zero();
  for (int s = 0; s < 4; ++s) {
    const double w = kWeight[s] * h;
    dp += w * pd[s];
    dtheta += w * th[s];
    dv += w * a[s];
    angle_ += w * k_angle_[s];
    rate_ += w * k_rate_[s];
  }
  pose_.position_world = p0 + dp;
  pose_.rotation = rotation_from_vector(dtheta) * r0;
  twist_ = v0 + dv;
}

int ElasticPlant::substeps_for(double period, int requested) const {
  const double needed = std::ceil(period / max_step_ - 1e-9);
  if (std::isnan(needed)) return requested;  // a blown-up state: the finite-state guard stops it
  // Saturated, not wrapped: simulate() stops a run above kMaxSubstepsPerPeriod.
  if (!(needed < static_cast<double>(std::numeric_limits<int>::max())))
    return std::numeric_limits<int>::max();
  return std::max(requested, static_cast<int>(needed));
}

void ElasticPlant::advance(double t, double period, int substeps, const VectorX& motor_torques,
                           const std::vector<Disturbance>& disturbances) {
  const int n = substeps_for(period, substeps);
  if (n > kMaxSubstepsPerPeriod)
    throw ArgumentError("ElasticPlant::advance: the period needs " + std::to_string(n) +
                        " integration steps, above the limit of " +
                        std::to_string(kMaxSubstepsPerPeriod) +
                        " (a cable too stiff for its drum's inertia)");
  const double h = period / static_cast<double>(n);
  for (int j = 0; j < n; ++j) {
    poll_before_substep(j);
    const double midpoint = t + (static_cast<double>(j) + 0.5) * h;
    step(h, motor_torques, disturbance_at(disturbances, midpoint));
  }
  refresh_outputs();
}

void ElasticPlant::refresh_outputs() {
  if (!state_is_finite()) return;
  Vector6 acceleration;
  // The torques only change the drums' accelerations, which are not kept here.
  derivative(pose_, twist_, angle_, rate_, zero_torques_, Vector6::Zero(), acceleration,
             stage_rate_);
  tensions_ = tensions_work_;
  if (sagging_) {
    anchor_tensions_ = anchor_work_;
    for (Eigen::Index i = 0; i < sags_.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double l0 = free_length_at_zero_[i] - winch_.drum_radius * angle_[i];
      sags_[i] = l0 > 0.0 ? model::catenary_sag(model::cable_fixed_end(pose_, cables_, i),
                                                model::cable_attachment_end(pose_, cables_, i), l0,
                                                catenary_cables_[k], catenary_forces_[k])
                          : 0.0;
    }
  } else {
    anchor_tensions_ = tensions_work_;
  }
  encoder_changes_ = -winch_.drum_radius * angle_;
  encoder_rates_ = -winch_.drum_radius * rate_;
  update_max_step();  // the cables stiffen as they are wound in
}

void ElasticPlant::update_max_step() {
  const double r = winch_.drum_radius;
  double stiffness_max = 0.0, stiffness_sum = 0.0, l0_min = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < angle_.size(); ++i) {
    const double l0 = std::max(free_length_at_zero_[i] - r * angle_[i], 1e-6);
    const double k = cables_settings_.stiffness[i] / l0;
    stiffness_max = std::max(stiffness_max, k);
    stiffness_sum += k;
    l0_min = std::min(l0_min, l0);
  }
  const double drum_compliance = r * r / winch_.inertia;
  const double omega2 = stiffness_max * drum_compliance + stiffness_sum * platform_compliance_;
  const double damping_coefficient = cables_settings_.damping / l0_min;
  const double rate = std::max(
      {damping_coefficient * (drum_compliance + model_.num_cables() * platform_compliance_),
       winch_.viscous_friction / winch_.inertia,
       winch_.coulomb_friction / (winch_.coulomb_velocity * winch_.inertia)});
  max_step_ = 0.5 / std::sqrt(omega2);
  if (rate > 0.0) max_step_ = std::min(max_step_, 1.0 / rate);
}

bool ElasticPlant::state_is_finite() const {
  return pose_.position_world.allFinite() && pose_.rotation.allFinite() && twist_.allFinite() &&
         angle_.allFinite() && rate_.allFinite();
}

}  // namespace cdpr::sim
