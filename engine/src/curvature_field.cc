// SPDX-License-Identifier: MIT
// The per-vertex curvature field at any scale: neighbourhoods by an exact FLANN radius search
// (or k-rings), the CSM tensor of curvature_tensor.h over their barycentric regions, flags,
// statistics and the PLY/CSV export.
#include "formwork/curvature_field.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>

#include <flann/flann.hpp>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"

namespace formwork {

namespace fs = std::filesystem;

namespace {

// FLANN takes the squared radius as a float and keeps points with distance < radius. The
// search is therefore run with a slightly larger radius and the candidates are filtered in
// double precision with <=, so the result is exact and independent of float rounding (a
// tie at exactly the radius, common on regular grids, is decided the same way everywhere).
constexpr double kFlannRadiusSlack = 1e-5;

// Keeps the vertices of `ball` (sorted ids, containing `centre`) that are connected to
// `centre` through vertices of `ball`, centre first, in breadth-first order. `stamp` is a
// scratch array of #V entries (values < 0 or other centres' marks).
std::vector<int> ConnectedPart(const TriMesh& om, int centre, const std::vector<int>& ball,
                               std::vector<int>* stamp, std::vector<int>* in_ball) {
  // in_ball marks (with centre + 1) the ball's vertices, stamp marks (with centre + 1) those
  // already reached; no clearing is needed between centres.
  for (int u : ball) (*in_ball)[u] = centre + 1;
  std::vector<int> region;
  region.reserve(ball.size());
  std::deque<int> queue{centre};
  (*stamp)[centre] = centre + 1;
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    region.push_back(u);
    for (const auto wh : om.vv_range(om.vertex_handle(u))) {
      const int w = wh.idx();
      if ((*in_ball)[w] != centre + 1 || (*stamp)[w] == centre + 1) continue;
      (*stamp)[w] = centre + 1;
      queue.push_back(w);
    }
  }
  return region;
}

std::vector<std::vector<int>> RingNeighbourhoods(const Mesh& mesh, int rings) {
  const TriMesh& om = mesh.om();
  const int n = mesh.num_vertices();
  std::vector<std::vector<int>> regions(n);
  std::vector<int> stamp(n, -1), depth(n, 0);
  for (int v = 0; v < n; ++v) {
    std::vector<int>& region = regions[v];
    std::deque<int> queue{v};
    stamp[v] = v;
    depth[v] = 0;
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      region.push_back(u);
      if (depth[u] == rings) continue;
      for (const auto wh : om.vv_range(om.vertex_handle(u))) {
        const int w = wh.idx();
        if (stamp[w] == v) continue;
        stamp[w] = v;
        depth[w] = depth[u] + 1;
        queue.push_back(w);
      }
    }
  }
  return regions;
}

}  // namespace

CurvatureNeighbourhood ParseCurvatureNeighbourhood(const std::string& name,
                                                   const std::string& where) {
  if (name == "ball") return CurvatureNeighbourhood::kBall;
  if (name == "ball-unconnected") return CurvatureNeighbourhood::kBallUnconnected;
  if (name == "rings") return CurvatureNeighbourhood::kRings;
  throw Error(where, "unknown neighbourhood '" + name +
                         "' (expected ball, ball-unconnected or rings)");
}

std::string CurvatureNeighbourhoodName(CurvatureNeighbourhood neighbourhood) {
  switch (neighbourhood) {
    case CurvatureNeighbourhood::kBall:
      return "ball";
    case CurvatureNeighbourhood::kBallUnconnected:
      return "ball-unconnected";
    case CurvatureNeighbourhood::kRings:
      return "rings";
  }
  return "ball";
}

double AverageOneRingRadius(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  double sum = 0;
  int count = 0;
  for (const auto vh : om.vertices()) {
    const auto p = om.point(vh);
    double ring = 0;
    int neighbours = 0;
    for (const auto wh : om.vv_range(vh)) {
      ring += (om.point(wh) - p).norm();
      ++neighbours;
    }
    if (neighbours == 0) continue;  // isolated: no one-ring to measure
    sum += ring / neighbours;
    ++count;
  }
  return count ? sum / count : 0;
}

