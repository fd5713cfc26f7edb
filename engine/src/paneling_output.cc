// SPDX-License-Identifier: MIT
// The paneling report, the trimmed panels and their OBJ. The trimming triangulates each panel's
// boundary loop with a CGAL constrained Delaunay triangulation in the loop's plane of best fit;
// all of CGAL stays in this translation unit.
#include "formwork/paneling_output.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <memory>
#include <sstream>
#include <unordered_map>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "formwork/subdivision_surface.h"
#include "formwork/paneling_samples.h"

namespace formwork {

namespace {

constexpr double kMillimetresPerMetre = 1000.0;
constexpr double kDegreesPerRadian = 180.0 / M_PI;

// Every number of the report goes through here: nlohmann writes NaN and infinity as null
// anyway, but silently; this makes the null deliberate and keeps integers exact.
nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json ThresholdsJson(const PanelingThresholds& thresholds) {
  return {{"divergence_mm", Number(thresholds.divergence * kMillimetresPerMetre)},
          {"kink_deg", Number(thresholds.kink * kDegreesPerRadian)}};
}

nlohmann::json WeightsJson(const PanelingWeights& weights) {
  return {{"fit", Number(weights.fit)},
          {"div", Number(weights.div)},
          {"kink", Number(weights.kink)},
          {"fair", Number(weights.fair)},
          {"cen", Number(weights.cen)}};
}

nlohmann::json TransformJson(const Eigen::Isometry3d& frame) {
  const Eigen::Matrix4d m = frame.matrix();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(Number(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json ShapeJson(const Eigen::VectorXd& shape) {
  nlohmann::json values = nlohmann::json::array();
  for (Eigen::Index j = 0; j < shape.size(); ++j) values.push_back(Number(shape[j]));
  return values;
}

bool ValidMold(const PanelingResult& result, int mold) {
  return mold >= 0 && mold < static_cast<int>(result.molds.size());
}

// ---- Trimming --------------------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;

struct VertexInfo {
  int index = -1;  // boundary sample index; -1 for interior points and constraint crossings
};
struct FaceInfo {
  int nesting = -1;  // number of constraint crossings from the infinite face; odd = inside
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb0 = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fb0>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact predicates with rounded constructions: constraints cross only where the boundary's
// projection folds over itself, and then a rounded crossing point is good enough (it is moved
// onto the mold afterwards anyway).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using FaceHandle = Cdt::Face_handle;
using VertexHandle = Cdt::Vertex_handle;

// Nesting levels by flood fill from the infinite face, crossing one constraint per level (the
// polygon-with-holes recipe of CGAL's manual): the inside of a closed loop has odd level, which
// also handles a non-convex loop and a projection that folds.
void MarkDomain(Cdt& cdt) {
  for (FaceHandle f : cdt.all_face_handles()) f->info().nesting = -1;
  std::list<Cdt::Edge> border;
  auto fill = [&](FaceHandle start, int level) {
    if (start->info().nesting != -1) return;
    std::list<FaceHandle> queue{start};
    while (!queue.empty()) {
      FaceHandle f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        FaceHandle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) {
          border.emplace_back(f, i);
        } else {
          queue.push_back(n);
        }
      }
    }
  };
  fill(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    FaceHandle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) fill(n, e.first->info().nesting + 1);
  }
}

bool InDomain(const Cdt& cdt, FaceHandle f) {
  return !cdt.is_infinite(f) && f->info().nesting % 2 == 1;
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

std::string SegmentName(const PanelResult& panel) { return fmt::format("segment {}", panel.segment); }

std::string ObjName(const std::string& type) {
  // Material names are single tokens in OBJ/MTL; panel type ids are dotted lower case already,
  // but a user's id could in principle hold anything.
  std::string name = type.empty() ? std::string("unknown") : type;
  for (char& c : name) {
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

Eigen::Vector3d HsvToRgb(double h, double s, double v) {
  const double c = v * s;
  const double hp = h * 6.0;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  Eigen::Vector3d rgb;
  switch (static_cast<int>(hp) % 6) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  return rgb + Eigen::Vector3d::Constant(v - c);
}

// Sharp features: the crease edges, and the kink statistics of the panel pairs with a crease
// between them and of the others, apart (across a crease no kink threshold applies).
nlohmann::json CreaseReportJson(const PanelingResult& result) {
  nlohmann::json edges = nlohmann::json::array();
  for (const LayoutEdge& edge : result.crease_edges) edges.push_back({edge[0], edge[1]});
  auto statistics = [](const KinkStatistics& k) {
    return nlohmann::json{{"pairs", k.pairs}, {"min_kink_deg", Number(k.min * kDegreesPerRadian)},
                          {"max_kink_deg", Number(k.max * kDegreesPerRadian)},
                          {"mean_kink_deg", Number(k.mean * kDegreesPerRadian)}};
  };
  return {{"edges", edges}, {"crease", statistics(result.crease_kink)}, {"smooth", statistics(result.smooth_kink)}};
}

}  // namespace

std::string PanelingModeName(PanelingMode mode) {
  switch (mode) {
    case PanelingMode::kFull:
      return "full";
    case PanelingMode::kSingleDiscrete:
      return "single-discrete";
    case PanelingMode::kGreedyLocal:
      return "greedy";
  }
  return "full";
}

PanelingMode ParsePanelingMode(const std::string& name, const std::string& where) {
  for (PanelingMode mode : {PanelingMode::kFull, PanelingMode::kSingleDiscrete, PanelingMode::kGreedyLocal}) {
    if (name == PanelingModeName(mode)) return mode;
  }
  throw Error(where, fmt::format("unknown paneling mode '{}' (known: full, single-discrete, greedy)", name));
}

std::vector<MoldReuseBin> MoldReuseHistogram(const PanelingResult& result) {
  std::vector<int> made(result.molds.size(), 0);
  for (const PanelResult& panel : result.panels) {
    if (ValidMold(result, panel.mold)) ++made[panel.mold];
  }
  std::map<int, MoldReuseBin> bins;
  for (size_t k = 0; k < made.size(); ++k) {
    if (made[k] == 0) continue;
    MoldReuseBin& bin = bins[made[k]];
    bin.panels_per_mold = made[k];
    ++bin.molds;
    bin.panels += made[k];
    bin.panels_by_type[result.molds[k].type] += made[k];
  }
  std::vector<MoldReuseBin> out;
  for (auto& [reuse, bin] : bins) out.push_back(std::move(bin));
  return out;
}

nlohmann::json PanelingReportJson(const PanelingResult& result, const PanelingDesign& design) {
  nlohmann::json report;
  report["design"] = design.path;
  report["cost_set"] = design.costs.name;
  report["thresholds"] = ThresholdsJson(result.target);
  report["weights"] = WeightsJson(result.weights);

  // by_type from the panels and molds themselves (so it always agrees with the lists below),
  // keyed by every allowed type even when unused, and by any other type that occurs (a custom
  // cubic mold when panel.cubic is not allowed).
  std::map<std::string, PanelingResult::TypeCount> by_type;
  for (const std::string& type : design.panel_types) by_type[type];
  for (const auto& [type, count] : result.by_type) by_type[type];
  for (const MoldResult& mold : result.molds) ++by_type[mold.type].molds;
  for (const PanelResult& panel : result.panels) ++by_type[panel.type].panels;
  std::vector<int> made(result.molds.size(), 0);
  for (const PanelResult& panel : result.panels) {
    if (ValidMold(result, panel.mold)) ++made[panel.mold];
  }

  report["panels"] = static_cast<int>(result.panels.size());
  report["molds"] = static_cast<int>(result.molds.size());
  report["custom_molds"] = result.custom_molds;
  report["cost"] = Number(result.cost);
  report["mold_cost"] = Number(result.mold_cost);
  report["panel_cost"] = Number(result.panel_cost);
  nlohmann::json types = nlohmann::json::object();
  for (const auto& [type, count] : by_type) types[type] = {{"molds", count.molds}, {"panels", count.panels}};
  report["by_type"] = types;
  report["max_divergence_mm"] = Number(result.max_divergence * kMillimetresPerMetre);
  report["max_kink_deg"] = Number(result.max_kink * kDegreesPerRadian);
  report["max_gap_mm"] = Number(result.max_gap * kMillimetresPerMetre);
  report["within_thresholds_pct"] = Number(result.within_thresholds_pct);
  report["max_deviation_mm"] = Number(result.max_deviation * kMillimetresPerMetre);
  report["mean_deviation_mm"] = Number(result.mean_deviation * kMillimetresPerMetre);
  report["creases"] = CreaseReportJson(result);
  report["samples"] = result.num_samples;
  report["pruning_share"] = Number(result.pruning_share);
  report["selected"] = result.selected;
  if (result.selected == "single_discrete" && result.interleaved_cost > 0) {
    report["interleaved"] = {{"cost", Number(result.interleaved_cost)},
                             {"within_thresholds_pct", Number(result.interleaved_within_pct)}};
  }
  report["seconds"] = Number(result.seconds);
  report["sample_thresholds"] = SampleThresholdsJson(result.sample_thresholds);

  nlohmann::json panels = nlohmann::json::array();
  for (size_t i = 0; i < result.panels.size(); ++i) {
    const PanelResult& p = result.panels[i];
    panels.push_back({{"index", static_cast<int>(i)},
                      {"segment", p.segment},
                      {"type", p.type},
                      {"mold", ValidMold(result, p.mold) ? nlohmann::json(p.mold) : nlohmann::json(nullptr)},
                      {"transform", TransformJson(p.frame)},
                      {"parameters", ShapeJson(p.shape.size() > 0 || !ValidMold(result, p.mold)
                                                   ? p.shape
                                                   : result.molds[p.mold].shape)},
                      {"area_m2", Number(p.area)},
                      {"max_divergence_mm", Number(p.max_divergence * kMillimetresPerMetre)},
                      {"max_kink_deg", Number(p.max_kink * kDegreesPerRadian)},
                      {"max_gap_mm", Number(p.max_gap * kMillimetresPerMetre)},
                      {"within_thresholds", p.within_thresholds},
                      {"boundary_samples", static_cast<int>(p.boundary.size())}});
  }
  nlohmann::json molds = nlohmann::json::array();
  for (size_t k = 0; k < result.molds.size(); ++k) {
    const MoldResult& m = result.molds[k];
    molds.push_back({{"id", static_cast<int>(k)},
                     {"type", m.type},
                     {"parameters", ShapeJson(m.shape)},
                     {"panels", made[k]},
                     {"custom", m.custom}});
  }
  nlohmann::json steps = nlohmann::json::array();
  for (const PanelingStepReport& s : result.steps) {
    steps.push_back({{"iteration", s.iteration},
                     {"stage", s.stage},
                     {"seconds", Number(s.seconds)},
                     {"thresholds", ThresholdsJson(s.thresholds)},
                     {"cost", Number(s.cost)},
                     {"molds", s.molds},
                     {"custom_molds", s.custom_molds},
                     {"within_thresholds_pct", Number(s.within_thresholds_pct)},
                     {"candidates", s.candidates},
                     {"pairs", s.pairs},
                     {"pairs_after_pruning", s.pairs_after_pruning},
                     {"registrations", s.registrations},
                     {"energy_before", Number(s.energy_before)},
                     {"energy_after", Number(s.energy_after)},
                     {"solver_iterations", s.solver_iterations}});
  }
  nlohmann::json histogram = nlohmann::json::array();
  for (const MoldReuseBin& bin : MoldReuseHistogram(result)) {
    histogram.push_back({{"panels_per_mold", bin.panels_per_mold},
                         {"molds", bin.molds},
                         {"panels", bin.panels},
                         {"by_type", bin.panels_by_type}});
  }
  // `panels` and `molds` are the totals; the per-panel and per-mold entries are named after
  // the C++ structs they come from.
  report["panel_results"] = panels;
  report["mold_results"] = molds;
  report["steps"] = steps;
  report["mold_reuse_histogram"] = histogram;
  return report;
}

namespace {

// The reference mesh's size; for a subdivision cage also the cage, its scheme and the
// tessellation that stands for F in the counts (closest points are on the limit surface).
nlohmann::json ReferenceSummaryJson(const PanelingDesign& design) {
  nlohmann::json reference = {{"vertices", design.reference.num_vertices()}, {"faces", design.reference.num_faces()}};
  if (const SubdivisionSurface* limit = design.limit_surface.get()) {
    reference["subdivision"] = {{"cage", limit->cage().path},
                                {"scheme", SubdivisionSchemeName(limit->scheme())},
                                {"cage_faces", limit->cage().faces.size()},
                                {"tessellation_level", limit->options().tessellation_level},
                                {"tessellation_deviation_m", limit->tessellation().max_deviation}};
  }
  return reference;
}

}  // namespace

nlohmann::json PanelingDesignSummaryJson(const PanelingDesign& design) {
  return {{"path", design.path},
          {"reference", ReferenceSummaryJson(design)},
          {"layout",
           {{"path", design.layout.path},
            {"vertices", static_cast<int>(design.layout.positions.rows())},
            {"segments", static_cast<int>(design.layout.faces.size())}}},
          {"thresholds", ThresholdsJson(design.thresholds)},
          {"panel_types", design.panel_types},
          {"cost_set", design.costs.name},
          {"weights", WeightsJson(design.weights)},
          {"samples_per_edge", design.samples_per_edge},
          {"iterations", design.iterations},
          {"divergence_start_offset_mm", Number(design.divergence_start_offset * kMillimetresPerMetre)},
          {"kink_start_offset_deg", Number(design.kink_start_offset * kDegreesPerRadian)},
          {"continuous_iterations", design.continuous_iterations}};
}

void WritePanelingReport(const PanelingResult& result, const PanelingDesign& design, const std::string& path) {
  const std::string text = PanelingReportJson(result, design).dump(2) + "\n";
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary);
    if (!stream) throw Error(path, "cannot write the report");
    stream << text;
    if (!stream) throw Error(path, "writing the report failed");
  });
}

TrimmedPanel TrimPanel(const PanelResult& panel, const PanelType& type, const Eigen::VectorXd& shape,
                       int interior_points) {
  // Distinct consecutive samples, without a repeated closing sample.
  std::vector<Eigen::Vector3d> loop;
  double scale = 0;
  for (const Eigen::Vector3d& p : panel.boundary) {
    if (!p.allFinite()) throw Error(SegmentName(panel), "the boundary has a non-finite sample");
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const double merge = 1e-12 * std::max(scale, 1.0);
  for (const Eigen::Vector3d& p : panel.boundary) {
    if (loop.empty() || (p - loop.back()).norm() > merge) loop.push_back(p);
  }
  while (loop.size() > 1 && (loop.front() - loop.back()).norm() <= merge) loop.pop_back();
  const int n = static_cast<int>(loop.size());
  if (n < 3) {
    throw Error(SegmentName(panel),
                fmt::format("the boundary has {} distinct samples; a panel needs at least 3", n));
  }

  // Plane of best fit: the two directions of largest spread.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : loop) centroid += p;
  centroid /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : loop) covariance += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  const Eigen::Vector3d u = eigen.eigenvectors().col(2);
  const Eigen::Vector3d v = eigen.eigenvectors().col(1);
  std::vector<Eigen::Vector2d> flat(n);
  for (int i = 0; i < n; ++i) flat[i] = Eigen::Vector2d((loop[i] - centroid).dot(u), (loop[i] - centroid).dot(v));
  double area2 = 0, extent = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = flat[i];
    const Eigen::Vector2d& b = flat[(i + 1) % n];
    area2 += a.x() * b.y() - a.y() * b.x();
    extent = std::max(extent, a.norm());
  }
  const double area = 0.5 * std::abs(area2);
  if (!(area > 1e-12 * extent * extent) || !(extent > 0)) {
    throw Error(SegmentName(panel), "the boundary spans no area");
  }

