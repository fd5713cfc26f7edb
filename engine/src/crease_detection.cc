// SPDX-License-Identifier: MIT
// Crease edges of the curve network (thesis 4.4, Fig. 4.18): the dihedral angle of the
// reference surface across layout edges, and which segments meet on either side of a crease at
// every sample.
#include "formwork/crease_detection.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {
namespace {

// How far into a face F's normal is taken beside an edge, as a share of the way from the
// sample to the face's centroid: near enough that the facets touching the edge are hit on a
// fine reference mesh, far enough that the foot is not on the crease line itself (where the
// face found could be either side's).
constexpr double kSideOffset = 0.1;

// Face normals of the reference mesh, unit (zero for degenerate faces).
Eigen::MatrixX3d FaceNormals(const Mesh& mesh) {
  const Positions positions = mesh.positions();
  const FaceIndices faces = mesh.faces();
  Eigen::MatrixX3d normals(faces.rows(), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = positions.row(faces(f, 0)), b = positions.row(faces(f, 1)), c = positions.row(faces(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    normals.row(f) = n.norm() > 0 ? Eigen::RowVector3d(n.normalized().transpose()) : Eigen::RowVector3d::Zero();
  }
  return normals;
}

// Mean of a segment's rest samples.
Eigen::Vector3d SegmentCentroid(const CurveNetwork& network, int segment) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int l : network.segment_loops[segment]) sum += network.rest.row(l).transpose();
  return sum / static_cast<double>(network.segment_loops[segment].size());
}

// F's facet normal a short way from sample l into `segment`, on the side of n'_l.
Eigen::Vector3d SideFacetNormal(const Eigen::MatrixX3d& face_normals, const ReferenceSurface& surface,
                                const CurveNetwork& network, int l, int segment) {
  const Eigen::Vector3d rest = network.rest.row(l).transpose();
  const Eigen::Vector3d normal = network.normals.row(l).transpose();
  const Eigen::Vector3d query = rest + kSideOffset * (SegmentCentroid(network, segment) - rest);
  const SurfaceFoot foot = surface.Closest(query);
  Eigen::Vector3d n = foot.face >= 0 && foot.face < face_normals.rows() ? Eigen::Vector3d(face_normals.row(foot.face).transpose())
                                                                        : foot.normal;
  if (n.squaredNorm() == 0) n = foot.normal;
  return n.dot(normal) < 0 ? Eigen::Vector3d(-n) : n;
}

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

LayoutEdge Key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// Per layout edge, its faces (one or two, ascending).
std::map<LayoutEdge, std::vector<int>> EdgeFaces(const PolygonLayout& layout) {
  std::map<LayoutEdge, std::vector<int>> faces;
  for (size_t f = 0; f < layout.faces.size(); ++f) {
    const auto& loop = layout.faces[f];
    for (size_t k = 0; k < loop.size(); ++k) faces[Key(loop[k], loop[(k + 1) % loop.size()])].push_back(static_cast<int>(f));
  }
  return faces;
}

// The interior samples of the layout edge from corner k of `face`, in the face loop: the loop
// has (samples per edge + 1) entries per corner.
std::vector<int> EdgeInteriorSamples(const PolygonLayout& layout, const CurveNetwork& network, int face, const LayoutEdge& edge) {
  const auto& corners = layout.faces[face];
  const std::vector<int>& loop = network.segment_loops[face];
  const size_t per_edge = loop.size() / corners.size();  // 1 + samples per edge
  for (size_t k = 0; k < corners.size(); ++k) {
    if (Key(corners[k], corners[(k + 1) % corners.size()]) != edge) continue;
    return std::vector<int>(loop.begin() + static_cast<std::ptrdiff_t>(k * per_edge + 1),
                            loop.begin() + static_cast<std::ptrdiff_t>((k + 1) * per_edge));
  }
  return {};
}

}  // namespace

KinkStatistics MakeKinkStatistics(const std::vector<double>& kinks) {
  KinkStatistics statistics;
  statistics.pairs = static_cast<int>(kinks.size());
  if (kinks.empty()) return statistics;
  statistics.min = *std::min_element(kinks.begin(), kinks.end());
  statistics.max = *std::max_element(kinks.begin(), kinks.end());
  statistics.mean = std::accumulate(kinks.begin(), kinks.end(), 0.0) / static_cast<double>(kinks.size());
  return statistics;
}

std::vector<LayoutEdgeDihedral> LayoutDihedralAngles(const Mesh& reference, const ReferenceSurface& surface,
                                                     const PolygonLayout& layout, const CurveNetwork& network) {
  const Eigen::MatrixX3d face_normals = FaceNormals(reference);
  std::vector<LayoutEdgeDihedral> out;
  for (const auto& [edge, faces] : EdgeFaces(layout)) {
    if (faces.size() != 2) continue;
    LayoutEdgeDihedral dihedral;
    dihedral.edge = edge;
    dihedral.faces[0] = std::min(faces[0], faces[1]);
    dihedral.faces[1] = std::max(faces[0], faces[1]);
    std::vector<double> angles;
    const std::vector<int> samples = EdgeInteriorSamples(layout, network, dihedral.faces[0], edge);
    if (samples.empty()) {
      // No interior samples: the corners' samples, which see the same two faces.
      for (int v : edge) {
        const int l = network.corner_samples[v];
        angles.push_back(Angle(SideFacetNormal(face_normals, surface, network, l, dihedral.faces[0]),
                               SideFacetNormal(face_normals, surface, network, l, dihedral.faces[1])));
      }
    }
    for (int l : samples) {
      angles.push_back(Angle(SideFacetNormal(face_normals, surface, network, l, dihedral.faces[0]),
                             SideFacetNormal(face_normals, surface, network, l, dihedral.faces[1])));
    }
    std::sort(angles.begin(), angles.end());
    const size_t m = angles.size();
    dihedral.angle = m % 2 == 1 ? angles[m / 2] : 0.5 * (angles[m / 2 - 1] + angles[m / 2]);
    out.push_back(dihedral);
  }
  return out;
}

