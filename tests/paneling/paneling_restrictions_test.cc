// SPDX-License-Identifier: MIT
// Mold-reuse restrictions (thesis 4.4) in whole paneling runs: a panel limit per mold, zones a
// mold may not cross, panel types per segment. Each holds in the result and, where it binds,
// changes it against the unrestricted run. Also deviation control (Fig. 4.4): the weight of
// E_fit against the largest distance of the curve network from F.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "formwork/error.h"
#include "formwork/mold_restrictions.h"
#include "formwork/paneling.h"
#include "formwork/plugin_loader.h"
#include "test_designs.h"

namespace formwork {
namespace {

using paneling_test::CylinderDesign;
using paneling_test::HyparDesign;

const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  return registry;
}

int MostPanelsPerMold(const PanelingResult& result) {
  std::map<int, int> panels;
  for (const PanelResult& panel : result.panels) ++panels[panel.mold];
  int most = 0;
  for (const auto& [mold, count] : panels) most = std::max(most, count);
  return most;
}

int UsedMolds(const PanelingResult& result) {
  std::set<int> molds;
  for (const PanelResult& panel : result.panels) molds.insert(panel.mold);
  return static_cast<int>(molds.size());
}

void Print(const char* name, const PanelingResult& r) {
  std::printf("%s: %zu panels, %d molds used, at most %d panels per mold, cost %.2f, within %.1f%%, custom %d\n", name,
              r.panels.size(), UsedMolds(r), MostPanelsPerMold(r), r.cost, r.within_thresholds_pct, r.custom_molds);
}

// Radius 20 m, a 60 degree sector, 8 m high, 2 m panels: 10 bands of 4 congruent panels, so one
// cylinder mold could make all 40.
PanelingDesign Facade() {
  PanelingDesign design = CylinderDesign(20, M_PI / 3, 8, 2);
  design.panel_types = {"panel.plane", "panel.cylinder"};
  design.iterations = 2;
  return design;
}

const PanelingResult& Unrestricted() {
  static const PanelingResult result = RunPaneling(Facade(), Registry());
  return result;
}

TEST(PanelingRestrictions, PanelLimitBuysMoreMolds) {
  const PanelingResult& free = Unrestricted();
  Print("unrestricted", free);
  PanelingDesign design = Facade();
  design.mold_reuse.max_panels_per_mold = 6;
  const PanelingResult limited = RunPaneling(design, Registry());
  Print("at most 6 panels per mold", limited);
  EXPECT_TRUE(MoldRestrictionViolations(limited, design).empty());
  EXPECT_LE(MostPanelsPerMold(limited), 6);
  // The free run reuses a mold more than 6 times, so the limit binds: more molds, at a cost.
  ASSERT_GT(MostPanelsPerMold(free), 6);
  EXPECT_GE(UsedMolds(limited), (static_cast<int>(limited.panels.size()) + 5) / 6);
  EXPECT_GT(UsedMolds(limited), UsedMolds(free));
  EXPECT_GT(limited.cost, free.cost);
  // The facade is still made within the thresholds, from cylinders.
  EXPECT_GE(limited.within_thresholds_pct, free.within_thresholds_pct - 5.0);
  // The check itself sees a violation when the limit is tighter than the free run.
  PanelingDesign tighter = Facade();
  tighter.mold_reuse.max_panels_per_mold = 6;
  EXPECT_FALSE(MoldRestrictionViolations(free, tighter).empty());
}

TEST(PanelingRestrictions, NoMoldServesTwoZones) {
  const PanelingResult& free = Unrestricted();
  PanelingDesign design = Facade();
  // Two zones: the left and the right five bands (segments are numbered row by row, 10 a row).
  const int n = static_cast<int>(design.layout.faces.size());
  for (int i = 0; i < n; ++i) design.mold_reuse.zones.push_back(i % 10 < 5 ? 0 : 1);
  const PanelingResult zoned = RunPaneling(design, Registry());
  Print("two zones", zoned);
  EXPECT_TRUE(MoldRestrictionViolations(zoned, design).empty());
  std::map<int, std::set<int>> zones_of_mold;
  for (const PanelResult& panel : zoned.panels) zones_of_mold[panel.mold].insert(design.mold_reuse.zones[panel.segment]);
  for (const auto& [mold, zones] : zones_of_mold) EXPECT_EQ(zones.size(), 1u) << "mold " << mold;
  // The free run has a mold in both zones, so the zones bind.
  bool crossed = false;
  std::map<int, std::set<int>> free_zones;
  for (const PanelResult& panel : free.panels) free_zones[panel.mold].insert(design.mold_reuse.zones[panel.segment]);
  for (const auto& [mold, zones] : free_zones) crossed = crossed || zones.size() > 1;
  ASSERT_TRUE(crossed);
  EXPECT_GT(UsedMolds(zoned), UsedMolds(free));
  EXPECT_FALSE(MoldRestrictionViolations(free, design).empty());
}

TEST(PanelingRestrictions, SegmentPanelTypesOverrideTheGlobalList) {
  const PanelingResult& free = Unrestricted();
  PanelingDesign design = Facade();
  // The first band may only be planes; the second also paraboloids (not on the global list).
  const int n = static_cast<int>(design.layout.faces.size());
  design.mold_reuse.segment_panel_types.assign(n, {});
  design.mold_reuse.segment_panel_types_entry.assign(n, "");
  std::vector<int> planes_only, paraboloid_band;
  for (int i = 0; i < n; ++i) {
    if (i % 10 == 0) {
      design.mold_reuse.segment_panel_types[i] = {"panel.plane"};
      design.mold_reuse.segment_panel_types_entry[i] = "mold_reuse.segment_panel_types[0].panel_types";
      planes_only.push_back(i);
    } else if (i % 10 == 1) {
      design.mold_reuse.segment_panel_types[i] = {"panel.paraboloid"};
      design.mold_reuse.segment_panel_types_entry[i] = "mold_reuse.segment_panel_types[1].panel_types";
      paraboloid_band.push_back(i);
    }
  }
  const PanelingResult typed = RunPaneling(design, Registry());
  Print("per-segment panel types", typed);
  EXPECT_TRUE(MoldRestrictionViolations(typed, design).empty());
  for (int i : planes_only) EXPECT_EQ(typed.panels[i].type, "panel.plane") << "segment " << i;
  for (int i : paraboloid_band) EXPECT_EQ(typed.panels[i].type, "panel.paraboloid") << "segment " << i;
  // Unrestricted, those bands are cylinders.
  for (int i : planes_only) EXPECT_EQ(free.panels[i].type, "panel.cylinder") << "segment " << i;
  EXPECT_FALSE(MoldRestrictionViolations(free, design).empty());
  // A plane on F misses a 20 m radius over 2 m by the sag, 25 mm, more than epsilon = 6 mm: the
  // planes meet the thresholds only because the continuous step moves the network off F towards
  // them, which the cylinders of the free run never need.
  std::printf("max deviation from F: %.2f mm with planes in the first band, %.2f mm without\n",
              1000 * typed.max_deviation, 1000 * free.max_deviation);
  EXPECT_GT(typed.max_deviation, free.max_deviation + 0.003);
}

TEST(PanelingRestrictions, UnknownPerSegmentTypeNamesTheEntry) {
  PanelingDesign design = Facade();
  design.path = "facade.json";
  design.costs.types["panel.conical"] = {1.0, 1.0, false};
  const int n = static_cast<int>(design.layout.faces.size());
  design.mold_reuse.segment_panel_types.assign(n, {});
  design.mold_reuse.segment_panel_types_entry.assign(n, "");
  design.mold_reuse.segment_panel_types[3] = {"panel.plane", "panel.conical"};
  design.mold_reuse.segment_panel_types_entry[3] = "mold_reuse.segment_panel_types[0].panel_types";
  try {
    RunPaneling(design, Registry());
    FAIL() << "an unknown panel type was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "facade.json: mold_reuse.segment_panel_types[0].panel_types[1]: unknown panel type 'panel.conical'"),
              std::string::npos)
        << e.what();
  }
}

