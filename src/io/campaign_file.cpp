#include "cdpr/io/campaign_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;
using namespace detail;

struct Campaign::Tree {
  YAML::Node scenario;  // never modified: each variant works on a clone
  std::string dir;
};

std::string shortest_number(double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

namespace {

// splitmix64: a stateless, portable mix, so a draw is a function of its key alone.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The random stream of one (seed, sample, stream) key. Own transforms, not <random>'s
// distributions, whose outputs differ between standard libraries.
class DrawStream {
 public:
  DrawStream(std::uint64_t seed, std::uint64_t sample, std::uint64_t stream)
      : state_(mix(mix(mix(seed) ^ sample) ^ (stream + 0x51ed27ULL))) {}
  std::uint64_t next() { return state_ = mix(state_); }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {                                                        // Box–Muller
    const double u1 = 1.0 - unit();                                        // (0, 1]
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

constexpr std::uint64_t kPlantSeedStream = 0xffffffffULL;

// As runs.csv shows a value: a scalar's text, a list of scalars space-separated.
std::string cell_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  std::string out;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i) out += ' ';
      out += node[i].IsScalar() ? node[i].Scalar() : YAML::Dump(node[i]);
    }
    return out;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

std::string flow_yaml(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

// Sets `path` in `root` (a clone) to `value`. Map keys may be new (an absent optional block,
// e.g. plant.perturb); list items must exist. Returns an empty string, or what is wrong.
std::string set_path(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::vector<std::string> parts = split_path(path);
  YAML::Node node = root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& key = parts[i];
    if (key.empty()) return "an empty segment";
    const bool last = i + 1 == parts.size();
    YAML::Node child;
    if (node.IsSequence()) {
      if (!is_index(key) || std::stoul(key) >= node.size())
        return "'" + key + "' is not an index of the list " + (walked.empty() ? "" : walked) +
               " (" + std::to_string(node.size()) + " items)";
      child = node[std::stoul(key)];
    } else if (node.IsMap() || node.IsNull() || !node.IsDefined()) {
      if (!node.IsMap()) node = YAML::Node(YAML::NodeType::Map);
      child = node[key];
    } else {
      return "'" + walked + "' is a scalar, not a map or list";
    }
    if (last) {
      child = value;
      return {};
    }
    if (!child.IsDefined() || child.IsNull()) {
      child = YAML::Node(YAML::NodeType::Map);
    }
    walked += (walked.empty() ? "" : ".") + key;
    node.reset(child);
  }
  return {};
}

std::vector<std::string> read_options(const YAML::Node& list, const std::string& field,
                                      const std::string& file, std::size_t min_size) {
  if (!list.IsSequence() || list.size() < min_size)
    fail(list, field, "a list of at least " + std::to_string(min_size) + " values", file);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    // The option's text goes into runs.csv and the variant scenarios: UTF-8, like every text.
    if (list[i].IsScalar())
      require_utf8(list[i].Scalar(), index_path(field, i), file, line_of(list[i]));
    out.push_back(flow_yaml(list[i]));
  }
  return out;
}

VaryRule read_rule(const std::string& path, const YAML::Node& spec, const std::string& file) {
  const std::string field = child_path("vary", path);
  if (!spec.IsMap() || spec.size() != 1)
    fail(spec, field, "a map with exactly one of values, uniform, normal, choice", file);
  check_keys(spec, {"values", "uniform", "normal", "choice"}, field, file);
  VaryRule rule;
  rule.path = path;
  const std::string kind = spec.begin()->first.as<std::string>();
  const YAML::Node arg = spec.begin()->second;
  const std::string arg_field = child_path(field, kind);
  if (kind == "values" || kind == "choice") {
    rule.kind = kind == "values" ? VaryKind::values : VaryKind::choice;
    rule.options_yaml = read_options(arg, arg_field, file, 1);
    return rule;
  }
  const VectorX pair = read_vector(arg, arg_field, file, 2);
  rule.a = pair[0];
  rule.b = pair[1];
  if (kind == "uniform") {
    rule.kind = VaryKind::uniform;
    if (!(rule.b >= rule.a)) fail(arg, arg_field, "[low, high] with low <= high", file);
  } else {
    rule.kind = VaryKind::normal;
    if (!(rule.b >= 0.0)) fail(arg, arg_field, "[mean, standard deviation >= 0]", file);
  }
  return rule;
}

}  // namespace