std::vector<std::vector<int>> BallNeighbourhoods(const Mesh& mesh, double radius) {
  const int n = mesh.num_vertices();
  std::vector<std::vector<int>> balls(n);
  if (!(radius > 0) || n == 0) {
    for (int v = 0; v < n; ++v) balls[v] = {v};
    return balls;
  }
  Positions positions = mesh.positions();  // row-major #V x 3: FLANN's dataset layout
  flann::Matrix<double> dataset(positions.data(), n, 3);
  // KDTreeSingleIndex is exact (KDTreeIndex, randomized trees, is approximate).
  flann::KDTreeSingleIndex<flann::L2<double>> index(dataset, flann::KDTreeSingleIndexParams(10));
  index.buildIndex();
  const double radius2 = radius * radius;
  flann::SearchParams params(-1, 0.0, /*sorted=*/false);
  std::vector<std::vector<size_t>> indices;
  std::vector<std::vector<double>> distances;
  // Query in blocks so the intermediate result lists stay small on large meshes.
  constexpr int kBlock = 4096;
  for (int begin = 0; begin < n; begin += kBlock) {
    const int rows = std::min(kBlock, n - begin);
    flann::Matrix<double> queries(positions.data() + 3 * begin, rows, 3);
    index.radiusSearch(queries, indices, distances,
                       static_cast<float>(radius2 * (1 + kFlannRadiusSlack)), params);
    for (int r = 0; r < rows; ++r) {
      const int v = begin + r;
      std::vector<int>& ball = balls[v];
      ball.reserve(indices[r].size());
      for (size_t c = 0; c < indices[r].size(); ++c) {
        const int u = static_cast<int>(indices[r][c]);
        // Recomputed in double: FLANN's distances went through its float radius test.
        if ((positions.row(u) - positions.row(v)).squaredNorm() <= radius2) ball.push_back(u);
      }
      // The centre is at distance 0, so it is always a candidate; a duplicate point elsewhere
      // is a separate vertex and stays.
      if (std::find(ball.begin(), ball.end(), v) == ball.end()) ball.push_back(v);
      std::sort(ball.begin(), ball.end());
    }
  }
  return balls;
}

std::vector<std::vector<int>> CurvatureFieldRegions(const Mesh& mesh,
                                                    const CurvatureFieldOptions& options) {
  if (!std::isfinite(options.scale) || options.scale < 0) {
    throw Error("curvature scale", fmt::format("must be a finite number >= 0, got {}",
                                               options.scale));
  }
  const int n = mesh.num_vertices();
  if (options.scale == 0) {
    std::vector<std::vector<int>> regions(n);
    for (int v = 0; v < n; ++v) regions[v] = {v};
    return regions;
  }
  if (options.neighbourhood == CurvatureNeighbourhood::kRings) {
    // A tiny tolerance keeps scale 2.0000000001 (from arithmetic) at two rings.
    const int rings = std::max(1, static_cast<int>(std::ceil(options.scale - 1e-9)));
    return RingNeighbourhoods(mesh, rings);
  }
  const double radius = options.scale * AverageOneRingRadius(mesh);
  std::vector<std::vector<int>> balls = BallNeighbourhoods(mesh, radius);
  if (options.neighbourhood == CurvatureNeighbourhood::kBallUnconnected) {
    for (int v = 0; v < n; ++v) {
      // Centre first, as BuildCurvatureStencil orders S.
      auto it = std::find(balls[v].begin(), balls[v].end(), v);
      std::rotate(balls[v].begin(), it, it + 1);
    }
    return balls;
  }
  std::vector<int> stamp(n, 0), in_ball(n, 0);
  std::vector<std::vector<int>> regions(n);
  for (int v = 0; v < n; ++v) regions[v] = ConnectedPart(mesh.om(), v, balls[v], &stamp, &in_ball);
  return regions;
}

