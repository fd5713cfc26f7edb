// SPDX-License-Identifier: MIT
// The two registries plugins fill: energy blocks and panel types, each keyed by a stable dotted
// id and remembering which module registered it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "formwork/energy_block.h"
#include "formwork/panel_type.h"

namespace formwork {

/// Collects what one module registers. The loader hands a fresh registrar to each module's
/// register function and merges it into the registry only if the whole call succeeded, so a
/// module that throws halfway leaves nothing behind.
class PluginRegistrar {
 public:
  /// Throws formwork::Error if the id is empty, not dotted lower case, or already added here,
  /// or if the descriptor has no factory.
  void AddEnergyBlock(EnergyBlockDescriptor descriptor);
  void AddPanelType(PanelTypeDescriptor descriptor);

  const std::vector<EnergyBlockDescriptor>& energy_blocks() const { return energy_blocks_; }
  const std::vector<PanelTypeDescriptor>& panel_types() const { return panel_types_; }

 private:
  std::vector<EnergyBlockDescriptor> energy_blocks_;
  std::vector<PanelTypeDescriptor> panel_types_;
};

/// Energy block and panel type descriptors by id, each with its module's name.
class PluginRegistry {
 public:
  /// Adds everything `registrar` holds, as registered by module `module`. Throws
  /// formwork::Error, adding nothing, if an id is already registered: the message names the id
  /// and both modules.
  void Merge(const std::string& module, const PluginRegistrar& registrar);

  /// Null if no such id.
  const EnergyBlockDescriptor* FindEnergyBlock(const std::string& id) const;
  const PanelTypeDescriptor* FindPanelType(const std::string& id) const;

  /// Throws formwork::Error listing the known ids if there is no such id.
  const EnergyBlockDescriptor& GetEnergyBlock(const std::string& id) const;
  const PanelTypeDescriptor& GetPanelType(const std::string& id) const;

  /// All descriptors, sorted by id.
  std::vector<const EnergyBlockDescriptor*> energy_blocks() const;
  std::vector<const PanelTypeDescriptor*> panel_types() const;

  /// The module that registered an id ("" if unknown).
  std::string ModuleOf(const std::string& id) const;

 private:
  std::map<std::string, EnergyBlockDescriptor> energy_blocks_;
  std::map<std::string, PanelTypeDescriptor> panel_types_;
  std::map<std::string, std::string> module_of_;
};

}  // namespace formwork
