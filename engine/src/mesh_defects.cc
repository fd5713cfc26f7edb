// SPDX-License-Identifier: MIT
// Defect finding on raw triangle lists: zero-area, duplicate and non-manifold faces, isolated
// vertices. Works on arrays because OpenMesh cannot hold the non-manifold cases.
//
// Every mesh read goes through here, so it is written for speed: the edges and vertex triples
// are numbered once by sorting flat arrays of 64-bit keys, and the face-order scan that decides
// which faces an OpenMesh-style builder would reject then only counts into plain arrays. The
// first version kept std::map/std::set per edge: about 0.3 s of CPU per check on a 75k-face
// mesh and 1.6 s on 301k faces, for which the sorts take a few tens of milliseconds. The results are those of that sequential definition, in face order.
#include "formwork/mesh_defects.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace formwork {

namespace {

// Numbers the distinct values of `keys` (in ascending order) and returns, for each entry of
// `keys`, the number of its value; `distinct` receives how many there are.
std::vector<int> NumberDistinct(const std::vector<uint64_t>& keys, int* distinct) {
  std::vector<uint32_t> order(keys.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<uint32_t>(k);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return keys[a] < keys[b] || (keys[a] == keys[b] && a < b);
  });
  std::vector<int> number(keys.size());
  int next = -1;
  for (size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || keys[order[k]] != keys[order[k - 1]]) ++next;
    number[order[k]] = next;
  }
  *distinct = next + 1;
  return number;
}

uint64_t EdgeKey(int a, int b) {
  const auto [low, high] = std::minmax(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(low)) << 32) | static_cast<uint32_t>(high);
}

}  // namespace

MeshDefects FindMeshDefects(const Positions& positions, const FaceIndices& faces) {
  MeshDefects defects;
  const int num_vertices = static_cast<int>(positions.rows());
  const int num_faces = static_cast<int>(faces.rows());
  double diagonal_squared = 0;
  if (num_vertices > 0) {
    diagonal_squared = (positions.colwise().maxCoeff() - positions.colwise().minCoeff()).squaredNorm();
  }
  // Relative threshold: a face is degenerate when its area is negligible at the mesh's scale.
  const double area_threshold = 1e-14 * diagonal_squared;

  // Duplicates: a face whose vertex set an earlier face already has. The sorted triple is
  // numbered through two sorts (first the sorted pair of its two smaller vertices, then that
  // pair's number with the largest vertex), so each key fits in 64 bits whatever #V is.
  std::vector<uint64_t> keys(static_cast<size_t>(num_faces));
  std::vector<std::array<int, 3>> sorted(static_cast<size_t>(num_faces));
  for (int f = 0; f < num_faces; ++f) {
    std::array<int, 3> key{faces(f, 0), faces(f, 1), faces(f, 2)};
    std::sort(key.begin(), key.end());
    sorted[f] = key;
    keys[f] = EdgeKey(key[0], key[1]);
  }
  int num_pairs = 0;
  const std::vector<int> pair_number = NumberDistinct(keys, &num_pairs);
  for (int f = 0; f < num_faces; ++f) {
    keys[f] = (static_cast<uint64_t>(pair_number[f]) << 32) | static_cast<uint32_t>(sorted[f][2]);
  }
  int num_sets = 0;
  const std::vector<int> set_number = NumberDistinct(keys, &num_sets);
  std::vector<char> set_seen(static_cast<size_t>(num_sets), 0);

  // Undirected edges of every face, numbered; the edge from corner k to corner k + 1 of face f
  // is entry 3 f + k.
  std::vector<uint64_t> edge_keys(3 * static_cast<size_t>(num_faces));
  for (int f = 0; f < num_faces; ++f) {
    for (int k = 0; k < 3; ++k) edge_keys[3 * f + k] = EdgeKey(faces(f, k), faces(f, (k + 1) % 3));
  }
  int num_edges = 0;
  const std::vector<int> edge_number = NumberDistinct(edge_keys, &num_edges);
  edge_keys.clear();
  edge_keys.shrink_to_fit();

  // The counts of the accepted faces so far: per undirected edge, and per direction (low ->
  // high is direction 0).
  std::vector<int> undirected(static_cast<size_t>(num_edges), 0);
  std::vector<int> directed(2 * static_cast<size_t>(num_edges), 0);
  std::vector<char> bad_edge(static_cast<size_t>(num_edges), 0);
  std::vector<char> used(static_cast<size_t>(num_vertices), 0);

  for (int f = 0; f < num_faces; ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    used[a] = used[b] = used[c] = 1;
    const Eigen::Vector3d pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    const double area = 0.5 * (pb - pa).cross(pc - pa).norm();
    if (a == b || b == c || a == c || area <= area_threshold) defects.zero_area_faces.push_back(f);

    if (set_seen[set_number[f]]) {
      defects.duplicate_faces.push_back(f);
      continue;  // a duplicate is reported once, not also as non-manifold
    }
    set_seen[set_number[f]] = 1;
    if (a == b || b == c || a == c) continue;

    bool manifold = true;
    const int corners[3] = {a, b, c};
    int directions[3];
    for (int k = 0; k < 3; ++k) {
      const int e = edge_number[3 * f + k];
      directions[k] = 2 * e + (corners[k] < corners[(k + 1) % 3] ? 0 : 1);
      if (directed[directions[k]] >= 1 || undirected[e] >= 2) {
        manifold = false;
        bad_edge[e] = 1;
      }
    }
    if (!manifold) {
      defects.non_manifold_faces.push_back(f);
      continue;  // left out of the counts, as the mesh builder leaves it out
    }
    for (int k = 0; k < 3; ++k) {
      ++directed[directions[k]];
      ++undirected[edge_number[3 * f + k]];
    }
  }
  defects.non_manifold_edges = static_cast<int>(std::count(bad_edge.begin(), bad_edge.end(), 1));
  for (int v = 0; v < num_vertices; ++v) {
    if (!used[v]) defects.isolated_vertices.push_back(v);
  }
  return defects;
}

}  // namespace formwork