  Cdt cdt;
  std::vector<VertexHandle> handles(n);
  for (int i = 0; i < n; ++i) {
    handles[i] = cdt.insert(Point2(flat[i].x(), flat[i].y()));
    if (handles[i]->info().index < 0) handles[i]->info().index = i;
  }
  for (int i = 0; i < n; ++i) {
    if (handles[i] != handles[(i + 1) % n]) cdt.insert_constraint(handles[i], handles[(i + 1) % n]);
  }
  MarkDomain(cdt);

  // A grid of interior points, so the trimmed panel follows the mold's curvature inside the
  // loop and not only along it; points near the loop would make slivers and are skipped.
  if (interior_points > 0) {
    const double h = std::sqrt(area / interior_points);
    Eigen::Vector2d lo = flat[0], hi = flat[0];
    for (const Eigen::Vector2d& p : flat) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::vector<Point2> inside;
    for (double x = lo.x() + 0.5 * h; x < hi.x(); x += h) {
      for (double y = lo.y() + 0.5 * h; y < hi.y(); y += h) {
        const Eigen::Vector2d q(x, y);
        if (!InDomain(cdt, cdt.locate(Point2(x, y)))) continue;
        double nearest = INFINITY;
        for (int i = 0; i < n; ++i) nearest = std::min(nearest, SegmentDistance(q, flat[i], flat[(i + 1) % n]));
        if (nearest > 0.35 * h) inside.emplace_back(x, y);
      }
    }
    for (const Point2& q : inside) cdt.insert(q);
    MarkDomain(cdt);
  }

