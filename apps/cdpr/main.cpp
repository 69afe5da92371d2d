// cdpr: command-line front end. Thin by design: parse, call the library, print one line on error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cdpr/core/error.hpp"
#include "cdpr/io/controller_registry.hpp"
#include "cdpr/sim/run_warnings.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/sim/tick_observer.hpp"
#include "commands.hpp"

void cdpr::cli::print_progress(const cdpr::sim::SimulationProgress& p) {
  if (p.wall_seconds < 2.0) return;  // short runs would only add noise
  std::fprintf(stderr, "[cdpr] %.*s: %3.0f %% (t = %.2f of %.2f s, %.1f s wall)\n",
               static_cast<int>(p.controller.size()), p.controller.data(), 100.0 * p.fraction,
               p.time, p.duration, p.wall_seconds);
}

void cdpr::cli::print_run_warnings(const std::string& scenario_file, const std::string& controller,
                                   const cdpr::sim::Metrics& metrics,
                                   const cdpr::sim::SimulationConfig& config) {
  for (const std::string& line : cdpr::sim::run_warnings(metrics, config))
    std::fprintf(stderr, "cdpr: warning: %s: %s: %s\n", scenario_file.c_str(), controller.c_str(),
                 line.c_str());
}

int main(int argc, char** argv) {
  using namespace cdpr::cli;
  CLI::App app{"cdpr: model, simulate and control cable-driven parallel robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cdpr " CDPR_VERSION);  // the CMake project version

  InspectArgs inspect;
  auto* cmd_inspect =
      app.add_subcommand("inspect", "Print lengths, W, M, g and static tensions at a pose (JSON)");
  cmd_inspect->add_option("robot", inspect.robot, "robot file (YAML)")->required();
  cmd_inspect->add_option("--pose", inspect.pose, "X Y Z ROLL PITCH YAW (m, rad)")
      ->required()
      ->expected(6);
  cmd_inspect->add_option("--sag", inspect.sag_mass_per_length,
                          "static tensions with sagging cables of this mass per length (kg/m)");
  cmd_inspect->add_option("--stiffness", inspect.sag_stiffness,
                          "with --sag: the cables' EA (N; default inextensible)");
  cmd_inspect->add_option("--plant", inspect.plant,
                          "scenario whose plant's winches give cable_drum_modes_hz (and, with "
                          "profile: as_built, the MPC rule's choices)");

  SimulateArgs simulate;
  auto* cmd_sim =
      app.add_subcommand("simulate", "Run one closed loop; write timeseries.csv and metrics.json");
  cmd_sim->add_option("scenario", simulate.scenario, "scenario file (YAML)")->required();
  cmd_sim
      ->add_option("--controller", simulate.controller,
                   "one of " + cdpr::io::controller_names_text())
      ->required();
  cmd_sim->add_option("--out", simulate.out, "output folder")->required();
  cmd_sim->add_option("--dump-qp", simulate.dump_qp, "write every MPC QP to this JSON Lines file");
  cmd_sim->add_option("--dump-from", simulate.dump_from, "first time of the QP dump (s)");
  cmd_sim->add_option("--dump-to", simulate.dump_to, "last time of the QP dump (s)");
  cmd_sim->add_flag("--quiet", simulate.quiet, "no progress on stderr");
  cmd_sim->add_flag("--force", simulate.force, "run even if the pre-flight check refuses the task");
  bool sim_no_replay = false;
  cmd_sim->add_flag("--no-replay", sim_no_replay, "do not write replay.html (the 3D replay page)");

  CompareArgs compare;
  auto* cmd_cmp =
      app.add_subcommand("compare", "Run every controller of a scenario; write the study");
  cmd_cmp->add_option("scenario", compare.scenario, "scenario file (YAML)")->required();
  cmd_cmp->add_option("--out", compare.out, "output folder")->required();
  cmd_cmp->add_option("--controllers", compare.controllers,
                      "subset to run (default: all configured)");
  cmd_cmp->add_flag("--quiet", compare.quiet, "no progress on stderr");
  cmd_cmp->add_flag("--force", compare.force, "run even if the pre-flight check refuses the task");
  bool no_figures = false;
  cmd_cmp->add_flag("--no-figures", no_figures,
                    "skip the figures and report.md (runs, metrics.csv, scenario.json only)");

  WorkspaceArgs workspace;
  auto* cmd_ws = app.add_subcommand(
      "workspace", "Wrench-feasible workspace and capacity margin on a grid of poses");
  cmd_ws->add_option("robot", workspace.robot, "robot file (YAML)")->required();
  cmd_ws->add_option("--box", workspace.box, "XMIN XMAX YMIN YMAX ZMIN ZMAX (m)")
      ->required()
      ->expected(6);
  cmd_ws->add_option("--step", workspace.step, "grid step of the positions (m)")->required();
  cmd_ws->add_option("--orientation", workspace.orientation, "ROLL PITCH YAW (rad), default 0 0 0")
      ->expected(3);
  cmd_ws
      ->add_option("--orientation-box", workspace.orientation_box,
                   "RMIN RMAX PMIN PMAX YMIN YMAX (rad): a grid of orientations instead")
      ->expected(6);
  cmd_ws->add_option("--angle-step", workspace.angle_step, "grid step of --orientation-box (rad)");
  cmd_ws
      ->add_option("--external-wrench-min", workspace.external_wrench_min,
                   "FX FY FZ MX MY MZ (N, N m): the box of external wrenches to resist")
      ->expected(6);
  cmd_ws
      ->add_option("--external-wrench-max", workspace.external_wrench_max,
                   "FX FY FZ MX MY MZ (N, N m)")
      ->expected(6);
  cmd_ws->add_option("--moment-length", workspace.moment_length,
                     "moments are divided by it (m), default 1");
  cmd_ws->add_option("--clearance", workspace.clearance,
                     "m: a pose counts as feasible only if no two cables come closer (adds the "
                     "min_cable_clearance column)");
  cmd_ws->add_option("--threads", workspace.threads, "threads (0: all cores)");
  cmd_ws->add_option("--out", workspace.out, "output folder")->required();
  cmd_ws->add_flag("--quiet", workspace.quiet, "no summary line on stderr");
  bool ws_no_figures = false;
  cmd_ws->add_flag("--no-figures", ws_no_figures,
                   "skip the figures (CSV, summary and report only)");

  ImportCasprArgs import_caspr;
  auto* cmd_import =
      app.add_subcommand("import", "Make a cdpr robot file from another tool's model");
  cmd_import->require_subcommand(1);
  auto* cmd_caspr = cmd_import->add_subcommand(
      "caspr", "From a CASPR model (one rigid body): BODIES.xml CABLES.xml");
  cmd_caspr->add_option("bodies", import_caspr.bodies, "CASPR bodies file (XML)")->required();
  cmd_caspr->add_option("cables", import_caspr.cables, "CASPR cables file (XML)")->required();
  cmd_caspr->add_option("--out", import_caspr.out, "robot file to write (YAML)")->required();
  cmd_caspr->add_option("--cable-set", import_caspr.cable_set,
                        "cable set id (default: the file's default_cable_set)");
  cmd_caspr->add_option("--tension-min", import_caspr.tension_min,
                        "N: every cable's lower tension limit (CASPR's force_min 0 leaves elastic "
                        "cables slack)");
  bool cmp_no_replay = false;
  cmd_cmp->add_flag("--no-replay", cmp_no_replay, "do not write replay.html (the 3D replay page)");

  LadderArgs ladder;
  auto* cmd_ladder = app.add_subcommand(
      "ladder", "Run the controllers up the ladder ideal, +delay, +noise, +winches, +model error");
  cmd_ladder->add_option("scenarios", ladder.scenarios, "scenario files (YAML)")->required();
  cmd_ladder->add_option("--out", ladder.out, "output folder")->required();
  cmd_ladder->add_option("--controllers", ladder.controllers,
                         "subset to run (default: all configured)");
  cmd_ladder->add_option("--rungs", ladder.rungs,
                         "the rungs' rules (YAML, e.g. a copy of scenarios/ladder_rungs.yaml)");
  cmd_ladder->add_flag("--quiet", ladder.quiet, "no progress on stderr");
  cmd_ladder->add_flag("--force", ladder.force, "run even if the pre-flight check refuses a task");
  bool ladder_no_figures = false;
  cmd_ladder->add_flag("--no-figures", ladder_no_figures, "skip the figure and report.md");

  PredictionArgs prediction;
  auto* cmd_pred = app.add_subcommand(
      "prediction",
      "The MPC's open-loop prediction error (LTI and LTV models) against the nonlinear plant");
  cmd_pred->add_option("scenario", prediction.scenario, "scenario file (YAML) with an MPC")
      ->required();
  cmd_pred->add_option("--out", prediction.out, "output folder")->required();
  cmd_pred->add_option("--every", prediction.every,
                       "one sample every K control steps (default 10)");
  cmd_pred->add_option("--sweep", prediction.sweep,
                       "a second scenario whose run maps the error over the workspace");
  cmd_pred->add_flag("--quiet", prediction.quiet, "no progress on stderr");
  cmd_pred->add_flag("--force", prediction.force,
                     "run even if the pre-flight check refuses a task");
  bool pred_no_figures = false;
  cmd_pred->add_flag("--no-figures", pred_no_figures,
                     "skip the figures (CSV, summary and report only)");

  CampaignArgs campaign;
  auto* cmd_campaign = app.add_subcommand(
      "campaign", "Many closed loops (Monte Carlo, sweeps): runs.csv, summary.md, figures");
  cmd_campaign->add_option("campaign", campaign.campaign, "campaign file (YAML)")->required();
  cmd_campaign->add_option("--out", campaign.out, "output folder")->required();
  cmd_campaign->add_option("--jobs", campaign.jobs, "threads (default: every core; 1 per MPI rank)")
      ->check(CLI::PositiveNumber);
  cmd_campaign->add_flag("--resume", campaign.resume, "run only what an interrupted campaign left");
  cmd_campaign->add_option("--shard", campaign.shard, "I/K: only the I-th of K disjoint parts");
  cmd_campaign->add_option("--run", campaign.run, "only run K, with its full outputs in --out")
      ->check(CLI::NonNegativeNumber);
  cmd_campaign->add_flag("--quiet", campaign.quiet, "no progress on stderr");
  cmd_campaign->add_flag("--force", campaign.force,
                         "run even the runs the pre-flight check refuses (else status refused)");
  bool campaign_no_figures = false;
  cmd_campaign->add_flag("--no-figures", campaign_no_figures, "skip summary.md and the figures");

  FkArgs fk;
  CLI::App* cmd_fk = add_fk_command(app, fk);
  CalibrateArgs calibrate;
  CLI::App* cmd_calibrate = add_calibrate_command(app, calibrate);
  RunArgs realtime;
  auto* cmd_run = app.add_subcommand(
      "run", "Run one controller in real time against a robot over UDP; write realtime.json");
  cmd_run->add_option("scenario", realtime.scenario, "scenario file (YAML)")->required();
  cmd_run
      ->add_option("--controller", realtime.controller,
                   "one of " + cdpr::io::controller_names_text())
      ->required();
  cmd_run->add_option("--robot", realtime.robot, "the robot, udp://HOST:PORT")->required();
  cmd_run->add_option("--out", realtime.out, "output folder")->required();
  cmd_run->add_option("--max-missed-periods", realtime.max_missed_periods,
                      "k: periods without a measurement before the safe stop (default 10)");
  cmd_run->add_option("--startup-timeout", realtime.startup_timeout,
                      "s to wait for the robot's first measurement (default 30)");
  cmd_run->add_flag("--quiet", realtime.quiet, "no summary line on stderr");

  RobotSimArgs robot_sim;
  auto* cmd_robot_sim = app.add_subcommand(
      "robot-sim", "The scenario's plant in real time over UDP (the robot end of `cdpr run`)");
  cmd_robot_sim->add_option("scenario", robot_sim.scenario, "scenario file (YAML)")->required();
  cmd_robot_sim->add_option("--listen", robot_sim.listen, "udp://HOST:PORT to listen on")
      ->required();
  cmd_robot_sim->add_option("--out", robot_sim.out, "output folder")->required();
  cmd_robot_sim->add_option("--startup-timeout", robot_sim.startup_timeout,
                            "s to wait for a controller (default 60)");
  cmd_robot_sim->add_flag("--quiet", robot_sim.quiet, "no summary line on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A bad argument is a bad input like a bad file: one line, exit 2.
    std::fprintf(stderr, "cdpr: %s (see cdpr --help)\n", e.what());
    return kExitBadInput;
  }
  compare.figures = !no_figures;
  workspace.figures = !ws_no_figures;
  simulate.replay = !sim_no_replay;
  compare.replay = !cmp_no_replay;
  ladder.figures = !ladder_no_figures;
  campaign.figures = !campaign_no_figures;
  prediction.figures = !pred_no_figures;
  try {
    if (*cmd_inspect) return run_inspect(inspect);
    if (*cmd_sim) return run_simulate(simulate);
    if (*cmd_cmp) return run_compare(compare);
    if (*cmd_ws) return run_workspace(workspace);
    if (*cmd_caspr) return run_import_caspr(import_caspr);
    if (*cmd_ladder) return run_ladder(ladder);
    if (*cmd_campaign) return run_campaign(campaign);
    if (*cmd_pred) return run_prediction(prediction);
    if (*cmd_fk) return run_fk(fk);
    if (*cmd_calibrate) return run_calibrate(calibrate);
    if (*cmd_run) return run_realtime(realtime);
    if (*cmd_robot_sim) return run_robot_sim(robot_sim);
  } catch (const cdpr::InputError& e) {
    std::fprintf(stderr, "cdpr: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdpr: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitFailure;
}
