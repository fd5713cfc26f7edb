// SPDX-License-Identifier: MIT
// Vertex sets and face patches: by region (box, sphere, half-space), by explicit list, and the
// patch a closed edge path cuts out around a seed face. Paths are in shortest_surface_path.cc
// and plane_section.cc.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/selection.h"

namespace formwork {

namespace {

std::string Format(const Eigen::Vector3d& v) {
  return fmt::format("[{:g}, {:g}, {:g}]", v.x(), v.y(), v.z());
}

void RequireBox(const char* where, const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!min.allFinite() || !max.allFinite()) {
    throw Error(where, fmt::format("box corners must be finite, got {} and {}", Format(min),
                                   Format(max)));
  }
  if ((min.array() > max.array()).any()) {
    throw Error(where, fmt::format("min {} exceeds max {} in some coordinate", Format(min),
                                   Format(max)));
  }
}

void RequireSphere(const char* where, const Eigen::Vector3d& center, double radius) {
  if (!center.allFinite() || !std::isfinite(radius) || radius <= 0) {
    throw Error(where, fmt::format("need a finite center and a positive finite radius, got {} "
                                   "and {}",
                                   Format(center), radius));
  }
}

using Predicate = std::function<bool(const Eigen::Vector3d&)>;

std::vector<int> VerticesWhere(const Mesh& mesh, const Predicate& inside) {
  std::vector<int> result;
  const TriMesh& om = mesh.om();
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    if (inside(Eigen::Vector3d(p[0], p[1], p[2]))) result.push_back(vh.idx());
  }
  return result;  // ascending by construction
}

// A face is inside a region when all three of its vertices are.
std::vector<int> FacesWhere(const Mesh& mesh, const Predicate& inside) {
  const TriMesh& om = mesh.om();
  std::vector<char> vertex_inside(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    vertex_inside[vh.idx()] = inside(Eigen::Vector3d(p[0], p[1], p[2]));
  }
  std::vector<int> result;
  for (const auto fh : om.faces()) {
    bool all = true;
    for (const auto vh : om.fv_range(fh)) all = all && vertex_inside[vh.idx()];
    if (all) result.push_back(fh.idx());
  }
  return result;
}

std::vector<int> CheckedList(const char* where, const char* element, const char* elements,
                             int count, std::vector<int> indices) {
  if (indices.empty()) throw Error(where, fmt::format("the list of {} is empty", elements));
  for (const int i : indices) {
    if (i < 0 || i >= count) {
      throw Error(where, fmt::format("{} {} out of range, the mesh has {} {}", element, i, count,
                                     elements));
    }
  }
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  return indices;
}

}  // namespace

std::vector<int> SelectVerticesInBox(const Mesh& mesh, const Eigen::Vector3d& min,
                                     const Eigen::Vector3d& max) {
  const char* where = "selector box";
  RequireBox(where, min, max);
  auto result = VerticesWhere(mesh, [&](const Eigen::Vector3d& p) {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  });
  if (result.empty()) {
    throw Error(where, fmt::format("no vertex inside {} to {}", Format(min), Format(max)));
  }
  return result;
}

std::vector<int> SelectVerticesBelowPlane(const Mesh& mesh, const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& normal) {
  const char* where = "selector below_plane";
  if (!point.allFinite() || !normal.allFinite() || normal.squaredNorm() == 0) {
    throw Error(where, fmt::format("need a finite point and a non-zero finite normal, got {} "
                                   "and {}",
                                   Format(point), Format(normal)));
  }
  auto result = VerticesWhere(
      mesh, [&](const Eigen::Vector3d& p) { return (p - point).dot(normal) < 0; });
  if (result.empty()) {
    throw Error(where, fmt::format("no vertex below the plane through {} with normal {}",
                                   Format(point), Format(normal)));
  }
  return result;
}

std::vector<int> SelectVerticesInSphere(const Mesh& mesh, const Eigen::Vector3d& center,
                                        double radius) {
  const char* where = "selector sphere";
  RequireSphere(where, center, radius);
  const double r2 = radius * radius;
  auto result = VerticesWhere(
      mesh, [&](const Eigen::Vector3d& p) { return (p - center).squaredNorm() <= r2; });
  if (result.empty()) {
    throw Error(where, fmt::format("no vertex within {:g} of {}", radius, Format(center)));
  }
  return result;
}

std::vector<int> SelectVertices(const Mesh& mesh, const std::vector<int>& vertices) {
  return CheckedList("selector vertices", "vertex", "vertices", mesh.num_vertices(), vertices);
}