  // Output vertices: the boundary loop first, in its order, then everything else.
  const Eigen::Isometry3d to_canonical = panel.frame.inverse();
  std::map<VertexHandle, int> index_of;
  std::vector<Eigen::Vector3d> lifted;
  for (int i = 0; i < n; ++i) {
    if (index_of.emplace(handles[i], static_cast<int>(lifted.size())).second) lifted.push_back(loop[i]);
  }
  const int boundary_vertices = static_cast<int>(lifted.size());
  for (VertexHandle vh : cdt.finite_vertex_handles()) {
    if (index_of.count(vh)) continue;
    index_of.emplace(vh, static_cast<int>(lifted.size()));
    lifted.push_back(centroid + vh->point().x() * u + vh->point().y() * v);
  }
  TrimmedPanel trimmed;
  trimmed.boundary_vertices = boundary_vertices;
  const int nv = static_cast<int>(lifted.size());
  trimmed.vertices.resize(nv, 3);
  trimmed.normals.resize(nv, 3);
  for (int i = 0; i < nv; ++i) {
    const SurfacePoint on_mold = type.ClosestPoint(shape, to_canonical * lifted[i]);
    trimmed.vertices.row(i) = (panel.frame * on_mold.point).transpose();
    trimmed.normals.row(i) = (panel.frame.linear() * on_mold.normal).normalized().transpose();
  }

