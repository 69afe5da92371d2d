#include "cdpr/sim/robot_as_built.hpp"

#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/sim/encoder_sensor.hpp"
#include "cdpr/sim/random_source.hpp"
#include "cdpr/sim/rigid_plant.hpp"

namespace cdpr::sim {

model::RobotModel perturbed_robot(const model::RobotModel& base, const RobotPerturbation& perturb,
                                  std::uint64_t seed) {
  model::RobotDescription d = base.description();
  d.mass *= perturb.mass_scale;
  d.com_platform += perturb.com_shift;
  d.inertia_com_platform *= perturb.inertia_scale;
  if (perturb.anchor_noise > 0.0) {
    std::mt19937_64 generator = stage_generator(seed, RandomStage::perturbation);
    std::normal_distribution<double> normal(0.0, perturb.anchor_noise);
    for (model::CableDescription& c : d.cables)
      for (int j = 0; j < 3; ++j) c.anchor_world[j] += normal(generator);
  }
  return model::RobotModel(std::move(d));
}

RobotAsBuilt::RobotAsBuilt(const PlantSettings& settings,
                           std::shared_ptr<const model::RobotModel> controllers_robot,
                           double control_period) {
  const std::shared_ptr<const model::RobotModel>& base =
      settings.robot ? settings.robot : controllers_robot;
  if (!base) throw ArgumentError("RobotAsBuilt: no robot");
  true_robot_ = settings.perturb ? std::make_shared<const model::RobotModel>(
                                       perturbed_robot(*base, *settings.perturb, settings.seed))
                                 : base;
  if (settings.cables.has_value() != settings.winches.has_value())
    throw ArgumentError("RobotAsBuilt: elastic cables and winches go together");
  if (settings.cables) {
    // The truth: the nominal actuators scaled by the perturbation (the controllers keep the
    // nominal values).
    CableSettings cables = *settings.cables;
    WinchSettings winches = *settings.winches;
    if (settings.perturb) {
      cables.stiffness *= settings.perturb->cable_stiffness_scale;
      winches.inertia *= settings.perturb->winch_inertia_scale;
      winches.viscous_friction *= settings.perturb->friction_scale;
      winches.coulomb_friction *= settings.perturb->friction_scale;
    }
    auto elastic = std::make_unique<ElasticPlant>(*true_robot_, cables, winches);
    elastic_ = elastic.get();
    plant_ = std::move(elastic);
    actuator_ =
        std::make_unique<WinchDrive>(settings.winches->drum_radius, settings.winches->max_torque);
  } else {
    plant_ = std::make_unique<RigidPlant>(*true_robot_);
    actuator_ = std::make_unique<IdealActuator>();
  }
  if (settings.sensing && settings.sensing->source == MeasurementSource::encoders) {
    if (settings.cables)
      throw ArgumentError(
          "RobotAsBuilt: encoder sensing runs on rigid plants only so far (docs/kinematics.md)");
    if (!controllers_robot)
      throw ArgumentError("RobotAsBuilt: encoder sensing needs the controllers' robot");
    controllers_robot_ = controllers_robot;  // the FK's model: kept alive with the sensor
    sensor_ =
        std::make_unique<EncoderSensor>(*controllers_robot_, *settings.sensing, control_period,
                                        stage_generator(settings.seed, RandomStage::sensing),
                                        settings.cables ? settings.cables->stiffness : VectorX());
  } else if (settings.sensing)
    sensor_ = std::make_unique<NoisySensor>(*settings.sensing, control_period,
                                            stage_generator(settings.seed, RandomStage::sensing));
  else
    sensor_ = std::make_unique<ExactSensor>();
  loop_ = Loop{plant_.get(), actuator_.get(), sensor_.get(), settings.delay_steps};
}

}  // namespace cdpr::sim
