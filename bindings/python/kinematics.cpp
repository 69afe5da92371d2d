// Forward kinematics from Python: what `cdpr fk` prints, as a dict with numpy arrays.
#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "convert.hpp"

namespace cdpr::python {

void bind_kinematics(py::module_& m) {
  m.def(
      "forward_kinematics",
      [](const Robot& robot, const py::handle& lengths, const py::object& guess) {
        const VectorX measured = to_vector(lengths, robot.model->num_cables(), "lengths");
        model::ForwardKinematics fk(*robot.model);
        const model::PlatformPose start =
            guess.is_none() ? fk.default_guess(measured)
                            : model::PlatformPose::from_vector(to_pose(guess, "guess"));
        const model::ForwardKinematicsResult& r = fk.solve(measured, start);
        py::dict out;
        out["pose"] = to_numpy(r.pose_vector);
        out["residual"] = r.max_residual;
        out["converged"] = r.converged;
        out["iterations"] = r.iterations;
        out["covariance"] = to_numpy(r.covariance);
        out["status"] = std::string(model::to_string(r.status));
        out["condition_number"] = r.condition_number;
        out["residuals"] = to_numpy(r.residuals);
        return out;
      },
      py::arg("robot"), py::arg("lengths"), py::arg("guess") = py::none(),
      "The pose from measured cable lengths (m, shape (m,)), as `cdpr fk`: a dict with pose\n"
      "[x y z roll pitch yaw], residual (m, max |l(pose) + offset - L|), converged, iterations,\n"
      "covariance (6, 6) per 1 m^2 of length variance, status, condition_number, residuals (m).\n"
      "guess: the pose to start from (default: docs/kinematics.md's rule).");
}

}  // namespace cdpr::python
