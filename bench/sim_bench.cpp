// Closed-loop costs on the paper scenario: one plant period (10 RKMK4 sub-steps), one PID+ and one
// SMC step (wrench + tension distribution), and a whole simulate() run per controller.
#include <benchmark/benchmark.h>

#include <memory>

#include "cdpr/io/ladder.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/sim/simulation.hpp"

namespace {

using namespace cdpr;

const io::Scenario& paper_scenario() {
  static const io::Scenario scenario =
      io::load_scenario(std::string(CDPR_SOURCE_DIR) + "/scenarios/paper_disturbance.yaml");
  return scenario;
}

void BM_PlantPeriod(benchmark::State& state) {
  const io::Scenario& scenario = paper_scenario();
  sim::RigidPlant plant(*scenario.robot);
  plant.set_state(model::PlatformPose::from_vector(scenario.trajectory.start), TwistVector::Zero());
  const VectorX tensions = VectorX::Constant(scenario.robot->num_cables(), 1500.0);
  const std::vector<sim::Disturbance> none;
  const int substeps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    plant.advance(0.0, scenario.simulation.control_period, substeps, tensions, none);
    benchmark::DoNotOptimize(plant.twist().data());
  }
}
BENCHMARK(BM_PlantPeriod)->Arg(1)->Arg(10);

void BM_ControllerStep(benchmark::State& state, const char* name) {
  const io::Scenario& scenario = paper_scenario();
  const std::unique_ptr<control::Controller> controller = io::make_controller(scenario, name);
  const trajectory::LineTrajectory reference(scenario.trajectory);
  const trajectory::TrajectorySample start = reference.sample(0.0);
  controller->reset(
      0.0, control::make_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero()),
      reference);
  // Slightly off the reference mid-motion, so every term of the control law is active.
  const double t = 1.0;
  const trajectory::TrajectorySample s = reference.sample(t);
  const control::PlatformState measured = control::make_state(
      {s.pose.head<3>() + Vector3(1e-3, -5e-4, 2e-4), s.rotation}, 0.95 * s.velocity);
  VectorX tensions = VectorX::Zero(scenario.robot->num_cables());
  control::ControlDiagnostics diagnostics;
  for (auto _ : state) {
    controller->step(t, measured, reference, tensions, diagnostics);
    benchmark::DoNotOptimize(tensions.data());
  }
}
BENCHMARK_CAPTURE(BM_ControllerStep, pid_plus, "pid_plus");
BENCHMARK_CAPTURE(BM_ControllerStep, smc, "smc");

void BM_SimulatePaperScenario(benchmark::State& state, const char* name) {
  const io::Scenario& scenario = paper_scenario();
  const trajectory::LineTrajectory reference(scenario.trajectory);
  for (auto _ : state) {
    const std::unique_ptr<control::Controller> controller = io::make_controller(scenario, name);
    const sim::SimulationResult result =
        sim::simulate(*scenario.robot, reference, *controller, scenario.simulation);
    benchmark::DoNotOptimize(result.record.time.data());
  }
}
BENCHMARK_CAPTURE(BM_SimulatePaperScenario, pid_plus, "pid_plus")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulatePaperScenario, smc, "smc")->Unit(benchmark::kMillisecond);

// The plant's cost per simulated second on each rung of the ladder (docs/performance.md): the
// rung's loop stages hold the stand-in at its start pose for 1000 control periods per iteration.
void BM_PlantSimulatedSecond(benchmark::State& state) {
  const io::Scenario& base = paper_scenario();
  const std::vector<io::LadderRung> rungs = io::ladder_rungs(base);
  const io::LadderRung& rung = rungs[static_cast<std::size_t>(state.range(0))];
  sim::RobotAsBuilt robot(*rung.scenario.plant, rung.scenario.robot,
                          base.simulation.control_period);
  sim::Loop& loop = robot.loop();
  const double period = base.simulation.control_period;
  const model::PlatformPose start = model::PlatformPose::from_vector(base.trajectory.start);
  loop.plant->set_state(start, TwistVector::Zero());
  // The command that holds the true platform: the plant's own cable tensions at rest (elastic), or
  // the static tensions (rigid: any admissible constant command costs the same).
  const VectorX command = loop.plant->cable_tensions().size() > 0
                              ? VectorX(loop.plant->cable_tensions())
                              : VectorX::Constant(base.robot->num_cables(), 1500.0);
  VectorX input;
  control::PlatformState measured;
  loop.sensor->reset(0.0, *loop.plant, measured);
  const std::vector<sim::Disturbance> none;
  for (auto _ : state) {
    loop.plant->set_state(start, TwistVector::Zero());
    for (int k = 0; k < 1000; ++k) {
      loop.sensor->measure(k * period, *loop.plant, measured);
      loop.actuator->apply(command, input);
      loop.plant->advance(k * period, period, base.simulation.substeps, input, none);
    }
    benchmark::DoNotOptimize(measured.pose.position_world.data());
  }
  state.SetLabel(rung.name + ", " +
                 std::to_string(loop.plant->substeps_for(period, base.simulation.substeps)) +
                 " sub-steps/period");
}
BENCHMARK(BM_PlantSimulatedSecond)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
