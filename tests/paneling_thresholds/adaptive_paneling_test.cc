// SPDX-License-Identifier: MIT
// Whole paneling runs with per-sample thresholds against global ones on the same design (thesis
// Figs. 4.15-4.16): a shallow barrel vault over a ground path at one end. With a global kink
// threshold of 1 degree every panel needs a cylinder mold; with visibility-adaptive thresholds
// (1 to 6 degrees) the panels far from the path may be planar, so the run uses cheaper panel
// types for less, and every panel still meets its own samples' thresholds.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "formwork/curve_network.h"
#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/reference_surface.h"
#include "formwork/plugin_loader.h"
#include "test_designs.h"

namespace formwork {
namespace {

constexpr double kDegree = M_PI / 180.0;

const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  return registry;
}

// A barrel vault of radius 25 m around the y axis, 12 m of arc by 12 m along the axis, apex at
// z = 6 m, 1 m panels: neighbouring planar panels kink by 1/25 rad = 2.3 degrees.
PanelingDesign Vault() {
  const double radius = 25, arc = 12, length = 12;
  PanelingDesign design = paneling_test::GridDesign(
      [=](double u, double v) {
        const double phi = (u - 0.5) * arc / radius;
        return Eigen::Vector3d(radius * std::sin(phi), v * length, radius * std::cos(phi) - radius + 6);
      },
      12, 12);
  design.panel_types = {"panel.plane", "panel.cylinder"};
  design.thresholds.kink = 1.0 * kDegree;
  design.iterations = 2;
  design.samples_per_edge = 2;
  // The network may leave F by 10 mm at most (a deviation threshold per sample): else the
  // continuous step flattens the shallow vault until planes kink by less than 1 degree.
  const ReferenceSurface reference(design.reference);
  const int num_samples = BuildCurveNetwork(reference, design.layout, design.samples_per_edge).num_samples();
  design.adaptive.deviation = {ThresholdSource::kList, "adaptive_thresholds.deviation_mm.list",
                               std::vector<double>(num_samples, 0.010), 0.0, 0.0};
  return design;
}

// People walk along the vault's open end (y = -2); samples nearer than 5 m count fully, from
// 12 m on not at all.
void UseVisibility(PanelingDesign* design) {
  design->adaptive.kink = {ThresholdSource::kVisibility, "adaptive_thresholds.kink_deg.visibility", {}, 1.0 * kDegree,
                           6.0 * kDegree};
  GroundPath path;
  path.points = {{-8, -2, 0}, {8, -2, 0}};
  path.eye_height = 1.7;
  design->adaptive.visibility.paths = {path};
  design->adaptive.visibility.viewpoint_spacing = 1.0;
  design->adaptive.visibility.near = 5.0;
  design->adaptive.visibility.far = 12.0;
  design->adaptive.visibility.full_visibility = 0.5;
}

void Print(const char* name, const PanelingResult& r) {
  const SampleThresholdReport& t = r.sample_thresholds;
  std::printf("%s: cost %.2f (molds %.2f, panels %.2f), %zu molds, within %.1f%%, max kink %.3f deg\n", name, r.cost,
              r.mold_cost, r.panel_cost, r.molds.size(), r.within_thresholds_pct, r.max_kink / kDegree);
  for (const auto& [type, count] : r.by_type) std::printf("   %s: %d molds, %d panels\n", type.c_str(), count.molds, count.panels);
  std::printf("   kink thresholds %.2f to %.2f deg (mean %.2f, %s), %d of %zu samples met, %d viewpoints\n",
              t.kink.min / kDegree, t.kink.max / kDegree, t.kink.mean / kDegree, t.kink.source.c_str(), t.samples_met,
              t.samples.size(), t.num_viewpoints);
}

TEST(AdaptivePaneling, VisibilityLetsUnseenPanelsBeCheaper) {
  const PanelingDesign global = Vault();
  PanelingDesign adaptive = Vault();
  UseVisibility(&adaptive);
  const PanelingResult g = RunPaneling(global, Registry());
  const PanelingResult a = RunPaneling(adaptive, Registry());
  Print("global 1 deg", g);
  Print("adaptive 1-6 deg", a);

  // The thresholds used: global everywhere, or 1 to 6 degrees from visibility.
  EXPECT_EQ(g.sample_thresholds.kink.source, "global");
  EXPECT_DOUBLE_EQ(g.sample_thresholds.kink.min, 1.0 * kDegree);
  EXPECT_DOUBLE_EQ(g.sample_thresholds.kink.max, 1.0 * kDegree);
  EXPECT_EQ(a.sample_thresholds.kink.source, "visibility");
  EXPECT_NEAR(a.sample_thresholds.kink.min, 1.0 * kDegree, 1e-12);
  EXPECT_NEAR(a.sample_thresholds.kink.max, 6.0 * kDegree, 1e-12);
  EXPECT_EQ(a.sample_thresholds.num_viewpoints, 17);

  // Cheaper panel types where the thresholds are looser: more planes, fewer cylinders, less cost.
  EXPECT_GT(a.by_type.at("panel.plane").panels, g.by_type.at("panel.plane").panels + 20);
  EXPECT_LT(a.by_type.at("panel.cylinder").panels, g.by_type.at("panel.cylinder").panels);
  EXPECT_LT(a.cost, g.cost);
  for (const PanelingResult* r : {&g, &a}) {
    EXPECT_EQ(r->sample_thresholds.deviation.source, "list");
    for (const SampleOutcome& s : r->sample_thresholds.samples) EXPECT_LE(s.deviation, 0.010 * (1 + 1e-9));
  }
  // Both meet their own thresholds: per panel and per sample.
  EXPECT_GE(g.within_thresholds_pct, 95.0);
  EXPECT_GE(a.within_thresholds_pct, 95.0);
  EXPECT_GE(a.sample_thresholds.samples_met, static_cast<int>(a.sample_thresholds.samples.size()) * 95 / 100);

  // Planes only far from the path: every planar panel's samples have loose thresholds (above the
  // 2.3 degrees planes kink by), and the tight ones (near the path) lie on cylinders.
  for (const PanelResult& panel : a.panels) {
    if (panel.type != "panel.plane" || !panel.within_thresholds) continue;
    double centre_y = 0;
    for (const Eigen::Vector3d& p : panel.boundary) centre_y += p.y() / panel.boundary.size();
    EXPECT_GT(centre_y, 2.0) << "planar panel " << panel.segment << " next to the path";
  }
  // A sample's outcome agrees with its thresholds.
  for (const SampleOutcome& s : a.sample_thresholds.samples) {
    EXPECT_EQ(s.met, s.kink <= s.kink_threshold && s.divergence <= s.divergence_threshold &&
                         s.deviation <= s.deviation_threshold * (1 + 1e-9));
    EXPECT_GE(s.visibility, 0.0);
  }
}

TEST(AdaptivePaneling, ListThresholdsDriveAcceptance) {
  // The same choice by a list: 6 degrees for the samples of the far half (y > 6 m), 1 degree
  // elsewhere; the far half's panels then may be planar, the near half's may not.
  PanelingDesign design = Vault();
  const ReferenceSurface reference(design.reference);
  const CurveNetwork network = BuildCurveNetwork(reference, design.layout, design.samples_per_edge);
  design.adaptive.kink.source = ThresholdSource::kList;
  design.adaptive.kink.entry = "adaptive_thresholds.kink_deg.list";
  for (int l = 0; l < network.num_samples(); ++l) {
    design.adaptive.kink.values.push_back((network.rest(l, 1) > 6.0 - 1e-9 ? 6.0 : 1.0) * kDegree);
  }
  const PanelingResult r = RunPaneling(design, Registry());
  Print("list 1 / 6 deg", r);
  EXPECT_EQ(r.sample_thresholds.kink.source, "list");
  int near_planes = 0, far_planes = 0;
  for (const PanelResult& panel : r.panels) {
    double centre_y = 0;
    for (const Eigen::Vector3d& p : panel.boundary) centre_y += p.y() / panel.boundary.size();
    if (panel.type == "panel.plane") (centre_y > 6 ? far_planes : near_planes) += 1;
  }
  std::printf("list: %d planar panels in the far half, %d in the near half\n", far_planes, near_planes);
  EXPECT_GT(far_planes, 50);
  EXPECT_EQ(near_planes, 0);
  EXPECT_GE(r.within_thresholds_pct, 95.0);

  // A list of the wrong length is refused, naming the design and the entry.
  design.adaptive.kink.values.pop_back();
  try {
    RunPaneling(design, Registry());
    ADD_FAILURE() << "a short list was accepted";
  } catch (const Error& e) {
    std::printf("error: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("test-design: adaptive_thresholds.kink_deg.list: has"), std::string::npos);
  }
}

}  // namespace
}  // namespace formwork
