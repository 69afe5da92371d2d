#include "convert.hpp"

#include <cmath>
#include <string>

namespace cdpr::python {

VectorX to_vector(const py::handle& value, Eigen::Index size, const char* what) {
  const std::string expected = std::to_string(size) + " numbers";
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) || value.is_none())
    throw py::type_error(std::string(what) + ": expected " + expected + ", got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array)
    throw py::type_error(std::string(what) + ": expected " + expected + ", got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  if (array.ndim() != 1 || array.size() != size) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < array.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(array.shape(i));
    shape += array.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(size) +
                          ",), got shape " + shape);
  }
  VectorX out(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    out[i] = array.at(i);
    if (!std::isfinite(out[i]))
      throw py::value_error(std::string(what) + "[" + std::to_string(i) +
                            "]: expected a finite number, got " +
                            std::string(py::str(py::float_(out[i]))));
  }
  return out;
}

PoseVector to_pose(const py::handle& value, const char* what) { return to_vector(value, 6, what); }

TwistVector to_twist(const py::handle& value, const char* what) {
  return to_vector(value, 6, what);
}

double to_finite(const py::handle& value, const char* what) {
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value) &&
      !py::hasattr(value, "__float__"))
    throw py::type_error(std::string(what) + ": expected a number, got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  const double v = py::float_(py::reinterpret_borrow<py::object>(value));
  if (!std::isfinite(v))
    throw py::value_error(std::string(what) + ": expected a finite number, got " +
                          std::string(py::str(py::float_(v))));
  return v;
}

}  // namespace cdpr::python
