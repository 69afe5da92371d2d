// Robots: from a file or from YAML/JSON text, and what the model says at a pose.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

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
  bind_input_type_error(m, input_error);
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

model::CableState cables_at(const Robot& robot, const PoseVector& x) {
  model::CableState cables = model::make_cable_state(*robot.model);
  model::compute_cable_state(*robot.model, model::PlatformPose::from_vector(x), cables);
  return cables;
}

model::CableState cables_at(const Robot& robot, const py::handle& x) {
  return cables_at(robot, to_pose(x));
}

// M and g only (what the static problems need), at a pose.
model::DynamicsTerms mass_and_gravity_at(const Robot& robot, const PoseVector& x) {
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*robot.model, model::PlatformPose::from_vector(x), terms);
  return terms;
}

model::DynamicsTerms mass_and_gravity_at(const Robot& robot, const py::handle& x) {
  return mass_and_gravity_at(robot, to_pose(x));
}

model::DynamicsTerms dynamics_at(const Robot& robot, const py::handle& x, const py::handle& twist) {
  model::DynamicsTerms terms;
  model::compute_dynamics(*robot.model, pose_of(x), to_twist(twist), terms);
  return terms;
}

// Poses given as one pose (6,) or a batch over a leading axis (k, 6): numpy's convention.
bool is_pose_batch(const py::handle& x) {
  if (py::isinstance<py::str>(x) || py::isinstance<py::bytes>(x) || x.is_none()) return false;
  if (py::isinstance<py::array>(x)) return py::reinterpret_borrow<py::array>(x).ndim() == 2;
  // A list of lists (or tuples): a batch when its first item is itself a sequence.
  if (!py::isinstance<py::list>(x) && !py::isinstance<py::tuple>(x)) return false;
  const py::sequence items = py::reinterpret_borrow<py::sequence>(x);
  return py::len(items) > 0 &&
         (py::isinstance<py::list>(items[0]) || py::isinstance<py::tuple>(items[0]) ||
          py::isinstance<py::array>(items[0]));
}

// `one(pose)` (an Eigen vector or matrix) at one pose, or stacked over the leading axis of a
// (k, 6) batch: (k,) + the shape of one answer.
template <class One>
py::array_t<double> over_poses(const py::handle& x, One&& one) {
  if (!is_pose_batch(x)) return to_numpy(one(to_pose(x)));
  const auto batch = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!batch || batch.ndim() != 2 || batch.shape(1) != 6) {
    std::string shape = "(";
    if (batch)
      for (py::ssize_t i = 0; i < batch.ndim(); ++i)
        shape += (i ? ", " : "") + std::to_string(batch.shape(i));
    throw py::value_error("pose: expected shape (6,) or (k, 6), got " +
                          (batch ? "shape " + shape + ")" : std::string("ragged rows")));
  }
  const py::ssize_t k = batch.shape(0);
  const auto rows = batch.unchecked<2>();
  py::array_t<double> out;
  for (py::ssize_t row = 0; row < k; ++row) {
    PoseVector pose;
    for (int j = 0; j < 6; ++j) {
      pose[j] = rows(row, j);
      if (!std::isfinite(pose[j]))
        throw py::value_error("pose[" + std::to_string(row) + "][" + std::to_string(j) +
                              "]: expected a finite number, got " +
                              std::string(py::str(py::float_(pose[j]))));
    }
    const auto value = one(pose).eval();
    using Value = std::decay_t<decltype(value)>;
    if (row == 0) {
      std::vector<py::ssize_t> shape{k, static_cast<py::ssize_t>(value.rows())};
      if constexpr (Value::ColsAtCompileTime != 1) shape.push_back(value.cols());
      out = py::array_t<double>(shape);
    }
    // Row-major within one answer, as to_numpy() lays it out.
    double* data = out.mutable_data() + row * static_cast<py::ssize_t>(value.size());
    for (Eigen::Index i = 0; i < value.rows(); ++i)
      for (Eigen::Index j = 0; j < value.cols(); ++j) data[i * value.cols() + j] = value(i, j);
  }
  if (k == 0) out = py::array_t<double>(std::vector<py::ssize_t>{0});  // nothing to evaluate
  return out;
}

// The m points of a robot, one row per cable (m, 3), as files and dicts list them.
py::array_t<double> rows_of(const Matrix3X& points) { return to_numpy(points.transpose()); }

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
          "anchors", [](const Robot& r) { return rows_of(r.model->anchors_world()); },
          "drawing points A_i, world frame, m, shape (m, 3): one row per cable, as in the file")
      .def_property_readonly(
          "attachments", [](const Robot& r) { return rows_of(r.model->attachments_platform()); },
          "attachment points b_i, platform frame, m, shape (m, 3): one row per cable")
      .def(
          "inspect_json",
          [](const Robot& r, const py::handle& x) {
            return io::inspect_json(*r.model, to_pose(x));
          },
          py::arg("pose"), "The JSON text `cdpr inspect` prints at pose [x y z roll pitch yaw].")
      .def(
          "lengths",
          [](const Robot& r, const py::handle& x) {
            return over_poses(x, [&](const PoseVector& p) { return cables_at(r, p).lengths; });
          },
          py::arg("pose"),
          "Cable lengths ‖A_i − p − R·b_i‖, m, shape (m,); of a (k, 6) batch of poses, (k, m).")
      .def(
          "unit_vectors",
          [](const Robot& r, const py::handle& x) {
            return over_poses(x, [&](const PoseVector& p) { return cables_at(r, p).unit_vectors; });
          },
          py::arg("pose"),
          "Unit vectors from attachment to drawing point, world frame, (3, m) (the top of W);\n"
          "of a (k, 6) batch, (k, 3, m).")
      .def(
          "wrench_matrix",
          [](const Robot& r, const py::handle& x) {
            return over_poses(x,
                              [&](const PoseVector& p) { return cables_at(r, p).wrench_matrix; });
          },
          py::arg("pose"),
          "Wrench matrix W(x): the platform wrench is W·τ; shape (6, m); of a (k, 6) batch,\n"
          "(k, 6, m).")
      .def(
          "mass_matrix",
          [](const Robot& r, const py::handle& x) {
            return over_poses(
                x, [&](const PoseVector& p) { return mass_and_gravity_at(r, p).mass_matrix; });
          },
          py::arg("pose"),
          "Mass matrix M(x) about the reference point, world frame, (6, 6); of a (k, 6) batch,\n"
          "(k, 6, 6).")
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
            return over_poses(
                x, [&](const PoseVector& p) { return mass_and_gravity_at(r, p).gravity_wrench; });
          },
          py::arg("pose"),
          "Gravity wrench g(x) at the reference point, N and N·m, shape (6,); of a (k, 6)\n"
          "batch, (k, 6).")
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
