// SPDX-License-Identifier: MIT
// The plugin listing shared by `formwork plugins --json`, the Python module and the GUI: one
// JSON document with the folders searched, the modules loaded, their items and the failures.
#pragma once

#include <nlohmann/json.hpp>

#include "formwork/plugin_loader.h"

namespace formwork {

/// JSON of one parameter list: [{name, type, default, minimum, maximum, unit, tooltip}].
nlohmann::json ParametersToJson(const std::vector<ParameterSpec>& parameters);

/// {directories, modules: [{name, path, energy_blocks, panel_types}],
///  energy_blocks: [{id, label, description, module, parameters}], panel_types: [...],
///  failures: [{path, problem}]}
nlohmann::json PluginListingToJson(const PluginRegistry& registry, const PluginLoadReport& report,
                                   const std::vector<std::string>& directories);

}  // namespace formwork
