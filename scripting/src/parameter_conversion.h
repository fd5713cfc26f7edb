// SPDX-License-Identifier: MIT
// Internal to the Python module: declared parameters (formwork/parameter.h) to and from Python,
// shared by the generic factories of energy blocks and panel types, so both check keyword
// arguments and document themselves the same way.
#pragma once

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "formwork/parameter.h"

namespace formwork::python {

/// The Python type name of `value` ("float", "str", "numpy.float32" -> "float32").
std::string TypeName(const pybind11::handle& value);

/// A Python value as the variant of its own type. The check against the declared type is
/// ResolveParameters' (one message for C++, the CLI and Python), so the Python type is kept: a
/// bool stays a bool although bool is an int subclass (and is then refused for a double), a str
/// stays a str. Throws formwork::Error naming `owner` and `name` for other types and for ints
/// beyond 64 bits.
ParameterValue ParameterFromPython(const std::string& owner, const std::string& name, const pybind11::handle& value);

/// Keyword arguments resolved against `specs` (ResolveParameters: defaults filled in, unknown
/// names, wrong types and out-of-range values refused naming `owner` and the parameter).
ParameterValues ResolveKeywordParameters(const std::string& owner, const std::vector<ParameterSpec>& specs,
                                         const pybind11::kwargs& kwargs);

pybind11::object ParameterToPython(const ParameterValue& value);
/// Resolved values as a dict name -> bool, int, float or str.
pybind11::dict ParametersToPython(const ParameterValues& values);
/// "formwork.make_x('id', a=1, b='c')", the repr of a configured item.
std::string FactoryRepr(const std::string& factory, const std::string& id, const ParameterValues& values);

/// The text help() shows for a registered item: "label (id)", its description (written once,
/// in the plugin) and its declared parameters with types, defaults, ranges, units and tooltips.
std::string DeclaredItemDoc(const std::string& label, const std::string& id, const std::string& description,
                            const std::vector<ParameterSpec>& specs);

}  // namespace formwork::python
