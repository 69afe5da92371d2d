// `cdpr robot-sim` (the scenario's plant in real time over UDP) — the runtime layer does the work.
#include "cdpr/runtime/robot_sim.hpp"

#include <cstdio>
#include <filesystem>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "commands.hpp"

namespace cdpr::cli {

namespace {
void log_line(const char* line) { std::fprintf(stderr, "%s\n", line); }
}  // namespace

int run_robot_sim(const RobotSimArgs& args) {
  const io::Scenario scenario = io::load_scenario(args.scenario);
  const sockaddr_in listen = runtime::parse_udp_address(args.listen, "--listen");
  if (!(args.startup_timeout > 0.0))
    throw InputError("--startup-timeout", format_number(args.startup_timeout), "a time > 0 s");
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw Error(args.out + ": cannot create the output folder (" + ec.message() + ")");
  for (const char* stale : {"timeseries.csv", "metrics.json"})
    std::filesystem::remove(std::filesystem::path(args.out) / stale, ec);
  runtime::UdpSocket socket;
  socket.bind(listen);
  runtime::RobotSimSettings settings;
  settings.startup_timeout = args.startup_timeout;
  const runtime::RobotSimReport report =
      runtime::run_robot_sim(scenario, socket, settings, log_line);
  io::write_run(args.out, report.run);
  const sim::Metrics& m = report.run.metrics;
  if (!args.quiet)
    std::fprintf(stderr,
                 "robot-sim: %zu samples, %lld commands missed, %lld late, %lld stalls; max "
                 "e_trans %.3f mm, rms %.3f mm -> %s\n",
                 report.run.result.record.size(), report.missed_commands, report.late_commands,
                 report.stalls, 1e3 * m.max_translation_error, 1e3 * m.rms_translation_error,
                 args.out.c_str());
  if (report.run.result.status != sim::SimulationStatus::completed) {
    std::fprintf(stderr, "cdpr: %s: robot-sim stopped at t = %g s: %s (partial results in %s)\n",
                 args.scenario.c_str(), report.run.result.stop_time,
                 report.run.result.message.c_str(), args.out.c_str());
    return kExitDiverged;
  }
  return kExitOk;
}

}  // namespace cdpr::cli
