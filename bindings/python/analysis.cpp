// Workspace analysis and model import: the capacity margin at a pose, a workspace grid, a robot
// from a CASPR model. Each is one library call (analysis::capacity_margin,
// analysis::analyse_workspace, io::load_caspr); the bindings only check and convert.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cdpr/analysis/capacity_margin.hpp"
#include "cdpr/analysis/workspace.hpp"
#include "cdpr/io/caspr_import.hpp"
#include "convert.hpp"

namespace cdpr::python {

namespace {

// The box of external wrenches the platform must resist (both None: gravity alone).
analysis::CapacityMarginSettings margin_settings(double moment_length, const py::handle& low,
                                                 const py::handle& high) {
  analysis::CapacityMarginSettings settings;
  settings.moment_length = moment_length;
  if (!low.is_none()) settings.external_wrench_min = to_vector(low, 6, "external_wrench_min");
  if (!high.is_none()) settings.external_wrench_max = to_vector(high, 6, "external_wrench_max");
  analysis::validate(settings);  // ArgumentError -> ValueError
  return settings;
}

analysis::GridAxis axis_of(double min, double max, double step) {
  analysis::GridAxis axis;
  axis.min = min;
  axis.max = max;
  axis.step = step;
  return axis;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "capacity_margin",
      [](const Robot& robot, const py::handle& pose, double moment_length,
         const py::handle& external_wrench_min, const py::handle& external_wrench_max) {
        const analysis::CapacityMarginSettings settings =
            margin_settings(moment_length, external_wrench_min, external_wrench_max);
        analysis::CapacityMarginData data(*robot.model);
        const analysis::CapacityMarginResult r = analysis::capacity_margin(
            *robot.model, model::PlatformPose::from_vector(to_pose(pose)), settings, data);
        py::dict out;
        out["capacity_margin"] = r.margin;
        out["feasible"] = r.feasible;
        out["facets"] = r.facets;
        py::list nearest;
        for (int cable : r.nearest_facet)
          if (cable >= 0) nearest.append(cable + 1);
        out["nearest_facet_cables"] = nearest;
        return out;
      },
      py::arg("robot"), py::arg("pose"), py::arg("moment_length") = 1.0,
      py::arg("external_wrench_min") = py::none(), py::arg("external_wrench_max") = py::none(),
      "Capacity margin (N) at pose [x y z roll pitch yaw] (m, rad), as `cdpr workspace` reports\n"
      "it: the signed distance from the required wrench to the nearest facet of the available\n"
      "wrench set {W tau : tau_min <= tau <= tau_max} (hyperplane shifting), moments divided by\n"
      "moment_length (m). With external_wrench_min/max (6 numbers, N and N m) the platform must\n"
      "also resist every wrench of that box. Returns a dict: capacity_margin, feasible (margin\n"
      ">= 0), facets, nearest_facet_cables (1-based cable numbers).");
  m.def(
      "workspace",
      [](const Robot& robot, const py::handle& box, double step, const py::handle& orientation,
         int threads) {
        const VectorX b = to_vector(box, 6, "box");
        const VectorX rpy = orientation.is_none() ? VectorX(VectorX::Zero(3))
                                                  : to_vector(orientation, 3, "orientation");
        analysis::WorkspaceGrid grid;
        for (int i = 0; i < 3; ++i) grid.axes[i] = axis_of(b[2 * i], b[2 * i + 1], step);
        for (int i = 0; i < 3; ++i) grid.axes[3 + i] = axis_of(rpy[i], rpy[i], 1.0);
        analysis::WorkspaceSettings settings;
        settings.threads = threads;
        analysis::validate(grid, settings.max_poses);
        analysis::WorkspaceResult result;
        {
          py::gil_scoped_release release;
          result = analysis::analyse_workspace(*robot.model, grid, settings);
        }
        const auto n = static_cast<py::ssize_t>(result.points.size());
        py::array_t<double> poses({n, static_cast<py::ssize_t>(6)});
        py::array_t<bool> feasible(n);
        py::array_t<double> margin(n), low(n), high(n);
        auto P = poses.mutable_unchecked<2>();
        auto F = feasible.mutable_unchecked<1>();
        auto C = margin.mutable_unchecked<1>();
        auto L = low.mutable_unchecked<1>();
        auto H = high.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i) {
          const PoseVector x = result.grid.pose(i);
          for (int j = 0; j < 6; ++j) P(i, j) = x[j];
          const analysis::WorkspacePoint& p = result.points[static_cast<std::size_t>(i)];
          F(i) = p.feasible;
          C(i) = p.capacity_margin;
          L(i) = p.min_static_tension;
          H(i) = p.max_static_tension;
        }
        py::dict out;
        out["pose"] = poses;
        out["feasible"] = feasible;
        out["capacity_margin"] = margin;
        out["min_static_tension"] = low;
        out["max_static_tension"] = high;
        out["poses"] = result.points.size();
        out["feasible_count"] = result.feasible;
        out["volume"] = static_cast<double>(result.feasible) * step * step * step;
        return out;
      },
      py::arg("robot"), py::arg("box"), py::arg("step"), py::arg("orientation") = py::none(),
      py::arg("threads") = 0,
      "The wrench-feasible workspace on a grid, as `cdpr workspace`: box = [xmin xmax ymin ymax\n"
      "zmin zmax] (m), step (m), one orientation [roll pitch yaw] (rad, default 0). Returns a\n"
      "dict of numpy arrays in workspace.csv's row order (pose (n, 6), feasible, capacity_margin\n"
      "N, min_static_tension N, max_static_tension N) and the counts poses, feasible_count,\n"
      "volume (m^3). Releases the GIL while it runs.");
  m.def(
      "import_caspr",
      [](const std::string& bodies, const std::string& cables, const std::string& cable_set,
         const py::handle& tension_min) {
        io::CasprModel imported = io::load_caspr(bodies, cables, cable_set);
        if (!tension_min.is_none())
          io::set_tension_min(imported, to_finite(tension_min, "tension_min"));
        const std::vector<std::string> warnings = io::caspr_import_warnings(imported, cables);
        return py::make_tuple(
            Robot{std::make_shared<const model::RobotModel>(std::move(imported.robot))}, warnings);
      },
      py::arg("bodies"), py::arg("cables"), py::arg("cable_set") = "",
      py::arg("tension_min") = py::none(),
      "(robot, warnings) from a CASPR model (one rigid body): BODIES.xml, CABLES.xml and a cable\n"
      "set (default: the file's default_cable_set), as `cdpr import caspr`; tension_min (N)\n"
      "replaces every cable's lower limit (--tension-min). Raises InputError for a model cdpr\n"
      "cannot represent.");
}

}  // namespace cdpr::python
