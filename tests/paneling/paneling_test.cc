// SPDX-License-Identifier: MIT
// Whole paneling runs on designs with known answers (tests/paneling/test_designs.h).
#include <gtest/gtest.h>

#include <cmath>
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
    std::printf("   it %d %-12s eps %.1f mm delta %.2f deg: cost %.2f molds %d (custom %d) within %.1f%% cand %lld pruned %lld reg %lld E %.3g->%.3g (%d it) %.2f s\n",
                s.iteration, s.stage.c_str(), 1000 * s.thresholds.divergence, s.thresholds.kink * 180 / M_PI, s.cost, s.molds,
                s.custom_molds, s.within_thresholds_pct, s.candidates, s.pairs_after_pruning, s.registrations, s.energy_before,
                s.energy_after, s.solver_iterations, s.seconds);
  }
}

// The full algorithm and the two baselines of Fig. 4.11 on one design, each printed.
struct ThreeModes {
  PanelingResult full, single, greedy;
};

ThreeModes RunThreeModes(const PanelingDesign& design) {
  ThreeModes runs;
  PanelingOptions options;
  runs.full = RunPaneling(design, Registry(), options);
  options.mode = PanelingMode::kSingleDiscrete;
  runs.single = RunPaneling(design, Registry(), options);
  options.mode = PanelingMode::kGreedyLocal;
  runs.greedy = RunPaneling(design, Registry(), options);
  Print("full", runs.full);
  Print("single discrete", runs.single);
  Print("greedy local", runs.greedy);
  return runs;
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

// With planes and paraboloids only, the interleaved iteration also beats both baselines of
// Fig. 4.11 on the hypar: measured 232.0 (2 paraboloid molds, 100% within) against 252.0 for a
// single discrete step (3 molds) and 2236.0 for greedy fitting (no reuse).
TEST(Paneling, HyparParaboloidsReachNearZeroDivergence) {
  PanelingDesign design = HyparDesign(24, 16, 2.4, 2);
  design.panel_types = {"panel.plane", "panel.paraboloid"};
  design.iterations = 3;
  const PanelingResult result = RunPaneling(design, Registry());
  Print("hypar", result);
  EXPECT_GT(result.within_thresholds_pct, 95.0);
  PanelingOptions options;
  options.mode = PanelingMode::kSingleDiscrete;
  const PanelingResult single = RunPaneling(design, Registry(), options);
  options.mode = PanelingMode::kGreedyLocal;
  const PanelingResult greedy = RunPaneling(design, Registry(), options);
  std::printf("hypar, planes and paraboloids: full (%s) cost %.2f, %.1f%% within; single discrete %.2f, %.1f%% within; "
              "greedy %.2f, %.1f%% within\n",
              result.selected.c_str(), result.cost, result.within_thresholds_pct, single.cost,
              single.within_thresholds_pct, greedy.cost, greedy.within_thresholds_pct);
  EXPECT_EQ(result.selected, "interleaved");
  EXPECT_LT(result.cost, single.cost);
  EXPECT_LT(result.cost, greedy.cost);
  EXPECT_GE(result.within_thresholds_pct, single.within_thresholds_pct);
}

}  // namespace
}  // namespace formwork

