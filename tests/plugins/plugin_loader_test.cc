// SPDX-License-Identifier: MIT
// The plugin loader against fake modules (one folder per failure case) and the real plugins of
// the build tree: every failure reported with its path, all collected in one call, nothing left
// behind by a failing module, no re-registration on a second load.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <thread>

#include "formwork/plugin_api.h"
#include "formwork/plugin_loader.h"
#include "formwork/version.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;

std::string Fake(const std::string& name) { return std::string(FORMWORK_FAKE_PLUGIN_DIR) + "/" + name; }

std::string Canonical(const std::string& path) { return fs::canonical(path).string(); }

// The one failure whose path ends in `file`, or fail the test.
const PluginLoadFailure* FailureFor(const PluginLoadReport& report, const std::string& file) {
  const PluginLoadFailure* found = nullptr;
  for (const PluginLoadFailure& failure : report.failures) {
    if (fs::path(failure.path).filename() == file) {
      EXPECT_EQ(found, nullptr) << "two failures for " << file;
      found = &failure;
    }
  }
  EXPECT_NE(found, nullptr) << "no failure for " << file << "; report:\n" << report.FailureSummary();
  return found;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PluginLoader, GoodModuleRegistersItsItems) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("good")});
  EXPECT_TRUE(report.failures.empty()) << report.FailureSummary();
  EXPECT_EQ(report.FailureSummary(), "");
  ASSERT_EQ(report.modules.size(), 1u);
  EXPECT_EQ(report.modules[0].name, "fake_good");
  EXPECT_EQ(report.modules[0].path, Canonical(Fake("good/good.so")));
  EXPECT_EQ(report.modules[0].energy_block_ids, std::vector<std::string>{"test.good_energy"});
  EXPECT_EQ(report.modules[0].panel_type_ids, std::vector<std::string>{"test.good_panel"});
  ASSERT_NE(registry.FindEnergyBlock("test.good_energy"), nullptr);
  ASSERT_NE(registry.FindPanelType("test.good_panel"), nullptr);
  EXPECT_EQ(registry.ModuleOf("test.good_energy"), "fake_good");
  // The factory is code inside the module: it must still work after loading.
  EXPECT_NE(registry.GetEnergyBlock("test.good_energy").create({}), nullptr);
}

TEST(PluginLoader, SameFolderTwiceDoesNotReRegister) {
  PluginRegistry registry;
  const PluginLoadReport first = LoadPlugins(registry, {Fake("good")});
  ASSERT_EQ(first.modules.size(), 1u) << first.FailureSummary();
  const PluginLoadReport second = LoadPlugins(registry, {Fake("good"), Fake("good/")});
  EXPECT_TRUE(second.failures.empty()) << "a second load must not be a duplicate-id failure:\n"
                                       << second.FailureSummary();
  EXPECT_TRUE(second.modules.empty());
  EXPECT_EQ(registry.energy_blocks().size(), 1u);
  EXPECT_EQ(registry.panel_types().size(), 1u);
}

TEST(PluginLoader, AnotherRegistryReceivesAnAlreadyLoadedModule) {
  PluginRegistry first;
  LoadPlugins(first, {Fake("good")});
  PluginRegistry second;
  const PluginLoadReport report = LoadPlugins(second, {Fake("good")});
  EXPECT_TRUE(report.failures.empty()) << report.FailureSummary();
  ASSERT_EQ(report.modules.size(), 1u);
  EXPECT_NE(second.FindEnergyBlock("test.good_energy"), nullptr);
}

TEST(PluginLoader, WrongAbiVersion) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("abi")});
  ASSERT_EQ(report.failures.size(), 1u) << report.FailureSummary();
  EXPECT_EQ(report.failures[0].path, Canonical(Fake("abi/wrong_abi.so")));
  // The fake module declares this engine's ABI version + 998 (tests/plugins/fake/fake_plugin.cc).
  const std::string declared = "ABI version " + std::to_string(FORMWORK_PLUGIN_ABI_VERSION + 998u);
  EXPECT_TRUE(Contains(report.failures[0].problem, declared)) << report.failures[0].problem;
  EXPECT_TRUE(report.modules.empty());
  EXPECT_EQ(registry.FindEnergyBlock("test.should_not_load"), nullptr);
}

