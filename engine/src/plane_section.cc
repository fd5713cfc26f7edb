// SPDX-License-Identifier: MIT
// The section of a mesh with a plane as surface paths: the curve the `plane` path selector of
// the constraints file names (e.g. the equator whose length is to be scaled, Fig. 3.3).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/selection.h"

namespace formwork {

namespace {

constexpr const char* kWhere = "selector plane_section";

std::string Format(const Eigen::Vector3d& v) {
  return fmt::format("[{:g}, {:g}, {:g}]", v.x(), v.y(), v.z());
}

// One crossing point of the section polyline, with what identifies it for merging: a point at
// a vertex lying on the plane is reached through every crossing edge ending there, and those
// copies must collapse into one point (zero-length segments have no direction, which length
// and curvature energies need).
struct SectionPoint {
  MeshPoint point;
  long long key;  // vertex v on the plane: -1 - v; otherwise the edge index
};

struct Polyline {
  std::vector<SectionPoint> points;
  bool closed = false;
};

double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

SurfacePath PlaneSection(const Mesh& mesh, const Eigen::Vector3d& point,
                         const Eigen::Vector3d& normal) {
  if (!point.allFinite() || !normal.allFinite() || normal.squaredNorm() == 0) {
    throw Error(kWhere, fmt::format("need a finite point and a non-zero finite normal, got {} "
                                    "and {}",
                                    Format(point), Format(normal)));
  }
  const TriMesh& om = mesh.om();
  const Eigen::Vector3d n = normal.normalized();
  // Signed distances. Vertices within rounding distance of the plane are put exactly on it
  // (e.g. r sin(pi) = 1e-16 r on a generated torus), then a distance of 0 counts as positive:
  // every vertex has a side, every edge crosses at most once, and the section passes exactly
  // through the vertices on the plane.
  // The tolerance scales with the mesh and with how far `point` is (the rounding error of s
  // grows with |p - point|), so that a scaled mesh gives the same section.
  const BoundingBox box = ComputeBoundingBox(mesh);
  const double snap =
      1e-13 * (box.diagonal().norm() + (point - (box.min + box.max) / 2).norm());
  std::vector<double> distance(om.n_vertices());
  std::vector<char> positive(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    double s = (Eigen::Vector3d(p[0], p[1], p[2]) - point).dot(n);
    if (std::abs(s) <= snap) s = 0.0;
    distance[vh.idx()] = s;
    positive[vh.idx()] = s >= 0;
  }
  auto from = [&](TriMesh::HalfedgeHandle h) { return om.from_vertex_handle(h).idx(); };
  auto to = [&](TriMesh::HalfedgeHandle h) { return om.to_vertex_handle(h).idx(); };
  // A face is entered through its half-edge going from the positive to the negative side and
  // left through the one going back; the opposite half-edge of an exit is the next face's
  // entry, so following entries orients every polyline the same way: along
  // (plane normal) x (face normal), the positive side on the left seen from outside.
  auto is_entry = [&](TriMesh::HalfedgeHandle h) { return positive[from(h)] && !positive[to(h)]; };
  auto is_exit = [&](TriMesh::HalfedgeHandle h) { return !positive[from(h)] && positive[to(h)]; };

  // The crossing point on half-edge h (either direction), as a point of h's face.
  auto crossing = [&](TriMesh::HalfedgeHandle h) {
    const int a = from(h), b = to(h);
    const int negative_vertex = positive[a] ? b : a, positive_vertex = positive[a] ? a : b;
    const double s_neg = distance[negative_vertex], s_pos = distance[positive_vertex];
    // t along negative -> positive; exactly 1 for a vertex on the plane.
    const double t = s_pos == 0.0 ? 1.0 : s_neg / (s_neg - s_pos);
    SectionPoint result;
    result.point.face = om.face_handle(h).idx();
    int k = 0;
    for (const auto vh : om.fv_range(om.face_handle(h))) {
      const int v = vh.idx();
      result.point.barycentric[k++] =
          v == negative_vertex ? 1.0 - t : (v == positive_vertex ? t : 0.0);
    }
    result.key = s_pos == 0.0 ? -1LL - positive_vertex
                              : static_cast<long long>(om.edge_handle(h).idx());
    return result;
  };
  auto exit_of = [&](TriMesh::HalfedgeHandle entry) {
    const auto h1 = om.next_halfedge_handle(entry);
    return is_exit(h1) ? h1 : om.next_halfedge_handle(h1);
  };

  std::vector<char> visited(om.n_edges(), 0);
  std::vector<Polyline> polylines;
  // Walks from an entry half-edge until the curve closes or leaves through a boundary edge.
  auto walk = [&](TriMesh::HalfedgeHandle h) {
    Polyline polyline;
    const int start_edge = om.edge_handle(h).idx();
    for (size_t guard = 0; guard <= om.n_edges(); ++guard) {
      visited[om.edge_handle(h).idx()] = 1;
      polyline.points.push_back(crossing(h));
      const auto exit = exit_of(h);
      const auto next = om.opposite_halfedge_handle(exit);
      if (om.is_boundary(next)) {
        visited[om.edge_handle(exit).idx()] = 1;
        polyline.points.push_back(crossing(exit));
        break;
      }
      if (om.edge_handle(next).idx() == start_edge) {
        polyline.closed = true;
        break;
      }
      h = next;
    }
    polylines.push_back(std::move(polyline));
  };
  // Open polylines first, from their start on the boundary, so that no walk starts mid-way.
  for (const auto eh : om.edges()) {
    if (!om.is_boundary(eh)) continue;
    for (int i = 0; i < 2; ++i) {
      const auto h = om.halfedge_handle(eh, i);
      if (!om.is_boundary(h) && is_entry(h) && !visited[eh.idx()]) walk(h);
    }
  }
  for (const auto eh : om.edges()) {
    if (visited[eh.idx()] || om.is_boundary(eh)) continue;
    for (int i = 0; i < 2; ++i) {
      const auto h = om.halfedge_handle(eh, i);
      if (is_entry(h) && !visited[eh.idx()]) walk(h);
    }
  }

  // Merge copies of a vertex on the plane; drop curves that degenerate to a point or an edge
  // traversed back and forth (the plane only touches the surface there).
  const Polyline* nearest = nullptr;
  double nearest_distance = std::numeric_limits<double>::infinity();
  std::vector<Polyline> kept;
  for (Polyline& polyline : polylines) {
    std::vector<SectionPoint> merged;
    for (const SectionPoint& p : polyline.points) {
      if (merged.empty() || merged.back().key != p.key) merged.push_back(p);
    }
    if (polyline.closed) {
      while (merged.size() > 1 && merged.back().key == merged.front().key) merged.pop_back();
    }
    if (merged.size() < (polyline.closed ? 3u : 2u)) continue;
    polyline.points = std::move(merged);
    kept.push_back(std::move(polyline));
  }
  for (const Polyline& polyline : kept) {
    std::vector<Eigen::Vector3d> positions;
    for (const SectionPoint& p : polyline.points) positions.push_back(p.point.Position(mesh));
    const size_t count = positions.size();
    const size_t segments = polyline.closed ? count : count - 1;
    for (size_t i = 0; i < segments; ++i) {
      const double d = PointSegmentDistance(point, positions[i], positions[(i + 1) % count]);
      if (d < nearest_distance) {
        nearest_distance = d;
        nearest = &polyline;
      }
    }
  }
  if (nearest == nullptr) {
    throw Error(kWhere, fmt::format("the plane through {} with normal {} does not cut the mesh",
                                    Format(point), Format(normal)));
  }
  SurfacePath path;
  path.closed = nearest->closed;
  for (const SectionPoint& p : nearest->points) path.points.push_back(p.point);
  return path;
}

}  // namespace formwork
