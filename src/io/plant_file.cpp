// The scenario key `plant`: every field read and range-checked here, so a run with the robot as
// built never starts from a half-valid description.
#include "plant_file.hpp"

#include <filesystem>
#include <limits>

#include "cdpr/io/robot_file.hpp"

namespace cdpr::io::detail {
namespace {

constexpr long long kMaxDelaySteps = 1000;

double positive(const YAML::Node& map, std::string_view key, const std::string& path,
                const std::string& file, const std::string& unit) {
  const YAML::Node n = require(map, key, path, file, "a finite number > 0 (" + unit + ")");
  return read_number_at_least(n, child_path(path, key), file, 0.0, true, unit);
}

double optional_number(const YAML::Node& map, std::string_view key, const std::string& path,
                       const std::string& file, double fallback, bool strict,
                       const std::string& unit) {
  const YAML::Node n = optional(map, key);
  if (!n.IsDefined()) return fallback;
  return read_number_at_least(n, child_path(path, key), file, 0.0, strict, unit);
}

std::shared_ptr<const model::RobotModel> read_true_robot(const YAML::Node& node,
                                                         const std::string& file,
                                                         const std::string& base_dir, int cables,
                                                         std::string& resolved) {
  const std::string expected = "the path of a robot file (YAML), relative to the scenario's folder";
  const std::string written = read_string(node, "plant.robot", file);
  if (written.empty() || written.find('\0') != std::string::npos)
    fail(node, "plant.robot", expected, file);
  const std::filesystem::path robot(written);
  resolved = (robot.is_absolute() ? robot : std::filesystem::path(base_dir) / robot)
                 .lexically_normal()
                 .string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(resolved, ec))
    fail(node, "plant.robot", describe(node) + " (" + resolved + ", no such file)",
         "an existing robot file (YAML), relative to the scenario's folder", file);
  auto model = std::make_shared<const model::RobotModel>(load_robot(resolved));
  if (model->num_cables() != cables)
    fail(node, "plant.robot", resolved + " with " + std::to_string(model->num_cables()) + " cables",
         "a robot with the controllers' " + std::to_string(cables) + " cables", file);
  return model;
}

sim::RobotPerturbation read_perturb(const YAML::Node& node, const std::string& file) {
  const std::string path = "plant.perturb";
  check_keys(node,
             {"mass_scale", "com_shift", "inertia_scale", "anchor_noise", "cable_stiffness_scale",
              "winch_inertia_scale", "friction_scale"},
             path, file);
  sim::RobotPerturbation p;
  p.mass_scale = optional_number(node, "mass_scale", path, file, 1.0, true, "factor");
  p.inertia_scale = optional_number(node, "inertia_scale", path, file, 1.0, true, "factor");
  p.anchor_noise = optional_number(node, "anchor_noise", path, file, 0.0, false, "m");
  p.cable_stiffness_scale =
      optional_number(node, "cable_stiffness_scale", path, file, 1.0, true, "factor on EA");
  p.winch_inertia_scale =
      optional_number(node, "winch_inertia_scale", path, file, 1.0, true, "factor on J");
  p.friction_scale =
      optional_number(node, "friction_scale", path, file, 1.0, true, "factor on the frictions");
  if (const YAML::Node c = optional(node, "com_shift"); c.IsDefined())
    p.com_shift = read_vector3(c, child_path(path, "com_shift"), file);
  return p;
}

sim::CableSettings read_cables(const YAML::Node& node, const std::string& file, int cables) {
  const std::string path = "plant.cables";
  check_keys(node, {"stiffness", "damping"}, path, file);
  sim::CableSettings c;
  const std::string expected =
      "a number > 0 or a list of " + std::to_string(cables) + " numbers > 0 (EA, N; one per cable)";
  const YAML::Node s = require(node, "stiffness", path, file, expected);
  const std::string field = child_path(path, "stiffness");
  if (s.IsScalar()) {
    c.stiffness = VectorX::Constant(cables, read_number_at_least(s, field, file, 0.0, true, "N"));
  } else {
    if (!s.IsSequence() || static_cast<int>(s.size()) != cables) fail(s, field, expected, file);
    c.stiffness.resize(cables);
    for (std::size_t i = 0; i < s.size(); ++i)
      c.stiffness[static_cast<Eigen::Index>(i)] =
          read_number_at_least(s[i], index_path(field, i), file, 0.0, true, "N");
  }
  c.damping = optional_number(node, "damping", path, file, 0.0, false, "N*s");
  return c;
}

sim::WinchSettings read_winches(const YAML::Node& node, const std::string& file) {
  const std::string path = "plant.winches";
  check_keys(node,
             {"drum_radius", "inertia", "viscous_friction", "coulomb_friction", "max_torque",
              "coulomb_velocity"},
             path, file);
  sim::WinchSettings w;
  w.drum_radius = positive(node, "drum_radius", path, file, "m");
  w.inertia = positive(node, "inertia", path, file, "kg*m^2");
  w.viscous_friction =
      optional_number(node, "viscous_friction", path, file, 0.0, false, "N*m*s/rad");
  w.coulomb_friction = optional_number(node, "coulomb_friction", path, file, 0.0, false, "N*m");
  w.max_torque = optional_number(node, "max_torque", path, file, 1e30, true, "N*m");
  w.coulomb_velocity = optional_number(node, "coulomb_velocity", path, file, 0.01, true, "rad/s");
  return w;
}

sim::SensingSettings read_sensing(const YAML::Node& node, const std::string& file) {
  const std::string path = "plant.sensing";
  check_keys(node, {"position_noise", "orientation_noise", "velocity_cutoff"}, path, file);
  sim::SensingSettings s;
  s.position_noise = optional_number(node, "position_noise", path, file, 0.0, false, "m");
  s.orientation_noise = optional_number(node, "orientation_noise", path, file, 0.0, false, "rad");
  s.velocity_cutoff = optional_number(node, "velocity_cutoff", path, file, 50.0, true, "Hz");
  return s;
}

long long read_count(const YAML::Node& node, const std::string& field, const std::string& file,
                     long long max) {
  const std::string expected = "an integer in [0, " + std::to_string(max) + "]";
  long long v = 0;
  try {
    v = read_integer(node, field, file);
  } catch (const InputError&) {
    fail(node, field, expected, file);
  }
  if (v < 0 || v > max) fail(node, field, expected, file);
  return v;
}

}  // namespace

