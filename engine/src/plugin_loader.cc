// SPDX-License-Identifier: MIT
// Finds plugin modules on disk, dlopens them (never unloads), checks their versions, calls their
// register function once and merges what they registered. Every failure is collected in the
// report, none stops the others: a user with one broken plugin still gets all the others, and
// sees every problem at once.
#include "formwork/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <spdlog/spdlog.h>

#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;

// What a module registered, kept per canonical path for the life of the process. The module is
// never unloaded, so the descriptors' factories (code in the module) stay valid; keeping them
// lets a second registry receive the items without calling the register function again.
struct ModuleRecord {
  std::string name;
  bool registered = false;       // register_items returned normally
  std::string register_failure;  // its exception message otherwise
  PluginRegistrar registrar;
};

std::mutex& LoaderMutex() {
  static std::mutex mutex;
  return mutex;
}

std::map<std::string, ModuleRecord>& ModuleRecords() {
  static std::map<std::string, ModuleRecord> records;
  return records;
}

std::vector<std::string> IdsOf(const PluginRegistrar& registrar) {
  std::vector<std::string> ids;
  for (const auto& descriptor : registrar.energy_blocks()) ids.push_back(descriptor.id);
  for (const auto& descriptor : registrar.panel_types()) ids.push_back(descriptor.id);
  return ids;
}

// Path of the module that registered `module_name`, for messages naming both sides of a clash.
std::string PathOfModule(const std::string& module_name) {
  for (const auto& [path, record] : ModuleRecords()) {
    if (record.registered && record.name == module_name) return path;
  }
  return "";
}

// Merges a registered module into `registry`, or records why it cannot be.
void MergeModule(PluginRegistry& registry, const std::string& path, const ModuleRecord& record,
                 PluginLoadReport& report) {
  // Check duplicates here (not only in Merge) so the message can give the other module's path.
  for (const std::string& id : IdsOf(record.registrar)) {
    const std::string other = registry.ModuleOf(id);
    if (other.empty()) continue;
    const std::string other_path = PathOfModule(other);
    report.failures.push_back(
        {path, "duplicate id '" + id + "': module '" + record.name + "' registers it, but module '" +
                   other + "'" + (other_path.empty() ? "" : " (" + other_path + ")") +
                   " already did; nothing from '" + record.name + "' was registered"});
    return;
  }
  try {
    registry.Merge(record.name, record.registrar);
  } catch (const Error& error) {
    report.failures.push_back({path, error.problem()});
    return;
  }
  LoadedModule loaded;
  loaded.name = record.name;
  loaded.path = path;
  for (const auto& descriptor : record.registrar.energy_blocks()) {
    loaded.energy_block_ids.push_back(descriptor.id);
  }
  for (const auto& descriptor : record.registrar.panel_types()) {
    loaded.panel_type_ids.push_back(descriptor.id);
  }
  spdlog::debug("formwork: loaded plugin module '{}' from {} ({} energy blocks, {} panel types)",
                loaded.name, path, loaded.energy_block_ids.size(), loaded.panel_type_ids.size());
  report.modules.push_back(std::move(loaded));
}

// True if everything the module registered is already in `registry` under its name.
bool AlreadyIn(const PluginRegistry& registry, const ModuleRecord& record) {
  const std::vector<std::string> ids = IdsOf(record.registrar);
  return std::all_of(ids.begin(), ids.end(),
                     [&](const std::string& id) { return registry.ModuleOf(id) == record.name; });
}

void LoadLocked(PluginRegistry& registry, const std::string& path, PluginLoadReport& report) {
  auto& records = ModuleRecords();
  auto cached = records.find(path);
  if (cached != records.end()) {
    const ModuleRecord& record = cached->second;
    if (!record.registered) {
      report.failures.push_back({path, record.register_failure});
    } else if (AlreadyIn(registry, record)) {
      spdlog::debug("formwork: plugin module {} is already loaded, skipped", path);
    } else {
      MergeModule(registry, path, record, report);
    }
    return;
  }

  // RTLD_LOCAL: modules must not see each other's symbols (two plugins may use the same helper
  // names). RTLD_NOW: a missing symbol is reported here, not as a crash in the middle of a solve.
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* message = dlerror();
    report.failures.push_back(
        {path, std::string("cannot load as a shared object: ") + (message ? message : "unknown error")});
    return;
  }
  // Never dlclose: descriptors, factories and objects created by the module live on in the
  // registry and in user data for the whole process.
  dlerror();
  void* symbol = dlsym(handle, FORMWORK_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) {
    report.failures.push_back({path, "no entry symbol '" FORMWORK_PLUGIN_ENTRY_SYMBOL
                                     "' (not a Formwork plugin, or built without FORMWORK_PLUGIN)"});
    return;
  }
  auto entry = reinterpret_cast<FormworkPluginEntry>(symbol);
  const FormworkPluginInfo* info = entry();
  if (!info) {
    report.failures.push_back({path, "entry '" FORMWORK_PLUGIN_ENTRY_SYMBOL "' returned no plugin info"});
    return;
  }
  // Check the ABI before reading any other field: a different ABI may lay the struct out
  // differently.
  if (info->abi_version != FORMWORK_PLUGIN_ABI_VERSION) {
    report.failures.push_back(
        {path, "plugin ABI version " + std::to_string(info->abi_version) + ", but this engine has " +
                   std::to_string(FORMWORK_PLUGIN_ABI_VERSION) + " (rebuild the plugin against it)"});
    return;
  }
  const std::string engine_version = info->engine_version ? info->engine_version : "";
  if (engine_version != FORMWORK_VERSION_STRING) {
    report.failures.push_back({path, "built for engine version '" + engine_version +
                                         "', but this engine is '" FORMWORK_VERSION_STRING
                                         "' (rebuild the plugin against it)"});
    return;
  }
  if (!info->name || !*info->name) {
    report.failures.push_back({path, "plugin info has no module name"});
    return;
  }
  if (!info->register_items) {
    report.failures.push_back({path, "plugin info of module '" + std::string(info->name) +
                                         "' has no register function"});
    return;
  }

  ModuleRecord record;
  record.name = info->name;
  // A fresh registrar per module: if register throws halfway, what it added so far is dropped.
  try {
    info->register_items(record.registrar);
    record.registered = true;
  } catch (const Error& error) {
    record.register_failure = "module '" + record.name + "' failed to register: " + error.what();
  } catch (const std::exception& error) {
    record.register_failure = "module '" + record.name + "' failed to register: " + error.what();
  } catch (...) {
    record.register_failure =
        "module '" + record.name + "' failed to register: unknown exception (not std::exception)";
  }
  if (!record.registered) record.registrar = PluginRegistrar();
  const ModuleRecord& stored = records.emplace(path, std::move(record)).first->second;
  if (!stored.registered) {
    report.failures.push_back({path, stored.register_failure});
    return;
  }
  MergeModule(registry, path, stored, report);
}

