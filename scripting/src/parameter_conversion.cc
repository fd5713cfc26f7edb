// SPDX-License-Identifier: MIT
#include "parameter_conversion.h"

#include <cstdint>

#include <fmt/format.h>

#include "bindings.h"
#include "formwork/error.h"

namespace formwork::python {

std::string TypeName(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

ParameterValue ParameterFromPython(const std::string& owner, const std::string& name, const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || TypeName(value) == "bool_") return PyObject_IsTrue(value.ptr()) == 1;
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyFloat_Check(value.ptr())) return PyFloat_AsDouble(value.ptr());
  if (PyIndex_Check(value.ptr())) {
    const py::int_ index = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
    long long v = 0;
    try {
      v = index.cast<long long>();
    } catch (const py::cast_error&) {
      throw Error(owner, fmt::format("parameter '{}' = {} does not fit a 64-bit int", name,
                                     py::repr(index).cast<std::string>()));
    }
    return static_cast<std::int64_t>(v);
  }
  // numpy.float32 and the like.
  if (py::hasattr(value, "__float__")) return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  throw Error(owner, fmt::format("parameter '{}': cannot use a {} (expected bool, int, float or str)", name,
                                 TypeName(value)));
}

ParameterValues ResolveKeywordParameters(const std::string& owner, const std::vector<ParameterSpec>& specs,
                                         const py::kwargs& kwargs) {
  ParameterValues given;
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    given[name] = ParameterFromPython(owner, name, value);
  }
  return ResolveParameters(owner, specs, given);
}

py::object ParameterToPython(const ParameterValue& value) {
  switch (value.index()) {
    case 0: return py::bool_(std::get<bool>(value));
    case 1: return py::int_(std::get<std::int64_t>(value));
    case 2: return py::float_(std::get<double>(value));
    default: return Utf8(std::get<std::string>(value));
  }
}

py::dict ParametersToPython(const ParameterValues& values) {
  py::dict d;
  for (const auto& [name, value] : values) d[Utf8(name)] = ParameterToPython(value);
  return d;
}

std::string FactoryRepr(const std::string& factory, const std::string& id, const ParameterValues& values) {
  std::string text = "formwork." + factory + "('" + id + "'";
  for (const auto& [name, value] : values) {
    text += ", " + name + "=" + py::repr(ParameterToPython(value)).cast<std::string>();
  }
  return text + ")";
}

std::string DeclaredItemDoc(const std::string& label, const std::string& id, const std::string& description,
                            const std::vector<ParameterSpec>& specs) {
  std::string doc = label + " (" + id + ")\n\n" + description + "\n\nParameters:\n";
  for (const ParameterSpec& p : specs) {
    doc += fmt::format("    {} ({}, default {}", p.name, ParameterTypeName(p.type), ParameterValueToString(p.default_value));
    if (p.minimum) doc += fmt::format(", >= {}", *p.minimum);
    if (p.maximum) doc += fmt::format(", <= {}", *p.maximum);
    if (!p.unit.empty()) doc += ", " + p.unit;
    for (size_t i = 0; i < p.choices.size(); ++i) doc += (i == 0 ? ", one of " : " ") + p.choices[i];
    doc += "): " + p.tooltip + "\n";
  }
  return doc;
}

}  // namespace formwork::python
