#include "convert.hpp"

#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::python {

namespace {

PyObject* input_type_error = nullptr;  // cdpr.InputTypeError, set by bind_input_type_error()

std::string type_name(const py::handle& value) {
  return std::string(py::str(py::type::of(value).attr("__name__")));
}

// How a rejected value shows in a message: short, and never 400 digits.
std::string shown(const py::handle& value) {
  std::string text = py::repr(value);
  if (text.size() > 40)
    text = text.substr(0, 20) + "…(" + std::to_string(text.size()) + " characters)";
  return text;
}

[[noreturn]] void wrong_type(const std::string& field, const py::handle& value,
                             const std::string& expected) {
  const InputError error(field, shown(value) + " (" + type_name(value) + ")", expected);
  PyErr_SetString(input_type_error != nullptr ? input_type_error : PyExc_TypeError, error.what());
  throw py::error_already_set();
}

const char* const kReal = "a real number (int, float or a numpy integer/floating scalar)";

// One element: a Python int or float (not bool) or a numpy integer/floating scalar, finite as a
// double. Complex numbers, strings and anything else are refused, not converted.
double real_of(const py::handle& item, const std::string& field) {
  static const py::object numpy_integer = py::module_::import("numpy").attr("integer");
  static const py::object numpy_floating = py::module_::import("numpy").attr("floating");
  if (PyBool_Check(item.ptr()) ||
      !(PyLong_Check(item.ptr()) || PyFloat_Check(item.ptr()) ||
        py::isinstance(item, numpy_integer) || py::isinstance(item, numpy_floating)))
    wrong_type(field, item, kReal);
  double v = 0.0;
  if (PyLong_Check(item.ptr())) {
    v = PyLong_AsDouble(item.ptr());
    if (v == -1.0 && PyErr_Occurred() != nullptr) {  // beyond the range of a double
      PyErr_Clear();
      throw InputError(field, shown(item), "a finite number (within ±1.8e308)");
    }
  } else {
    v = py::float_(py::reinterpret_borrow<py::object>(item));
  }
  if (!std::isfinite(v))
    throw InputError(field, std::string(py::str(py::float_(v))), "a finite number");
  return v;
}

}  // namespace

void bind_input_type_error(py::module_& m, const py::handle& input_error) {
  const py::tuple bases = py::make_tuple(input_error, py::handle(PyExc_TypeError));
  input_type_error = PyErr_NewExceptionWithDoc(
      "cdpr._cdpr.InputTypeError",
      "A value of the wrong type (a string, a complex number, ...): both an InputError and a "
      "TypeError.",
      bases.ptr(), nullptr);
  if (input_type_error == nullptr) throw py::error_already_set();
  m.attr("InputTypeError") = py::handle(input_type_error);
}

VectorX to_vector(const py::handle& value, Eigen::Index size, const char* what) {
  const std::string expected = std::to_string(size) + " real numbers";
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) || value.is_none() ||
      py::isinstance<py::dict>(value) || PyBool_Check(value.ptr()))
    wrong_type(what, value, expected);
  // What numpy would make of it, without converting: strings, complex numbers and mixtures are
  // refused here, element by element, instead of being cast to double.
  py::array raw;
  try {
    raw = py::module_::import("numpy").attr("asarray")(value);
  } catch (const py::error_already_set&) {  // ragged nesting and the like
    throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(size) +
                          ",), got a ragged sequence");
  }
  const char kind = raw.dtype().kind();
  if (raw.ndim() == 0) wrong_type(what, value, expected);
  const bool sequence = PyList_Check(value.ptr()) || PyTuple_Check(value.ptr());
  if ((sequence || (kind != 'i' && kind != 'u' && kind != 'f')) && raw.ndim() == 1) {
    // Name the first element that is not a real number (or convert the object array's reals).
    // The user's own items when they gave a list or tuple (a str, not numpy's str_; a bool,
    // which numpy would have made an integer).
    VectorX out(raw.size());
    for (py::ssize_t i = 0; i < raw.size(); ++i) {
      const py::object item =
          sequence ? py::reinterpret_borrow<py::sequence>(value)[i] : py::object(raw[py::int_(i)]);
      out[i] = real_of(item, std::string(what) + "[" + std::to_string(i) + "]");
    }
    if (raw.size() != size)
      throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(size) +
                            ",), got shape (" + std::to_string(raw.size()) + ",)");
    return out;
  }
  if (kind != 'i' && kind != 'u' && kind != 'f' && raw.ndim() > 1 && kind != 'O')
    wrong_type(what, value, expected);
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (!array) wrong_type(what, value, expected);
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

double to_finite(const py::handle& value, const char* what) { return real_of(value, what); }

long long to_integer(const py::handle& value, const char* what) {
  if (PyBool_Check(value.ptr()) ||
      !(PyLong_Check(value.ptr()) ||
        py::isinstance(value, py::module_::import("numpy").attr("integer"))))
    wrong_type(what, value, "an integer");
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(
      py::int_(py::reinterpret_borrow<py::object>(value)).ptr(), &overflow);
  if (overflow != 0) throw InputError(what, shown(value), "an integer within ±9.2e18");
  return v;
}

}  // namespace cdpr::python