  // CGAL's faces are counter-clockwise in (u, v), so their normal is u x v; flip them where
  // that disagrees with the mold's normal.
  const Eigen::Vector3d plane_normal = u.cross(v);
  std::vector<Eigen::Vector3i> triangles;
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!InDomain(cdt, f)) continue;
    Eigen::Vector3i t(index_of.at(f->vertex(0)), index_of.at(f->vertex(1)), index_of.at(f->vertex(2)));
    const Eigen::Vector3d mold_normal =
        trimmed.normals.row(t[0]) + trimmed.normals.row(t[1]) + trimmed.normals.row(t[2]);
    if (mold_normal.dot(plane_normal) < 0) std::swap(t[1], t[2]);
    triangles.push_back(t);
  }
  if (triangles.empty()) throw Error(SegmentName(panel), "the boundary encloses no triangle");
  trimmed.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) trimmed.triangles.row(i) = triangles[i].transpose();
  return trimmed;
}

std::vector<TrimmedPanel> TrimPanels(const PanelingResult& result, const PluginRegistry& registry) {
  std::map<std::string, std::unique_ptr<PanelType>> types;
  std::vector<TrimmedPanel> trimmed;
  trimmed.reserve(result.panels.size());
  for (size_t i = 0; i < result.panels.size(); ++i) {
    const PanelResult& panel = result.panels[i];
    if (!ValidMold(result, panel.mold)) {
      throw Error(fmt::format("panel {}", i), fmt::format("mold index {} is out of range ({} molds)",
                                                          panel.mold, result.molds.size()));
    }
    const MoldResult& mold = result.molds[panel.mold];
    std::unique_ptr<PanelType>& type = types[mold.type];
    if (!type) {
      const PanelTypeDescriptor& descriptor = registry.GetPanelType(mold.type);
      type = descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {}));
    }
    // The panel's own shape carries its placement parameters (the torus angle sigma); a
    // result without one (built by hand) uses the mold's.
    trimmed.push_back(TrimPanel(panel, *type, panel.shape.size() > 0 ? panel.shape : mold.shape));
  }
  return trimmed;
}

