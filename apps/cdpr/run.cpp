// `cdpr run` (the controller in real time over UDP) — the runtime layer does the work.
#include <cstdio>
#include <filesystem>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/runtime/controller_runner.hpp"
#include "commands.hpp"

namespace cdpr::cli {

namespace {
void log_line(const char* line) { std::fprintf(stderr, "%s\n", line); }
}  // namespace

int run_realtime(const RunArgs& args) {
  const io::Scenario scenario = io::load_scenario(args.scenario);
  std::unique_ptr<control::Controller> controller = io::make_controller(scenario, args.controller);
  const sockaddr_in robot = runtime::parse_udp_address(args.robot, "--robot");
  if (args.max_missed_periods < 1)
    throw InputError("--max-missed-periods", std::to_string(args.max_missed_periods),
                     "an integer >= 1");
  if (!(args.startup_timeout > 0.0))
    throw InputError("--startup-timeout", format_number(args.startup_timeout), "a time > 0 s");
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw Error(args.out + ": cannot create the output folder (" + ec.message() + ")");
  const std::string report_path = (std::filesystem::path(args.out) / "realtime.json").string();
  std::filesystem::remove(report_path, ec);  // an earlier run's report must not pass for this one

  const auto reference = scenario.make_reference();
  runtime::ControlCycle cycle(*controller, *reference, scenario.robot, scenario.simulation);
  runtime::RunnerSettings settings;
  settings.max_missed_periods = args.max_missed_periods;
  settings.startup_timeout = args.startup_timeout;
  // The stop ramp decelerates no harder than the scenario's own trajectory accelerates.
  // (waypoint and CSV references leave the default 0.3 m/s² when the block gives none).
  if (scenario.trajectory.limits.max_acceleration > 0.0)
    settings.safe_stop.max_deceleration = scenario.trajectory.limits.max_acceleration;
  runtime::UdpSocket socket;
  sockaddr_in any{};
  any.sin_family = AF_INET;
  socket.bind(any);
  const runtime::RealtimeReport report = runtime::run_controller(
      cycle, socket, robot, settings, scenario.robot, scenario.tension, log_line);
  io::write_file_atomic(report_path, runtime::realtime_json(report, args.controller, args.robot));
  if (report.safe_stopped) {
    std::fprintf(stderr, "cdpr: %s\n", report.stop_reason.c_str());
    return kExitSafeStop;
  }
  if (!args.quiet)
    std::fprintf(stderr,
                 "%s: %lld periods, %lld deadline misses, %lld lost and %lld late packets, "
                 "compute %.0f/%.0f/%.0f us, jitter %.0f/%.0f/%.0f us (median/p99/max) -> %s\n",
                 args.controller.c_str(), report.periods, report.deadline_misses,
                 report.lost_packets, report.late_packets, report.compute_us.median,
                 report.compute_us.p99, report.compute_us.max, report.jitter_us.median,
                 report.jitter_us.p99, report.jitter_us.max, report_path.c_str());
  return kExitOk;
}

}  // namespace cdpr::cli
