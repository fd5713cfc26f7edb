// SPDX-License-Identifier: MIT
// Boundary loops, connected components and genus of a manifold triangle mesh.
#include "formwork/topology.h"

#include <numeric>

namespace formwork {

std::vector<std::vector<int>> BoundaryLoops(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  std::vector<std::vector<int>> loops;
  std::vector<bool> visited(om.n_halfedges(), false);
  for (const auto start : om.halfedges()) {
    if (!om.is_boundary(start) || visited[start.idx()]) continue;
    std::vector<int> loop;
    auto heh = start;
    // A manifold boundary is a cycle of boundary half-edges; the guard bounds a corrupt one.
    for (size_t guard = 0; guard <= om.n_halfedges(); ++guard) {
      visited[heh.idx()] = true;
      loop.push_back(om.from_vertex_handle(heh).idx());
      heh = om.next_halfedge_handle(heh);
      if (heh == start) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

int ConnectedComponents(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  // Union-find over vertices that belong to faces.
  std::vector<int> parent(om.n_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto eh : om.edges()) {
    const auto heh = om.halfedge_handle(eh, 0);
    const int a = find(om.from_vertex_handle(heh).idx());
    const int b = find(om.to_vertex_handle(heh).idx());
    if (a != b) parent[a] = b;
  }
  int components = 0;
  for (const auto vh : om.vertices()) {
    if (!om.is_isolated(vh) && find(vh.idx()) == vh.idx()) ++components;
  }
  return components;
}

int Genus(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  if (om.n_faces() == 0) return -1;
  int used_vertices = 0;
  for (const auto vh : om.vertices()) used_vertices += om.is_isolated(vh) ? 0 : 1;
  const int euler = used_vertices - static_cast<int>(om.n_edges()) + static_cast<int>(om.n_faces());
  const int components = ConnectedComponents(mesh);
  const int boundaries = static_cast<int>(BoundaryLoops(mesh).size());
  return (2 * components - boundaries - euler) / 2;
}

}  // namespace formwork
