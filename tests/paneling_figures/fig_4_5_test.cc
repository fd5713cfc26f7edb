// SPDX-License-Identifier: MIT
// Thesis Fig. 4.5: mold reuse on a strip over a planar curve of N circle arcs of equal length
// whose radii decrease linearly from 25 to 5 m; segments are one arc each. Three ways to pick
// three cylinder molds: (b) k-means on the radii, (c) k-means on the curvatures 1/R (the 6D
// metric of Appendix B is linear in 1/R for cylinders), (d) the set cover of the discrete step
// (4.3.2), with the kink threshold bisected until the depot has three molds. The thesis's order
// of the maximal kink angles is (b) > (c) > (d). A single discrete step keeps it for the angle
// each panel makes with F's normals, which is what 4.3.2 bounds (delta / 2 per panel against
// the samples' normals, by local registration independent of the neighbours), but not for the
// kink: its candidates are the segments' own fitted cylinders, i.e. only the arcs' radii. The
// thesis's algorithm as a whole reaches the figure's (d): in the interleaved iteration (4.3.3)
// the continuous steps optimize every mold's radius over its panels and the next discrete step
// takes the depot as candidates; its 3-mold depot kinks less than (c), placed on F as (c) is
// and on its own network (second test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "formwork/panel_registration.h"
#include "formwork/paneling.h"
#include "formwork/plugin_loader.h"
#include "build_tree_plugins.h"

namespace formwork {
namespace {

constexpr double kDeg = M_PI / 180.0;

const PluginRegistry& Registry() { return testing::BuildTreePlugins(); }

std::unique_ptr<PanelType> Make(const std::string& id) {
  const PanelTypeDescriptor& descriptor = Registry().GetPanelType(id);
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {}));
}

// The design curve in the xz-plane, tangent-continuous, made of arcs of length `arc_length`
// with radii from r_first to r_last (linear in the arc index), bending towards +z; extruded
// along y over `width`.
struct ArcStrip {
  int num_arcs = 20;
  double arc_length = 2.0, width = 2.0, r_first = 25.0, r_last = 5.0;
  std::vector<double> radii, start_angle;          // per arc
  std::vector<Eigen::Vector2d> start_point;        // per arc, (x, z)

  ArcStrip() {
    radii.resize(num_arcs);
    double total = 0;
    for (int i = 0; i < num_arcs; ++i) {
      radii[i] = r_first + (r_last - r_first) * i / (num_arcs - 1.0);
      total += arc_length / radii[i];
    }
    double theta = -0.5 * total;  // symmetric about the z axis
    Eigen::Vector2d p(0, 0);
    for (int i = 0; i < num_arcs; ++i) {
      start_angle.push_back(theta);
      start_point.push_back(p);
      p = Curve(i, arc_length);
      theta += arc_length / radii[i];
    }
  }
  // Point of arc i at arc length u from its start, and the tangent angle there.
  Eigen::Vector2d Curve(int i, double u) const {
    const double r = radii[i], t0 = start_angle[i], t = t0 + u / r;
    return start_point[i] + r * Eigen::Vector2d(std::sin(t) - std::sin(t0), -(std::cos(t) - std::cos(t0)));
  }
  Eigen::Vector3d Point(int i, double u, double y) const {
    const Eigen::Vector2d c = Curve(i, u);
    return Eigen::Vector3d(c.x(), y, c.y());
  }
  // Unit normal towards the centres of curvature (the side of du x dy of the mesh below).
  Eigen::Vector3d Normal(int i, double u) const {
    const double t = start_angle[i] + u / radii[i];
    return Eigen::Vector3d(-std::sin(t), 0, std::cos(t));
  }
};

