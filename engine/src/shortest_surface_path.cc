// SPDX-License-Identifier: MIT
// Picked vertices joined by shortest edge paths (Dijkstra on edge lengths): how users draw a
// curve on the surface for length and curvature constraints.
#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/selection.h"

namespace formwork {

namespace {

constexpr const char* kWhere = "selector shortest_path";

// Dijkstra from `source` to `target` with early exit; `distance` and `previous` are #V scratch
// arrays that must hold +inf and -1 on entry and are restored on exit (only the vertices the
// search touched are reset, so many short legs on a large mesh stay cheap).
std::vector<int> ShortestLeg(const TriMesh& om, int source, int target,
                             std::vector<double>& distance, std::vector<int>& previous) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::vector<int> touched = {source};
  distance[source] = 0.0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;  // stale entry: v was reached more cheaply since
    if (v == target) break;
    const TriMesh::VertexHandle vh(v);
    const auto& p = om.point(vh);
    for (const auto wh : om.vv_range(vh)) {
      const int w = wh.idx();
      const double candidate = d + (om.point(wh) - p).norm();
      if (candidate < distance[w]) {
        if (distance[w] == std::numeric_limits<double>::infinity()) touched.push_back(w);
        distance[w] = candidate;
        previous[w] = v;
        queue.emplace(candidate, w);
      }
    }
  }
  std::vector<int> leg;
  if (distance[target] < std::numeric_limits<double>::infinity()) {
    for (int v = target; v != -1; v = previous[v]) leg.push_back(v);
    std::reverse(leg.begin(), leg.end());
  }
  for (const int v : touched) {
    distance[v] = std::numeric_limits<double>::infinity();
    previous[v] = -1;
  }
  return leg;
}

}  // namespace

SurfacePath ShortestSurfacePath(const Mesh& mesh, const std::vector<int>& vertices, bool closed) {
  const TriMesh& om = mesh.om();
  if (vertices.size() < 2) {
    throw Error(kWhere, fmt::format("need at least 2 vertices, got {}", vertices.size()));
  }
  for (const int v : vertices) {
    if (v < 0 || v >= mesh.num_vertices()) {
      throw Error(kWhere, fmt::format("vertex {} out of range, the mesh has {} vertices", v,
                                      mesh.num_vertices()));
    }
    if (om.is_isolated(TriMesh::VertexHandle(v))) {
      throw Error(kWhere, fmt::format("vertex {} is isolated (it belongs to no face)", v));
    }
  }
  std::vector<double> distance(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  std::vector<int> previous(mesh.num_vertices(), -1);
  std::vector<int> chain = {vertices.front()};
  const size_t legs = closed ? vertices.size() : vertices.size() - 1;
  for (size_t i = 0; i < legs; ++i) {
    const int a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    if (a == b) continue;
    const std::vector<int> leg = ShortestLeg(om, a, b, distance, previous);
    if (leg.empty()) {
      throw Error(kWhere, fmt::format("vertices {} and {} are not connected on the surface", a, b));
    }
    // leg.front() == a is already the chain's last vertex.
    chain.insert(chain.end(), leg.begin() + 1, leg.end());
  }
  // A closed path's last leg returns to the first vertex, which the closing segment implies.
  if (closed && chain.size() > 1 && chain.back() == chain.front()) chain.pop_back();
  if (chain.size() < 2 || (closed && chain.size() < 3)) {
    throw Error(kWhere, fmt::format("the vertices span only {} distinct point(s), too few for {} "
                                    "path",
                                    chain.size(), closed ? "a closed" : "an open"));
  }
  SurfacePath path;
  path.closed = closed;
  path.points.reserve(chain.size());
  for (const int v : chain) path.points.push_back(MeshPointAtVertex(mesh, v));
  return path;
}

}  // namespace formwork