CurvatureField ComputeCurvatureField(const Mesh& mesh, const CurvatureFieldOptions& options) {
  const int n = mesh.num_vertices();
  CurvatureField field;
  field.scale = options.scale;
  field.neighbourhood = options.neighbourhood;
  field.one_ring_radius = AverageOneRingRadius(mesh);
  field.radius = options.neighbourhood == CurvatureNeighbourhood::kRings
                     ? 0
                     : options.scale * field.one_ring_radius;
  field.kappa1 = Eigen::VectorXd::Zero(n);
  field.kappa2 = Eigen::VectorXd::Zero(n);
  field.mean = Eigen::VectorXd::Zero(n);
  field.gaussian = Eigen::VectorXd::Zero(n);
  field.direction1 = Positions::Zero(n, 3);
  field.direction2 = Positions::Zero(n, 3);
  field.normal = Positions::Zero(n, 3);
  field.area = Eigen::VectorXd::Zero(n);
  field.region_size = Eigen::VectorXi::Zero(n);
  field.flags = Eigen::VectorXi::Zero(n);

  const std::vector<std::vector<int>> regions = CurvatureFieldRegions(mesh, options);
  const Positions positions = mesh.positions();
  const TriMesh& om = mesh.om();
  // Vertices are independent (each writes only its own rows, the mesh is only read), so
  // they are evaluated in parallel; the result does not depend on the thread count.
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256),
                    [&](const tbb::blocked_range<int>& range) {
      std::vector<const double*> pointers;
      CurvatureTensorValue value;
      for (int v = range.begin(); v < range.end(); ++v) {
        const auto vh = om.vertex_handle(v);
        field.region_size[v] = static_cast<int>(regions[v].size());
        if (om.vf_range(vh).begin() == om.vf_range(vh).end()) {
          // No incident face: even if an unconnected ball reaches other vertices, the vertex is
          // not on the surface, so its values are 0 by definition (a valid frame, no NaN).
          field.flags[v] = kCurvatureFieldIsolated;
          field.direction1.row(v) << 1, 0, 0;
          field.direction2.row(v) << 0, 1, 0;
          field.normal.row(v) << 0, 0, 1;
          continue;
        }
        const CurvatureStencil stencil = BuildCurvatureStencil(mesh, v, regions[v]);
        int flags = (stencil.boundary ? kCurvatureFieldBoundary : 0) |
                    (stencil.isolated ? kCurvatureFieldIsolated : 0);
        const int valence = static_cast<int>(om.valence(vh));
        if (valence < options.min_valence) flags |= kCurvatureFieldLowValence;
        pointers.clear();
        for (int g : stencil.vertices) pointers.push_back(positions.data() + 3 * g);
        EvaluateCurvatureTensor(stencil, pointers.data(), false, &value);
        const PrincipalCurvatures pc =
            SelectPrincipalCurvatures(value.tensor, value.normal, options.normal_rule);
        const bool finite = std::isfinite(pc.kappa1) && std::isfinite(pc.kappa2) &&
                            pc.direction1.allFinite() && pc.direction2.allFinite() &&
                            pc.normal.allFinite();
        if (!stencil.isolated && (!(value.area > 0) || !finite)) flags |= kCurvatureFieldDegenerate;
        field.flags[v] = flags;
        field.area[v] = std::isfinite(value.area) ? value.area : 0;
        if (!finite) {
          // Keep the zeros and give a valid frame, so downstream code never meets a NaN.
          field.direction1.row(v) << 1, 0, 0;
          field.direction2.row(v) << 0, 1, 0;
          field.normal.row(v) << 0, 0, 1;
          continue;
        }
        field.kappa1[v] = pc.kappa1;
        field.kappa2[v] = pc.kappa2;
        field.mean[v] = 0.5 * (pc.kappa1 + pc.kappa2);
        field.gaussian[v] = pc.kappa1 * pc.kappa2;
        field.direction1.row(v) = pc.direction1.transpose();
        field.direction2.row(v) = pc.direction2.transpose();
        field.normal.row(v) = pc.normal.transpose();
      }
                    });
  return field;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  q = std::clamp(q, 0.0, 100.0);
  const double position = q / 100.0 * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  std::nth_element(values.begin(), values.begin() + below, values.end());
  const double low = values[below];
  // The next order statistic is the smallest of the values after `below`.
  const double high =
      above == below ? low : *std::min_element(values.begin() + below + 1, values.end());
  return low + (position - static_cast<double>(below)) * (high - low);
}

nlohmann::json ValueSummary::ToJson() const {
  return {{"count", count}, {"min", min}, {"max", max}, {"mean", mean}, {"p01", p01},
          {"p05", p05},     {"p25", p25}, {"p50", p50}, {"p75", p75},   {"p95", p95},
          {"p99", p99}};
}

ValueSummary SummarizeValues(const Eigen::VectorXd& values, const std::vector<bool>& mask) {
  std::vector<double> kept;
  kept.reserve(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (mask.empty() || mask[i]) kept.push_back(values[i]);
  }
  ValueSummary summary;
  summary.count = static_cast<int>(kept.size());
  if (kept.empty()) return summary;
  std::sort(kept.begin(), kept.end());
  summary.min = kept.front();
  summary.max = kept.back();
  double sum = 0;
  for (double x : kept) sum += x;
  summary.mean = sum / kept.size();
  // Sorted already: Percentile's selection is then linear and cheap.
  summary.p01 = Percentile(kept, 1);
  summary.p05 = Percentile(kept, 5);
  summary.p25 = Percentile(kept, 25);
  summary.p50 = Percentile(kept, 50);
  summary.p75 = Percentile(kept, 75);
  summary.p95 = Percentile(kept, 95);
  summary.p99 = Percentile(kept, 99);
  return summary;
}