// The design: the layout is a row of quads with corners at the arc ends; F is the exact strip
// triangulated finely (`refine_s` intervals per arc, `refine_y` across).
PanelingDesign StripDesign(const ArcStrip& strip, int refine_s = 40, int refine_y = 10) {
  const int n = strip.num_arcs, fs = n * refine_s;
  Positions positions((fs + 1) * (refine_y + 1), 3);
  auto at = [&](int k, double y) {
    const int i = std::min(k / refine_s, n - 1);
    return strip.Point(i, strip.arc_length * (k - i * refine_s) / refine_s, y);
  };
  for (int j = 0; j <= refine_y; ++j) {
    for (int k = 0; k <= fs; ++k) positions.row(j * (fs + 1) + k) = at(k, strip.width * j / refine_y).transpose();
  }
  FaceIndices faces(2 * fs * refine_y, 3);
  int f = 0;
  for (int j = 0; j < refine_y; ++j) {
    for (int k = 0; k < fs; ++k) {
      const int a = j * (fs + 1) + k, b = a + 1, c = a + fs + 2, d = a + fs + 1;
      faces.row(f++) << a, b, c;
      faces.row(f++) << a, c, d;
    }
  }
  PanelingDesign design;
  design.path = "fig-4.5-strip";
  design.reference = Mesh::FromArrays(positions, faces, "fig 4.5 strip");
  design.layout.path = "fig-4.5-layout";
  design.layout.positions.resize(2 * (n + 1), 3);
  for (int j = 0; j <= 1; ++j) {
    for (int i = 0; i <= n; ++i) {
      design.layout.positions.row(j * (n + 1) + i) =
          (i < n ? strip.Point(i, 0, j * strip.width) : strip.Point(n - 1, strip.arc_length, j * strip.width)).transpose();
    }
  }
  for (int i = 0; i < n; ++i) {
    design.layout.faces.push_back({i, i + 1, i + n + 2, i + n + 1});
    design.layout.face_lines.push_back(0);
  }
  design.costs.name = "test";
  design.costs.types["panel.cylinder"] = {5.0, 1.5, false};
  design.costs.types["panel.cubic"] = {50.0, 3.0, false};
  design.panel_types = {"panel.cylinder"};
  return design;
}

// Boundary samples of segment i as the curve network has them (corners plus `per_edge` interior
// samples per edge, loop order), exact points and normals; `interior` adds a grid inside.
SegmentGeometry SegmentSamples(const ArcStrip& strip, int i, int per_edge, bool interior = false) {
  std::vector<Eigen::Vector3d> points, normals;
  const int m = per_edge + 1;
  const double s = strip.arc_length, w = strip.width;
  auto add = [&](double u, double y) {
    points.push_back(strip.Point(i, u, y));
    normals.push_back(strip.Normal(i, u));
  };
  for (int k = 0; k < m; ++k) add(s * k / m, 0);          // along the arc at y = 0
  for (int k = 0; k < m; ++k) add(s, w * k / m);          // the generator at the arc's end
  for (int k = 0; k < m; ++k) add(s * (m - k) / m, w);    // back along y = w
  for (int k = 0; k < m; ++k) add(0, w * (m - k) / m);    // the generator at the arc's start
  if (interior) {
    for (int a = 1; a < 5; ++a) {
      for (int b = 1; b < 5; ++b) add(s * a / 5.0, w * b / 5.0);
    }
  }
  SegmentGeometry g;
  g.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  g.normals.resize(g.points.rows(), 3);
  for (size_t k = 0; k < points.size(); ++k) {
    g.points.row(static_cast<Eigen::Index>(k)) = points[k].transpose();
    g.normals.row(static_cast<Eigen::Index>(k)) = normals[k].transpose();
  }
  g.barycenter = g.points.topRows(4 * m).colwise().mean().transpose();
  return g;
}

// 1D k-means with quantile initialization and Lloyd iterations until the assignment is stable.
// Returns the centres; `assignment` gets each value's cluster.
std::vector<double> KMeans1D(const std::vector<double>& values, int k, std::vector<int>* assignment) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> centres(k);
  for (int j = 0; j < k; ++j) {
    centres[j] = sorted[static_cast<size_t>((j + 0.5) * static_cast<double>(sorted.size()) / k)];
  }
  assignment->assign(values.size(), -1);
  for (int iteration = 0; iteration < 1000; ++iteration) {
    bool changed = false;
    for (size_t v = 0; v < values.size(); ++v) {
      int best = 0;
      for (int j = 1; j < k; ++j) {
        if (std::abs(values[v] - centres[j]) < std::abs(values[v] - centres[best])) best = j;
      }
      if ((*assignment)[v] != best) changed = true;
      (*assignment)[v] = best;
    }
    if (!changed) break;
    for (int j = 0; j < k; ++j) {
      double sum = 0;
      int count = 0;
      for (size_t v = 0; v < values.size(); ++v) {
        if ((*assignment)[v] == j) {
          sum += values[v];
          ++count;
        }
      }
      if (count > 0) centres[j] = sum / count;
    }
  }
  return centres;
}

struct Placed {
  PanelPlacement placement;
  PlacementMeasure measure;
};