std::size_t Campaign::grid_size() const {
  std::size_t n = 1;
  for (const VaryRule& r : vary)
    if (r.kind == VaryKind::values) n *= r.options_yaml.size();
  return n;
}

std::string Campaign::scenario_dir() const { return base ? base->dir : std::string(); }

RunSpec Campaign::run_spec(std::size_t run) const {
  if (run >= run_count())
    throw ArgumentError("Campaign::run_spec: run " + std::to_string(run) + " of " +
                        std::to_string(run_count()));
  RunSpec spec;
  spec.run = run;
  const std::size_t nc = controllers.size();
  spec.controller = controllers[run % nc];
  spec.sample = (run / nc) % samples;
  spec.grid_index = run / nc / samples;
  spec.values.resize(vary.size());
  // Grid digits: the last `values` rule varies fastest.
  std::size_t rest = spec.grid_index;
  for (std::size_t i = vary.size(); i-- > 0;) {
    const VaryRule& r = vary[i];
    switch (r.kind) {
      case VaryKind::values: {
        const std::size_t n = r.options_yaml.size();
        spec.values[i] = cell_text(YAML::Load(r.options_yaml[rest % n]));
        rest /= n;
        break;
      }
      case VaryKind::choice: {
        DrawStream s(seed, spec.sample, i);
        spec.values[i] = cell_text(YAML::Load(r.options_yaml[s.next() % r.options_yaml.size()]));
        break;
      }
      case VaryKind::uniform: {
        DrawStream s(seed, spec.sample, i);
        spec.values[i] = shortest_number(r.a + (r.b - r.a) * s.unit());
        break;
      }
      case VaryKind::normal: {
        DrawStream s(seed, spec.sample, i);
        spec.values[i] = shortest_number(r.a + r.b * s.normal());
        break;
      }
    }
  }
  return spec;
}

namespace {

YAML::Node value_node(const VaryRule& rule, const RunSpec& spec, std::size_t i) {
  if (rule.kind == VaryKind::uniform || rule.kind == VaryKind::normal)
    return YAML::Load(spec.values[i]);
  // values/choice: the option itself (lists stay lists); found again by its cell text.
  for (const std::string& option : rule.options_yaml) {
    YAML::Node n = YAML::Load(option);
    if (cell_text(n) == spec.values[i]) return n;
  }
  throw ArgumentError("Campaign: no option of " + rule.path + " shows as " + spec.values[i]);
}

}  // namespace

std::string Campaign::variant_scenario_yaml(std::size_t run, bool standalone) const {
  const RunSpec spec = run_spec(run);
  YAML::Node tree = YAML::Clone(base->scenario);
  bool seed_varied = false;
  for (std::size_t i = 0; i < vary.size(); ++i) {
    if (vary[i].path == "plant.seed") seed_varied = true;
    const std::string problem = set_path(tree, vary[i].path, value_node(vary[i], spec, i));
    if (!problem.empty())
      throw InputError(child_path("vary", vary[i].path), vary[i].path,
                       "a path into the scenario (" + problem + ")", path, vary[i].line);
  }
  if (tree["plant"].IsMap() && !seed_varied) {
    DrawStream s(seed, spec.sample, kPlantSeedStream);
    tree["plant"]["seed"] = static_cast<long long>(s.next() >> 2);
  }
  if (standalone) {
    // Every key that names a file (the scenario loader resolves each against the scenario's
    // folder): written elsewhere, the text must not depend on it.
    const auto absolute = [&](YAML::Node n) {
      if (n.IsScalar() && !n.Scalar().empty() && fs::path(n.Scalar()).is_relative())
        n = (fs::absolute(fs::path(base->dir) / n.Scalar())).lexically_normal().string();
    };
    absolute(tree["robot"]);
    for (const auto& [block, key] : {std::pair{"plant", "robot"}, std::pair{"trajectory", "csv"}})
      if (tree[block].IsMap() && tree[block][key].IsDefined()) absolute(tree[block][key]);
  }
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << tree;
  return std::string(e.c_str()) + "\n";
}