Eigen::Vector3d PanelTypeColour(const std::string& type) {
  static const std::map<std::string, Eigen::Vector3d> kColours = {
      {"panel.plane", {0.70, 0.70, 0.70}},       // grey
      {"panel.cylinder", {0.20, 0.42, 0.85}},    // blue
      {"panel.paraboloid", {0.25, 0.68, 0.30}},  // green
      {"panel.torus", {0.98, 0.58, 0.12}},       // orange
      {"panel.cubic", {0.84, 0.16, 0.16}},       // red
  };
  const auto found = kColours.find(type);
  if (found != kColours.end()) return found->second;
  // FNV-1a: stable across runs and platforms, unlike std::hash.
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : type) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  const double hue = static_cast<double>(hash % 3600) / 3600.0;
  return HsvToRgb(hue, 0.55, 0.80);
}

void WritePanelsObj(const PanelingResult& result, const PluginRegistry& registry, const std::string& obj_path) {
  namespace fs = std::filesystem;
  const std::vector<TrimmedPanel> trimmed = TrimPanels(result, registry);
  const fs::path obj(obj_path);
  const fs::path mtl = fs::path(obj).replace_extension(".mtl");

  std::vector<std::string> materials;
  for (const PanelResult& panel : result.panels) {
    if (std::find(materials.begin(), materials.end(), panel.type) == materials.end()) materials.push_back(panel.type);
  }
  std::sort(materials.begin(), materials.end());
  std::ostringstream mtl_text;
  mtl_text << "# Formwork paneling: one material per panel type\n";
  for (const std::string& type : materials) {
    const Eigen::Vector3d c = PanelTypeColour(type);
    mtl_text << fmt::format("newmtl {}\nKa {:.4f} {:.4f} {:.4f}\nKd {:.4f} {:.4f} {:.4f}\nKs 0.1 0.1 0.1\nNs 20\nd 1\nillum 2\n\n",
                            ObjName(type), 0.2 * c.x(), 0.2 * c.y(), 0.2 * c.z(), c.x(), c.y(), c.z());
  }

  std::ostringstream obj_text;
  obj_text << fmt::format("# Formwork paneling: {} panels, {} molds; each panel is its mold trimmed to its segment\n",
                          result.panels.size(), result.molds.size());
  obj_text << "mtllib " << mtl.filename().string() << "\n";
  long offset = 1;
  for (size_t i = 0; i < trimmed.size(); ++i) {
    const TrimmedPanel& t = trimmed[i];
    obj_text << fmt::format("g panel_{}\nusemtl {}\n", i, ObjName(result.panels[i].type));
    // Shortest round-trip text of each double: the file holds exactly the computed points.
    for (Eigen::Index r = 0; r < t.vertices.rows(); ++r) {
      obj_text << fmt::format("v {} {} {}\n", t.vertices(r, 0), t.vertices(r, 1), t.vertices(r, 2));
    }
    for (Eigen::Index r = 0; r < t.normals.rows(); ++r) {
      obj_text << fmt::format("vn {} {} {}\n", t.normals(r, 0), t.normals(r, 1), t.normals(r, 2));
    }
    for (Eigen::Index r = 0; r < t.triangles.rows(); ++r) {
      const long a = offset + t.triangles(r, 0), b = offset + t.triangles(r, 1), c = offset + t.triangles(r, 2);
      obj_text << fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", a, b, c);
    }
    offset += t.vertices.rows();
  }

  auto write_text = [](const std::string& path, const std::string& text) {
    WriteFileAtomically(path, [&](const std::string& temporary) {
      std::ofstream stream(temporary);
      if (!stream) throw Error(path, "cannot write the file");
      stream << text;
      if (!stream) throw Error(path, "writing the file failed");
    });
  };
  // The material library first, so the OBJ never names a library that is not there yet.
  write_text(mtl.string(), mtl_text.str());
  write_text(obj_path, obj_text.str());
}

}  // namespace formwork
