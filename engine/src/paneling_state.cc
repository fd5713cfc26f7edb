// SPDX-License-Identifier: MIT
#include "paneling_state.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "formwork/error.h"

namespace formwork::paneling {

SegmentGeometry State::Geometry(int segment) const {
  const std::vector<int>& loop = network.segment_loops[segment];
  SegmentGeometry geometry;
  geometry.points.resize(static_cast<Eigen::Index>(loop.size()), 3);
  geometry.normals.resize(static_cast<Eigen::Index>(loop.size()), 3);
  for (size_t k = 0; k < loop.size(); ++k) {
    const int l = loop[k];
    geometry.points.row(k) = network.rest.row(l) + d[l] * network.normals.row(l);
    geometry.normals.row(k) = sample_normals.row(l);
    if (creases.OnCrease(l)) {
      // Across a crease the panels' normals need not agree: each side registers against F's
      // normal on its own side, not the mean of both.
      const std::vector<int>& segments = network.sample_segments[l];
      const size_t side = std::find(segments.begin(), segments.end(), segment) - segments.begin();
      geometry.normals.row(k) = creases.SideNormal(l, side).transpose();
    }
  }
  geometry.barycenter = geometry.points.colwise().mean().transpose();
  return geometry;
}

void State::FitPoints(int segment, Eigen::MatrixX3d* points, Eigen::MatrixX3d* normals) const {
  const SegmentGeometry boundary = Geometry(segment);
  const Eigen::MatrixX3d& inner = interior_points[segment];
  const Eigen::MatrixX3d& inner_normals = interior_normals[segment];
  // Interior points follow the segment's mean displacement, so they stay with the network.
  double mean_d = 0;
  for (int l : network.segment_loops[segment]) mean_d += d[l];
  mean_d /= static_cast<double>(network.segment_loops[segment].size());
  points->resize(boundary.points.rows() + inner.rows(), 3);
  normals->resize(points->rows(), 3);
  points->topRows(boundary.points.rows()) = boundary.points;
  normals->topRows(boundary.points.rows()) = boundary.normals;
  points->bottomRows(inner.rows()) = inner + mean_d * inner_normals;
  normals->bottomRows(inner.rows()) = inner_normals;
}

double State::PanelCostOf(int type, int segment) const {
  const PanelCost& cost = types[type].cost;
  return cost.panel_per_square_metre ? cost.panel * network.segment_areas[segment] : cost.panel;
}

double State::TotalCost() const {
  std::vector<char> used(molds.size(), 0);
  double total = 0;
  for (size_t i = 0; i < panels.size(); ++i) {
    const int mold = panels[i].mold;
    used[mold] = 1;
    total += PanelCostOf(molds[mold].type, static_cast<int>(i));
  }
  for (size_t k = 0; k < molds.size(); ++k) {
    if (used[k]) total += types[molds[k].type].cost.mold;
  }
  return total;
}

int State::UsedMolds() const {
  std::vector<char> used(molds.size(), 0);
  for (const Panel& panel : panels) used[panel.mold] = 1;
  return static_cast<int>(std::count(used.begin(), used.end(), 1));
}

int State::UsedCustomMolds() const {
  std::vector<char> used(molds.size(), 0);
  for (const Panel& panel : panels) used[panel.mold] = molds[panel.mold].custom ? 1 : 0;
  return static_cast<int>(std::count(used.begin(), used.end(), 1));
}

void State::CompactMolds() {
  std::vector<int> remap(molds.size(), -1);
  std::vector<Mold> kept;
  for (Panel& panel : panels) {
    if (remap[panel.mold] < 0) {
      remap[panel.mold] = static_cast<int>(kept.size());
      kept.push_back(molds[panel.mold]);
    }
    panel.mold = remap[panel.mold];
  }
  molds = std::move(kept);
}

bool FitNewMold(const State& state, int type, int segment, PanelPlacement* placement, PlacementMeasure* measure) {
  const PanelType& panel_type = *state.types[type].type;
  Eigen::MatrixX3d points, normals;
  state.FitPoints(segment, &points, &normals);
  PanelFit fit;
  try {
    fit = panel_type.Fit(points);
  } catch (const Error&) {
    return false;
  }
  if (!fit.shape.allFinite() || !panel_type.IsValidShape(fit.shape)) return false;
  placement->shape = fit.shape;
  placement->frame = fit.frame;
  *measure = RegisterPanel(panel_type, state.Geometry(segment), state.weights, ShapeFreedom::kAll, 10, placement);
  return measure->valid;
}

void ParallelFor(int num_threads, int n, const std::function<void(int)>& body) {
  if (n <= 0) return;
  if (num_threads <= 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(num_threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i != range.end(); ++i) body(i);
    });
  });
}

