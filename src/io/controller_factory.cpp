#include <memory>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"

namespace cdpr::io {

std::unique_ptr<control::Controller> make_controller(const Scenario& scenario,
                                                     const std::string& name) {
  const double period = scenario.simulation.control_period;
  auto missing = [&] {
    return InputError("controllers." + name, "nothing", "a configuration for this controller",
                      scenario.path);
  };
  if (name == "pid_plus") {
    if (!scenario.pid_plus) throw missing();
    return std::make_unique<control::PidPlusController>(scenario.robot, *scenario.pid_plus, period,
                                                        scenario.tension);
  }
  if (name == "smc") {
    if (!scenario.smc) throw missing();
    return std::make_unique<control::SlidingModeController>(scenario.robot, *scenario.smc,
                                                            scenario.tension);
  }
  if (name == "mpc") {
    if (!scenario.mpc) throw missing();
    return std::make_unique<control::MpcController>(scenario.robot, *scenario.mpc, period);
  }
  throw InputError("--controller", name, "one of pid_plus, smc, mpc");
}

}  // namespace cdpr::io
