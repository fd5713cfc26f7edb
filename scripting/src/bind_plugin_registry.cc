// SPDX-License-Identifier: MIT
// The plugin registry as plain Python data: which modules were loaded, which failed, and the
// energy blocks and panel types they registered with their declared parameters. Everything goes
// through PluginListingToJson, so the dicts are exactly what `formwork plugins --json` prints
// and what the GUI shows.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/plugin_listing.h"
#include "formwork/plugin_loader.h"
#include "formwork/plugin_registry.h"

namespace formwork::python {
namespace {

// What load_plugins() added after the first, global load: GlobalPluginLoadReport() describes
// only that first load, and plugins() should list everything this process has loaded.
PluginLoadReport& ExtraLoadReport() {
  static PluginLoadReport report;
  return report;
}
std::vector<std::string>& ExtraDirectories() {
  static std::vector<std::string> directories;
  return directories;
}

nlohmann::json Listing() {
  // GlobalPluginRegistry() performs the first load; the report only exists after it.
  const PluginRegistry& registry = GlobalPluginRegistry();
  PluginLoadReport report = GlobalPluginLoadReport();
  const PluginLoadReport& extra = ExtraLoadReport();
  report.modules.insert(report.modules.end(), extra.modules.begin(), extra.modules.end());
  report.failures.insert(report.failures.end(), extra.failures.begin(), extra.failures.end());
  std::vector<std::string> directories = DefaultPluginDirectories();
  directories.insert(directories.end(), ExtraDirectories().begin(), ExtraDirectories().end());
  return PluginListingToJson(registry, report, directories);
}

// The one item of `kind` ("energy_blocks" or "panel_types") with `id`; the caller has checked
// that it exists.
nlohmann::json ListedItem(const char* kind, const std::string& id) {
  const nlohmann::json listing = Listing();  // a named local: the loop refers into it
  for (const nlohmann::json& item : listing[kind]) {
    if (item["id"] == id) return item;
  }
  throw Error("plugin registry", "'" + id + "' is registered but not listed");
}

constexpr const char* kItemFields = R"doc(
Each item is a dict:
    id: stable dotted lower-case id, e.g. "energy.position" or "panel.plane"
    label: short human name
    description: one paragraph
    module: name of the plugin module that registered it
    parameters: list of dicts {name, type ("bool", "int", "double" or "string"), default
        (of that type), minimum, maximum (float, or None if unbounded), unit ("" if
        dimensionless), tooltip, choices (the allowed strings of a string parameter that
        takes one of a fixed set; [] otherwise)}
)doc";

}  // namespace

void BindPluginRegistry(py::module_& m) {
  // pybind11 copies docstrings while def() runs, so locals suffice.
  const std::string energy_blocks_doc =
      std::string("The registered energy blocks, sorted by id.\n") + kItemFields;
  const std::string panel_types_doc =
      std::string("The registered panel (mold) types, sorted by id.\n") + kItemFields;

  m.def(
      "plugins", []() { return JsonToPython(Listing()); },
      R"doc(
What the plugin loader found, exactly as `formwork plugins --json` prints it: a dict with
    directories: the folders searched (the plugin folder next to the engine library, the
        folders of FORMWORK_PLUGIN_PATH, then folders given to load_plugins)
    modules: list of dicts {name, path, energy_blocks, panel_types} (the ids it registered)
    energy_blocks, panel_types: as energy_blocks() and panel_types() return them
    failures: list of dicts {path, problem}, one per module that could not be loaded
The default folders are loaded on first use of the registry.
)doc");

  m.def(
      "load_plugins",
      [](const std::filesystem::path& directory) {
        const std::string path = directory.string();
        std::error_code error;
        // The loader ignores missing folders (the default path may name absent ones), but a
        // folder a script names explicitly is expected to exist: a typo must not pass silently.
        if (!std::filesystem::is_directory(directory, error)) {
          throw Error(path, "no such plugin directory");
        }
        const PluginLoadReport report = LoadPlugins(GlobalPluginRegistry(), {path});
        ExtraDirectories().push_back(path);
        PluginLoadReport& extra = ExtraLoadReport();
        extra.modules.insert(extra.modules.end(), report.modules.begin(), report.modules.end());
        extra.failures.insert(extra.failures.end(), report.failures.begin(),
                              report.failures.end());
        // Same shapes as in plugins(); the items listed are those of the whole registry.
        const nlohmann::json listing =
            PluginListingToJson(GlobalPluginRegistry(), report, {path});
        py::dict result;
        result["modules"] = JsonToPython(listing["modules"]);
        result["failures"] = JsonToPython(listing["failures"]);
        return result;
      },
      py::arg("directory"), R"doc(
Loads every *.so plugin module in `directory` (str or os.PathLike; non-recursive, by file
name) into the global registry. Modules already loaded into this process are skipped.
Failures do not raise: they are returned (and listed by plugins() from then on).

Returns:
    dict {modules, failures} of this call only, shaped as in plugins().

Raises:
    formwork.Error: if `directory` is not an existing folder.
)doc");

  m.def(
      "energy_blocks", []() { return JsonToPython(Listing()["energy_blocks"]); },
      energy_blocks_doc.c_str());
  m.def(
      "energy_block",
      [](const std::string& id) {
        GlobalPluginRegistry().GetEnergyBlock(id);  // throws, listing the known ids
        return JsonToPython(ListedItem("energy_blocks", id));
      },
      py::arg("id"),
      "The energy block `id` as a dict (fields as in energy_blocks()); raises formwork.Error\n"
      "listing the known ids if there is no such block.");
  m.def(
      "panel_types", []() { return JsonToPython(Listing()["panel_types"]); },
      panel_types_doc.c_str());
  m.def(
      "panel_type",
      [](const std::string& id) {
        GlobalPluginRegistry().GetPanelType(id);  // throws, listing the known ids
        return JsonToPython(ListedItem("panel_types", id));
      },
      py::arg("id"),
      "The panel type `id` as a dict (fields as in panel_types()); raises formwork.Error\n"
      "listing the known ids if there is no such type.");
}

}  // namespace formwork::python
