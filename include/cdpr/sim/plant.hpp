#pragma once
//! What the closed loop integrates: the true robot. Two kinds (docs/plant.md): RigidPlant, the
//! paper's eq. (1) with massless inextensible cables whose input is the tensions themselves, and
//! ElasticPlant, elastic unilateral cables wound by winches whose input is the motor torques.
//! The Actuator stage (sim/actuator.hpp) turns the controller's tension command into the input.
#include <vector>

#include "cdpr/core/types.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"
#include "cdpr/sim/disturbance.hpp"

namespace cdpr::sim {

//! Asked by a plant during long integrations, so that a caller can stop a run inside one control
//! period (a Python Ctrl-C with millions of sub-steps): advance() calls poll() before every
//! kSubstepsPerPoll-th integration step after the first. poll() may throw to abandon the run; the
//! exception leaves advance() and simulate() as it is.
class SubstepPoll {
 public:
  virtual ~SubstepPoll() = default;
  virtual void poll() = 0;
};

//! Integration steps between two polls: a power of two, so that the check in the sub-step loop is
//! a mask and a branch (≈ 1 ms of the stiffest shipped plant between polls).
inline constexpr int kSubstepsPerPoll = 1024;

//! The most integration steps one control period may take. A plant whose stiffest mode needs more
//! (a stiff cable on an almost massless drum) cannot be resolved in any useful time: simulate()
//! stops the run there with a status and a message instead of running for hours, and advance()
//! refuses such a period (ArgumentError) when called directly.
inline constexpr int kMaxSubstepsPerPeriod = 100000;

class Plant {
 public:
  virtual ~Plant() = default;

  //! The true robot (it may differ from the controllers' model).
  virtual const model::RobotModel& model() const = 0;

  //! Sets the platform state; a plant with cables also puts them (and its winches) in static
  //! equilibrium there, holding the platform's weight.
  virtual void set_state(const model::PlatformPose& pose, const TwistVector& twist) = 0;
  virtual const model::PlatformPose& pose() const = 0;
  virtual const TwistVector& twist() const = 0;  //!< [ṗ; ω_world], reference point

  //! One control period [t, t + period): at least `substeps` equal integration steps (a plant
  //! with stiff modes takes more, see substeps_for), `input` held (zero-order hold), the
  //! disturbance wrench evaluated at each step's midpoint and held over that step. Allocates
  //! nothing.
  virtual void advance(double t, double period, int substeps, const VectorX& input,
                       const std::vector<Disturbance>& disturbances) = 0;

  //! The number of integration steps advance() takes for this period and request.
  virtual int substeps_for(double period, int requested) const {
    (void)period;
    return requested;
  }

  //! The poll advance() asks during long integrations (nullptr: none). Not owned.
  void set_substep_poll(SubstepPoll* poll) { substep_poll_ = poll; }
  SubstepPoll* substep_poll() const { return substep_poll_; }

  //! True when the whole state is finite.
  virtual bool state_is_finite() const = 0;

  //! Tension in each cable where it pulls on the platform, N, at the current state; empty when
  //! the cables are rigid (the input tensions are then exactly what acts).
  virtual const VectorX& cable_tensions() const { return no_values_; }

  //! Each cable's sag (its largest distance from its chord, m) when the cables have mass; empty
  //! otherwise.
  virtual const VectorX& cable_sags() const { return no_values_; }

  //! Winch encoders (empty when the plant has no winches): the change of each cable's paid-out
  //! length since set_state (m, + = paid out) and its rate (m/s), from the drum angles.
  virtual const VectorX& encoder_length_changes() const { return no_values_; }
  virtual const VectorX& encoder_length_change_rates() const { return no_values_; }

 protected:
  //! For advance(): before integration step `substep`, asks the poll on every kSubstepsPerPoll-th.
  void poll_before_substep(int substep) const {
    if ((substep & (kSubstepsPerPoll - 1)) == 0 && substep > 0 && substep_poll_ != nullptr)
      substep_poll_->poll();
  }

 private:
  VectorX no_values_;
  SubstepPoll* substep_poll_ = nullptr;
};

}  // namespace cdpr::sim