namespace {

// "disturbances.0.wrench" as the scenario loader names the field: "disturbances[0].wrench".
std::string field_of_path(const std::string& path) {
  std::string field;
  for (const std::string& part : split_path(path))
    field = is_index(part) ? index_path(field, std::stoul(part)) : child_path(field, part);
  return field;
}

// The line of the vary rule a variant's error is about (its field is the rule's path or inside
// it), else -1.
int line_of_rule_for(const std::vector<VaryRule>& vary, const std::string& field) {
  for (const VaryRule& rule : vary) {
    const std::string f = field_of_path(rule.path);
    if (field == f || (field.size() > f.size() && field.compare(0, f.size(), f) == 0 &&
                       (field[f.size()] == '.' || field[f.size()] == '[')))
      return rule.line;
  }
  return -1;
}

// a · b, saturating at kMaxCampaignRuns + 1 (so a grid of many lists cannot overflow).
std::size_t capped_product(std::size_t a, std::size_t b) {
  if (a != 0 && b > (kMaxCampaignRuns + 1) / a) return kMaxCampaignRuns + 1;
  return std::min(a * b, kMaxCampaignRuns + 1);
}

void add_referenced(std::vector<std::string>& files, const Scenario& s) {
  for (const std::string& f : {s.robot_path, s.plant_robot_path, s.trajectory_csv})
    if (!f.empty()) files.push_back(fs::absolute(f).lexically_normal().string());
}

const char* kind_name(VaryKind kind) {
  switch (kind) {
    case VaryKind::values:
      return "values";
    case VaryKind::uniform:
      return "uniform";
    case VaryKind::normal:
      return "normal";
    case VaryKind::choice:
      return "choice";
  }
  return "?";
}

}  // namespace

std::string Campaign::identity() const {
  // One item per line, lengths before free text: no two different campaigns print alike.
  std::string out = "cdpr campaign identity 1\ncontrollers";
  for (const std::string& c : controllers) out += " " + c;
  out += "\nseed " + std::to_string(seed) + "\nsamples " + std::to_string(samples) + "\n";
  for (const VaryRule& r : vary) {
    out += "vary " + std::to_string(r.path.size()) + " " + r.path + " " + kind_name(r.kind);
    if (r.kind == VaryKind::uniform || r.kind == VaryKind::normal)
      out += " " + shortest_number(r.a) + " " + shortest_number(r.b);
    for (const std::string& o : r.options_yaml) out += " " + std::to_string(o.size()) + " " + o;
    out += "\n";
  }
  const std::string tree = YAML::Dump(base->scenario);
  out += "scenario " + std::to_string(tree.size()) + "\n" + tree + "\n";
  // By content, not path: the same files reached from another folder are the same campaign.
  std::vector<std::string> contents;
  for (const std::string& f : referenced_files) contents.push_back(read_text_file(f, "file"));
  std::sort(contents.begin(), contents.end());
  for (const std::string& c : contents) out += "file " + std::to_string(c.size()) + "\n" + c + "\n";
  return out;
}

