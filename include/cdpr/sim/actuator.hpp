#pragma once
//! The actuation stage of the loop: the controller's tension command → the plant's input.
#include "cdpr/core/types.hpp"

namespace cdpr::sim {

class Actuator {
 public:
  virtual ~Actuator() = default;
  //! The plant input (sized like the command) for a command τ_cmd (N). Allocates nothing once
  //! `input` has the command's size.
  virtual void apply(const VectorX& command, VectorX& input) = 0;
};

//! Rigid cables driven in tension: the command is what acts (today's loop).
class IdealActuator final : public Actuator {
 public:
  void apply(const VectorX& command, VectorX& input) override { input = command; }
};

//! A winch drive in torque mode: motor torque u_i = clamp(r·τ_cmd,i, ±max_torque) (N·m) on a
//! drum of radius r. Friction is not compensated: it is the drum's (ElasticPlant).
class WinchDrive final : public Actuator {
 public:
  WinchDrive(double drum_radius, double max_torque);  //!< m, N·m; both > 0 (else ArgumentError)
  void apply(const VectorX& command, VectorX& input) override;

 private:
  double drum_radius_, max_torque_;
};

}  // namespace cdpr::sim
