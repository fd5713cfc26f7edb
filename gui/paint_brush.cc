// SPDX-License-Identifier: MIT
#include "paint_brush.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace formwork_gui {
namespace {

double ScreenDistance(const ProjectedVertices& projected, int v, QPointF centre) {
  return std::hypot(projected.xy(v, 0) - centre.x(), projected.xy(v, 1) - centre.y());
}

}  // namespace

double BrushFalloffAt(BrushFalloff falloff, double t) {
  t = std::clamp(t, 0.0, 1.0);
  switch (falloff) {
    case BrushFalloff::kConstant: return 1.0;
    case BrushFalloff::kLinear: return 1.0 - t;
    case BrushFalloff::kSmooth: return (1.0 - t * t) * (1.0 - t * t);
  }
  return 1.0;
}

std::vector<int> VerticesUnderBrush(const formwork::Mesh& mesh, const ProjectedVertices& projected, int seed,
                                    QPointF centre, double radius) {
  std::vector<int> reached;
  if (seed < 0 || seed >= mesh.num_vertices() || ScreenDistance(projected, seed, centre) >= radius) return reached;
  const formwork::TriMesh& om = mesh.om();
  std::vector<char> seen(mesh.num_vertices(), 0);
  std::vector<int> stack{seed};
  seen[seed] = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    reached.push_back(v);
    for (const auto neighbour : om.vv_range(om.vertex_handle(v))) {
      const int n = neighbour.idx();
      if (seen[n]) continue;
      seen[n] = 1;
      if (ScreenDistance(projected, n, centre) < radius) stack.push_back(n);
    }
  }
  std::sort(reached.begin(), reached.end());
  return reached;
}

void ApplyDab(const formwork::Mesh& mesh, const ProjectedVertices& projected, const std::vector<int>& vertices,
              QPointF centre, const BrushSettings& settings, Eigen::VectorXd& values) {
  const Eigen::VectorXd before = values;
  const formwork::TriMesh& om = mesh.om();
  for (int v : vertices) {
    const double amount =
        settings.strength * BrushFalloffAt(settings.falloff, ScreenDistance(projected, v, centre) / settings.radius);
    double value = before[v];
    switch (settings.mode) {
      case BrushMode::kAdd: value += amount; break;
      case BrushMode::kErase: value += (1.0 - value) * std::min(amount, 1.0); break;
      case BrushMode::kSmooth: {
        double sum = 0;
        int count = 0;
        for (const auto neighbour : om.vv_range(om.vertex_handle(v))) {
          sum += before[neighbour.idx()];
          ++count;
        }
        if (count > 0) value += (sum / count - value) * std::min(amount, 1.0);
        break;
      }
    }
    values[v] = std::max(value, kMinimumWeight);
  }
}

const char* BrushModeName(BrushMode mode) {
  switch (mode) {
    case BrushMode::kAdd: return "add";
    case BrushMode::kErase: return "erase";
    case BrushMode::kSmooth: return "smooth";
  }
  return "add";
}

const char* BrushFalloffName(BrushFalloff falloff) {
  switch (falloff) {
    case BrushFalloff::kConstant: return "constant";
    case BrushFalloff::kLinear: return "linear";
    case BrushFalloff::kSmooth: return "smooth";
  }
  return "smooth";
}

}  // namespace formwork_gui