sim::PlantSettings read_plant(const YAML::Node& node, const std::string& file,
                              const std::string& base_dir,
                              const model::RobotModel& controllers_robot,
                              std::string& plant_robot_path) {
  const std::string path = "plant";
  if (node.IsNull()) return {};  // "plant:" with nothing: the ideal loop's stages, as a plant
  check_keys(node, {"robot", "perturb", "cables", "winches", "sensing", "delay_steps", "seed"},
             path, file);
  const int m = controllers_robot.num_cables();
  sim::PlantSettings s;
  if (const YAML::Node n = optional(node, "robot"); n.IsDefined())
    s.robot = read_true_robot(n, file, base_dir, m, plant_robot_path);
  if (const YAML::Node n = optional(node, "perturb"); n.IsDefined())
    s.perturb = read_perturb(n, file);
  if (const YAML::Node n = optional(node, "cables"); n.IsDefined())
    s.cables = read_cables(n, file, m);
  if (const YAML::Node n = optional(node, "winches"); n.IsDefined())
    s.winches = read_winches(n, file);
  if (s.cables.has_value() != s.winches.has_value()) {
    const char* missing = s.cables ? "winches" : "cables";
    fail(node, child_path(path, missing), "nothing",
         "plant.cables and plant.winches together (the winches wind the elastic cables)", file);
  }
  if (const YAML::Node n = optional(node, "sensing"); n.IsDefined())
    s.sensing = read_sensing(n, file);
  if (const YAML::Node n = optional(node, "delay_steps"); n.IsDefined())
    s.delay_steps = static_cast<int>(read_count(n, "plant.delay_steps", file, kMaxDelaySteps));
  if (const YAML::Node n = optional(node, "seed"); n.IsDefined())
    s.seed = static_cast<std::uint64_t>(
        read_count(n, "plant.seed", file, std::numeric_limits<long long>::max()));
  if (s.perturb) {
    // The perturbed robot must still be a robot (a CoM shift cannot make the inertia invalid,
    // but a huge anchor noise can put two anchors together).
    try {
      (void)sim::perturbed_robot(s.robot ? *s.robot : controllers_robot, *s.perturb, s.seed);
    } catch (const InputError& e) {
      fail(optional(node, "perturb"), "plant.perturb",
           std::string("a perturbation giving ") + e.what(),
           "a perturbation that leaves a valid robot", file);
    }
  }
  return s;
}

}  // namespace cdpr::io::detail