TEST(PluginLoader, WrongEngineVersion) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("engine_version")});
  ASSERT_EQ(report.failures.size(), 1u) << report.FailureSummary();
  const std::string& problem = report.failures[0].problem;
  EXPECT_TRUE(Contains(problem, "0.0.0-wrong")) << problem;
  EXPECT_TRUE(Contains(problem, FORMWORK_VERSION_STRING)) << problem;
  EXPECT_TRUE(registry.energy_blocks().empty());
}

TEST(PluginLoader, MissingEntrySymbol) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("no_entry")});
  ASSERT_EQ(report.failures.size(), 1u) << report.FailureSummary();
  EXPECT_TRUE(Contains(report.failures[0].problem, "formwork_plugin_entry"))
      << report.failures[0].problem;
  EXPECT_TRUE(registry.energy_blocks().empty());
}

TEST(PluginLoader, NotASharedObject) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("not_elf")});
  ASSERT_EQ(report.failures.size(), 1u) << report.FailureSummary();
  EXPECT_EQ(report.failures[0].path, Canonical(Fake("not_elf/bad.so")));
  EXPECT_TRUE(Contains(report.failures[0].problem, "cannot load as a shared object"))
      << report.failures[0].problem;
}

TEST(PluginLoader, DuplicateIdNamesTheIdAndBothModules) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("duplicate")});
  ASSERT_EQ(report.modules.size(), 1u) << report.FailureSummary();
  EXPECT_EQ(report.modules[0].name, "fake_dup_a") << "modules load in file name order";
  ASSERT_EQ(report.failures.size(), 1u) << report.FailureSummary();
  const PluginLoadFailure& failure = report.failures[0];
  EXPECT_EQ(failure.path, Canonical(Fake("duplicate/dup_b.so")));
  EXPECT_TRUE(Contains(failure.problem, "'test.duplicate'")) << failure.problem;
  EXPECT_TRUE(Contains(failure.problem, "fake_dup_a")) << failure.problem;
  EXPECT_TRUE(Contains(failure.problem, "fake_dup_b")) << failure.problem;
  EXPECT_TRUE(Contains(failure.problem, Canonical(Fake("duplicate/dup_a.so")))) << failure.problem;
  EXPECT_EQ(registry.ModuleOf("test.duplicate"), "fake_dup_a");
  EXPECT_NE(registry.FindEnergyBlock("test.only_fake_dup_a"), nullptr);
  EXPECT_EQ(registry.FindEnergyBlock("test.only_fake_dup_b"), nullptr)
      << "a clashing module registers nothing at all";
}

TEST(PluginLoader, ThrowingRegisterLeavesNothing) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {Fake("throws")});
  EXPECT_TRUE(report.modules.empty());
  ASSERT_EQ(report.failures.size(), 3u) << report.FailureSummary();
  EXPECT_TRUE(Contains(FailureFor(report, "throw_error.so")->problem, "formwork error from register"));
  EXPECT_TRUE(Contains(FailureFor(report, "throw_std.so")->problem, "std exception from register"));
  EXPECT_TRUE(Contains(FailureFor(report, "throw_other.so")->problem, "unknown exception"));
  EXPECT_TRUE(registry.energy_blocks().empty());
  EXPECT_TRUE(registry.panel_types().empty());
  // Loading again reports the same failures (and still registers nothing).
  const PluginLoadReport again = LoadPlugins(registry, {Fake("throws")});
  EXPECT_EQ(again.failures.size(), 3u);
  EXPECT_TRUE(registry.energy_blocks().empty());
}

TEST(PluginLoader, CollectsEveryFailureInOneCall) {
  PluginRegistry registry;
  const PluginLoadReport report =
      LoadPlugins(registry, {Fake("abi"), Fake("engine_version"), Fake("no_entry"), Fake("not_elf"),
                             Fake("throws"), Fake("duplicate"), Fake("good"), Fake("missing_dir")});
  // abi, engine, no entry, bad.so, three throwing modules, dup_b.
  EXPECT_EQ(report.failures.size(), 8u) << report.FailureSummary();
  for (const char* file : {"wrong_abi.so", "wrong_engine.so", "no_entry.so", "bad.so",
                           "throw_error.so", "throw_std.so", "throw_other.so", "dup_b.so"}) {
    const PluginLoadFailure* failure = FailureFor(report, file);
    if (failure) {
      EXPECT_FALSE(failure->problem.empty()) << file;
    }
  }
  // The good modules after the failing ones still load.
  ASSERT_EQ(report.modules.size(), 2u);
  EXPECT_NE(registry.FindEnergyBlock("test.good_energy"), nullptr);
  EXPECT_NE(registry.FindEnergyBlock("test.only_fake_dup_a"), nullptr);
  // One line per failure, "<path>: <problem>".
  const std::string summary = report.FailureSummary();
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 7);
  EXPECT_TRUE(Contains(summary, Canonical(Fake("not_elf/bad.so")) + ": cannot load")) << summary;
}