std::vector<LayoutEdge> DesignCreaseEdges(const PanelingDesign& design, const ReferenceSurface& surface,
                                          const CurveNetwork& network) {
  std::set<LayoutEdge> edges;
  for (const auto& edge : design.creases.edges) edges.insert(Key(edge[0], edge[1]));
  if (design.creases.detect_angle > 0) {
    for (const LayoutEdgeDihedral& dihedral : LayoutDihedralAngles(design.reference, surface, design.layout, network)) {
      if (dihedral.angle > design.creases.detect_angle) edges.insert(dihedral.edge);
    }
  }
  return std::vector<LayoutEdge>(edges.begin(), edges.end());
}

CreaseSides::CreaseSides(const Mesh& reference, const ReferenceSurface& surface, const PolygonLayout& layout,
                         const CurveNetwork& network, std::vector<LayoutEdge> creases)
    : edges_(std::move(creases)) {
  if (edges_.empty()) return;
  const std::set<LayoutEdge> crease_set(edges_.begin(), edges_.end());
  const std::map<LayoutEdge, std::vector<int>> edge_faces = EdgeFaces(layout);
  for (const LayoutEdge& edge : edges_) {
    if (edge_faces.count(edge) == 0) {
      throw Error(layout.path, fmt::format("crease {}-{} is not an edge of the layout", edge[0], edge[1]));
    }
  }
  const int num_samples = network.num_samples();
  side_.assign(num_samples, {});
  side_normals_.assign(num_samples, {});
  const Eigen::MatrixX3d face_normals = FaceNormals(reference);

  // Side labels per sample: union-find over the segments at the sample, joined by the
  // non-crease layout edges through it.
  auto label = [&](int l, const std::vector<std::pair<int, int>>& joins) {
    const std::vector<int>& segments = network.sample_segments[l];
    std::vector<int> parent(segments.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    auto position = [&](int segment) {
      return static_cast<int>(std::find(segments.begin(), segments.end(), segment) - segments.begin());
    };
    for (const auto& [a, b] : joins) {
      const int pa = position(a), pb = position(b);
      if (pa < static_cast<int>(segments.size()) && pb < static_cast<int>(segments.size())) parent[find(pa)] = find(pb);
    }
    std::vector<int> sides(segments.size());
    for (size_t k = 0; k < segments.size(); ++k) sides[k] = find(static_cast<int>(k));
    if (std::all_of(sides.begin(), sides.end(), [&](int s) { return s == sides[0]; })) return;  // one side
    side_[l] = sides;
    for (int segment : segments) side_normals_[l].push_back(SideFacetNormal(face_normals, surface, network, l, segment));
  };

  // Per layout vertex, the non-crease edges through it with their face pairs.
  std::map<int, std::vector<std::pair<int, int>>> vertex_joins;
  std::set<int> crease_vertices;
  for (const auto& [edge, faces] : edge_faces) {
    if (crease_set.count(edge)) {
      crease_vertices.insert(edge[0]);
      crease_vertices.insert(edge[1]);
      continue;
    }
    if (faces.size() == 2) {
      for (int v : edge) vertex_joins[v].push_back({faces[0], faces[1]});
    }
  }
  for (const LayoutEdge& edge : edges_) {
    const std::vector<int>& faces = edge_faces.at(edge);
    if (faces.size() != 2) continue;  // a crease on the border separates nothing
    for (int l : EdgeInteriorSamples(layout, network, faces[0], edge)) label(l, {});
  }
  for (int v : crease_vertices) label(network.corner_samples[v], vertex_joins[v]);
}

void CreaseSides::SharpenNormals(const Mesh& reference, const ReferenceSurface& surface, CurveNetwork* network) const {
  if (edges_.empty()) return;
  const Eigen::MatrixX3d face_normals = FaceNormals(reference);
  for (const std::vector<int>& loop : network->segment_loops) {
    if (std::none_of(loop.begin(), loop.end(), [&](int l) { return OnCrease(l); })) continue;
    for (int l : loop) {
      if (OnCrease(l)) continue;
      const SurfaceFoot foot = surface.Closest(network->rest.row(l).transpose());
      if (foot.face < 0 || foot.face >= face_normals.rows()) continue;
      Eigen::Vector3d n = face_normals.row(foot.face).transpose();
      if (n.squaredNorm() == 0) continue;
      if (n.dot(network->normals.row(l).transpose()) < 0) n = -n;
      network->normals.row(l) = n.transpose();
    }
  }
}

}  // namespace formwork