std::vector<int> SelectFacesInSphere(const Mesh& mesh, const Eigen::Vector3d& center,
                                     double radius) {
  const char* where = "selector face sphere";
  RequireSphere(where, center, radius);
  const double r2 = radius * radius;
  auto result =
      FacesWhere(mesh, [&](const Eigen::Vector3d& p) { return (p - center).squaredNorm() <= r2; });
  if (result.empty()) {
    throw Error(where, fmt::format("no face with all its vertices within {:g} of {}", radius,
                                   Format(center)));
  }
  return result;
}

std::vector<int> SelectFacesInBox(const Mesh& mesh, const Eigen::Vector3d& min,
                                  const Eigen::Vector3d& max) {
  const char* where = "selector face box";
  RequireBox(where, min, max);
  auto result = FacesWhere(mesh, [&](const Eigen::Vector3d& p) {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  });
  if (result.empty()) {
    throw Error(where, fmt::format("no face with all its vertices inside {} to {}", Format(min),
                                   Format(max)));
  }
  return result;
}

std::vector<int> SelectFaces(const Mesh& mesh, const std::vector<int>& faces) {
  return CheckedList("selector faces", "face", "faces", mesh.num_faces(), faces);
}

std::vector<int> SelectFacesInsidePath(const Mesh& mesh, const SurfacePath& boundary,
                                       int seed_face) {
  const char* where = "selector inside_path";
  const TriMesh& om = mesh.om();
  if (seed_face < 0 || seed_face >= mesh.num_faces()) {
    throw Error(where, fmt::format("seed face {} out of range, the mesh has {} faces", seed_face,
                                   mesh.num_faces()));
  }
  // The path's points must sit at vertices: a coordinate of (numerically) one.
  std::vector<int> vertices;
  for (size_t i = 0; i < boundary.points.size(); ++i) {
    const MeshPoint& point = boundary.points[i];
    if (point.face < 0 || point.face >= mesh.num_faces()) {
      throw Error(where, fmt::format("boundary point {} has face {} out of range", i, point.face));
    }
    int k;
    if (point.barycentric.maxCoeff(&k) < 1 - 1e-9) {
      throw Error(where, fmt::format("boundary point {} is not at a vertex; the boundary must run "
                                     "along mesh edges (e.g. from ShortestSurfacePath)",
                                     i));
    }
    auto fv = om.cfv_begin(TriMesh::FaceHandle(point.face));
    for (int j = 0; j < k; ++j) ++fv;
    const int v = fv->idx();
    if (vertices.empty() || vertices.back() != v) vertices.push_back(v);
  }
  if (boundary.closed && vertices.size() > 1 && vertices.front() == vertices.back()) {
    vertices.pop_back();
  }
  if (vertices.size() < 2) {
    throw Error(where, fmt::format("the boundary has {} distinct vertices, it needs at least 2",
                                   vertices.size()));
  }
  // Edges on the path block the flood.
  std::vector<char> blocked(om.n_edges(), 0);
  const size_t segments = boundary.closed ? vertices.size() : vertices.size() - 1;
  for (size_t i = 0; i < segments; ++i) {
    const int a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    const auto heh = om.find_halfedge(TriMesh::VertexHandle(a), TriMesh::VertexHandle(b));
    if (!heh.is_valid()) {
      throw Error(where, fmt::format("boundary vertices {} and {} are not joined by a mesh edge; "
                                     "the boundary must run along mesh edges",
                                     a, b));
    }
    blocked[om.edge_handle(heh).idx()] = 1;
  }
  // Flood fill twice: across unblocked edges (the patch) and across all edges (the seed's
  // component). If both reach the same faces, the path cuts nothing off.
  auto flood = [&](bool use_blocked) {
    std::vector<char> reached(om.n_faces(), 0);
    std::vector<int> stack = {seed_face};
    reached[seed_face] = 1;
    int count = 1;
    while (!stack.empty()) {
      const auto fh = TriMesh::FaceHandle(stack.back());
      stack.pop_back();
      for (const auto heh : om.fh_range(fh)) {
        if (use_blocked && blocked[om.edge_handle(heh).idx()]) continue;
        const auto other = om.face_handle(om.opposite_halfedge_handle(heh));
        if (!other.is_valid() || reached[other.idx()]) continue;
        reached[other.idx()] = 1;
        ++count;
        stack.push_back(other.idx());
      }
    }
    return std::make_pair(std::move(reached), count);
  };
  auto [inside, inside_count] = flood(true);
  const int component_count = flood(false).second;
  if (inside_count == component_count) {
    throw Error(where, fmt::format("the boundary does not separate the surface: the flood from "
                                   "face {} reaches all {} faces of its component",
                                   seed_face, component_count));
  }
  std::vector<int> result;
  result.reserve(inside_count);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (inside[f]) result.push_back(f);
  }
  return result;
}

}  // namespace formwork
