// SPDX-License-Identifier: MIT
// Defect finding on raw triangle lists: zero-area, duplicate and non-manifold faces, isolated
// vertices. Works on arrays because OpenMesh cannot hold the non-manifold cases.
#include "formwork/mesh_defects.h"

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <utility>

namespace formwork {

MeshDefects FindMeshDefects(const Positions& positions, const FaceIndices& faces) {
  MeshDefects defects;
  const int num_vertices = static_cast<int>(positions.rows());
  double diagonal_squared = 0;
  if (num_vertices > 0) {
    diagonal_squared = (positions.colwise().maxCoeff() - positions.colwise().minCoeff()).squaredNorm();
  }
  // Relative threshold: a face is degenerate when its area is negligible at the mesh's scale.
  const double area_threshold = 1e-14 * diagonal_squared;

  std::vector<bool> used(num_vertices, false);
  std::set<std::array<int, 3>> vertex_sets;
  // Directed edge -> count, and undirected edge -> faces, for the manifold test.
  std::map<std::pair<int, int>, int> directed;
  std::map<std::pair<int, int>, int> undirected;
  std::set<std::pair<int, int>> bad_edges;

  for (int f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    for (int k = 0; k < 3; ++k) used[faces(f, k)] = true;
    const Eigen::Vector3d pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    const double area = 0.5 * (pb - pa).cross(pc - pa).norm();
    if (a == b || b == c || a == c || area <= area_threshold) defects.zero_area_faces.push_back(f);

    std::array<int, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    if (!vertex_sets.insert(key).second) {
      defects.duplicate_faces.push_back(f);
      continue;  // a duplicate is reported once, not also as non-manifold
    }
    if (a == b || b == c || a == c) continue;

    bool manifold = true;
    const std::array<std::pair<int, int>, 3> edges{{{a, b}, {b, c}, {c, a}}};
    for (const auto& e : edges) {
      const auto unordered = std::minmax(e.first, e.second);
      if (directed[e] >= 1 || undirected[unordered] >= 2) {
        manifold = false;
        bad_edges.insert(unordered);
      }
    }
    if (!manifold) {
      defects.non_manifold_faces.push_back(f);
      continue;  // left out of the counts, as the mesh builder leaves it out
    }
    for (const auto& e : edges) {
      ++directed[e];
      ++undirected[std::minmax(e.first, e.second)];
    }
  }
  defects.non_manifold_edges = static_cast<int>(bad_edges.size());
  for (int v = 0; v < num_vertices; ++v) {
    if (!used[v]) defects.isolated_vertices.push_back(v);
  }
  return defects;
}

}  // namespace formwork
