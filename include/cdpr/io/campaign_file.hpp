#pragma once
//! Campaign files (YAML): a base scenario, controllers, a seed, samples and `vary` over dotted
//! paths into the scenario's YAML tree. Every run is a function of (campaign, run index) alone:
//! run_spec(k) names its controller, sample and values, variant_scenario_yaml(k) is its scenario.
//!
//! Numbering: run = (grid_index · samples + sample) · controllers + controller_index, where
//! grid_index enumerates the `values` lists with the last `vary` path fastest. The random draws
//! depend on (seed, sample, path) only, so every controller and every grid point of one sample
//! sees the same draws (common random numbers: differences between controllers are theirs).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cdpr::io {

enum class VaryKind { values, uniform, normal, choice };

struct VaryRule {
  std::string path;  //!< dotted path into the scenario ("plant.perturb.mass_scale")
  VaryKind kind = VaryKind::values;
  //! The options of `values`/`choice` as YAML text (one per option); for uniform [low, high],
  //! for normal [mean, standard deviation].
  std::vector<std::string> options_yaml;
  double a = 0.0, b = 0.0;
  int line = -1;  //!< 1-based line of the path in the campaign file (errors point at it)
};

struct RunSpec {
  std::size_t run = 0;
  std::string controller;
  std::size_t sample = 0;
  std::size_t grid_index = 0;
  //! One per VaryRule, as runs.csv shows it (lists: space-separated numbers).
  std::vector<std::string> values;
};

class Campaign {
 public:
  std::string path;           //!< the campaign file
  std::string scenario_path;  //!< the base scenario, resolved against the campaign's folder
  std::vector<std::string> controllers;
  std::uint64_t seed = 0;
  std::size_t samples = 1;
  std::vector<VaryRule> vary;
  //! Every file the base scenario and the grid points' scenarios name (robot, plant.robot,
  //! trajectory.csv), resolved, sorted, once each: part of identity().
  std::vector<std::string> referenced_files;
  //! Run what the pre-flight check (io::preflight_scenario) refuses (`cdpr campaign --force`);
  //! otherwise such a run is not simulated and its row has status `refused`.
  bool force_preflight = false;

  std::size_t grid_size() const;  //!< product of the `values` list lengths (1 without any)
  std::size_t run_count() const { return grid_size() * samples * controllers.size(); }

  //! Throws ArgumentError for run ≥ run_count().
  RunSpec run_spec(std::size_t run) const;
  //! The scenario of the run as YAML text: the base tree with every vary path set, and, when the
  //! base has a `plant` whose seed is not varied, plant.seed drawn from (seed, sample).
  //! `standalone`: every file reference (robot, plant.robot, trajectory.csv) made absolute, so
  //! the text works from any folder.
  std::string variant_scenario_yaml(std::size_t run, bool standalone = false) const;
  //! Folder against which the variant's relative paths (robot, plant.robot) resolve.
  std::string scenario_dir() const;

  //! What the campaign is, as canonical text: controllers, seed, samples, the vary rules, the
  //! base scenario's YAML tree (not its formatting or comments) and the contents of
  //! referenced_files. Two campaigns with the same identity have the same runs, row for row.
  //! Throws InputError when a referenced file can no longer be read.
  std::string identity() const;

  struct Tree;  // the parsed base scenario (yaml-cpp stays private to io)
  std::shared_ptr<const Tree> base;
};

//! Reads and validates the whole campaign before anything runs: keys, values, that every vary
//! path exists in the scenario (map keys may be new; list indices must exist) and that the
//! scenario of every grid point with every controller parses. Throws InputError (file, field,
//! value, expectation) on the first problem. At most kMaxCampaignRuns runs (checked before any
//! run list is built).
Campaign load_campaign(const std::string& path);

//! The largest campaign one folder holds: 1e7 runs (runs.csv of a few GB; its run lists and
//! bookkeeping stay below ~200 MB). A larger study is several campaign files (other seeds).
constexpr std::size_t kMaxCampaignRuns = 10000000;

//! The shortest decimal text that reads back as exactly `value`.
std::string shortest_number(double value);

}  // namespace cdpr::io