// Each segment's panel on a cylinder mold of radius `radii[i]`: the segment's own fitted
// cylinder with the radius replaced, then registration with the shape fixed.
std::vector<Placed> PlaceMolds(const ArcStrip& strip, const PanelType& cylinder, const std::vector<double>& radii) {
  std::vector<Placed> placed(strip.num_arcs);
  const RegistrationWeights weights;
  for (int i = 0; i < strip.num_arcs; ++i) {
    const SegmentGeometry boundary = SegmentSamples(strip, i, 4);
    const SegmentGeometry fit_points = SegmentSamples(strip, i, 4, true);
    const PanelFit fit = cylinder.Fit(fit_points.points);
    placed[i].placement.shape = fit.shape;
    placed[i].placement.shape[0] = radii[i];
    placed[i].placement.frame = fit.frame;
    placed[i].measure =
        RegisterPanel(cylinder, boundary, weights, ShapeFreedom::kPlacementOnly, 100, &placed[i].placement);
  }
  return placed;
}

// Largest kink between adjacent panels at the curve-network samples of their shared generator
// (the closest points of each sample on both panels; normals on the reference normal's side).
double MaxKink(const ArcStrip& strip, const PanelType& cylinder, const std::vector<PanelPlacement>& panels, int per_edge) {
  double kink = 0;
  const int m = per_edge + 1;
  for (int i = 1; i < strip.num_arcs; ++i) {
    const Eigen::Vector3d side = strip.Normal(i, 0);
    for (int k = 0; k <= m; ++k) {
      const Eigen::Vector3d c = strip.Point(i, 0, strip.width * k / m);
      Eigen::Vector3d normal[2];
      for (int p = 0; p < 2; ++p) {
        const PanelPlacement& placement = panels[i - 1 + p];
        const SurfacePoint foot = cylinder.ClosestPoint(placement.shape, placement.frame.inverse() * c);
        normal[p] = placement.frame.linear() * foot.normal;
        if (normal[p].dot(side) < 0) normal[p] = -normal[p];
      }
      kink = std::max(kink, std::acos(std::clamp(normal[0].dot(normal[1]), -1.0, 1.0)));
    }
  }
  return kink;
}

struct MethodResult {
  std::vector<double> mold_radii;     // the depot
  std::vector<int> assignment;        // segment -> mold
  double max_kink = 0, max_divergence = 0;
  /// The discrete step's own criterion: the largest angle between a panel's normal and the
  /// reference normals at its boundary samples (the set cover keeps it <= delta / 2).
  double max_angle = 0;
};

void PrintMethod(const char* name, const ArcStrip& strip, const MethodResult& r) {
  std::printf("%s: molds R =", name);
  for (double radius : r.mold_radii) std::printf(" %.2f", radius);
  std::printf(" m; max kink %.3f deg, max angle to F's normals %.3f deg, max divergence %.2f mm\n   segment R -> mold:",
              r.max_kink / kDeg, r.max_angle / kDeg, 1000 * r.max_divergence);
  for (int i = 0; i < strip.num_arcs; ++i) std::printf(" %.1f->%d", strip.radii[i], r.assignment[i]);
  std::printf("\n");
}

// Places the molds of `result` (mold_radii, assignment) and measures it.
void PlaceAndMeasure(const ArcStrip& strip, const PanelType& cylinder, MethodResult* result) {
  std::vector<double> radii;
  for (int i = 0; i < strip.num_arcs; ++i) radii.push_back(result->mold_radii[result->assignment[i]]);
  const std::vector<Placed> placed = PlaceMolds(strip, cylinder, radii);
  std::vector<PanelPlacement> panels;
  for (const Placed& p : placed) {
    panels.push_back(p.placement);
    result->max_divergence = std::max(result->max_divergence, p.measure.max_divergence);
    result->max_angle = std::max(result->max_angle, p.measure.max_angle);
  }
  result->max_kink = MaxKink(strip, cylinder, panels, 4);
}

MethodResult KMeansMethod(const ArcStrip& strip, const PanelType& cylinder, bool inverse) {
  std::vector<double> values;
  for (double r : strip.radii) values.push_back(inverse ? 1.0 / r : r);
  MethodResult result;
  const std::vector<double> centres = KMeans1D(values, 3, &result.assignment);
  for (double c : centres) result.mold_radii.push_back(inverse ? 1.0 / c : c);
  PlaceAndMeasure(strip, cylinder, &result);
  return result;
}

