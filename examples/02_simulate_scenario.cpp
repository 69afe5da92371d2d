// One closed loop through the library API, exactly what `cdpr simulate` runs.
//   02_simulate_scenario scenarios/paper_disturbance.yaml smc
#include <cdpr/core/error.hpp>
#include <cdpr/io/scenario_file.hpp>
#include <cdpr/io/study.hpp>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: 02_simulate_scenario SCENARIO.yaml pid_plus|smc|mpc\n";
    return 2;
  }
  try {
    const cdpr::io::Scenario scenario = cdpr::io::load_scenario(argv[1]);
    const cdpr::io::RunOutput run = cdpr::io::run_scenario(scenario, argv[2]);
    std::cout << argv[2] << ": " << run.result.record.size() << " samples, max translation error "
              << run.metrics.max_translation_error * 1e3 << " mm, max tension "
              << run.metrics.max_tension << " N, status "
              << cdpr::sim::to_string(run.result.status) << "\n";
  } catch (const cdpr::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
