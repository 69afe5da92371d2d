// Robots: from a file or from YAML/JSON text, and what the model says at a pose.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/inspect.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "convert.hpp"

namespace cdpr::python {

void bind_errors(py::module_& m) {
  // InputError is a ValueError carrying the CLI's one-line message; misuse of the library that
  // the checks here did not catch is a ValueError too; any other cdpr error a RuntimeError.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const ArgumentError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

namespace {

model::PlatformPose pose_of(const py::handle& x) {
  return model::PlatformPose::from_vector(to_pose(x));
}

model::CableState cables_at(const Robot& robot, const py::handle& x) {
  model::CableState cables = model::make_cable_state(*robot.model);
  model::compute_cable_state(*robot.model, pose_of(x), cables);
  return cables;
}

// M and g only (what the static problems need), at a pose.
model::DynamicsTerms mass_and_gravity_at(const Robot& robot, const py::handle& x) {
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*robot.model, pose_of(x), terms);
  return terms;
}

model::DynamicsTerms dynamics_at(const Robot& robot, const py::handle& x, const py::handle& twist) {
  model::DynamicsTerms terms;
  model::compute_dynamics(*robot.model, pose_of(x), to_twist(twist), terms);
  return terms;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<Robot>(m, "Robot", "A cable robot model (robot file, docs/interfaces.md).")
      .def_property_readonly("name", [](const Robot& r) { return r.model->name(); })
      .def_property_readonly("num_cables", [](const Robot& r) { return r.model->num_cables(); })
      .def_property_readonly(
          "mass", [](const Robot& r) { return r.model->mass(); }, "platform mass, kg")
      .def_property_readonly(
          "gravity", [](const Robot& r) { return r.model->gravity(); },
          "gravitational acceleration, m/s²")
      .def_property_readonly(
          "tension_min", [](const Robot& r) { return to_numpy(r.model->tension_min()); },
          "lower tension limit of each cable, N, shape (m,)")
      .def_property_readonly(
          "tension_max", [](const Robot& r) { return to_numpy(r.model->tension_max()); },
          "upper tension limit of each cable, N, shape (m,)")
      .def_property_readonly(
          "anchors", [](const Robot& r) { return to_numpy(r.model->anchors_world()); },
          "drawing points A_i, world frame, m, shape (3, m)")
      .def_property_readonly(
          "attachments", [](const Robot& r) { return to_numpy(r.model->attachments_platform()); },
          "attachment points b_i, platform frame, m, shape (3, m)")
      .def(
          "inspect_json",
          [](const Robot& r, const py::handle& x) {
            return io::inspect_json(*r.model, to_pose(x));
          },
          py::arg("pose"), "The JSON text `cdpr inspect` prints at pose [x y z roll pitch yaw].")
      .def(
          "lengths",
          [](const Robot& r, const py::handle& x) { return to_numpy(cables_at(r, x).lengths); },
          py::arg("pose"), "Cable lengths ‖A_i − p − R·b_i‖, m, shape (m,).")
      .def(
          "unit_vectors",
          [](const Robot& r, const py::handle& x) {
            return to_numpy(cables_at(r, x).unit_vectors);
          },
          py::arg("pose"), "Unit vectors from attachment to drawing point, world frame, (3, m).")
      .def(
          "wrench_matrix",
          [](const Robot& r, const py::handle& x) {
            return to_numpy(cables_at(r, x).wrench_matrix);
          },
          py::arg("pose"), "Wrench matrix W(x): the platform wrench is W·τ; shape (6, m).")
      .def(
          "mass_matrix",
          [](const Robot& r, const py::handle& x) {
            return to_numpy(mass_and_gravity_at(r, x).mass_matrix);
          },
          py::arg("pose"), "Mass matrix M(x) about the reference point, world frame, (6, 6).")
      .def(
          "coriolis_matrix",
          [](const Robot& r, const py::handle& x, const py::handle& twist) {
            return to_numpy(dynamics_at(r, x, twist).coriolis_matrix);
          },
          py::arg("pose"), py::arg("twist"),
          "C(x, ẋ) with C·ẋ the Coriolis/centrifugal wrench; twist [ṗ; ω] in m/s, rad/s; (6, 6).")
      .def(
          "coriolis_wrench",
          [](const Robot& r, const py::handle& x, const py::handle& twist) {
            return to_numpy(dynamics_at(r, x, twist).coriolis_wrench);
          },
          py::arg("pose"), py::arg("twist"), "C(x, ẋ)·ẋ, N and N·m, shape (6,).")
      .def(
          "gravity_wrench",
          [](const Robot& r, const py::handle& x) {
            return to_numpy(mass_and_gravity_at(r, x).gravity_wrench);
          },
          py::arg("pose"), "Gravity wrench g(x) at the reference point, N and N·m, shape (6,).")
      .def(
          "static_tensions",
          [](const Robot& r, const py::handle& x) {
            const model::CableState cables = cables_at(r, x);
            const model::DynamicsTerms terms = mass_and_gravity_at(r, x);
            tension::TensionDistributor distributor(*r.model);
            VectorX tau;
            const tension::TensionResult result =
                distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tau);
            return py::make_tuple(to_numpy(tau), std::string(tension::to_string(result.kind)));
          },
          py::arg("pose"),
          "Tensions (N, shape (m,)) holding the platform at rest at the pose, and the "
          "distributor's\n"
          "case ('exact' when W·τ = −g within the limits).")
      .def("__repr__", [](const Robot& r) {
        return "<cdpr.Robot '" + r.model->name() + "' with " +
               std::to_string(r.model->num_cables()) + " cables>";
      });

  m.def(
      "load_robot",
      [](const std::string& path) {
        return Robot{std::make_shared<const model::RobotModel>(io::load_robot(path))};
      },
      py::arg("path"), "Loads a robot file (YAML). Raises InputError for a bad file.");
  m.def(
      "parse_robot",
      [](const std::string& text, const std::string& name) {
        return Robot{
            std::make_shared<const model::RobotModel>(io::parse_robot_description(text, name))};
      },
      py::arg("text"), py::arg("name") = "<string>",
      "A robot from the text of a robot file (YAML or JSON); `name` names it in errors.");
}

}  // namespace cdpr::python
