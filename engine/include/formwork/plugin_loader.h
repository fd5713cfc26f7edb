// SPDX-License-Identifier: MIT
// Finds plugin modules on disk, loads them (never unloads) and registers their items.
#pragma once

#include <string>
#include <vector>

#include "formwork/plugin_registry.h"

namespace formwork {

struct LoadedModule {
  std::string name;  ///< from the module's FormworkPluginInfo
  std::string path;  ///< canonical path of the shared object
  std::vector<std::string> energy_block_ids;
  std::vector<std::string> panel_type_ids;
};

struct PluginLoadFailure {
  std::string path;     ///< the module that failed
  std::string problem;  ///< one line: why (dlopen error, missing entry, version, duplicate id)
};

struct PluginLoadReport {
  std::vector<LoadedModule> modules;
  std::vector<PluginLoadFailure> failures;
  /// All failures, one line each ("<path>: <problem>"), or "" if none.
  std::string FailureSummary() const;
};

/// The plugin folder next to the engine library (build tree and install tree have the same
/// layout: <libdir>/formwork/plugins), followed by the folders in FORMWORK_PLUGIN_PATH
/// (colon-separated), in that order, without duplicates.
std::vector<std::string> DefaultPluginDirectories();

/// Loads every `*.so` module in `directories` (non-recursive, sorted by file name) into
/// `registry`. A module already loaded into this process (same canonical path) is skipped.
/// Every failure is collected; none stops the others. Missing directories are ignored.
PluginLoadReport LoadPlugins(PluginRegistry& registry, const std::vector<std::string>& directories);

/// Loads one module file; failures go into `report`.
void LoadPluginModule(PluginRegistry& registry, const std::string& path, PluginLoadReport& report);

/// The process-wide registry, filled on first use from DefaultPluginDirectories(); the report
/// of that first load is kept for `formwork plugins`.
PluginRegistry& GlobalPluginRegistry();
const PluginLoadReport& GlobalPluginLoadReport();

}  // namespace formwork
