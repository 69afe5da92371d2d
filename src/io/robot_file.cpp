#include "cdpr/io/robot_file.hpp"

#include <map>
#include <optional>
#include <utility>

#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

using namespace detail;

// Where each field came from, so that the model's validation errors point at a line.
class FieldLines {
 public:
  void note(const std::string& field, const YAML::Node& node) {
    const int line = line_of(node);
    if (line > 0) lines_[field] = line;
  }
  // The line of the field, else of its closest recorded parent ("cables[3].anchor" → "cables[3]").
  int find(std::string field) const {
    while (!field.empty()) {
      if (auto it = lines_.find(field); it != lines_.end()) return it->second;
      const std::size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field.resize(cut);
    }
    return -1;
  }

 private:
  std::map<std::string, int> lines_;
};

struct TensionLimits {
  std::optional<double> min_N, max_N;
  YAML::Node min_node, max_node;
};

TensionLimits read_tension_block(const YAML::Node& node, const std::string& path,
                                 const std::string& file) {
  check_keys(node, {"min", "max"}, path, file);
  TensionLimits limits;
  if (const YAML::Node n = optional(node, "min"); n.IsDefined()) {
    limits.min_N = read_number(n, child_path(path, "min"), file);
    limits.min_node = n;
  }
  if (const YAML::Node n = optional(node, "max"); n.IsDefined()) {
    limits.max_N = read_number(n, child_path(path, "max"), file);
    limits.max_node = n;
  }
  if (!limits.min_N && !limits.max_N)
    fail(node, path, "an empty map", "a map with min and/or max (N)", file);
  return limits;
}

