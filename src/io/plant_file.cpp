// The scenario key `plant`: every field read and range-checked here, so a run with the robot as
// built never starts from a half-valid description.
#include "plant_file.hpp"

#include <filesystem>
#include <limits>
#include <tuple>

#include "cdpr/io/robot_file.hpp"
#include "scenario_trajectory.hpp"  // rounded()

namespace cdpr::io::detail {
namespace {

constexpr long long kMaxDelaySteps = 1000;
// The smallest reflected drum mass J/r² as a fraction of the platform's mass (docs/plant.md).
// The cable–drum mode has ω² ≈ (EA/l0)·r²/J: below this fraction it is so fast that resolving it
// takes millions of sub-steps per control period, for a drum that weighs nothing against the
// platform (the rigid limit: run without plant.cables/winches). Real winches sit near 1e-3, and at
// the limit the stock cables (EA = 2e6 N) need about 40 sub-steps per millisecond.
constexpr double kMinReflectedDrumMassFraction = 1e-6;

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

// A number or one per cable, each >= the bound (strictly when `strict`).
VectorX read_per_cable(const YAML::Node& s, const std::string& field, const std::string& file,
                       int cables, bool strict, const std::string& expected,
                       const std::string& unit) {
  if (s.IsScalar())
    return VectorX::Constant(cables, read_number_at_least(s, field, file, 0.0, strict, unit));
  if (!s.IsSequence() || static_cast<int>(s.size()) != cables) fail(s, field, expected, file);
  VectorX v(cables);
  for (std::size_t i = 0; i < s.size(); ++i)
    v[static_cast<Eigen::Index>(i)] =
        read_number_at_least(s[i], index_path(field, i), file, 0.0, strict, unit);
  return v;
}

sim::CableSettings read_cables(const YAML::Node& node, const std::string& file, int cables) {
  const std::string path = "plant.cables";
  check_keys(node, {"stiffness", "damping", "mass_per_length"}, path, file);
  sim::CableSettings c;
  const std::string count = std::to_string(cables);
  const std::string expected =
      "a number > 0 or a list of " + count + " numbers > 0 (EA, N; one per cable)";
  const YAML::Node s = require(node, "stiffness", path, file, expected);
  c.stiffness = read_per_cable(s, child_path(path, "stiffness"), file, cables, true, expected, "N");
  c.damping = optional_number(node, "damping", path, file, 0.0, false, "N*s");
  if (const YAML::Node w = optional(node, "mass_per_length"); w.IsDefined())
    c.mass_per_length = read_per_cable(
        w, child_path(path, "mass_per_length"), file, cables, false,
        "a number >= 0 or a list of " + count + " numbers >= 0 (kg/m; one per cable)", "kg/m");
  return c;
}

sim::WinchSettings read_winches(const YAML::Node& node, const std::string& file,
                                double platform_mass) {
  const std::string path = "plant.winches";
  check_keys(node,
             {"drum_radius", "inertia", "viscous_friction", "coulomb_friction", "max_torque",
              "coulomb_velocity"},
             path, file);
  sim::WinchSettings w;
  w.drum_radius = positive(node, "drum_radius", path, file, "m");
  w.inertia = positive(node, "inertia", path, file, "kg*m^2");
  const double reflected_mass = w.inertia / (w.drum_radius * w.drum_radius);  // kg, at the cable
  const double min_reflected_mass = kMinReflectedDrumMassFraction * platform_mass;
  if (!(reflected_mass >= min_reflected_mass))
    fail(optional(node, "inertia"), child_path(path, "inertia"),
         format_number(w.inertia) + " kg*m^2, a reflected drum mass inertia/drum_radius^2 of " +
             rounded(reflected_mass) + " kg",
         "at least " + format_number(kMinReflectedDrumMassFraction) +
             " of the platform's mass: >= " +
             rounded(min_reflected_mass * w.drum_radius * w.drum_radius) +
             " kg*m^2 for drum_radius " + format_number(w.drum_radius) + " m and " +
             rounded(platform_mass) +
             " kg (a lighter drum's cable mode needs sub-steps far too small to simulate; "
             "drop plant.cables and plant.winches for the rigid limit)",
         file);
  w.viscous_friction =
      optional_number(node, "viscous_friction", path, file, 0.0, false, "N*m*s/rad");
  w.coulomb_friction = optional_number(node, "coulomb_friction", path, file, 0.0, false, "N*m");
  w.max_torque = optional_number(node, "max_torque", path, file, 1e30, true, "N*m");
  w.coulomb_velocity = optional_number(node, "coulomb_velocity", path, file, 0.01, true, "rad/s");
  return w;
}

sim::SensingSettings read_sensing(const YAML::Node& node, const std::string& file) {
  const std::string path = "plant.sensing";
  check_keys(node,
             {"source", "length_noise", "position_noise", "orientation_noise", "velocity_cutoff"},
             path, file);
  sim::SensingSettings s;
  if (const YAML::Node n = optional(node, "source"); n.IsDefined()) {
    const std::string source = read_string(n, child_path(path, "source"), file);
    if (source == "encoders")
      s.source = sim::MeasurementSource::encoders;
    else if (source != "pose")
      fail(n, child_path(path, "source"), "pose or encoders", file);
  }
  // Each source has its own noise: a tracker's on the pose, the encoders' on the lengths.
  const bool encoders = s.source == sim::MeasurementSource::encoders;
  for (const char* key : {"position_noise", "orientation_noise"})
    if (const YAML::Node n = optional(node, key); n.IsDefined() && encoders)
      fail(n, child_path(path, key),
           "nothing with source: encoders (the pose is not measured; use length_noise)", file);
  if (const YAML::Node n = optional(node, "length_noise"); n.IsDefined() && !encoders)
    fail(n, child_path(path, "length_noise"),
         "nothing with source: pose (use position_noise, orientation_noise)", file);
  // A σ beyond a metre or a radian is no sensor: the measured pose would leave the frame.
  for (const auto& [key, value, unit] :
       {std::tuple{"length_noise", &s.length_noise, "m"},
        std::tuple{"position_noise", &s.position_noise, "m"},
        std::tuple{"orientation_noise", &s.orientation_noise, "rad"}})
    if (const YAML::Node n = optional(node, key); n.IsDefined())
      *value = read_number_within(n, child_path(path, key), file, 0.0, false, 1.0, unit);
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
    s.winches = read_winches(n, file, (s.robot ? *s.robot : controllers_robot).mass());
  if (s.cables.has_value() != s.winches.has_value()) {
    const char* missing = s.cables ? "winches" : "cables";
    fail(node, child_path(path, missing), "nothing",
         "plant.cables and plant.winches together (the winches wind the elastic cables)", file);
  }
  if (const YAML::Node n = optional(node, "sensing"); n.IsDefined())
    s.sensing = read_sensing(n, file);
  if (s.sensing && s.sensing->source == sim::MeasurementSource::encoders && s.cables)
    fail(optional(optional(node, "sensing"), "source"), "plant.sensing.source",
         "encoders (with plant.cables)",
         "pose: encoder sensing runs on rigid plants only so far (docs/kinematics.md)", file);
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
