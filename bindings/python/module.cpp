// cdpr._cdpr: the native half of the Python module `cdpr` (see docs/python.md). No logic of its
// own: checked conversions, then calls into the library.
#include "bindings.hpp"

PYBIND11_MODULE(_cdpr, m) {
  m.doc() = "Native bindings of the cdpr library (use the package `cdpr`).";
  m.attr("__version__") = CDPR_VERSION;
  cdpr::python::bind_errors(m);
  cdpr::python::bind_robot(m);
  cdpr::python::bind_scenario(m);
  cdpr::python::bind_loop(m);
  cdpr::python::bind_run(m);
  cdpr::python::bind_analysis(m);
  cdpr::python::bind_kinematics(m);
  cdpr::python::bind_catenary(m);
}
