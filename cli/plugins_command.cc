// SPDX-License-Identifier: MIT
// `formwork plugins [--json]`: loaded modules, their energy blocks and panel types, and every
// module that failed to load.
#include <iostream>

#include <fmt/format.h>

#include "commands.h"
#include "formwork/plugin_listing.h"

namespace formwork::cli {

namespace {

template <typename Descriptor>
void PrintDescriptors(const char* title, const PluginRegistry& registry,
                      const std::vector<const Descriptor*>& descriptors) {
  std::cout << fmt::format("{} ({}):\n", title, descriptors.size());
  for (const Descriptor* d : descriptors) {
    std::cout << fmt::format("  {:<24} {:<28} [{}]\n", d->id, d->label, registry.ModuleOf(d->id));
    for (const ParameterSpec& p : d->parameters) {
      std::cout << fmt::format("      {:<20} {:<7} default {}{}{}\n", p.name, ParameterTypeName(p.type),
                               ParameterValueToString(p.default_value),
                               p.unit.empty() ? "" : " " + p.unit,
                               p.tooltip.empty() ? "" : "  " + p.tooltip);
    }
  }
}

}  // namespace

Runner AddPluginsCommand(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand(
      "plugins", "List plugin modules, their energy blocks and panel types, and load failures "
                 "(plugin folder of the build or install tree, then FORMWORK_PLUGIN_PATH)");
  command->add_flag("--json", *json, "Print one JSON object on stdout");
  return [json]() {
    const PluginRegistry& registry = GlobalPluginRegistry();
    const PluginLoadReport& report = GlobalPluginLoadReport();
    if (*json) {
      const nlohmann::json out =
          PluginListingToJson(registry, report, DefaultPluginDirectories());
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "plugin folders:\n";
      for (const std::string& d : DefaultPluginDirectories()) std::cout << "  " << d << "\n";
      std::cout << fmt::format("modules ({}):\n", report.modules.size());
      for (const LoadedModule& m : report.modules) {
        std::cout << fmt::format("  {:<24} {}\n", m.name, m.path);
      }
      PrintDescriptors("energy blocks", registry, registry.energy_blocks());
      PrintDescriptors("panel types", registry, registry.panel_types());
      if (!report.failures.empty()) {
        std::cout << fmt::format("failures ({}):\n", report.failures.size());
        for (const PluginLoadFailure& f : report.failures) {
          std::cout << fmt::format("  {}: {}\n", f.path, f.problem);
        }
      }
    }
    // Failed modules are reported, not fatal: the rest of the tool still works.
    return report.failures.empty() ? kExitOk : kExitError;
  };
}

}  // namespace formwork::cli
