// SPDX-License-Identifier: MIT
// Whole paneling runs on designs with known answers (tests/paneling/test_designs.h).
#include <gtest/gtest.h>

#include <cstdio>

#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/plugin_loader.h"
#include "test_designs.h"

namespace formwork {
namespace {

using paneling_test::CylinderDesign;
using paneling_test::HyparDesign;
using paneling_test::PlaneDesign;

const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  return registry;
}

void Print(const std::string& name, const PanelingResult& r) {
  std::printf("%s: %zu panels, %zu molds, cost %.2f, max div %.2f mm, max kink %.3f deg, within %.1f%%, custom %d, %.2f s\n",
              name.c_str(), r.panels.size(), r.molds.size(), r.cost, 1000 * r.max_divergence, r.max_kink * 180 / M_PI,
              r.within_thresholds_pct, r.custom_molds, r.seconds);
  for (const auto& [type, count] : r.by_type) std::printf("   %s: %d molds, %d panels\n", type.c_str(), count.molds, count.panels);
  for (const auto& s : r.steps) {
    std::printf("   it %d %-12s eps %.1f mm delta %.2f deg: cost %.2f molds %d cand %lld pruned %lld reg %lld E %.3g->%.3g (%d it) %.2f s\n",
                s.iteration, s.stage.c_str(), 1000 * s.thresholds.divergence, s.thresholds.kink * 180 / M_PI, s.cost, s.molds,
                s.candidates, s.pairs_after_pruning, s.registrations, s.energy_before, s.energy_after, s.solver_iterations, s.seconds);
  }
}

TEST(Paneling, PlaneGetsOnePlanarMold) {
  PanelingDesign design = PlaneDesign(20, 10, 2);
  design.iterations = 2;
  const PanelingResult result = RunPaneling(design, Registry());
  Print("plane", result);
  EXPECT_EQ(result.panels.size(), 50u);
  EXPECT_EQ(result.molds.size(), 1u);
  EXPECT_EQ(result.by_type.at("panel.plane").panels, 50);
  EXPECT_LT(result.max_divergence, 1e-6);
  EXPECT_LT(result.max_kink, 1e-6);
  EXPECT_DOUBLE_EQ(result.within_thresholds_pct, 100.0);
}

TEST(Paneling, HyparParaboloidsReachNearZeroDivergence) {
  PanelingDesign design = HyparDesign(24, 16, 2.4, 2);
  design.panel_types = {"panel.plane", "panel.paraboloid"};
  design.iterations = 3;
  const PanelingResult result = RunPaneling(design, Registry());
  Print("hypar", result);
  EXPECT_GT(result.within_thresholds_pct, 95.0);
}

}  // namespace
}  // namespace formwork