CurvatureFieldStatistics SummarizeCurvatureField(const CurvatureField& field) {
  CurvatureFieldStatistics statistics;
  const Eigen::Index n = field.flags.size();
  statistics.vertices = static_cast<int>(n);
  std::vector<bool> measured(n);
  for (Eigen::Index v = 0; v < n; ++v) {
    const int f = field.flags[v];
    measured[v] = !(f & kCurvatureFieldIsolated);
    statistics.boundary += (f & kCurvatureFieldBoundary) ? 1 : 0;
    statistics.isolated += (f & kCurvatureFieldIsolated) ? 1 : 0;
    statistics.low_valence += (f & kCurvatureFieldLowValence) ? 1 : 0;
    statistics.degenerate += (f & kCurvatureFieldDegenerate) ? 1 : 0;
  }
  statistics.kappa1 = SummarizeValues(field.kappa1, measured);
  statistics.kappa2 = SummarizeValues(field.kappa2, measured);
  statistics.mean = SummarizeValues(field.mean, measured);
  statistics.gaussian = SummarizeValues(field.gaussian, measured);
  return statistics;
}

nlohmann::json CurvatureFieldStatistics::ToJson(const CurvatureField& field) const {
  nlohmann::json json;
  json["vertices"] = vertices;
  json["scale"] = field.scale;
  json["neighbourhood"] = CurvatureNeighbourhoodName(field.neighbourhood);
  json["one_ring_radius"] = field.one_ring_radius;
  json["radius"] = field.radius;
  json["kappa1"] = kappa1.ToJson();
  json["kappa2"] = kappa2.ToJson();
  json["mean"] = mean.ToJson();
  json["gaussian"] = gaussian.ToJson();
  json["flags"] = {{"boundary", boundary},
                   {"isolated", isolated},
                   {"low_valence", low_valence},
                   {"degenerate", degenerate}};
  return json;
}

CurvatureQuantity ParseCurvatureQuantity(const std::string& name, const std::string& where) {
  if (name == "kappa1") return CurvatureQuantity::kKappa1;
  if (name == "kappa2") return CurvatureQuantity::kKappa2;
  if (name == "mean") return CurvatureQuantity::kMean;
  if (name == "gaussian") return CurvatureQuantity::kGaussian;
  throw Error(where, "unknown quantity '" + name + "' (expected kappa1, kappa2, mean or gaussian)");
}

std::string CurvatureQuantityName(CurvatureQuantity quantity) {
  switch (quantity) {
    case CurvatureQuantity::kKappa1:
      return "kappa1";
    case CurvatureQuantity::kKappa2:
      return "kappa2";
    case CurvatureQuantity::kMean:
      return "mean";
    case CurvatureQuantity::kGaussian:
      return "gaussian";
  }
  return "kappa1";
}

const Eigen::VectorXd& CurvatureQuantityValues(const CurvatureField& field,
                                               CurvatureQuantity quantity) {
  switch (quantity) {
    case CurvatureQuantity::kKappa1:
      return field.kappa1;
    case CurvatureQuantity::kKappa2:
      return field.kappa2;
    case CurvatureQuantity::kMean:
      return field.mean;
    case CurvatureQuantity::kGaussian:
      return field.gaussian;
  }
  return field.kappa1;
}

void ExportCurvatureField(const Mesh& mesh, const CurvatureField& field, const std::string& path,
                          bool overwrite) {
  const int n = mesh.num_vertices();
  if (field.kappa1.size() != n) {
    throw Error(path, fmt::format("the curvature field has {} vertices, the mesh {}",
                                  field.kappa1.size(), n));
  }
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".ply") {
    Mesh copy = mesh;
    copy.SetVertexAttribute("kappa1", field.kappa1);
    copy.SetVertexAttribute("kappa2", field.kappa2);
    copy.SetVertexAttribute("mean", field.mean);
    copy.SetVertexAttribute("gaussian", field.gaussian);
    copy.SetVertexAttribute("flags", field.flags.cast<double>());
    MeshWriteOptions options;
    options.allow_overwrite = overwrite;
    WriteMesh(copy, path, options);
    return;
  }
  if (extension != ".csv") {
    throw Error(path, "unknown export format '" + extension + "' (expected .ply or .csv)");
  }
  std::error_code error;
  if (fs::exists(path, error) && !overwrite) {
    throw Error(path, "the file exists; refusing to overwrite it (pass --overwrite)");
  }
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary);
    if (!stream) throw Error(path, "cannot write the file");
    stream << "vertex,x,y,z,kappa1,kappa2,mean,gaussian,flags\n";
    const Positions p = mesh.positions();
    std::string line;
    for (int v = 0; v < n; ++v) {
      line = fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", v,
                         p(v, 0), p(v, 1), p(v, 2), field.kappa1[v], field.kappa2[v],
                         field.mean[v], field.gaussian[v], field.flags[v]);
      stream << line;
    }
    stream.close();
    if (!stream) throw Error(path, "writing failed");
  });
}

}  // namespace formwork
