// SPDX-License-Identifier: MIT
// Registrar (what one module adds) and registry (everything loaded, by id, with its module).
// Ids are validated here once so every front end (CLI, Python, GUI) can rely on their form.
#include "formwork/plugin_registry.h"

#include <algorithm>
#include <set>

#include "formwork/error.h"

namespace formwork {
namespace {

constexpr const char* kRegistrarWhere = "plugin registrar";
constexpr const char* kRegistryWhere = "plugin registry";

bool IsLowerWord(const std::string& word) {
  if (word.empty() || word[0] < 'a' || word[0] > 'z') return false;
  return std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// "energy.position", "panel.torus", "energy.curvature_2": at least two words separated by dots,
// each starting with a lower-case letter. Scripts and saved sessions key on these strings.
bool IsDottedLowerCase(const std::string& id) {
  size_t start = 0;
  int words = 0;
  while (true) {
    const size_t dot = id.find('.', start);
    if (!IsLowerWord(id.substr(start, dot == std::string::npos ? std::string::npos : dot - start))) {
      return false;
    }
    ++words;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return words >= 2;
}

template <typename Descriptor>
void CheckNew(const char* kind, const Descriptor& descriptor,
              const std::vector<EnergyBlockDescriptor>& energy_blocks,
              const std::vector<PanelTypeDescriptor>& panel_types) {
  const std::string& id = descriptor.id;
  if (id.empty()) throw Error(kRegistrarWhere, std::string(kind) + " with an empty id");
  if (!IsDottedLowerCase(id)) {
    throw Error(kRegistrarWhere, std::string(kind) + " id '" + id +
                                     "' is not dotted lower case (e.g. \"energy.position\")");
  }
  // Energy blocks and panel types share one id space, so ModuleOf(id) is unambiguous.
  auto same = [&id](const auto& other) { return other.id == id; };
  if (std::any_of(energy_blocks.begin(), energy_blocks.end(), same) ||
      std::any_of(panel_types.begin(), panel_types.end(), same)) {
    throw Error(kRegistrarWhere, std::string(kind) + " id '" + id + "' is added twice");
  }
  if (!descriptor.create) {
    throw Error(kRegistrarWhere, std::string(kind) + " '" + id + "' has no factory (create)");
  }
}

template <typename Descriptor>
std::vector<const Descriptor*> SortedValues(const std::map<std::string, Descriptor>& items) {
  std::vector<const Descriptor*> result;
  result.reserve(items.size());
  for (const auto& item : items) result.push_back(&item.second);  // std::map is sorted by id
  return result;
}

template <typename Descriptor>
std::string KnownIds(const std::map<std::string, Descriptor>& items) {
  if (items.empty()) return "none are registered";
  std::string ids = "known: ";
  bool first = true;
  for (const auto& item : items) {
    if (!first) ids += ", ";
    ids += item.first;
    first = false;
  }
  return ids;
}

}  // namespace

void PluginRegistrar::AddEnergyBlock(EnergyBlockDescriptor descriptor) {
  CheckNew("energy block", descriptor, energy_blocks_, panel_types_);
  energy_blocks_.push_back(std::move(descriptor));
}

void PluginRegistrar::AddPanelType(PanelTypeDescriptor descriptor) {
  CheckNew("panel type", descriptor, energy_blocks_, panel_types_);
  panel_types_.push_back(std::move(descriptor));
}

void PluginRegistry::Merge(const std::string& module, const PluginRegistrar& registrar) {
  // Check everything before adding anything: a failed merge must leave the registry unchanged.
  std::set<std::string> ids;
  auto check = [&](const std::string& id) {
    auto it = module_of_.find(id);
    if (it != module_of_.end()) {
      throw Error(kRegistryWhere, "duplicate id '" + id + "': module '" + module +
                                      "' registers it, but module '" + it->second +
                                      "' already did");
    }
    if (!ids.insert(id).second) {
      throw Error(kRegistryWhere, "duplicate id '" + id + "' within module '" + module + "'");
    }
  };
  for (const auto& descriptor : registrar.energy_blocks()) check(descriptor.id);
  for (const auto& descriptor : registrar.panel_types()) check(descriptor.id);

  for (const auto& descriptor : registrar.energy_blocks()) {
    energy_blocks_.emplace(descriptor.id, descriptor);
    module_of_.emplace(descriptor.id, module);
  }
  for (const auto& descriptor : registrar.panel_types()) {
    panel_types_.emplace(descriptor.id, descriptor);
    module_of_.emplace(descriptor.id, module);
  }
}

const EnergyBlockDescriptor* PluginRegistry::FindEnergyBlock(const std::string& id) const {
  auto it = energy_blocks_.find(id);
  return it == energy_blocks_.end() ? nullptr : &it->second;
}

const PanelTypeDescriptor* PluginRegistry::FindPanelType(const std::string& id) const {
  auto it = panel_types_.find(id);
  return it == panel_types_.end() ? nullptr : &it->second;
}

const EnergyBlockDescriptor& PluginRegistry::GetEnergyBlock(const std::string& id) const {
  const EnergyBlockDescriptor* descriptor = FindEnergyBlock(id);
  if (!descriptor) {
    throw Error(kRegistryWhere, "no energy block '" + id + "' (" + KnownIds(energy_blocks_) + ")");
  }
  return *descriptor;
}

const PanelTypeDescriptor& PluginRegistry::GetPanelType(const std::string& id) const {
  const PanelTypeDescriptor* descriptor = FindPanelType(id);
  if (!descriptor) {
    throw Error(kRegistryWhere, "no panel type '" + id + "' (" + KnownIds(panel_types_) + ")");
  }
  return *descriptor;
}

std::vector<const EnergyBlockDescriptor*> PluginRegistry::energy_blocks() const {
  return SortedValues(energy_blocks_);
}

std::vector<const PanelTypeDescriptor*> PluginRegistry::panel_types() const {
  return SortedValues(panel_types_);
}

std::string PluginRegistry::ModuleOf(const std::string& id) const {
  auto it = module_of_.find(id);
  return it == module_of_.end() ? std::string() : it->second;
}

}  // namespace formwork
