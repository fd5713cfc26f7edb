// SPDX-License-Identifier: MIT
// Parameters declared as data: one list per energy block or panel type drives the CLI, the
// Python keyword arguments, the GUI dialogs and validation.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace formwork {

enum class ParameterType { kBool, kInt, kDouble, kString };

/// Name of a parameter type as used in listings and JSON: "bool", "int", "double", "string".
const char* ParameterTypeName(ParameterType type);

using ParameterValue = std::variant<bool, std::int64_t, double, std::string>;
using ParameterValues = std::map<std::string, ParameterValue>;

/// One declared parameter. `minimum`/`maximum` apply to int and double parameters (inclusive);
/// `choices` to string parameters.
struct ParameterSpec {
  std::string name;     ///< snake_case key, e.g. "weight"
  ParameterType type = ParameterType::kDouble;
  ParameterValue default_value = 0.0;
  std::optional<double> minimum;
  std::optional<double> maximum;
  std::string unit;     ///< e.g. "m", "deg", "" for dimensionless
  std::string tooltip;  ///< one sentence for users
  /// String parameters that take one of a fixed set of words (a mode, a formula): the words, in
  /// the order a menu lists them; the default must be one of them. Empty: any string. Generated
  /// forms show a non-empty list as a combo box. Declaring choices on another type is refused
  /// by ResolveParameters (a plugin bug).
  std::vector<std::string> choices;
};

/// Text form of a value ("true", "3", "0.001", "abc").
std::string ParameterValueToString(const ParameterValue& value);

/// Completes `given` with defaults and checks names, types, ranges and choices. An int given
/// for a double parameter is converted. Throws formwork::Error naming `owner` (e.g. the energy
/// block id) and the parameter on an unknown name, a wrong type, a value out of range or a
/// string that is not one of the declared choices (the message lists them).
ParameterValues ResolveParameters(const std::string& owner, const std::vector<ParameterSpec>& specs,
                                  const ParameterValues& given);

/// Typed access to a resolved value; throws formwork::Error if missing or of another type.
double GetDouble(const ParameterValues& values, const std::string& name);
std::int64_t GetInt(const ParameterValues& values, const std::string& name);
bool GetBool(const ParameterValues& values, const std::string& name);
const std::string& GetString(const ParameterValues& values, const std::string& name);

}  // namespace formwork
