// SPDX-License-Identifier: MIT
// The hand-built paneling the output and plot tests share: one L-shaped (non-convex) plane
// panel and two cylinder panels cut from one mold, with frames and boundaries constructed here,
// and the plane and cylinder panel types from the build tree's plugin folder.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace paneling_test {

inline const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  if (!registry.FindPanelType("panel.plane") || !registry.FindPanelType("panel.cylinder")) {
    ADD_FAILURE() << "panel types not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  return registry;
}

inline Eigen::Isometry3d Frame(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  frame.translation() = translation;
  return frame;
}

// A point of the canonical cylinder of radius r (axis parallel to y, tangent to z = 0 at the
// origin, panel.cylinder) at angle theta and height y.
inline Eigen::Vector3d CylinderPoint(double r, double theta, double y) {
  return {r * std::sin(theta), y, r - r * std::cos(theta)};
}

// The boundary of the cylinder patch theta in [-t, t], y in [-h, h], 6 samples per side.
inline std::vector<Eigen::Vector3d> CylinderLoop(double r, double t, double h, const Eigen::Isometry3d& frame) {
  std::vector<Eigen::Vector3d> loop;
  const int k = 6;
  for (int i = 0; i < k; ++i) loop.push_back(frame * CylinderPoint(r, -t + 2 * t * i / k, -h));
  for (int i = 0; i < k; ++i) loop.push_back(frame * CylinderPoint(r, t, -h + 2 * h * i / k));
  for (int i = 0; i < k; ++i) loop.push_back(frame * CylinderPoint(r, t - 2 * t * i / k, h));
  for (int i = 0; i < k; ++i) loop.push_back(frame * CylinderPoint(r, -t, h - 2 * h * i / k));
  return loop;
}

// An L-shaped (non-convex) plane panel of area 3: the 2 x 2 square without its top-right
// quarter, with a repeated closing sample.
inline std::vector<Eigen::Vector3d> LLoop(const Eigen::Isometry3d& frame) {
  const std::vector<Eigen::Vector2d> corners = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0.5, 2}, {0, 2},
                                                {0, 1}, {0, 0}};
  std::vector<Eigen::Vector3d> loop;
  for (const Eigen::Vector2d& c : corners) loop.push_back(frame * Eigen::Vector3d(c.x(), c.y(), 0.0));
  return loop;
}

constexpr double kRadius = 2.0;

inline PanelingResult HandBuiltResult() {
  PanelingResult result;
  MoldResult plane;
  plane.type = "panel.plane";
  plane.shape = Eigen::VectorXd(0);
  plane.panels = 1;
  MoldResult cylinder;
  cylinder.type = "panel.cylinder";
  cylinder.shape = Eigen::VectorXd::Constant(1, kRadius);
  cylinder.panels = 2;
  result.molds = {plane, cylinder};

  PanelResult p0;
  p0.segment = 0;
  p0.type = "panel.plane";
  p0.mold = 0;
  p0.frame = Frame(0.5, {1, 0.2, 0}, {1, 2, 3});
  p0.boundary = LLoop(p0.frame);
  p0.area = 3.0;
  p0.max_divergence = 0.0021;  // 2.1 mm
  p0.max_kink = 1.0 * M_PI / 180.0;
  p0.max_gap = 0.0005;
  p0.within_thresholds = true;
  PanelResult p1;
  p1.segment = 1;
  p1.type = "panel.cylinder";
  p1.mold = 1;
  p1.frame = Frame(-0.3, {0, 1, 1}, {4, 0, 1});
  p1.boundary = CylinderLoop(kRadius, 0.4, 0.8, p1.frame);
  p1.area = 2 * 0.4 * kRadius * 1.6;
  p1.max_divergence = 0.008;
  p1.max_kink = 4.0 * M_PI / 180.0;
  p1.within_thresholds = false;
  PanelResult p2 = p1;
  p2.segment = 2;
  p2.frame = Frame(1.2, {1, 1, 0}, {-3, 1, 0.5});
  p2.boundary = CylinderLoop(kRadius, 0.3, 0.5, p2.frame);
  p2.area = 2 * 0.3 * kRadius * 1.0;
  p2.max_divergence = 0.001;
  p2.max_kink = 0.5 * M_PI / 180.0;
  p2.within_thresholds = true;
  result.panels = {p0, p1, p2};

  result.cost = 123.5;
  result.mold_cost = 100;
  result.panel_cost = 23.5;
  result.by_type["panel.plane"] = {1, 1};
  result.by_type["panel.cylinder"] = {1, 2};
  result.max_divergence = 0.008;
  result.max_kink = 4.0 * M_PI / 180.0;
  result.max_gap = 0.0005;
  result.within_thresholds_pct = 200.0 / 3.0;
  result.max_deviation = 0.0042;
  result.mean_deviation = 0.0011;
  result.num_samples = 54;
  result.pruning_share = 0.25;
  result.seconds = 1.5;
  PanelingStepReport step;
  step.iteration = 1;
  step.stage = "discrete";
  step.thresholds.divergence = 0.015;
  step.thresholds.kink = 7.5 * M_PI / 180.0;
  step.seconds = 0.7;
  step.cost = 130;
  step.molds = 2;
  step.candidates = 10;
  step.pairs = 30;
  step.pairs_after_pruning = 8;
  step.registrations = 8;
  result.steps = {step};
  result.target.divergence = 0.006;
  result.target.kink = 3.0 * M_PI / 180.0;
  result.weights.kink = 4000;
  return result;
}

inline PanelingDesign HandBuiltDesign() {
  PanelingDesign design;
  design.path = "/data/roof.json";
  design.panel_types = {"panel.plane", "panel.cylinder", "panel.paraboloid"};
  design.costs.name = "glass";
  return design;
}

}  // namespace paneling_test
}  // namespace formwork