Campaign load_campaign(const std::string& file) {
  const std::string text = read_text_file(file, "campaign file");
  Campaign c;
  c.path = file;
  guard_yaml(file, [&] {
    const YAML::Node root = parse_document(text, file);
    check_keys(root, {"scenario", "controllers", "seed", "samples", "vary"}, "", file);
    const YAML::Node scen = require(root, "scenario", "", file, "a scenario file path");
    const fs::path dir = fs::path(file).parent_path();
    const fs::path sp = fs::path(read_string(scen, "scenario", file));
    c.scenario_path = (sp.is_absolute() ? sp : dir / sp).lexically_normal().string();
    if (std::error_code ec; !fs::is_regular_file(c.scenario_path, ec))
      fail(scen, "scenario", describe(scen) + " (" + c.scenario_path + ", no such file)",
           "an existing scenario file (YAML), relative to the campaign file", file);
    const Scenario base_scenario = load_scenario(c.scenario_path);
    add_referenced(c.referenced_files, base_scenario);
    const std::vector<std::string> configured = base_scenario.controller_names();
    if (const YAML::Node n = optional(root, "controllers"); n.IsDefined()) {
      if (!n.IsSequence() || n.size() == 0)
        fail(n, "controllers", "a non-empty list of controller names", file);
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string name = read_string(n[i], index_path("controllers", i), file);
        if (std::find(configured.begin(), configured.end(), name) == configured.end())
          fail(
              n[i], index_path("controllers", i),
              "a controller the scenario configures (" +
                  [&] {
                    std::string s;
                    for (const std::string& x : configured) s += (s.empty() ? "" : ", ") + x;
                    return s;
                  }() +
                  ")",
              file);
        if (std::find(c.controllers.begin(), c.controllers.end(), name) != c.controllers.end())
          fail(n[i], index_path("controllers", i), "each controller once", file);
        c.controllers.push_back(name);
      }
    } else {
      c.controllers = configured;
    }
    if (c.controllers.empty())
      throw InputError("controllers", "nothing", "at least one controller", file);
    const YAML::Node seed = require(root, "seed", "", file, "an integer >= 0");
    const long long sv = read_integer(seed, "seed", file);
    if (sv < 0) fail(seed, "seed", "an integer >= 0", file);
    c.seed = static_cast<std::uint64_t>(sv);
    if (const YAML::Node n = optional(root, "samples"); n.IsDefined()) {
      const long long s = read_integer(n, "samples", file);
      if (s < 1 || s > static_cast<long long>(kMaxCampaignRuns))
        fail(n, "samples", "an integer in 1 .. 1e7", file);
      c.samples = static_cast<std::size_t>(s);
      // Before anything is sized by it: a campaign too big for one folder fails now, not with
      // std::bad_alloc after a while.
      if (capped_product(c.samples, c.controllers.size()) > kMaxCampaignRuns)
        fail(n, "samples",
             std::to_string(s) + " (x " + std::to_string(c.controllers.size()) +
                 " controllers: more than 1e7 runs)",
             "at most 1e7 runs in one campaign (split it into campaign files with other seeds)",
             file);
    }
    if (const YAML::Node n = optional(root, "vary"); n.IsDefined()) {
      require_map(n, "vary", file);
      std::size_t runs = c.samples * c.controllers.size();
      for (const auto& kv : n) {
        const std::string p = kv.first.as<std::string>();
        require_utf8(p, "vary", file, line_of(kv.first));  // a column name of runs.csv
        VaryRule rule = read_rule(p, kv.second, file);
        rule.line = line_of(kv.first);
        if (rule.kind == VaryKind::values) runs = capped_product(runs, rule.options_yaml.size());
        if (runs > kMaxCampaignRuns)
          fail(kv.first, child_path("vary", p),
               "a grid of more than 1e7 runs (x " + std::to_string(c.samples) + " samples x " +
                   std::to_string(c.controllers.size()) + " controllers)",
               "at most 1e7 runs in one campaign (split it into campaign files)", file);
        c.vary.push_back(std::move(rule));
      }
    }
    auto tree = std::make_shared<Campaign::Tree>();
    tree->scenario = parse_document(read_text_file(c.scenario_path), c.scenario_path);
    tree->dir = fs::path(c.scenario_path).parent_path().string();
    c.base = std::move(tree);
    // Every grid point (first sample) must give a valid scenario for every controller: a
    // campaign with a typo in a path fails now, not after hours.
    const std::size_t nc = c.controllers.size();
    for (std::size_t g = 0; g < c.grid_size(); ++g) {
      const std::size_t run = g * c.samples * nc;
      const RunSpec spec = c.run_spec(run);
      std::string name = c.scenario_path + " (campaign run " + std::to_string(run) + ")";
      try {
        const Scenario s = parse_scenario(c.variant_scenario_yaml(run), name, c.scenario_dir());
        for (const std::string& ctrl : c.controllers) (void)make_controller(s, ctrl);
        add_referenced(c.referenced_files, s);
      } catch (const InputError& e) {
        // Located in the campaign: the variant's text has no lines a user could look up.
        std::string values;
        for (std::size_t i = 0; i < c.vary.size(); ++i)
          values += (values.empty() ? "" : ", ") + c.vary[i].path + " = " + spec.values[i];
        // The variant's own lines mean nothing to a user: point at the vary rule instead.
        int line = e.file() == file ? e.line() : line_of_rule_for(c.vary, e.field());
        if (line < 0) line = line_of(optional(root, "vary"));
        throw InputError(e.field(), e.value(),
                         e.expected() + " (in the scenario of run " + std::to_string(run) +
                             (values.empty() ? "" : ": " + values) + ")",
                         file, line);
      }
    }
    std::sort(c.referenced_files.begin(), c.referenced_files.end());
    c.referenced_files.erase(std::unique(c.referenced_files.begin(), c.referenced_files.end()),
                             c.referenced_files.end());
    return 0;
  });
  return c;
}

}  // namespace cdpr::io