// Not a method of the figure, a yardstick: the three contiguous groups of arcs whose largest
// half range of 1/R is smallest (exhaustive), each with the mold at the middle of its range:
// the optimum of the discrete step's per-panel criterion for a first-order model of it.
MethodResult MinimaxCurvatureCover(const ArcStrip& strip, const PanelType& cylinder) {
  const int n = strip.num_arcs;
  auto half_range = [&](int from, int to) { return 0.5 * (1.0 / strip.radii[to - 1] - 1.0 / strip.radii[from]); };
  double best = std::numeric_limits<double>::infinity();
  int cut1 = 1, cut2 = 2;
  for (int a = 1; a < n - 1; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double w = std::max({half_range(0, a), half_range(a, b), half_range(b, n)});
      if (w < best) {
        best = w;
        cut1 = a;
        cut2 = b;
      }
    }
  }
  MethodResult result;
  const int bounds[4] = {0, cut1, cut2, n};
  for (int g = 0; g < 3; ++g) {
    const double mid = 0.5 * (1.0 / strip.radii[bounds[g]] + 1.0 / strip.radii[bounds[g + 1] - 1]);
    result.mold_radii.push_back(1.0 / mid);
    for (int i = bounds[g]; i < bounds[g + 1]; ++i) result.assignment.push_back(g);
  }
  PlaceAndMeasure(strip, cylinder, &result);
  return result;
}

// The set cover run at kink threshold delta (divergence threshold loose, so that the kink
// decides), with the registration weights fixed to the defaults (as for (b) and (c)).
PanelingResult SetCoverRun(const PanelingDesign& base, double delta, double epsilon) {
  PanelingDesign design = base;
  design.thresholds.kink = delta;
  design.thresholds.divergence = epsilon;
  const RegistrationWeights defaults;
  design.weights.div = defaults.div;
  design.weights.kink = defaults.kink;
  PanelingOptions options;
  options.mode = PanelingMode::kSingleDiscrete;
  return RunPaneling(design, Registry(), options);
}

