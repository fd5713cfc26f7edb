// SPDX-License-Identifier: MIT
// The build tree's plugin modules for tests that need real energy blocks and panel types.
// Header-only: every gtest executable gets its own registry, loaded on first use.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "formwork/energy_block.h"
#include "formwork/parameter.h"
#include "formwork/plugin_loader.h"
#include "formwork/plugin_registry.h"

namespace formwork::testing {

/// The modules of FORMWORK_PLUGIN_BUILD_DIR (the build's lib/formwork/plugins), loaded once per
/// test executable. A module that fails to load is reported as a test failure (with the
/// loader's reasons) rather than aborting, so the tests that do not need it still run.
inline const PluginRegistry& BuildTreePlugins() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
    EXPECT_TRUE(report.failures.empty()) << report.FailureSummary();
    return true;
  }();
  (void)loaded;
  return registry;
}

/// A fresh instance of the build tree's energy block `id` with its declared defaults, except
/// for `values` (e.g. {{"weight", 2.0}}). Throws formwork::Error for an unknown id or value.
inline std::unique_ptr<EnergyBlock> MakeBuildTreeEnergyBlock(const std::string& id, const ParameterValues& values) {
  const EnergyBlockDescriptor& descriptor = BuildTreePlugins().GetEnergyBlock(id);
  return descriptor.create(ResolveParameters(id, descriptor.parameters, values));
}

}  // namespace formwork::testing
