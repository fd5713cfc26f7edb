// SPDX-License-Identifier: MIT
// Checked conversions from numpy array-likes to the engine's Eigen types, and from engine text
// and JSON to Python objects (see bindings.h).
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include "bindings.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

std::string ShapeText(const py::array& array) {
  std::ostringstream out;
  out << "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    out << (i ? ", " : "") << array.shape(i);
  }
  out << (array.ndim() == 1 ? ",)" : ")");
  return out.str();
}

py::array AsArray(const py::handle& object, const std::string& what) {
  py::array array = py::array::ensure(object);
  if (!array) {
    throw Error(what, "expected an array of numbers, got " +
                          std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  return array;
}

void CheckRows3(const py::array& array, const std::string& what, const char* rows) {
  if (array.ndim() != 2 || array.shape(1) != 3) {
    throw Error(what, std::string("expected an array of shape (") + rows + ", 3), got shape " +
                          ShapeText(array));
  }
}

}  // namespace

Positions PositionsFromArray(const py::handle& object, const std::string& what) {
  py::array array = AsArray(object, what);
  CheckRows3(array, what, "#V");
  auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!values) throw Error(what, "cannot convert " + std::string(py::str(array.dtype())) +
                                     " values to float64");
  Positions positions(values.shape(0), 3);
  std::copy(values.data(), values.data() + values.size(), positions.data());
  return positions;
}

FaceIndices FaceIndicesFromArray(const py::handle& object, const std::string& what) {
  py::array array = AsArray(object, what);
  CheckRows3(array, what, "#F");
  // Casting floats would silently truncate 1.7 to 1; only an empty array may be float (that is
  // what numpy gives for np.zeros((0, 3)) or an empty list).
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u' && array.size() != 0) {
    throw Error(what, "expected integer vertex indices, got dtype " +
                          std::string(py::str(array.dtype())));
  }
  auto values = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!values) throw Error(what, "cannot convert the indices to integers");
  FaceIndices faces(values.shape(0), 3);
  const std::int64_t* data = values.data();
  for (py::ssize_t i = 0; i < values.size(); ++i) {
    if (data[i] < std::numeric_limits<int>::min() || data[i] > std::numeric_limits<int>::max()) {
      throw Error(what, "face " + std::to_string(i / 3) + " references vertex " +
                            std::to_string(data[i]) + ", which is out of range");
    }
    faces.data()[i] = static_cast<int>(data[i]);
  }
  return faces;
}

Eigen::VectorXd VectorFromArray(const py::handle& object, const std::string& what,
                                Eigen::Index expected_size) {
  py::array array = AsArray(object, what);
  if (array.ndim() != 1 || array.shape(0) != expected_size) {
    throw Error(what, "expected an array of shape (" + std::to_string(expected_size) +
                          ",), got shape " + ShapeText(array));
  }
  auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!values) throw Error(what, "cannot convert " + std::string(py::str(array.dtype())) +
                                     " values to float64");
  Eigen::VectorXd vector(values.shape(0));
  std::copy(values.data(), values.data() + values.size(), vector.data());
  return vector;
}

std::vector<int> IndicesFromArray(const py::handle& object, const std::string& what) {
  py::array array = AsArray(object, what);
  if (array.ndim() != 1) {
    throw Error(what, "expected a one-dimensional array of indices, got shape " + ShapeText(array));
  }
  // As for faces: a float index is a mistake, not something to truncate; an empty list is float.
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u' && array.size() != 0) {
    throw Error(what, "expected integer indices, got dtype " + std::string(py::str(array.dtype())));
  }
  auto values = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!values) throw Error(what, "cannot convert the indices to integers");
  std::vector<int> indices(static_cast<size_t>(values.size()));
  for (py::ssize_t i = 0; i < values.size(); ++i) {
    const std::int64_t value = values.data()[i];
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      throw Error(what, "index " + std::to_string(value) + " is out of range");
    }
    indices[static_cast<size_t>(i)] = static_cast<int>(value);
  }
  return indices;
}

py::str Utf8(const std::string& text) {
  PyObject* str = PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()),
                                       "replace");
  if (!str) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(str);
}

py::object JsonToPython(const nlohmann::json& json) {
  // The replace handler keeps a file name with invalid UTF-8 from failing the dump.
  const std::string text = json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return py::module_::import("json").attr("loads")(py::str(text));
}

nlohmann::json PythonToJson(const py::object& object) {
  if (object.is_none()) return nullptr;
  // bool before int: Python's True is an int too.
  if (py::isinstance<py::bool_>(object)) return object.cast<bool>();
  if (py::isinstance<py::int_>(object)) return object.cast<long long>();
  if (py::isinstance<py::float_>(object)) {
    const double value = object.cast<double>();
    // JSON has no NaN or infinity; as text they reach the parsers, whose messages then name the
    // entry ("constraints[0].points[0]: expected a number, got \"nan\"").
    if (!std::isfinite(value)) return py::str(object).cast<std::string>();
    return value;
  }
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::isinstance<py::dict>(object)) {
    nlohmann::json json = nlohmann::json::object();
    for (const auto& [key, value] : object.cast<py::dict>()) {
      json[py::str(key).cast<std::string>()] = PythonToJson(py::reinterpret_borrow<py::object>(value));
    }
    return json;
  }
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    nlohmann::json json = nlohmann::json::array();
    for (const auto& item : object) json.push_back(PythonToJson(py::reinterpret_borrow<py::object>(item)));
    return json;
  }
  // numpy arrays and scalars: their plain Python equivalents.
  if (py::hasattr(object, "tolist")) return PythonToJson(object.attr("tolist")());
  throw Error("python", fmt::format("cannot use a {} as JSON data (expected dict, list, str, number, bool or None)",
                                    py::str(object.get_type().attr("__name__")).cast<std::string>()));
}

std::function<bool(const IterationReport&)> ProgressBridge::Callback() {
  // A callback even without a callable: the solve runs with the GIL released, so Python's
  // SIGINT handler only sets a flag, and this is where the flag is seen and the solve stopped.
  return [this](const IterationReport& r) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (progress_.is_none()) return true;
      py::dict report;
      report["iteration"] = r.iteration;
      report["cost"] = r.cost;
      report["max_gradient"] = r.max_gradient;
      report["step_size"] = r.step_size;
      report["evaluate_seconds"] = r.evaluate_seconds;
      report["factor_seconds"] = r.factor_seconds;
      const py::object answer = progress_(report);
      return answer.is_none() || answer.cast<bool>();
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  };
}

void ProgressBridge::RethrowIfFailed() const {
  if (error_) std::rethrow_exception(error_);
}

}  // namespace formwork::python