SolutionMeasure MeasureSolution(const State& state) {
  const CurveNetwork& network = state.network;
  const int num_samples = network.num_samples();
  const int num_panels = state.num_segments();
  SolutionMeasure measure;
  measure.max_divergence.assign(num_panels, 0.0);
  measure.max_kink.assign(num_panels, 0.0);
  measure.max_gap.assign(num_panels, 0.0);
  measure.panel_normals_mean = network.normals;
  struct Foot {
    int panel;
    Eigen::Vector3d point, normal;
  };
  std::vector<std::vector<Foot>> feet(num_samples);
  measure.sample_divergence.resize(num_samples);
  measure.sample_kink.resize(num_samples);
  ParallelFor(state.num_threads, num_samples, [&](int l) {
    const Eigen::Vector3d c = network.rest.row(l).transpose() + state.d[l] * network.normals.row(l).transpose();
    const Eigen::Vector3d side = network.normals.row(l).transpose();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i : network.sample_segments[l]) {
      const PanelPlacement& placement = state.panels[i].placement;
      Foot foot{i, c, side};
      try {
        const SurfacePoint p = state.TypeOf(i).ClosestPoint(placement.shape, placement.frame.inverse() * c);
        foot.point = placement.frame * p.point;
        foot.normal = placement.frame.linear() * p.normal;
        if (foot.normal.dot(side) < 0) foot.normal = -foot.normal;
      } catch (const Error&) {
      }
      sum += foot.normal;
      feet[l].push_back(foot);
    }
    if (sum.norm() > 1e-12) measure.panel_normals_mean.row(l) = sum.normalized().transpose();
  });
  for (int l = 0; l < num_samples; ++l) {
    const Eigen::Vector3d c = network.rest.row(l).transpose() + state.d[l] * network.normals.row(l).transpose();
    const std::vector<Foot>& f = feet[l];
    measure.sample_divergence[l].assign(f.size(), 0.0);
    measure.sample_kink[l].assign(f.size(), 0.0);
    for (size_t a = 0; a < f.size(); ++a) {
      double& divergence = measure.max_divergence[f[a].panel];
      divergence = std::max(divergence, (c - f[a].point).norm());
      measure.sample_divergence[l][a] = (c - f[a].point).norm();
      for (size_t b = a + 1; b < f.size(); ++b) {
        const double kink = std::acos(std::clamp(f[a].normal.dot(f[b].normal), -1.0, 1.0));
        const double gap = (f[a].point - f[b].point).norm();
        if (state.creases.Across(l, a, b)) {  // no kink threshold across a crease
          measure.crease_kinks.push_back(kink);
          for (int panel : {f[a].panel, f[b].panel}) measure.max_gap[panel] = std::max(measure.max_gap[panel], gap);
          continue;
        }
        measure.smooth_kinks.push_back(kink);
        for (int panel : {f[a].panel, f[b].panel}) {
          measure.max_kink[panel] = std::max(measure.max_kink[panel], kink);
          measure.max_gap[panel] = std::max(measure.max_gap[panel], gap);
        }
        measure.sample_kink[l][a] = std::max(measure.sample_kink[l][a], kink);
        measure.sample_kink[l][b] = std::max(measure.sample_kink[l][b], kink);
      }
    }
  }
  return measure;
}

}  // namespace formwork::paneling
