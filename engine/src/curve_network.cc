// SPDX-License-Identifier: MIT
#include "formwork/curve_network.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

Eigen::MatrixX3d CurveNetwork::Positions(const Eigen::VectorXd& d) const {
  return rest + normals.cwiseProduct(d.replicate(1, 3));
}

namespace {

std::string FaceWhere(const PolygonLayout& layout, size_t face) {
  const int line = face < layout.face_lines.size() ? layout.face_lines[face] : 0;
  return line > 0 ? fmt::format("{}:{}", layout.path, line) : layout.path;
}

}  // namespace

CurveNetwork BuildCurveNetwork(const ReferenceSurface& reference, const PolygonLayout& layout, int samples_per_edge) {
  if (samples_per_edge < 0) throw Error(layout.path, "samples_per_edge must be >= 0");
  if (layout.faces.empty()) throw Error(layout.path, "the layout has no faces");
  const Eigen::Index num_vertices = layout.positions.rows();
  const double diagonal =
      (layout.positions.colwise().maxCoeff() - layout.positions.colwise().minCoeff()).norm();
  const double tolerance = 0.01 * diagonal;

  CurveNetwork network;
  std::vector<Eigen::Vector3d> rest, normals;
  auto add_sample = [&](const Eigen::Vector3d& p) {
    const SurfaceFoot foot = reference.Closest(p);
    rest.push_back(foot.point);
    normals.push_back(foot.normal);
    return static_cast<int>(rest.size()) - 1;
  };

  // Corners: only vertices some face uses.
  std::vector<char> used(num_vertices, 0);
  for (size_t f = 0; f < layout.faces.size(); ++f) {
    const auto& loop = layout.faces[f];
    if (loop.size() < 3) throw Error(FaceWhere(layout, f), fmt::format("face {} has fewer than 3 vertices", f));
    std::set<int> distinct(loop.begin(), loop.end());
    if (distinct.size() != loop.size()) throw Error(FaceWhere(layout, f), fmt::format("face {} repeats a vertex", f));
    for (int v : loop) {
      if (v < 0 || v >= num_vertices) throw Error(FaceWhere(layout, f), fmt::format("face {}: vertex {} is out of range", f, v));
      used[v] = 1;
    }
  }
  network.corner_samples.assign(num_vertices, -1);
  for (Eigen::Index v = 0; v < num_vertices; ++v) {
    if (!used[v]) continue;
    const Eigen::Vector3d p = layout.positions.row(v).transpose();
    if (!p.allFinite()) throw Error(layout.path, fmt::format("vertex {} has a non-finite coordinate", v));
    const SurfaceFoot foot = reference.Closest(p);
    if (foot.distance > tolerance) {
      throw Error(layout.path, fmt::format("vertex {} does not lie on the reference surface: it is {:.4g} m away "
                                           "(tolerance {:.4g} m, 1% of the layout's size)",
                                           v, foot.distance, tolerance));
    }
    network.corner_samples[v] = add_sample(p);
  }

  // Edges: interior samples from the lower to the higher vertex index, shared by both faces.
  std::map<std::pair<int, int>, std::vector<int>> edge_samples;
  std::map<std::pair<int, int>, int> edge_faces;
  for (size_t f = 0; f < layout.faces.size(); ++f) {
    const auto& loop = layout.faces[f];
    for (size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      if (++edge_faces[key] > 2) {
        throw Error(FaceWhere(layout, f), fmt::format("edge {}-{} is used by more than 2 faces", key.first, key.second));
      }
      if (edge_samples.count(key)) continue;
      std::vector<int>& samples = edge_samples[key];
      const Eigen::Vector3d p = layout.positions.row(key.first).transpose();
      const Eigen::Vector3d q = layout.positions.row(key.second).transpose();
      int previous = network.corner_samples[key.first];
      for (int s = 1; s <= samples_per_edge; ++s) {
        const double t = static_cast<double>(s) / (samples_per_edge + 1);
        const int sample = add_sample((1 - t) * p + t * q);
        samples.push_back(sample);
        network.edges.push_back({previous, sample});
        previous = sample;
      }
      network.edges.push_back({previous, network.corner_samples[key.second]});
    }
  }

  // Segment loops and areas.
  network.segment_loops.resize(layout.faces.size());
  network.segment_areas.resize(layout.faces.size());
  for (size_t f = 0; f < layout.faces.size(); ++f) {
    const auto& loop = layout.faces[f];
    std::vector<int>& samples = network.segment_loops[f];
    for (size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      samples.push_back(network.corner_samples[a]);
      const std::vector<int>& interior = edge_samples.at({std::min(a, b), std::max(a, b)});
      if (a < b) {
        samples.insert(samples.end(), interior.begin(), interior.end());
      } else {
        samples.insert(samples.end(), interior.rbegin(), interior.rend());
      }
    }
    Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < samples.size(); ++k) {
      vector_area += 0.5 * rest[samples[k]].cross(rest[samples[(k + 1) % samples.size()]]);
    }
    const double area = vector_area.norm();
    double perimeter = 0;
    for (size_t k = 0; k < loop.size(); ++k) {
      perimeter += (layout.positions.row(loop[k]) - layout.positions.row(loop[(k + 1) % loop.size()])).norm();
    }
    if (!(area > 1e-9 * perimeter * perimeter)) {
      throw Error(FaceWhere(layout, f), fmt::format("face {} has zero area", f));
    }
    network.segment_areas[f] = area;
  }

  const int num_samples = static_cast<int>(rest.size());
  network.rest.resize(num_samples, 3);
  network.normals.resize(num_samples, 3);
  network.sample_segments.assign(num_samples, {});
  for (int l = 0; l < num_samples; ++l) {
    network.rest.row(l) = rest[l].transpose();
    network.normals.row(l) = normals[l].transpose();
  }
  for (size_t f = 0; f < network.segment_loops.size(); ++f) {
    for (int l : network.segment_loops[f]) network.sample_segments[l].push_back(static_cast<int>(f));
  }
  for (auto& segments : network.sample_segments) {
    std::sort(segments.begin(), segments.end());
    segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
  }
  return network;
}

}  // namespace formwork
