// cdpr calibrate: anchors and length offsets from lengths measured at many poses
// (docs/kinematics.md, "Calibration").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "cdpr/analysis/calibration.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/calibration_file.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/robot_file_writer.hpp"
#include "commands.hpp"

namespace cdpr::cli {

CLI::App* add_calibrate_command(CLI::App& app, CalibrateArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Estimate the anchors and length offsets from lengths measured at many poses (JSON summary)");
  cmd->add_option("robot", args.robot, "nominal robot file (YAML)")->required();
  cmd->add_option("measurements", args.measurements,
                  "measurements (CSV): [x,y,z,roll,pitch,yaw,]l_1,...,l_m")
      ->required();
  cmd->add_option("--out", args.out, "calibrated robot file to write (YAML)")->required();
  cmd->add_option("--length-noise", args.length_noise,
                  "length noise sigma (m) for the sigmas (default: from the residuals)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-offsets", args.no_offsets,
                "keep the length offsets of the robot file (estimate the anchors only)");
  return cmd;
}

int run_calibrate(const CalibrateArgs& args) {
  const model::RobotModel nominal = io::load_robot(args.robot);
  const analysis::CalibrationMeasurements data =
      io::load_calibration_csv(args.measurements, nominal.num_cables());
  analysis::CalibrationSettings settings;
  settings.estimate_offsets = !args.no_offsets;
  settings.length_noise = args.length_noise;
  analysis::CalibrationResult result;
  try {
    result = analysis::calibrate(nominal, data, settings);
  } catch (const InputError& e) {
    throw e.in_file(args.measurements);
  }
  const std::string comment = "Calibrated by `cdpr calibrate` from " +
                              std::filesystem::path(args.measurements).filename().string() + " (" +
                              std::to_string(data.lengths.rows()) + " poses, " +
                              (result.poses_known ? "known" : "estimated") + ") on " +
                              std::filesystem::path(args.robot).filename().string() +
                              ".\nRMS length residual " +
                              format_number(result.rms_residual_before) + " m before, " +
                              format_number(result.rms_residual_after) + " m after.";
  const std::string text = io::robot_file_yaml(result.robot, comment);
  (void)io::parse_robot_description(text, args.out);  // what is written must load as it is
  io::write_file_atomic(args.out, text);
  std::printf("%s\n", io::calibration_summary_json(result).c_str());
  for (const std::string& warning : result.warnings)
    std::fprintf(stderr, "cdpr: warning: %s: %s\n", args.measurements.c_str(), warning.c_str());
  return kExitOk;
}

}  // namespace cdpr::cli