TEST(Fig4_5, KMeansOnRadiusKinksMost) {
  const ArcStrip strip;
  const std::unique_ptr<PanelType> cylinder = Make("panel.cylinder");

  // Sanity: each segment's own fitted cylinder reproduces its arc.
  {
    const std::vector<Placed> own = PlaceMolds(strip, *cylinder, strip.radii);
    std::vector<PanelPlacement> panels;
    double divergence = 0;
    for (const Placed& p : own) {
      panels.push_back(p.placement);
      divergence = std::max(divergence, p.measure.max_divergence);
    }
    const double kink = MaxKink(strip, *cylinder, panels, 4);
    std::printf("own molds: max kink %.2e deg, max divergence %.2e mm\n", kink / kDeg, 1000 * divergence);
    EXPECT_LT(kink, 1e-3 * kDeg);
    EXPECT_LT(divergence, 1e-6);
  }

  const MethodResult radius = KMeansMethod(strip, *cylinder, false);
  PrintMethod("(b) k-means on R", strip, radius);
  const MethodResult curvature = KMeansMethod(strip, *cylinder, true);
  PrintMethod("(c) k-means on 1/R", strip, curvature);

  // (d): bisection on delta for the smallest threshold whose depot has at most 3 molds (no
  // custom molds, i.e. every segment covered by a cylinder).
  const PanelingDesign design = StripDesign(strip);
  const double epsilon = 0.05;  // 50 mm: loose, so that only the kink threshold binds
  auto molds_at = [&](double delta, PanelingResult* out) {
    PanelingResult r = SetCoverRun(design, delta, epsilon);
    const int molds = r.custom_molds > 0 ? 1000 : static_cast<int>(r.molds.size());
    if (out) *out = std::move(r);
    return molds;
  };
  double lo = 0.01 * kDeg, hi = 10 * kDeg;
  ASSERT_LE(molds_at(hi, nullptr), 3) << "even delta = 10 deg needs more than 3 molds";
  ASSERT_GT(molds_at(lo, nullptr), 3);
  for (int k = 0; k < 30 && hi - lo > 1e-4 * kDeg; ++k) {
    const double mid = 0.5 * (lo + hi);
    const int molds = molds_at(mid, nullptr);
    std::printf("   bisection: delta %.4f deg -> %d molds\n", mid / kDeg, molds);
    (molds <= 3 ? hi : lo) = mid;
  }
  PanelingResult cover;
  const int cover_molds = molds_at(hi, &cover);
  MethodResult set_cover;
  std::vector<PanelPlacement> panels;
  for (const MoldResult& mold : cover.molds) set_cover.mold_radii.push_back(mold.shape[0]);
  for (const PanelResult& panel : cover.panels) {
    set_cover.assignment.push_back(panel.mold);
    panels.push_back({panel.shape, panel.frame});
  }
  set_cover.max_kink = cover.max_kink;
  set_cover.max_divergence = cover.max_divergence;
  for (int i = 0; i < strip.num_arcs; ++i) {
    const PlacementMeasure m = MeasurePlacement(*cylinder, panels[i], SegmentSamples(strip, i, 4), RegistrationWeights{});
    set_cover.max_angle = std::max(set_cover.max_angle, m.max_angle);
  }
  std::printf("(d) set cover: kink threshold %.4f deg (epsilon %.0f mm), %d molds\n", hi / kDeg, 1000 * epsilon,
              cover_molds);
  PrintMethod("(d) set cover", strip, set_cover);
  // Cross-check of the engine's max_kink with this test's measure on the same panels (the
  // network's samples on the shared generators coincide with this test's).
  const double own_measure = MaxKink(strip, *cylinder, panels, design.samples_per_edge);
  std::printf("   (d) kink by this test's measure: %.3f deg\n", own_measure / kDeg);
  EXPECT_NEAR(own_measure, cover.max_kink, 0.05 * kDeg);

  // The same depot and assignment placed as (b) and (c) are (fit, radius set, 100 iterations
  // of registration), since the discrete step keeps a placement that meets the thresholds
  // as it finds it and registers the others for 8 iterations only.
  MethodResult set_cover_replaced;
  set_cover_replaced.mold_radii = set_cover.mold_radii;
  set_cover_replaced.assignment = set_cover.assignment;
  PlaceAndMeasure(strip, *cylinder, &set_cover_replaced);
  PrintMethod("(d') set cover depot placed as (b), (c)", strip, set_cover_replaced);
  const MethodResult minimax = MinimaxCurvatureCover(strip, *cylinder);
  PrintMethod("yardstick: minimax cover of 1/R", strip, minimax);

  std::printf("max kink: (b) k-means R %.3f deg, (c) k-means 1/R %.3f deg, (d) set cover %.3f deg\n",
              radius.max_kink / kDeg, curvature.max_kink / kDeg, set_cover.max_kink / kDeg);
  std::printf("max angle to F's normals: (b) %.3f deg, (c) %.3f deg, (d) %.3f deg\n", radius.max_angle / kDeg,
              curvature.max_angle / kDeg, set_cover.max_angle / kDeg);
  EXPECT_LE(cover_molds, 3);
  EXPECT_LE(set_cover.max_angle, 0.5 * hi + 0.01 * kDeg);
  // The thesis's order (b) > (c) > (d) holds for what the discrete step bounds, the angle of
  // every panel to F's normals (<= delta / 2) ...
  EXPECT_GT(radius.max_angle, curvature.max_angle);
  EXPECT_GT(curvature.max_angle, set_cover.max_angle);
  // ... but for the kink between neighbours only (b) > (c) and (b) > (d) hold for a single
  // discrete step: (c) comes out below (d) (2.93 against 3.23 deg). Two reasons, both measured:
  // (1) the candidate molds of a single discrete step are the segments' own fitted cylinders
  // (4.3.2: the t |S| new molds plus the current depot, here the planar start), so the set cover
  // can only pick radii of the arcs; within that candidate set its 3-mold depot is the minimax
  // optimum of the per-panel angle (1.84 deg in a first-order model of it), while free radii
  // reach 1.39 deg (the yardstick above). (2) The kink is not twice the per-panel angle
  // everywhere: (c)'s worst panel (R = 5 on the 6.36 mold) is the strip's last one, with a single
  // neighbour that fits well, while in (d)'s large cluster (R 25 .. 10.3 on the 14.47 mold)
  // neighbours at the cluster's ends deviate in the same sense and their angles add up. Not the
  // reason: the discrete step's placements; placed as (b) and (c) are, the set cover's depot
  // kinks the same (3.24 deg; only its divergence drops, from 16 to 10 mm). The interleaved
  // iteration, whose depot's radii are free, reaches (c) > (d): InterleavedDepotKinksLessThanKMeans.
  EXPECT_GT(radius.max_kink, curvature.max_kink);
  EXPECT_GT(radius.max_kink, set_cover.max_kink);
}

