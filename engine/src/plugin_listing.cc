// SPDX-License-Identifier: MIT
// JSON form of the plugin registry and load report.
#include "formwork/plugin_listing.h"

namespace formwork {

namespace {

nlohmann::json ValueToJson(const ParameterValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

template <typename Descriptor>
nlohmann::json DescriptorsToJson(const PluginRegistry& registry,
                                 const std::vector<const Descriptor*>& descriptors) {
  nlohmann::json list = nlohmann::json::array();
  for (const Descriptor* d : descriptors) {
    list.push_back({{"id", d->id},
                    {"label", d->label},
                    {"description", d->description},
                    {"module", registry.ModuleOf(d->id)},
                    {"parameters", ParametersToJson(d->parameters)}});
  }
  return list;
}

}  // namespace

nlohmann::json ParametersToJson(const std::vector<ParameterSpec>& parameters) {
  nlohmann::json list = nlohmann::json::array();
  for (const ParameterSpec& p : parameters) {
    nlohmann::json item = {{"name", p.name},
                           {"type", ParameterTypeName(p.type)},
                           {"default", ValueToJson(p.default_value)},
                           {"unit", p.unit},
                           {"tooltip", p.tooltip}};
    item["minimum"] = p.minimum ? nlohmann::json(*p.minimum) : nlohmann::json(nullptr);
    item["maximum"] = p.maximum ? nlohmann::json(*p.maximum) : nlohmann::json(nullptr);
    item["choices"] = p.choices;  // [] for a free string and for other types
    list.push_back(item);
  }
  return list;
}

nlohmann::json PluginListingToJson(const PluginRegistry& registry, const PluginLoadReport& report,
                                   const std::vector<std::string>& directories) {
  nlohmann::json out;
  out["directories"] = directories;
  out["modules"] = nlohmann::json::array();
  for (const LoadedModule& m : report.modules) {
    out["modules"].push_back({{"name", m.name},
                              {"path", m.path},
                              {"energy_blocks", m.energy_block_ids},
                              {"panel_types", m.panel_type_ids}});
  }
  out["energy_blocks"] = DescriptorsToJson(registry, registry.energy_blocks());
  out["panel_types"] = DescriptorsToJson(registry, registry.panel_types());
  out["failures"] = nlohmann::json::array();
  for (const PluginLoadFailure& f : report.failures) {
    out["failures"].push_back({{"path", f.path}, {"problem", f.problem}});
  }
  return out;
}

}  // namespace formwork
