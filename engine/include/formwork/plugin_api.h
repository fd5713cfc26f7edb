// SPDX-License-Identifier: MIT
// The one C-linkage entry point every Formwork plugin module exports. The host dlopens each
// module, calls the entry, checks both versions, then calls `register_items` exactly once.
//
// A plugin's source:
//   static void Register(formwork::PluginRegistrar& registrar) { registrar.AddEnergyBlock(...); }
//   FORMWORK_PLUGIN("energy_position", Register)
#pragma once

#include <cstdint>

#include "formwork/plugin_registry.h"
#include "formwork/version.h"

/// Bumped whenever a type a plugin sees (descriptors, EnergyBlock, PanelType, Mesh) changes.
/// 3: ParameterSpec::choices.
#define FORMWORK_PLUGIN_ABI_VERSION 3u
/// Name of the exported entry symbol.
#define FORMWORK_PLUGIN_ENTRY_SYMBOL "formwork_plugin_entry"

extern "C" {

struct FormworkPluginInfo {
  std::uint32_t abi_version;   ///< FORMWORK_PLUGIN_ABI_VERSION the module was built with
  const char* engine_version;  ///< FORMWORK_VERSION_STRING the module was built against
  const char* name;            ///< module name, e.g. "energy_position"
  /// Adds the module's items; may throw formwork::Error (reported by the loader).
  void (*register_items)(formwork::PluginRegistrar& registrar);
};

using FormworkPluginEntry = const FormworkPluginInfo* (*)();
}

#define FORMWORK_PLUGIN(module_name, register_function)                                     \
  extern "C" __attribute__((visibility("default"))) const FormworkPluginInfo*               \
  formwork_plugin_entry() {                                                                 \
    static const FormworkPluginInfo info{FORMWORK_PLUGIN_ABI_VERSION, FORMWORK_VERSION_STRING, \
                                         module_name, &register_function};                  \
    return &info;                                                                           \
  }