// (d) as the thesis's whole algorithm produces it: the interleaved iteration of 4.3.3 (3
// iterations), whose continuous steps optimize each mold's radius over all its panels and whose
// discrete steps take the molds of the previous depot as candidates (4.3.2), so the depot's
// radii are no longer limited to the arcs' own. The kink threshold is bisected as for (d) until
// the depot has at most three molds. The network may leave F in this algorithm (4.3.1), so the
// depot is measured twice: on the run's own network, and placed on F exactly as (b) and (c)
// are, which compares the molds alone. Measured: threshold 0.953 deg, molds R = 21.93, 10.34,
// 5.94 m; max kink 2.166 deg placed on F and 0.703 deg on its own network (up to 35.5 mm off F),
// against 6.906 deg for (b) and 2.934 deg for (c).
TEST(Fig4_5, InterleavedDepotKinksLessThanKMeans) {
  const ArcStrip strip;
  const std::unique_ptr<PanelType> cylinder = Make("panel.cylinder");
  const MethodResult radius = KMeansMethod(strip, *cylinder, false);
  const MethodResult curvature = KMeansMethod(strip, *cylinder, true);
  PrintMethod("(c) k-means on 1/R", strip, curvature);
  PanelingDesign design = StripDesign(strip);
  design.thresholds.divergence = 0.05;  // as for (d): only the kink threshold binds
  design.iterations = 3;
  const RegistrationWeights defaults;
  design.weights.div = defaults.div;
  design.weights.kink = defaults.kink;
  auto run = [&](double delta, PanelingResult* out) {
    design.thresholds.kink = delta;
    PanelingResult r = RunPaneling(design, Registry());
    const int molds = r.custom_molds > 0 ? 1000 : static_cast<int>(r.molds.size());
    std::printf("   bisection: delta %.4f deg -> %d molds (%s)\n", delta / kDeg, molds, r.selected.c_str());
    if (out) *out = std::move(r);
    return molds;
  };
  double lo = 0.25 * kDeg, hi = 4 * kDeg;
  ASSERT_LE(run(hi, nullptr), 3);
  ASSERT_GT(run(lo, nullptr), 3);
  for (int k = 0; k < 6; ++k) {  // 6 halvings: the bracket ends 0.06 deg wide
    const double mid = 0.5 * (lo + hi);
    (run(mid, nullptr) <= 3 ? hi : lo) = mid;
  }
  PanelingResult full;
  const int molds = run(hi, &full);
  ASSERT_LE(molds, 3);
  MethodResult interleaved;
  for (const MoldResult& mold : full.molds) interleaved.mold_radii.push_back(mold.shape[0]);
  for (const PanelResult& panel : full.panels) interleaved.assignment.push_back(panel.mold);
  std::printf("(d*) interleaved iteration: kink threshold %.4f deg, %d molds, %s solution; on its own network max kink "
              "%.3f deg, max divergence %.2f mm, max deviation from F %.1f mm, %.1f%% within\n",
              hi / kDeg, molds, full.selected.c_str(), full.max_kink / kDeg, 1000 * full.max_divergence,
              1000 * full.max_deviation, full.within_thresholds_pct);
  PlaceAndMeasure(strip, *cylinder, &interleaved);
  PrintMethod("(d*) interleaved depot placed on F as (b), (c)", strip, interleaved);
  std::printf("max kink: (b) k-means R %.3f deg, (c) k-means 1/R %.3f deg, (d*) interleaved depot on F %.3f deg, on its "
              "own network %.3f deg\n",
              radius.max_kink / kDeg, curvature.max_kink / kDeg, interleaved.max_kink / kDeg, full.max_kink / kDeg);
  // The solution returned is the interleaved one, and it meets its thresholds.
  EXPECT_EQ(full.selected, "interleaved");
  EXPECT_DOUBLE_EQ(full.within_thresholds_pct, 100.0);
  EXPECT_LE(full.max_kink, hi + 1e-9);
  // The thesis's order (b) > (c) > (d), for the molds alone and for the paneling.
  EXPECT_GT(radius.max_kink, curvature.max_kink);
  EXPECT_GT(curvature.max_kink, interleaved.max_kink);
  EXPECT_GT(curvature.max_kink, full.max_kink);
}

}  // namespace
}  // namespace formwork
