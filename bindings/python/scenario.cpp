// Scenarios: from a file or from YAML/JSON text, editable in place before a run.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "convert.hpp"

namespace cdpr::python {

namespace {

io::Scenario& edit(Scenario& s) { return *s.data; }

// The trajectory fields (start, goal, hold) of a straight-line scenario; the planned reference is
// dropped so that the next run plans the edited line. Waypoints and recorded CSVs are edited in
// their files.
io::Scenario& edit_line(Scenario& s, const char* what) {
  io::Scenario& scenario = *s.data;
  if (!scenario.waypoints.empty() || !scenario.trajectory_csv.empty())
    throw py::value_error(std::string(what) +
                          ": only a start/goal trajectory can be edited here; this scenario's "
                          "trajectory is given as waypoints or a CSV (edit its file)");
  scenario.reference = nullptr;
  return scenario;
}

double positive(const py::handle& value, const char* what) {
  const double v = to_finite(value, what);
  if (!(v > 0.0)) throw py::value_error(std::string(what) + ": expected a positive number");
  return v;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                       "A scenario (scenario file, docs/interfaces.md). The properties below edit\n"
                       "it in place; controllers, plants and runs made afterwards see the edits.")
      .def_property_readonly("path", [](const Scenario& s) { return s.data->path; })
      .def_property_readonly("robot_path", [](const Scenario& s) { return s.data->robot_path; })
      .def_property_readonly(
          "robot", [](const Scenario& s) { return Robot{s.data->robot}; },
          "the controllers' robot model")
      .def_property_readonly(
          "controllers", [](const Scenario& s) { return s.data->controller_names(); },
          "names of the controllers the scenario configures")
      .def_property_readonly(
          "has_plant", [](const Scenario& s) { return s.data->plant.has_value(); },
          "True when the scenario describes the robot as built (`plant`)")
      .def_property_readonly(
          "control_period", [](const Scenario& s) { return s.data->simulation.control_period; },
          "T, s (the controllers are designed for it)")
      .def_property(
          "duration",
          [](const Scenario& s) {
            const double d = s.data->simulation.duration;
            return d < 0.0 ? s.data->make_reference()->duration() : d;
          },
          [](Scenario& s, const py::handle& v) {
            edit(s).simulation.duration = positive(v, "duration");
          },
          "simulated time, s (default: the trajectory's motion + hold)")
      .def_property(
          "substeps", [](const Scenario& s) { return s.data->simulation.substeps; },
          [](Scenario& s, long long v) {
            if (v < 1 || v > sim::kMaxSubstepsPerPeriod)
              throw py::value_error("substeps: got " + std::to_string(v) +
                                    "; expected an integer in [1, " +
                                    std::to_string(sim::kMaxSubstepsPerPeriod) +
                                    "] (more integration steps per control period resolve "
                                    "nothing and take hours)");
            edit(s).simulation.substeps = static_cast<int>(v);
          },
          "RK4 steps of the plant per control period (at least; at most 100000)")
      .def_property(
          "start", [](const Scenario& s) { return to_numpy(s.data->trajectory.start); },
          [](Scenario& s, const py::handle& v) {
            edit_line(s, "start").trajectory.start = to_pose(v, "start");
          },
          "trajectory start pose [x y z roll pitch yaw], m and rad")
      .def_property(
          "goal", [](const Scenario& s) { return to_numpy(s.data->trajectory.goal); },
          [](Scenario& s, const py::handle& v) {
            edit_line(s, "goal").trajectory.goal = to_pose(v, "goal");
          },
          "trajectory goal pose [x y z roll pitch yaw], m and rad")
      .def_property(
          "hold", [](const Scenario& s) { return s.data->trajectory.hold; },
          [](Scenario& s, const py::handle& v) {
            const double h = to_finite(v, "hold");
            if (h < 0.0) throw py::value_error("hold: expected a number >= 0");
            edit_line(s, "hold").trajectory.hold = h;
          },
          "s at the goal after arrival")
      .def_property(
          "mpc_horizon",
          [](const Scenario& s) -> py::object {
            if (!s.data->mpc) return py::none();
            return py::int_(s.data->mpc->horizon);
          },
          [](Scenario& s, int v) {
            if (!s.data->mpc) throw py::value_error("mpc_horizon: the scenario configures no MPC");
            if (v < 1) throw py::value_error("mpc_horizon: expected an integer >= 1");
            edit(s).mpc->horizon = v;
          },
          "prediction horizon N of the MPC (None when the scenario has no MPC)")
      .def(
          "copy",
          [](const Scenario& s) { return Scenario{std::make_shared<io::Scenario>(*s.data)}; },
          "An independent copy (edits of one do not change the other).")
      .def("__repr__", [](const Scenario& s) { return "<cdpr.Scenario '" + s.data->path + "'>"; });

  m.def(
      "load_scenario",
      [](const std::string& path) {
        return Scenario{std::make_shared<io::Scenario>(io::load_scenario(path))};
      },
      py::arg("path"), "Loads a scenario file (YAML). Raises InputError for a bad file.");
  m.def(
      "parse_scenario",
      [](const std::string& text, const std::string& name, const std::string& base_dir) {
        return Scenario{std::make_shared<io::Scenario>(io::parse_scenario(text, name, base_dir))};
      },
      py::arg("text"), py::arg("name") = "<string>", py::arg("base_dir") = "",
      "A scenario from the text of a scenario file (YAML or JSON); relative robot paths resolve\n"
      "against base_dir; `name` names it in errors.");
}

}  // namespace cdpr::python
