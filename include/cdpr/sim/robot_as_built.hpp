#pragma once
//! The scenario's `plant`: what makes the simulated robot differ from the ideal loop, and the
//! loop stages built from it (docs/plant.md).
#include <cstdint>
#include <memory>
#include <optional>

#include "cdpr/model/robot_model.hpp"
#include "cdpr/sim/actuator.hpp"
#include "cdpr/sim/elastic_plant.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/sim/simulation.hpp"

namespace cdpr::sim {

//! The true robot = the base robot changed so (`plant.perturb`).
struct RobotPerturbation {
  double mass_scale = 1.0;              //!< × mass
  Vector3 com_shift = Vector3::Zero();  //!< m, platform frame, added to the CoM
  double inertia_scale = 1.0;           //!< × inertia about the CoM
  double anchor_noise = 0.0;            //!< m, σ of an independent offset per anchor coordinate
  //! The true actuators against the nominal `plant.cables` / `plant.winches` the controllers know
  //! (a datasheet): × EA, × the drums' inertia, × both frictions (each > 0, default 1).
  double cable_stiffness_scale = 1.0;
  double winch_inertia_scale = 1.0;
  double friction_scale = 1.0;
};

struct PlantSettings {
  //! The true robot before perturbation (`plant.robot`); empty: the controllers' robot.
  std::shared_ptr<const model::RobotModel> robot;
  std::optional<RobotPerturbation> perturb;
  std::optional<CableSettings> cables;  //!< with winches: an ElasticPlant
  std::optional<WinchSettings> winches;
  //! a NoisySensor, or with source encoders an EncoderSensor (else exact)
  std::optional<SensingSettings> sensing;
  int delay_steps = 0;
  std::uint64_t seed = 0;
};

//! `base` perturbed, the anchor offsets drawn from the seed's perturbation stream. Throws
//! cdpr::InputError (through RobotModel) when the result is not a valid robot.
model::RobotModel perturbed_robot(const model::RobotModel& base, const RobotPerturbation& perturb,
                                  std::uint64_t seed);

//! Every stage of one run's loop, owned together (the Loop refers into it).
class RobotAsBuilt {
 public:
  //! `controllers_robot`: the scenario's robot (the true one when the plant names none).
  RobotAsBuilt(const PlantSettings& settings,
               std::shared_ptr<const model::RobotModel> controllers_robot, double control_period);
  RobotAsBuilt(const RobotAsBuilt&) = delete;
  RobotAsBuilt& operator=(const RobotAsBuilt&) = delete;

  Loop& loop() { return loop_; }
  const model::RobotModel& true_robot() const { return *true_robot_; }
  bool has_cables() const { return elastic_ != nullptr; }

 private:
  std::shared_ptr<const model::RobotModel> true_robot_;
  std::shared_ptr<const model::RobotModel> controllers_robot_;  //!< set for encoder sensing
  std::unique_ptr<Plant> plant_;
  ElasticPlant* elastic_ = nullptr;
  std::unique_ptr<Actuator> actuator_;
  std::unique_ptr<Sensor> sensor_;
  Loop loop_;
};

}  // namespace cdpr::sim