model::RobotDescription parse_root(const YAML::Node& root, const std::string& file,
                                   FieldLines& lines) {
  if (!root.IsDefined() || root.IsNull())
    throw InputError("", "an empty document",
                     "a robot description (a map with keys name, gravity, platform, tension, "
                     "cables)",
                     file, line_of(root) > 0 ? line_of(root) : 1);
  check_keys(root, {"name", "gravity", "platform", "tension", "cables"}, "", file);

  model::RobotDescription d;
  if (const YAML::Node n = optional(root, "name"); n.IsDefined())
    d.name = read_string(n, "name", file);
  if (const YAML::Node n = optional(root, "gravity"); n.IsDefined()) {
    d.gravity = read_number_at_least(n, "gravity", file, 0.0, false, "m/s^2");
    lines.note("gravity", n);
  }

  const YAML::Node platform = require(root, "platform", "", file, "a map with mass, com, inertia");
  check_keys(platform, {"mass", "com", "inertia"}, "platform", file);
  const YAML::Node mass = require(platform, "mass", "platform", file, "a finite number > 0 (kg)");
  d.mass = read_number_at_least(mass, "platform.mass", file, 0.0, true, "kg");
  lines.note("platform.mass", mass);
  const YAML::Node com =
      require(platform, "com", "platform", file, "a list of 3 finite numbers (m)");
  d.com_platform = read_vector3(com, "platform.com", file);
  lines.note("platform.com", com);
  const YAML::Node inertia = require(platform, "inertia", "platform", file,
                                     "3 numbers (the diagonal) or 3 rows of 3 numbers (kg*m^2)");
  d.inertia_com_platform = read_matrix3_or_diag(inertia, "platform.inertia", file);
  lines.note("platform.inertia", inertia);

  // The shared limits; optional only when every cable gives its own.
  TensionLimits shared;
  const YAML::Node tension = optional(root, "tension");
  if (tension.IsDefined()) {
    shared = read_tension_block(tension, "tension", file);
    if (!shared.min_N) fail(tension, "tension.min", "nothing", "a finite number >= 0 (N)", file);
    if (!shared.max_N) fail(tension, "tension.max", "nothing", "a finite number (N)", file);
    if (*shared.min_N < 0.0) fail(shared.min_node, "tension.min", "a finite number >= 0 (N)", file);
    if (!(*shared.max_N > *shared.min_N))
      fail(shared.max_node, "tension.max",
           "a finite number > tension.min = " + format_number(*shared.min_N) + " (N)", file);
  }

  const YAML::Node cables = require(root, "cables", "", file, "a list of at least 6 cables");
  if (!cables.IsSequence()) fail(cables, "cables", "a list of at least 6 cables", file);
  lines.note("cables", cables);
  d.cables.reserve(cables.size());
  for (std::size_t i = 0; i < cables.size(); ++i) {
    const std::string path = index_path("cables", i);
    const YAML::Node cable = cables[i];
    check_keys(cable, {"anchor", "attachment", "tension", "length_offset", "pulley"}, path, file);
    lines.note(path, cable);
    model::CableDescription c;
    const YAML::Node anchor =
        require(cable, "anchor", path, file, "a list of 3 finite numbers (m)");
    c.anchor_world = read_vector3(anchor, child_path(path, "anchor"), file);
    lines.note(child_path(path, "anchor"), anchor);
    const YAML::Node attachment =
        require(cable, "attachment", path, file, "a list of 3 finite numbers (m)");
    c.attachment_platform = read_vector3(attachment, child_path(path, "attachment"), file);
    lines.note(child_path(path, "attachment"), attachment);
    if (const YAML::Node offset = optional(cable, "length_offset"); offset.IsDefined()) {
      c.length_offset = read_number(offset, child_path(path, "length_offset"), file);
      lines.note(child_path(path, "length_offset"), offset);
    }
    if (const YAML::Node pulley = optional(cable, "pulley"); pulley.IsDefined()) {
      const std::string pulley_path = child_path(path, "pulley");
      require_map(pulley, pulley_path, file, {"radius", "axis"});
      check_keys(pulley, {"radius", "axis"}, pulley_path, file);
      model::PulleyDescription p;
      const YAML::Node radius =
          require(pulley, "radius", pulley_path, file, "a finite number > 0 (m)");
      p.radius =
          read_number_at_least(radius, child_path(pulley_path, "radius"), file, 0.0, true, "m");
      lines.note(child_path(pulley_path, "radius"), radius);
      const YAML::Node axis =
          require(pulley, "axis", pulley_path, file,
                  "a list of 3 finite numbers (the entering cable's direction)");
      p.axis_world = read_vector3(axis, child_path(pulley_path, "axis"), file);
      lines.note(child_path(pulley_path, "axis"), axis);
      c.pulley = p;
    }

    TensionLimits own;
    if (const YAML::Node t = optional(cable, "tension"); t.IsDefined())
      own = read_tension_block(t, child_path(path, "tension"), file);
    const std::string min_field = child_path(path, "tension.min");
    const std::string max_field = child_path(path, "tension.max");
    if (!own.min_N && !shared.min_N)
      fail(cable, min_field, "nothing", "a finite number >= 0 (N), here or in tension.min", file);
    if (!own.max_N && !shared.max_N)
      fail(cable, max_field, "nothing", "a finite number (N), here or in tension.max", file);
    c.tension_min = own.min_N ? *own.min_N : *shared.min_N;
    c.tension_max = own.max_N ? *own.max_N : *shared.max_N;
    lines.note(min_field, own.min_N ? own.min_node : shared.min_node);
    lines.note(max_field, own.max_N ? own.max_node : shared.max_node);
    d.cables.push_back(c);
  }
  return d;
}

model::RobotDescription parse_with_lines(const std::string& yaml_text, const std::string& file,
                                         FieldLines& lines) {
  return guard_yaml(file, [&] { return parse_root(parse_document(yaml_text, file), file, lines); });
}

}  // namespace

model::RobotDescription parse_robot_description(const std::string& yaml_text,
                                                const std::string& file_name) {
  FieldLines lines;
  model::RobotDescription d = parse_with_lines(yaml_text, file_name, lines);
  // Validate here too, so that the description a caller gets is one RobotModel accepts, and
  // the model's errors are located in the file.
  try {
    const model::RobotModel check(d);
  } catch (const InputError& error) {
    throw error.in_file(file_name, lines.find(error.field()));
  }
  return d;
}

model::RobotModel load_robot(const std::string& path) {
  const std::string text = read_text_file(path, "robot file (YAML)");
  FieldLines lines;
  model::RobotDescription d = parse_with_lines(text, path, lines);
  try {
    return model::RobotModel(std::move(d));
  } catch (const InputError& error) {
    throw error.in_file(path, lines.find(error.field()));
  }
}

}  // namespace cdpr::io
