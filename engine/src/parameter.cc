// SPDX-License-Identifier: MIT
// Parameters declared as data: text forms, resolution of user-given values against the declared
// list (defaults, names, types, ranges) and typed access for factories.
#include "formwork/parameter.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "formwork/error.h"

namespace formwork {
namespace {

ParameterType TypeOf(const ParameterValue& value) {
  switch (value.index()) {
    case 0: return ParameterType::kBool;
    case 1: return ParameterType::kInt;
    case 2: return ParameterType::kDouble;
    default: return ParameterType::kString;
  }
}

// The shortest decimal text that reads back as the same double, so listings show "0.001"
// rather than "0.0010000000000000000208".
std::string ShortestDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[40];
  // Whole numbers read better as "100" than as the shorter "1e+02".
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string KnownNames(const std::vector<ParameterSpec>& specs) {
  if (specs.empty()) return "it has no parameters";
  std::string names = "known: ";
  for (size_t i = 0; i < specs.size(); ++i) {
    if (i > 0) names += ", ";
    names += specs[i].name;
  }
  return names;
}

// Range checks run on doubles: int parameters hold values far below 2^53 in practice, and the
// declared bounds are doubles anyway.
void CheckRange(const std::string& owner, const ParameterSpec& spec, double value,
                const ParameterValue& shown) {
  if (spec.type == ParameterType::kDouble && !std::isfinite(value)) {
    throw Error(owner, "parameter '" + spec.name + "' = " + ParameterValueToString(shown) +
                           " is not a finite number");
  }
  if (spec.minimum && value < *spec.minimum) {
    throw Error(owner, "parameter '" + spec.name + "' = " + ParameterValueToString(shown) +
                           " is below the minimum " + ShortestDouble(*spec.minimum));
  }
  if (spec.maximum && value > *spec.maximum) {
    throw Error(owner, "parameter '" + spec.name + "' = " + ParameterValueToString(shown) +
                           " is above the maximum " + ShortestDouble(*spec.maximum));
  }
}

// "incircle, cotangent or angle" for messages.
std::string ChoiceList(const std::vector<std::string>& choices) {
  std::string text;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) text += i + 1 == choices.size() ? " or " : ", ";
    text += "\"" + choices[i] + "\"";
  }
  return text;
}

void CheckChoice(const std::string& owner, const ParameterSpec& spec, const std::string& value,
                 bool is_default) {
  if (spec.choices.empty()) return;
  for (const std::string& choice : spec.choices) {
    if (choice == value) return;
  }
  throw Error(owner, "parameter '" + spec.name + "' = \"" + value + "\" is not one of the choices " +
                         ChoiceList(spec.choices) + (is_default ? " (declared default)" : ""));
}

const ParameterValue& Find(const ParameterValues& values, const std::string& name,
                           ParameterType type) {
  auto it = values.find(name);
  if (it == values.end()) throw Error("parameters", "no parameter '" + name + "'");
  if (TypeOf(it->second) != type) {
    throw Error("parameters", "parameter '" + name + "' is " + ParameterTypeName(TypeOf(it->second)) +
                                  ", not " + ParameterTypeName(type));
  }
  return it->second;
}

}  // namespace

const char* ParameterTypeName(ParameterType type) {
  switch (type) {
    case ParameterType::kBool: return "bool";
    case ParameterType::kInt: return "int";
    case ParameterType::kDouble: return "double";
    case ParameterType::kString: return "string";
  }
  return "unknown";
}

std::string ParameterValueToString(const ParameterValue& value) {
  switch (value.index()) {
    case 0: return std::get<bool>(value) ? "true" : "false";
    case 1: return std::to_string(std::get<std::int64_t>(value));
    case 2: return ShortestDouble(std::get<double>(value));
    default: return std::get<std::string>(value);
  }
}

ParameterValues ResolveParameters(const std::string& owner, const std::vector<ParameterSpec>& specs,
                                  const ParameterValues& given) {
  for (const auto& [name, value] : given) {
    bool known = false;
    for (const ParameterSpec& spec : specs) known = known || spec.name == name;
    if (!known) throw Error(owner, "unknown parameter '" + name + "' (" + KnownNames(specs) + ")");
  }

  ParameterValues resolved;
  for (const ParameterSpec& spec : specs) {
    auto it = given.find(spec.name);
    ParameterValue value = it != given.end() ? it->second : spec.default_value;
    // Scripts and JSON write "weight=1" for 1.0; accepting it avoids a surprising type error.
    if (spec.type == ParameterType::kDouble && TypeOf(value) == ParameterType::kInt) {
      value = static_cast<double>(std::get<std::int64_t>(value));
    }
    if (TypeOf(value) != spec.type) {
      const bool is_default = it == given.end();
      throw Error(owner, std::string("parameter '") + spec.name + "' expects " +
                             ParameterTypeName(spec.type) + ", got " +
                             ParameterTypeName(TypeOf(value)) + " " + ParameterValueToString(value) +
                             (is_default ? " (declared default)" : ""));
    }
    if (!spec.choices.empty() && spec.type != ParameterType::kString) {
      throw Error(owner, std::string("parameter '") + spec.name + "' declares choices but is " +
                             ParameterTypeName(spec.type) + "; only string parameters take choices");
    }
    if (spec.type == ParameterType::kString) {
      CheckChoice(owner, spec, std::get<std::string>(value), it == given.end());
    } else if (spec.type == ParameterType::kDouble) {
      CheckRange(owner, spec, std::get<double>(value), value);
    } else if (spec.type == ParameterType::kInt) {
      CheckRange(owner, spec, static_cast<double>(std::get<std::int64_t>(value)), value);
    }
    resolved.emplace(spec.name, std::move(value));
  }
  return resolved;
}

double GetDouble(const ParameterValues& values, const std::string& name) {
  return std::get<double>(Find(values, name, ParameterType::kDouble));
}

std::int64_t GetInt(const ParameterValues& values, const std::string& name) {
  return std::get<std::int64_t>(Find(values, name, ParameterType::kInt));
}

bool GetBool(const ParameterValues& values, const std::string& name) {
  return std::get<bool>(Find(values, name, ParameterType::kBool));
}

const std::string& GetString(const ParameterValues& values, const std::string& name) {
  return std::get<std::string>(Find(values, name, ParameterType::kString));
}

}  // namespace formwork