TEST(PluginLoader, LoadPluginModuleOnAMissingFile) {
  PluginRegistry registry;
  PluginLoadReport report;
  LoadPluginModule(registry, Fake("good/nothing_here.so"), report);
  ASSERT_EQ(report.failures.size(), 1u);
  EXPECT_TRUE(Contains(report.failures[0].path, "nothing_here.so"));
}

TEST(PluginLoader, DefaultDirectoriesStartNextToTheEngine) {
  ::setenv("FORMWORK_PLUGIN_PATH", (Fake("good") + ":" + Fake("abi") + "::" + Fake("good")).c_str(), 1);
  const std::vector<std::string> directories = DefaultPluginDirectories();
  ::unsetenv("FORMWORK_PLUGIN_PATH");
  ASSERT_EQ(directories.size(), 3u);
  EXPECT_EQ(directories[0], Canonical(FORMWORK_PLUGIN_BUILD_DIR));
  EXPECT_EQ(directories[1], Canonical(Fake("good")));
  EXPECT_EQ(directories[2], Canonical(Fake("abi")));
}

// What `formwork plugins` lists: the real modules of the build tree with their ids.
TEST(PluginLoader, RealPluginsOfTheBuildTree) {
  PluginRegistry registry;
  const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  EXPECT_TRUE(report.failures.empty()) << report.FailureSummary();
  auto module = [&](const std::string& name) -> const LoadedModule* {
    for (const LoadedModule& loaded : report.modules) {
      if (loaded.name == name) return &loaded;
    }
    return nullptr;
  };
  const LoadedModule* position = module("energy_position");
  ASSERT_NE(position, nullptr);
  EXPECT_EQ(position->path, Canonical(std::string(FORMWORK_PLUGIN_BUILD_DIR) + "/energy_position.so"));
  EXPECT_EQ(position->energy_block_ids, std::vector<std::string>{"energy.position"});
  EXPECT_TRUE(position->panel_type_ids.empty());
  const LoadedModule* plane = module("panel_plane");
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(plane->panel_type_ids, std::vector<std::string>{"panel.plane"});
  EXPECT_EQ(registry.ModuleOf("energy.position"), "energy_position");
  EXPECT_EQ(registry.ModuleOf("panel.plane"), "panel_plane");
}

TEST(PluginLoader, GlobalRegistryLoadsTheBuildTreeOnce) {
  PluginRegistry& registry = GlobalPluginRegistry();
  EXPECT_EQ(&registry, &GlobalPluginRegistry());
  EXPECT_NE(registry.FindEnergyBlock("energy.position"), nullptr)
      << GlobalPluginLoadReport().FailureSummary();
  EXPECT_NE(registry.FindPanelType("panel.plane"), nullptr);
  EXPECT_EQ(&GlobalPluginLoadReport(), &GlobalPluginLoadReport());
  const size_t modules = GlobalPluginLoadReport().modules.size();
  EXPECT_GE(modules, 2u);
  GlobalPluginRegistry();
  EXPECT_EQ(GlobalPluginLoadReport().modules.size(), modules);
}

TEST(PluginLoader, GlobalRegistryIsLoadedOnceAcrossThreads) {
  std::vector<const PluginRegistry*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&seen, i] { seen[i] = &GlobalPluginRegistry(); });
  }
  for (std::thread& thread : threads) thread.join();
  for (const PluginRegistry* registry : seen) EXPECT_EQ(registry, seen[0]);
  ASSERT_NE(seen[0], nullptr);
  EXPECT_NE(seen[0]->FindEnergyBlock("energy.position"), nullptr);
  // The first load already registered everything: no module appears twice.
  std::set<std::string> names;
  for (const LoadedModule& loaded : GlobalPluginLoadReport().modules) {
    EXPECT_TRUE(names.insert(loaded.name).second) << loaded.name;
  }
}

}  // namespace
}  // namespace formwork
