#pragma once
// The parts of the native module cdpr._cdpr, one per file; module.cpp puts them together.
#include <pybind11/pybind11.h>

#include <memory>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::python {

namespace py = pybind11;

//! A robot model shared by the scenarios, controllers and plants built from it.
struct Robot {
  std::shared_ptr<const model::RobotModel> model;
};

//! A scenario, editable in place; controllers and plants copy what they need when made.
struct Scenario {
  std::shared_ptr<io::Scenario> data;
};

void bind_errors(py::module_& m);
void bind_robot(py::module_& m);
void bind_scenario(py::module_& m);
void bind_loop(py::module_& m);
void bind_run(py::module_& m);
void bind_analysis(py::module_& m);
void bind_kinematics(py::module_& m);
void bind_catenary(py::module_& m);

}  // namespace cdpr::python
