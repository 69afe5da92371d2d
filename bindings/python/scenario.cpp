// Scenarios: from a file or from YAML/JSON text, editable in place before a run.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/plausibility.hpp"
#include "cdpr/io/scenario_limits.hpp"
#include "cdpr/sim/plant.hpp"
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

// The trajectory's own duration after an edit of start, goal or hold must still fit in a run,
// as the file loader requires (its message, naming the field edited).
void check_planned_run(const Scenario& s, const char* what) {
  if (s.data->simulation.duration >= 0.0) return;  // an explicit duration decides the run
  io::check_run_duration(s.data->make_reference()->duration(), s.data->simulation.control_period,
                         what, s.data->path);
}

py::list as_list(const std::vector<io::PlausibilityWarning>& warnings) {
  py::list out;
  for (const io::PlausibilityWarning& w : warnings) out.append(py::make_tuple(w.file, w.message));
  return out;
}

}  // namespace

void bind_scenario(py::module_& m) {
  m.def(
      "plausibility_warnings",
      [](const Scenario& s) { return as_list(io::plausibility_warnings(*s.data)); },
      py::arg("scenario"),
      "Likely unit slips (io::plausibility_warnings): a list of (file, message) pairs.");
  m.def(
      "plausibility_warnings",
      [](const Robot& r, const std::string& file) {
        return as_list(io::plausibility_warnings(*r.model, file));
      },
      py::arg("robot"), py::arg("file"));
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
            const double d = to_finite(v, "duration");
            io::check_run_duration(d, s.data->simulation.control_period, "duration", s.data->path);
            edit(s).simulation.duration = d;
          },
          "simulated time, s (default: the trajectory's motion + hold)")
      .def_property(
          "substeps", [](const Scenario& s) { return s.data->simulation.substeps; },
          [](Scenario& s, const py::handle& value) {
            const long long v = to_integer(value, "substeps");
            if (v < 1 || v > sim::kMaxSubstepsPerPeriod)
              throw InputError("substeps", std::to_string(v), "an integer in [1, " + std::to_string(sim::kMaxSubstepsPerPeriod) + "] (more integration steps per control period resolve nothing and take hours)",
                               s.data->path);
            edit(s).simulation.substeps = static_cast<int>(v);
          },
          "RK4 steps of the plant per control period (at least; at most 100000)")
      .def_property(
          "start", [](const Scenario& s) { return to_numpy(s.data->trajectory.start); },
          [](Scenario& s, const py::handle& v) {
            const PoseVector pose = to_pose(v, "start");
            io::Scenario before = *s.data;
            edit_line(s, "start").trajectory.start = pose;
            try {
              check_planned_run(s, "start");
            } catch (...) {
              *s.data = std::move(before);  // a refused edit leaves the scenario as it was
              throw;
            }
          },
          "trajectory start pose [x y z roll pitch yaw], m and rad")
      .def_property(
          "goal", [](const Scenario& s) { return to_numpy(s.data->trajectory.goal); },
          [](Scenario& s, const py::handle& v) {
            const PoseVector pose = to_pose(v, "goal");
            io::Scenario before = *s.data;
            edit_line(s, "goal").trajectory.goal = pose;
            try {
              check_planned_run(s, "goal");
            } catch (...) {
              *s.data = std::move(before);  // a refused edit leaves the scenario as it was
              throw;
            }
          },
          "trajectory goal pose [x y z roll pitch yaw], m and rad")
      .def_property(
          "hold", [](const Scenario& s) { return s.data->trajectory.hold; },
          [](Scenario& s, const py::handle& v) {
            const double h = to_finite(v, "hold");
            if (h < 0.0)
              throw InputError("hold", format_number(h), "a number >= 0 (s)", s.data->path);
            io::Scenario before = *s.data;
            edit_line(s, "hold").trajectory.hold = h;
            try {
              check_planned_run(s, "hold");
            } catch (...) {
              *s.data = std::move(before);
              throw;
            }
          },
          "s at the goal after arrival")
      .def_property(
          "mpc_horizon",
          [](const Scenario& s) -> py::object {
            if (!s.data->mpc) return py::none();
            return py::int_(s.data->mpc->horizon);
          },
          [](Scenario& s, const py::handle& value) {
            if (!s.data->mpc) throw py::value_error("mpc_horizon: the scenario configures no MPC");
            const long long v = to_integer(value, "mpc_horizon");
            io::check_mpc_horizon(v, s.data->robot->num_cables(), "controllers.mpc.horizon",
                                  s.data->path);
            edit(s).mpc->horizon = static_cast<int>(v);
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