TEST(PanelingDeviation, LargerFitWeightKeepsTheNetworkCloserToTheReference) {
  // Planes only on a hypar: no plane fits a 2 m panel of it within the thresholds, so the
  // continuous step trades distance from F (E_fit) against divergence from the planes (E_div,
  // weight 1000). A small alpha_fit lets the network leave F to flatten towards the planes; a
  // large one pins it to F (Fig. 4.4).
  PanelingDesign design = HyparDesign(12, 12, 1.2, 2);
  design.panel_types = {"panel.plane"};
  design.iterations = 2;
  std::vector<double> alphas = {1e-4, 1e-2, 1.0, 100.0, 1000.0}, deviations;
  for (double alpha : alphas) {
    design.weights.fit = alpha;
    const PanelingResult result = RunPaneling(design, Registry());
    std::printf("alpha_fit %-8g max deviation %.3f mm, mean %.3f mm, max divergence %.3f mm, within %.1f%% (%s)\n", alpha,
                1000 * result.max_deviation, 1000 * result.mean_deviation, 1000 * result.max_divergence,
                result.within_thresholds_pct, result.selected.c_str());
    EXPECT_TRUE(std::isfinite(result.max_deviation) && std::isfinite(result.mean_deviation));
    EXPECT_LE(result.mean_deviation, result.max_deviation + 1e-12);
    deviations.push_back(result.max_deviation);
  }
  // Measured (12 x 12 m hypar, sag 1.2 m, 2 m planes, 2 iterations): max deviation 1.96, 1.95,
  // 1.89, 1.49, 0.74 mm for alpha_fit 1e-4, 1e-2, 1, 100, 1000, all panels within the
  // thresholds. Below alpha_fit ~ 1 the network moves as far as the planes want (the
  // deviation that makes each quad planar, about 2 mm here) and E_fit hardly matters against
  // alpha_div = 1000; as alpha_fit approaches alpha_div the network stays nearer F and the
  // divergence from the planes grows instead (0.002 mm at 1e-4, 0.25 mm at 1000).
  // Overall from the smallest to the largest weight the deviation falls, by a clear factor.
  EXPECT_LT(deviations.back(), 0.5 * deviations.front());
  // And never rises by more than a rounding step from one weight to the next larger one.
  for (size_t k = 1; k < deviations.size(); ++k) EXPECT_LE(deviations[k], deviations[k - 1] + 1e-6) << alphas[k];
}

}  // namespace
}  // namespace formwork