std::string NormalizedDirectory(const std::string& directory) {
  std::error_code error;
  fs::path normalized = fs::weakly_canonical(fs::path(directory), error);
  if (error) normalized = fs::path(directory).lexically_normal();
  std::string text = normalized.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

}  // namespace

std::string PluginLoadReport::FailureSummary() const {
  std::string summary;
  for (const PluginLoadFailure& failure : failures) {
    if (!summary.empty()) summary += '\n';
    summary += failure.path + ": " + failure.problem;
  }
  return summary;
}

std::vector<std::string> DefaultPluginDirectories() {
  std::vector<std::string> directories;
  auto add = [&directories](const std::string& directory) {
    if (directory.empty()) return;
    const std::string normalized = NormalizedDirectory(directory);
    if (std::find(directories.begin(), directories.end(), normalized) == directories.end()) {
      directories.push_back(normalized);
    }
  };

  // The engine library's own location, not the executable's: the CLI, the Python module and
  // the GUI live in different folders but share one engine and one plugin folder.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&DefaultPluginDirectories), &info) && info.dli_fname) {
    std::error_code error;
    fs::path library = fs::canonical(fs::path(info.dli_fname), error);
    if (error) library = fs::path(info.dli_fname);
    add((library.parent_path() / "formwork" / "plugins").string());
  } else {
    spdlog::debug("formwork: dladdr could not locate the engine library");
  }

  if (const char* path = std::getenv("FORMWORK_PLUGIN_PATH")) {
    const std::string list = path;
    size_t start = 0;
    while (start <= list.size()) {
      size_t colon = list.find(':', start);
      if (colon == std::string::npos) colon = list.size();
      add(list.substr(start, colon - start));
      start = colon + 1;
    }
  }
  return directories;
}

PluginLoadReport LoadPlugins(PluginRegistry& registry, const std::vector<std::string>& directories) {
  PluginLoadReport report;
  std::set<std::string> seen;  // a folder listed twice must not report its failures twice
  for (const std::string& directory : directories) {
    std::error_code error;
    if (!fs::is_directory(directory, error)) {
      spdlog::debug("formwork: plugin folder {} does not exist, skipped", directory);
      continue;
    }
    std::vector<fs::path> files;
    for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
      std::error_code status_error;
      if (it->path().extension() == ".so" && it->is_regular_file(status_error)) {
        files.push_back(it->path());
      }
    }
    if (error) {
      report.failures.push_back({directory, "cannot list plugin folder: " + error.message()});
    }
    std::sort(files.begin(), files.end(),
              [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
    for (const fs::path& file : files) {
      std::error_code canonical_error;
      const fs::path canonical = fs::canonical(file, canonical_error);
      const std::string key = canonical_error ? file.string() : canonical.string();
      if (!seen.insert(key).second) continue;
      LoadPluginModule(registry, key, report);
    }
  }
  return report;
}

void LoadPluginModule(PluginRegistry& registry, const std::string& path, PluginLoadReport& report) {
  std::error_code error;
  const fs::path canonical = fs::canonical(fs::path(path), error);
  if (error) {
    report.failures.push_back({path, "cannot open: " + error.message()});
    return;
  }
  std::lock_guard<std::mutex> lock(LoaderMutex());
  LoadLocked(registry, canonical.string(), report);
}

namespace {

struct GlobalPlugins {
  std::once_flag once;
  PluginRegistry registry;
  PluginLoadReport report;
};

GlobalPlugins& LoadedGlobalPlugins() {
  static GlobalPlugins plugins;
  std::call_once(plugins.once, [] {
    plugins.report = LoadPlugins(plugins.registry, DefaultPluginDirectories());
    if (!plugins.report.failures.empty()) {
      spdlog::debug("formwork: plugin load failures:\n{}", plugins.report.FailureSummary());
    }
  });
  return plugins;
}

}  // namespace

PluginRegistry& GlobalPluginRegistry() { return LoadedGlobalPlugins().registry; }

const PluginLoadReport& GlobalPluginLoadReport() { return LoadedGlobalPlugins().report; }

}  // namespace formwork