namespace formwork {
namespace {

using paneling_test::CylinderDesign;
using paneling_test::HyparDesign;
using paneling_test::PlaneDesign;

bool AllFinite(const PanelingResult& r) {
  bool finite = std::isfinite(r.cost) && std::isfinite(r.max_divergence) && std::isfinite(r.max_kink) &&
                std::isfinite(r.max_gap) && std::isfinite(r.max_deviation) && std::isfinite(r.mean_deviation);
  for (const PanelResult& p : r.panels) {
    finite = finite && p.frame.matrix().allFinite() && p.shape.allFinite() && std::isfinite(p.max_divergence) &&
             std::isfinite(p.max_kink);
    for (const Eigen::Vector3d& b : p.boundary) finite = finite && b.allFinite();
  }
  for (const MoldResult& m : r.molds) finite = finite && m.shape.allFinite();
  return finite;
}

TEST(Paneling, HyparWithPlanesOnlyLeavesPanelsFailing) {
  PanelingDesign design = HyparDesign(24, 16, 2.4, 2);
  design.panel_types = {"panel.plane"};
  design.iterations = 2;
  const PanelingResult result = RunPaneling(design, Registry());
  Print("hypar, planes only", result);
  // Grid quads of a hyperbolic paraboloid are not planar (its rulings are the diagonals): the
  // panels planes cannot make within the thresholds get custom cubic molds (4.3.2), which the
  // discrete steps may then reuse for other segments.
  const int not_planar = static_cast<int>(result.panels.size()) - result.by_type.at("panel.plane").panels;
  std::printf("planes only: %d of %zu panels cannot be planar at (6 mm, 3 deg); %d custom molds\n", not_planar,
              result.panels.size(), result.custom_molds);
  EXPECT_GT(not_planar, 0);
  EXPECT_GT(result.custom_molds, 0);
  EXPECT_TRUE(AllFinite(result));
}

TEST(Paneling, CylinderFacadeNeedsOneCylinderMoldPerBand) {
  // Radius 20 m, a 60 degree sector, 8 m high, 2 m panels: 10 bands along the axis, every
  // panel a congruent piece of one cylinder.
  PanelingDesign design = CylinderDesign(20, M_PI / 3, 8, 2);
  design.panel_types = {"panel.plane", "panel.cylinder"};
  design.iterations = 2;
  const PanelingResult result = RunPaneling(design, Registry());
  Print("cylinder facade", result);
  const int bands = static_cast<int>(std::lround(20 * M_PI / 3 / 2));
  EXPECT_LE(result.by_type.at("panel.cylinder").molds, bands);
  EXPECT_GE(result.by_type.at("panel.cylinder").panels, static_cast<int>(result.panels.size()) * 9 / 10);
  EXPECT_GT(result.within_thresholds_pct, 95.0);
  EXPECT_TRUE(AllFinite(result));
}

// Fig. 4.11: on a freeform design, against the two baselines at the same thresholds. The bump's
// 2 m panels are too curved for some local fits at the targets (the single discrete step on F
// leaves custom molds), while the interleaved iteration lets the network leave F and registers
// neighbours together. Measured (3 iterations, test costs): full 409.5 with 15 molds, 100% within,
// no custom mold, network up to 171 mm off F (494.0 with 20 molds while the re-initializations
// refitted at the iteration's own thresholds instead of the next discrete step's); single
// discrete 600.0 (11 molds, 4 custom, 91.7% within); greedy 1893.0 (48 molds, 91.7% within).
TEST(Paneling, FullAlgorithmCostsLessThanBothBaselines) {
  PanelingDesign design = paneling_test::BumpDesign(16, 12, 3, 3, 2);
  design.iterations = 3;
  const auto [full, single, greedy] = RunThreeModes(design);
  std::printf("bump: full (%s) cost %.2f, %.1f%% within; single discrete %.2f, %.1f%% within; greedy %.2f, %.1f%% within\n",
              full.selected.c_str(), full.cost, full.within_thresholds_pct, single.cost, single.within_thresholds_pct,
              greedy.cost, greedy.within_thresholds_pct);
  // The interleaved iteration's own solution, not the single discrete safeguard.
  EXPECT_EQ(full.selected, "interleaved");
  EXPECT_LT(full.cost, single.cost);
  EXPECT_LT(full.cost, greedy.cost);
  EXPECT_GE(full.within_thresholds_pct, single.within_thresholds_pct);
  EXPECT_GE(full.within_thresholds_pct, greedy.within_thresholds_pct);
  EXPECT_TRUE(AllFinite(full) && AllFinite(single) && AllFinite(greedy));
}

// With all five types every panel of the hypar is a patch of one paraboloid, so a single
// discrete step on F is already nearly optimal (3 paraboloid molds, cost 252.0), while the loose
// thresholds of the first iterations let cheaper cylinders in and the continuous steps shape the
// network for them (up to 15 cm off F). The re-initialization before the final step refits the
// cylinders failing the targets at the targets, so the final step starts from paraboloids and
// tori registered on the network. Measured (3 iterations): interleaved 243.0 (6 molds, 100%
// within) against 252.0 single discrete and 2112.0 greedy; before, when that re-initialization
// refitted at the last iteration's loose thresholds, the interleaved solution cost 1067.0 (12
// custom molds, 87.5% within) and `full` returned the single discrete one.
TEST(Paneling, FullAlgorithmOnTheHyparBeatsTheExactSingleDiscreteStep) {
  PanelingDesign design = HyparDesign(24, 16, 2.4, 2);
  design.iterations = 3;
  const auto [full, single, greedy] = RunThreeModes(design);
  std::printf("hypar: full returned the %s solution, cost %.2f (interleaved %.2f); single discrete %.2f; greedy %.2f\n",
              full.selected.c_str(), full.cost, full.selected == "interleaved" ? full.cost : full.interleaved_cost,
              single.cost, greedy.cost);
  EXPECT_EQ(full.selected, "interleaved");
  EXPECT_LT(full.cost, single.cost);
  EXPECT_GE(full.within_thresholds_pct, single.within_thresholds_pct - 1e-9);
  EXPECT_LT(full.cost, 0.5 * greedy.cost);
  EXPECT_TRUE(AllFinite(full) && AllFinite(single) && AllFinite(greedy));
}

std::string RunError(const PanelingDesign& design, const PanelingOptions& options = {}) {
  try {
    RunPaneling(design, Registry(), options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Paneling, BadInputIsRefusedWithAClearMessage) {
  const PanelingDesign good = PlaneDesign(8, 4, 2);
  {
    PanelingDesign design = good;
    design.panel_types = {"panel.plane", "panel.cone"};
    EXPECT_NE(RunError(design).find("panel_types[1]: unknown panel type 'panel.cone'"), std::string::npos) << RunError(design);
  }
  {
    PanelingDesign design = good;
    design.layout.positions(3, 2) += 1.0;  // 1 m above the plane: the layout is 8.9 m across
    EXPECT_NE(RunError(design).find("vertex 3 does not lie on the reference surface"), std::string::npos) << RunError(design);
  }
  {
    PanelingDesign design = good;
    design.layout.positions(4, 0) = std::nan("");
    EXPECT_NE(RunError(design).find("vertex 4 has a non-finite coordinate"), std::string::npos) << RunError(design);
  }
  {
    PanelingDesign design = good;
    design.layout.faces[2] = {design.layout.faces[2][0], design.layout.faces[2][1], design.layout.faces[2][0]};
    EXPECT_NE(RunError(design).find("face 2 repeats a vertex"), std::string::npos) << RunError(design);
  }
  {
    // A sliver: three collinear layout vertices.
    PanelingDesign design = good;
    const int n = static_cast<int>(design.layout.positions.rows());
    design.layout.positions.conservativeResize(n + 1, 3);
    design.layout.positions.row(n) = 0.5 * (design.layout.positions.row(0) + design.layout.positions.row(1));
    design.layout.faces.push_back({0, n, 1});
    design.layout.face_lines.push_back(0);
    EXPECT_NE(RunError(design).find("has zero area"), std::string::npos) << RunError(design);
  }
  {
    PanelingDesign design = good;
    design.thresholds.kink = 0;
    EXPECT_NE(RunError(design).find("thresholds must be positive"), std::string::npos) << RunError(design);
  }
  {
    PanelingDesign design = good;
    design.costs.types.erase("panel.cylinder");
    EXPECT_NE(RunError(design).find("costs: no entry for panel type 'panel.cylinder'"), std::string::npos) << RunError(design);
  }
  {
    PanelingOptions options;
    options.progress = [](const PanelingProgress&) { return false; };
    EXPECT_NE(RunError(good, options).find("cancelled"), std::string::npos);
  }
}

}  // namespace
}  // namespace formwork
