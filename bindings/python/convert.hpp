#pragma once
// Checked conversions from what a Python user passes to the library's types: a wrong type (a
// string, a complex number, a bool) raises cdpr.InputTypeError (an InputError and a TypeError),
// a wrong shape or a non-finite number ValueError, a number beyond a double's range InputError,
// so nothing reaches the library that it would reject as a programming error (or crash on).
// Only real numbers are accepted: Python int/float and numpy integer/floating scalars or arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "cdpr/core/types.hpp"

namespace cdpr::python {

namespace py = pybind11;

//! A 1-D array of exactly `size` finite numbers (a list, tuple or numpy array) named `what` in
//! the error message.
VectorX to_vector(const py::handle& value, Eigen::Index size, const char* what);

//! The same, as a pose [x y z roll pitch yaw] (m, rad) or a twist [ṗ; ω] (m/s, rad/s).
PoseVector to_pose(const py::handle& value, const char* what = "pose");
TwistVector to_twist(const py::handle& value, const char* what = "twist");

//! A finite real number named `what`.
double to_finite(const py::handle& value, const char* what);

//! An integer (Python int or numpy integer, not bool) named `what`.
long long to_integer(const py::handle& value, const char* what);

//! Creates cdpr.InputTypeError (bases: `input_error`, TypeError) in module m; call once, first.
void bind_input_type_error(py::module_& m, const py::handle& input_error);

//! A numpy copy of an Eigen vector (1-D) or matrix (2-D).
template <class Derived>
py::array_t<double> to_numpy(const Eigen::MatrixBase<Derived>& m) {
  if constexpr (Derived::ColsAtCompileTime == 1) {
    py::array_t<double> out(m.size());
    for (Eigen::Index i = 0; i < m.size(); ++i) out.mutable_at(i) = m(i);
    return out;
  } else {
    py::array_t<double> out({m.rows(), m.cols()});
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) out.mutable_at(i, j) = m(i, j);
    return out;
  }
}

}  // namespace cdpr::python
