// SPDX-License-Identifier: MIT
// The curvature field at several scales (formwork/curvature_field.h): sphere and cylinder
// against their analytic curvatures at several resolutions and scales, mean and Gaussian
// curvature, the sign pattern of K on a torus, scale invariance, robustness at boundaries,
// isolated, valence-3 and collapsed vertices, the FLANN neighbourhoods against brute force,
// percentiles, and the PLY/CSV export read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "formwork/curvature_field.h"
#include "formwork/curvature_tensor.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0 : values[values.size() / 2];
}

// Relative deviations max(|k1 - a|, |k2 - b|) / scale over the vertices selected by `keep`.
struct Deviation {
  std::vector<double> values;
  double median() const { return Median(values); }
  double worst() const {
    return values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  }
};

// Everything a field must satisfy on any mesh: finite, ordered, consistent, unit frames.
void ExpectWellFormed(const Mesh& mesh, const CurvatureField& field) {
  const int n = mesh.num_vertices();
  ASSERT_EQ(field.kappa1.size(), n);
  ASSERT_EQ(field.flags.size(), n);
  for (int v = 0; v < n; ++v) {
    ASSERT_TRUE(std::isfinite(field.kappa1[v]) && std::isfinite(field.kappa2[v])) << v;
    ASSERT_TRUE(field.direction1.row(v).allFinite() && field.direction2.row(v).allFinite()) << v;
    EXPECT_GE(field.kappa1[v], field.kappa2[v]) << v;
    EXPECT_DOUBLE_EQ(field.mean[v], 0.5 * (field.kappa1[v] + field.kappa2[v])) << v;
    EXPECT_DOUBLE_EQ(field.gaussian[v], field.kappa1[v] * field.kappa2[v]) << v;
    EXPECT_NEAR(field.direction1.row(v).norm(), 1.0, 1e-9) << v;
    EXPECT_NEAR(field.direction2.row(v).norm(), 1.0, 1e-9) << v;
    EXPECT_NEAR(field.direction1.row(v).dot(field.direction2.row(v)), 0.0, 1e-9) << v;
  }
}

TEST(CurvatureField, OneRingRadiusIsTheMeanOfPerVertexMeans) {
  // A fan: centre 0 with neighbours at distances 1, 1, 2 (a valence-3 vertex of a
  // tetrahedron-like open fan), so per-vertex means differ and the definition is visible.
  Positions p(4, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2;
  FaceIndices f(3, 3);
  f << 0, 1, 2, 0, 2, 3, 0, 3, 1;
  const Mesh fan = Mesh::FromArrays(p, f);
  const double d12 = std::sqrt(2.0), d13 = std::sqrt(5.0);
  const double centre = (1 + 1 + 2) / 3.0;
  const double v1 = (1 + d12 + d13) / 3.0, v2 = (1 + d12 + d13) / 3.0, v3 = (2 + d13 + d13) / 3.0;
  EXPECT_NEAR(AverageOneRingRadius(fan), (centre + v1 + v2 + v3) / 4, 1e-15);
  EXPECT_EQ(AverageOneRingRadius(Mesh()), 0.0);
}

TEST(CurvatureField, SphereAtSeveralResolutionsAndScales) {
  // r = 0.5: kappa1 = kappa2 = 2, H = 2, K = 4.
  double previous_median[5] = {0, 0, 0, 0, 0};
  for (int subdivisions : {3, 4, 5}) {
    const Mesh sphere = MakeIcosphere(0.5, subdivisions);
    for (double scale : {1.0, 2.0, 4.0}) {
      CurvatureFieldOptions options;
      options.scale = scale;
      const CurvatureField field = ComputeCurvatureField(sphere, options);
      ExpectWellFormed(sphere, field);
      Deviation kappa, mean, gaussian;
      for (int v = 0; v < sphere.num_vertices(); ++v) {
        kappa.values.push_back(
            std::max(std::abs(field.kappa1[v] - 2), std::abs(field.kappa2[v] - 2)) / 2);
        mean.values.push_back(std::abs(field.mean[v] - 2) / 2);
        gaussian.values.push_back(std::abs(field.gaussian[v] - 4) / 4);
        EXPECT_EQ(field.flags[v] & ~kCurvatureFieldLowValence, 0) << v;
      }
      std::printf("sphere r=0.5, %6d vertices, scale %.0f (radius %.4f, |S| mean %.1f): kappa "
                  "median %.3f%% worst %.3f%%; H median %.3f%%; K median %.3f%%\n",
                  sphere.num_vertices(), scale, field.radius, field.region_size.cast<double>().mean(),
                  100 * kappa.median(), 100 * kappa.worst(), 100 * mean.median(),
                  100 * gaussian.median());
      // Over a ball of radius rho the tensor sums edge directions that turn with the surface,
      // which biases kappa by about 0.3 (rho / r)^2 on a sphere of radius r (measured 0.24 to
      // 0.36 at rho / r from 0.04 to 0.6), on top of the discretization error: larger scales
      // need finer meshes for the same accuracy.
      const double relative_radius = field.radius / 0.5;
      EXPECT_LT(kappa.median(), 0.01 + 0.4 * relative_radius * relative_radius)
          << "subdivisions " << subdivisions << " scale " << scale;
      if (subdivisions >= 4 && scale <= 2) {
        EXPECT_LT(kappa.median(), 0.01) << "subdivisions " << subdivisions << " scale " << scale;
        EXPECT_LT(mean.median(), 0.01);
        EXPECT_LT(gaussian.median(), 0.02);
      }
      if (subdivisions >= 4 && scale == 2) {
        EXPECT_LT(kappa.worst(), 0.02) << "subdivisions " << subdivisions << " scale " << scale;
      }
      if (subdivisions == 5) {
        EXPECT_LT(kappa.median(), 0.01) << "scale " << scale;
        EXPECT_LT(kappa.worst(), scale >= 2 ? 0.01 : 0.03) << "scale " << scale;
      }
      // Refining at a fixed scale shrinks the ball and with it the error.
      double& previous = previous_median[static_cast<int>(scale)];
      if (previous > 0) EXPECT_LT(kappa.median(), previous) << "scale " << scale;
      previous = kappa.median();
    }
  }
}

TEST(CurvatureField, CylinderAtSeveralResolutionsAndScales) {
  // r = 1: kappa1 = 1 (around), kappa2 = 0 (along the axis), H = 0.5, K = 0. Vertices whose
  // region touches the rim are flagged and excluded (the tensor misses the creases there).
  for (int segments : {48, 96, 192}) {
    // Rings chosen so the triangles are close to right isosceles: height 2 pi / segments each.
    const double height = 4.0;
    const int rings = static_cast<int>(std::round(height * segments / (2 * M_PI)));
    const Mesh cylinder = MakeCylinder(1.0, height, rings, segments);
    for (double scale : {1.0, 2.0, 4.0}) {
      CurvatureFieldOptions options;
      options.scale = scale;
      const CurvatureField field = ComputeCurvatureField(cylinder, options);
      ExpectWellFormed(cylinder, field);
      Deviation kappa;
      double worst_mean = 0, worst_gaussian = 0, worst_axis = 0;
      int interior = 0;
      for (int v = 0; v < cylinder.num_vertices(); ++v) {
        if (field.flags[v] & kCurvatureFieldBoundary) continue;
        ++interior;
        kappa.values.push_back(
            std::max(std::abs(field.kappa1[v] - 1), std::abs(field.kappa2[v])));
        worst_mean = std::max(worst_mean, std::abs(field.mean[v] - 0.5));
        worst_gaussian = std::max(worst_gaussian, std::abs(field.gaussian[v]));
        // direction2 (of kappa2 = 0) is the axis.
        worst_axis = std::max(worst_axis, 1 - std::abs(field.direction2(v, 2)));
      }
      std::printf("cylinder r=1, %6d vertices (%d interior), scale %.0f: |kappa - (1, 0)| "
                  "median %.4f worst %.4f; |H - 0.5| worst %.4f; |K| worst %.4f; axis "
                  "deviation %.1e\n",
                  cylinder.num_vertices(), interior, scale, kappa.median(), kappa.worst(),
                  worst_mean, worst_gaussian, worst_axis);
      ASSERT_GT(interior, cylinder.num_vertices() / 3);
      EXPECT_LT(kappa.median(), 0.01);
      EXPECT_LT(kappa.worst(), 0.02);
      EXPECT_LT(worst_mean, 0.01);
      EXPECT_LT(worst_gaussian, 0.02);
      EXPECT_LT(worst_axis, 1e-6);
    }
  }
}

TEST(CurvatureField, TorusGaussianSignIsPositiveOutsideNegativeInside) {
  // Tube radius r = 0.5 around a circle of radius R = 2: with v the angle from the outer
  // equator, K = cos v / (r (R + r cos v)), H = (R + 2 r cos v) / (2 r (R + r cos v)).
  const double R = 2.0, r = 0.5;
  const Mesh torus = MakeTorus(R, r, 192, 48);
  CurvatureFieldOptions options;
  options.scale = 2;
  const CurvatureField field = ComputeCurvatureField(torus, options);
  ExpectWellFormed(torus, field);
  int positive = 0, negative = 0, wrong = 0;
  double worst_relative_k = 0;
  for (int v = 0; v < torus.num_vertices(); ++v) {
    const Eigen::Vector3d p = torus.point(v);
    const double distance = std::hypot(p.x(), p.y());
    const double cos_v = (distance - R) / r;
    const double exact_k = cos_v / (r * (R + r * cos_v));
    // Near the top and bottom circles K crosses zero; the sign is only meaningful away from it.
    if (std::abs(cos_v) < 0.3) continue;
    if (exact_k > 0) {
      ++positive;
      wrong += field.gaussian[v] <= 0;
    } else {
      ++negative;
      wrong += field.gaussian[v] >= 0;
    }
    worst_relative_k = std::max(worst_relative_k, std::abs(field.gaussian[v] - exact_k) /
                                                      std::abs(exact_k));
  }
  std::printf("torus R=2 r=0.5, %d vertices: %d outside (K > 0), %d inside (K < 0), %d with the "
              "wrong sign; worst |K - K_exact| / |K_exact| %.3f where |cos v| >= 0.3\n",
              torus.num_vertices(), positive, negative, wrong, worst_relative_k);
  EXPECT_GT(positive, 1000);
  EXPECT_GT(negative, 1000);
  EXPECT_EQ(wrong, 0);
  // About 3% of it is the (rho / r)^2 bias of the ball (rho = 0.15, r = 0.5), the rest is
  // where |cos v| = 0.3 makes K small and its relative error large.
  EXPECT_LT(worst_relative_k, 0.12);
}

TEST(CurvatureField, CurvatureTimesSizeIsScaleInvariant) {
  // The scale is measured in one-ring radii, so a uniformly scaled mesh gets the same regions
  // and kappa s is unchanged: kappa has units 1/length.
  Mesh base = MakeTorus(2.0, 0.7, 64, 24);
  for (double scale : {0.0, 1.5, 3.0}) {
    CurvatureFieldOptions options;
    options.scale = scale;
    const CurvatureField reference = ComputeCurvatureField(base, options);
    for (double s : {1e-3, 0.37, 1e3}) {
      Mesh scaled = base;
      scaled.SetPositions(base.positions() * s);
      const CurvatureField field = ComputeCurvatureField(scaled, options);
      EXPECT_NEAR(field.one_ring_radius, reference.one_ring_radius * s,
                  1e-12 * reference.one_ring_radius * s);
      EXPECT_EQ(field.region_size, reference.region_size) << "scale " << scale << " s " << s;
      const double k_error = (field.kappa1 * s - reference.kappa1).cwiseAbs().maxCoeff() +
                             (field.kappa2 * s - reference.kappa2).cwiseAbs().maxCoeff();
      const double gaussian_error =
          (field.gaussian * s * s - reference.gaussian).cwiseAbs().maxCoeff();
      EXPECT_LT(k_error, 1e-9) << "scale " << scale << " s " << s;
      EXPECT_LT(gaussian_error, 1e-9) << "scale " << scale << " s " << s;
    }
  }
}

// A 4 x 4 grid (boundary, corners of valence 2 and 3) with a vertex inserted in the middle of
// one interior triangle (valence 3, interior), plus an isolated vertex and a separate triangle
// with collinear vertices (zero area).
struct RobustnessMesh {
  Mesh mesh;
  int valence3 = -1, isolated = -1, corner = -1;
  int collapsed[3] = {-1, -1, -1};
};

RobustnessMesh MakeRobustnessMesh() {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  Positions p = grid.positions();
  FaceIndices f = grid.faces();
  // Lift the grid into a paraboloid so there is curvature to measure.
  for (int i = 0; i < p.rows(); ++i) {
    p(i, 2) = 0.5 * ((p(i, 0) - 0.5) * (p(i, 0) - 0.5) + (p(i, 1) - 0.5) * (p(i, 1) - 0.5));
  }
  // Split an interior face (one not touching the boundary) at its centroid.
  const TriMesh& om = grid.om();
  int face = -1;
  for (const auto fh : om.faces()) {
    bool interior = true;
    for (const auto vh : om.fv_range(fh)) interior &= !om.is_boundary(vh);
    if (interior) {
      face = fh.idx();
      break;
    }
  }
  EXPECT_GE(face, 0);
  const int a = f(face, 0), b = f(face, 1), c = f(face, 2);
  const int centre = static_cast<int>(p.rows());
  const Eigen::RowVector3d centroid = (p.row(a) + p.row(b) + p.row(c)) / 3.0;
  const int base = static_cast<int>(p.rows());
  Positions q(base + 5, 3);
  q.topRows(base) = p;
  // On the paraboloid, so the vertex does not make a bump of its own (the centroid of three
  // points of a convex graph lies above it).
  q.row(centre) = centroid;
  q(centre, 2) = 0.5 * ((centroid.x() - 0.5) * (centroid.x() - 0.5) +
                        (centroid.y() - 0.5) * (centroid.y() - 0.5));
  q.row(base + 1) << 5, 5, 5;                      // isolated
  q.row(base + 2) << 2, 0, 0;                      // collapsed triangle: three collinear points
  q.row(base + 3) << 3, 0, 0;
  q.row(base + 4) << 4, 0, 0;
  FaceIndices g(f.rows() + 3, 3);
  int k = 0;
  for (int i = 0; i < f.rows(); ++i) {
    if (i != face) g.row(k++) = f.row(i);
  }
  g.row(k++) << a, b, centre;
  g.row(k++) << b, c, centre;
  g.row(k++) << c, a, centre;
  g.row(k++) << base + 2, base + 3, base + 4;
  RobustnessMesh result;
  result.mesh = Mesh::FromArrays(q, g.topRows(k), "robustness mesh");
  result.valence3 = centre;
  result.isolated = base + 1;
  result.corner = 0;  // (0, 0) of the grid
  result.collapsed[0] = base + 2;
  result.collapsed[1] = base + 3;
  result.collapsed[2] = base + 4;
  return result;
}

TEST(CurvatureField, BoundaryIsolatedValenceThreeAndCollapsedVerticesAreFiniteAndFlagged) {
  const RobustnessMesh fixture = MakeRobustnessMesh();
  const Mesh& mesh = fixture.mesh;
  ASSERT_EQ(mesh.om().valence(mesh.om().vertex_handle(fixture.valence3)), 3u);
  ASSERT_FALSE(mesh.om().is_boundary(mesh.om().vertex_handle(fixture.valence3)));
  for (CurvatureNeighbourhood neighbourhood :
       {CurvatureNeighbourhood::kBall, CurvatureNeighbourhood::kBallUnconnected,
        CurvatureNeighbourhood::kRings}) {
    for (double scale : {0.0, 1.0, 2.0, 4.0, 50.0}) {
      SCOPED_TRACE(CurvatureNeighbourhoodName(neighbourhood) + " scale " + std::to_string(scale));
      CurvatureFieldOptions options;
      options.scale = scale;
      options.neighbourhood = neighbourhood;
      const CurvatureField field = ComputeCurvatureField(mesh, options);
      ExpectWellFormed(mesh, field);
      const int iso = fixture.isolated;
      EXPECT_EQ(field.flags[iso], kCurvatureFieldIsolated);
      EXPECT_EQ(field.kappa1[iso], 0.0);
      EXPECT_EQ(field.gaussian[iso], 0.0);
      EXPECT_TRUE(field.flags[fixture.valence3] & kCurvatureFieldLowValence);
      EXPECT_TRUE(field.flags[fixture.corner] & kCurvatureFieldBoundary);
      EXPECT_TRUE(field.flags[fixture.corner] & kCurvatureFieldLowValence);
      // An unconnected ball of a few one-ring radii reaches the grid from the collapsed
      // triangle, whose B then has area: only the connected neighbourhoods keep it degenerate.
      const bool reaches_grid =
          neighbourhood == CurvatureNeighbourhood::kBallUnconnected && scale >= 4;
      for (int v : fixture.collapsed) {
        if (reaches_grid) continue;
        EXPECT_TRUE(field.flags[v] & kCurvatureFieldDegenerate) << v;
        EXPECT_TRUE(field.flags[v] & kCurvatureFieldBoundary) << v;
        EXPECT_EQ(field.kappa1[v], 0.0);
        EXPECT_EQ(field.kappa2[v], 0.0);
      }
      // The paraboloid z = (x^2 + y^2) / 2 has kappa about 1 near its apex, concave seen
      // along the grid's +z normal, so H is about -1: the valence-3 vertex must give a value
      // of that order and sign, not garbage.
      // At scale 0 the three-face region is too small for the creases (why the vertex is
      // flagged): H comes out near -3.8; any larger scale brings it back near -1.
      EXPECT_LT(field.mean[fixture.valence3], -0.2);
      EXPECT_GT(field.mean[fixture.valence3], scale == 0 ? -10.0 : -3.0);
      if (neighbourhood == CurvatureNeighbourhood::kBall) {
        std::printf("valence-3 vertex on z = r^2 / 2, scale %g: H = %.3f\n", scale,
                    field.mean[fixture.valence3]);
      }
      // Connected balls never reach the isolated vertex or the collapsed triangle.
      if (neighbourhood != CurvatureNeighbourhood::kBallUnconnected) {
        EXPECT_EQ(field.region_size[iso], 1);
      }
    }
  }
  CurvatureFieldOptions bad;
  bad.scale = -1;
  EXPECT_THROW(ComputeCurvatureField(mesh, bad), Error);
  bad.scale = std::nan("");
  EXPECT_THROW(ComputeCurvatureField(mesh, bad), Error);
  const CurvatureField empty = ComputeCurvatureField(Mesh(), {});
  EXPECT_EQ(empty.kappa1.size(), 0);
}

Mesh NoisySphere(int subdivisions, double amplitude, unsigned seed) {
  Mesh sphere = MakeIcosphere(1.0, subdivisions);
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Positions p = sphere.positions();
  for (int i = 0; i < p.rows(); ++i) {
    for (int k = 0; k < 3; ++k) p(i, k) += uniform(generator);
  }
  sphere.SetPositions(p);
  return sphere;
}

TEST(CurvatureField, FlannBallsEqualBruteForce) {
  const Mesh mesh = NoisySphere(4, 0.01, 7);
  const Positions p = mesh.positions();
  const double rho = AverageOneRingRadius(mesh);
  // Include radii that land exactly on a vertex distance, where float rounding inside FLANN
  // would decide the tie differently.
  const TriMesh& om = mesh.om();
  const int neighbour = om.vv_range(om.vertex_handle(0)).begin()->idx();
  const double tie = (p.row(0) - p.row(neighbour)).norm();
  for (double radius : {0.3 * rho, rho, 2.5 * rho, 6 * rho, tie}) {
    const std::vector<std::vector<int>> balls = BallNeighbourhoods(mesh, radius);
    size_t total = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      std::vector<int> brute;
      for (int u = 0; u < mesh.num_vertices(); ++u) {
        if ((p.row(u) - p.row(v)).squaredNorm() <= radius * radius) brute.push_back(u);
      }
      ASSERT_EQ(balls[v], brute) << "vertex " << v << " radius " << radius;
      total += brute.size();
    }
    std::printf("FLANN balls, radius %.4f (%.2f one-ring radii): %.1f vertices per ball, equal to "
                "brute force for all %d vertices\n",
                radius, radius / rho, double(total) / mesh.num_vertices(), mesh.num_vertices());
  }
}

TEST(CurvatureField, ConnectedBallsEqualTheBreadthFirstRegionsAndRingsAreRings) {
  // A thin slab (two sheets 0.05 apart): the unconnected ball crosses to the other sheet, the
  // connected one (like CurvatureRegions' BFS) does not.
  const Mesh slab = MakeTorus(1.0, 0.025, 128, 8);
  for (double scale : {1.0, 3.0, 6.0}) {
    CurvatureFieldOptions options;
    options.scale = scale;
    const std::vector<std::vector<int>> regions = CurvatureFieldRegions(slab, options);
    const double radius = scale * AverageOneRingRadius(slab);
    const std::vector<std::vector<int>> bfs = CurvatureRegions(slab, radius);
    options.neighbourhood = CurvatureNeighbourhood::kBallUnconnected;
    const std::vector<std::vector<int>> unconnected = CurvatureFieldRegions(slab, options);
    for (int v = 0; v < slab.num_vertices(); ++v) {
      ASSERT_EQ(regions[v].front(), v);
      ASSERT_EQ(unconnected[v].front(), v);
      EXPECT_EQ(std::set<int>(regions[v].begin(), regions[v].end()),
                std::set<int>(bfs[v].begin(), bfs[v].end()))
          << v;
      EXPECT_LE(regions[v].size(), unconnected[v].size());
    }
  }
  const Mesh sphere = MakeIcosphere(1.0, 3);
  CurvatureFieldOptions rings;
  rings.neighbourhood = CurvatureNeighbourhood::kRings;
  rings.scale = 1;
  const std::vector<std::vector<int>> one = CurvatureFieldRegions(sphere, rings);
  rings.scale = 1.5;  // rounds up to two rings
  const std::vector<std::vector<int>> two = CurvatureFieldRegions(sphere, rings);
  const TriMesh& om = sphere.om();
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    std::set<int> ring1{v}, ring2{v};
    for (const auto w : om.vv_range(om.vertex_handle(v))) {
      ring1.insert(w.idx());
      ring2.insert(w.idx());
      for (const auto x : om.vv_range(w)) ring2.insert(x.idx());
    }
    EXPECT_EQ(std::set<int>(one[v].begin(), one[v].end()), ring1);
    EXPECT_EQ(std::set<int>(two[v].begin(), two[v].end()), ring2);
  }
}

TEST(CurvatureField, PercentilesInterpolateLikeNumpy) {
  // numpy.percentile([1, 2, 3, 4], q) = 1 + 3 q / 100.
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 95), 3.85);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 100), 4);
  EXPECT_DOUBLE_EQ(Percentile({7}, 30), 7);
  EXPECT_DOUBLE_EQ(Percentile({}, 30), 0);
  Eigen::VectorXd values(5);
  values << 5, -1, 3, 100, 0;
  const ValueSummary all = SummarizeValues(values);
  EXPECT_EQ(all.count, 5);
  EXPECT_EQ(all.min, -1);
  EXPECT_EQ(all.max, 100);
  EXPECT_DOUBLE_EQ(all.mean, 21.4);
  EXPECT_DOUBLE_EQ(all.p50, 3);
  EXPECT_DOUBLE_EQ(all.p75, 5);
  const ValueSummary masked = SummarizeValues(values, {true, true, true, false, true});
  EXPECT_EQ(masked.count, 4);
  EXPECT_EQ(masked.max, 5);
}

TEST(CurvatureField, StatisticsSkipIsolatedVerticesAndCountFlags) {
  const RobustnessMesh fixture = MakeRobustnessMesh();
  const CurvatureField field = ComputeCurvatureField(fixture.mesh, {});
  const CurvatureFieldStatistics statistics = SummarizeCurvatureField(field);
  EXPECT_EQ(statistics.vertices, fixture.mesh.num_vertices());
  EXPECT_EQ(statistics.isolated, 1);
  EXPECT_EQ(statistics.degenerate, 3);
  EXPECT_EQ(statistics.kappa1.count, fixture.mesh.num_vertices() - 1);
  EXPECT_GE(statistics.low_valence, 3);  // the valence-3 vertex and two grid corners at least
  const nlohmann::json json = statistics.ToJson(field);
  EXPECT_EQ(json["flags"]["isolated"], 1);
  EXPECT_EQ(json["neighbourhood"], "ball");
  EXPECT_DOUBLE_EQ(json["kappa2"]["p50"].get<double>(), statistics.kappa2.p50);
}

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream stream(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

fs::path ScratchFolder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("formwork_curvature_field_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

TEST(CurvatureField, CsvExportReadsBackExactly) {
  const RobustnessMesh fixture = MakeRobustnessMesh();
  CurvatureFieldOptions options;
  options.scale = 1.5;
  const CurvatureField field = ComputeCurvatureField(fixture.mesh, options);
  const fs::path folder = ScratchFolder("csv");
  const fs::path csv = folder / "field.csv";
  ExportCurvatureField(fixture.mesh, field, csv.string());
  const std::vector<std::string> lines = ReadLines(csv);
  ASSERT_EQ(static_cast<int>(lines.size()), fixture.mesh.num_vertices() + 1);
  EXPECT_EQ(lines[0], "vertex,x,y,z,kappa1,kappa2,mean,gaussian,flags");
  const Positions p = fixture.mesh.positions();
  for (int v = 0; v < fixture.mesh.num_vertices(); ++v) {
    std::stringstream row(lines[v + 1]);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << lines[v + 1];
    EXPECT_EQ(std::stoi(cells[0]), v);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(std::stod(cells[1 + k]), p(v, k));
    EXPECT_EQ(std::stod(cells[4]), field.kappa1[v]);
    EXPECT_EQ(std::stod(cells[5]), field.kappa2[v]);
    EXPECT_EQ(std::stod(cells[6]), field.mean[v]);
    EXPECT_EQ(std::stod(cells[7]), field.gaussian[v]);
    EXPECT_EQ(std::stoi(cells[8]), field.flags[v]);
  }
  // Never replaced without being asked, and no temporary left behind.
  EXPECT_THROW(ExportCurvatureField(fixture.mesh, field, csv.string()), Error);
  ExportCurvatureField(fixture.mesh, field, csv.string(), /*overwrite=*/true);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(ExportCurvatureField(fixture.mesh, field, (folder / "field.txt").string()), Error);
  EXPECT_THROW(ExportCurvatureField(fixture.mesh, field, (folder / "no/such/dir.csv").string()),
               Error);
  fs::remove_all(folder);
}

TEST(CurvatureField, PlyExportListsTheAttributesAndReadsBack) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  CurvatureFieldOptions options;
  options.scale = 2;
  const CurvatureField field = ComputeCurvatureField(sphere, options);
  const fs::path folder = ScratchFolder("ply");
  const fs::path ply = folder / "field.ply";
  ExportCurvatureField(sphere, field, ply.string());
  const std::vector<std::string> lines = ReadLines(ply);
  ASSERT_GT(lines.size(), 10u);
  ASSERT_EQ(lines[0], "ply");
  // Column order of the vertex element, from the header.
  std::vector<std::string> columns;
  size_t body = 0;
  bool in_vertex = false;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::stringstream words(lines[i]);
    std::string keyword;
    words >> keyword;
    if (keyword == "element") {
      std::string element;
      words >> element;
      in_vertex = element == "vertex";
    } else if (keyword == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      columns.push_back(name);
    } else if (keyword == "end_header") {
      body = i + 1;
      break;
    }
  }
  for (const char* name : {"x", "y", "z", "kappa1", "kappa2", "mean", "gaussian", "flags"}) {
    EXPECT_NE(std::find(columns.begin(), columns.end(), name), columns.end())
        << "the PLY header lists no vertex property " << name;
  }
  auto column = [&](const std::string& name) {
    return static_cast<int>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  ASSERT_GE(lines.size(), body + sphere.num_vertices());
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    std::stringstream row(lines[body + v]);
    std::vector<double> values;
    for (double x; row >> x;) values.push_back(x);
    ASSERT_EQ(values.size(), columns.size()) << lines[body + v];
    // Positions and attributes are written as shortest round-trip decimals (mesh_io.h).
    EXPECT_EQ(values[column("x")], sphere.point(v).x());
    EXPECT_NEAR(values[column("kappa1")], field.kappa1[v], 1e-9 * std::abs(field.kappa1[v]));
    EXPECT_NEAR(values[column("kappa2")], field.kappa2[v], 1e-9 * std::abs(field.kappa2[v]));
    EXPECT_NEAR(values[column("mean")], field.mean[v], 1e-9 * std::abs(field.mean[v]));
    EXPECT_NEAR(values[column("gaussian")], field.gaussian[v], 1e-9 * std::abs(field.gaussian[v]));
    EXPECT_EQ(values[column("flags")], field.flags[v]);
  }
  EXPECT_THROW(ExportCurvatureField(sphere, field, ply.string()), Error);
  fs::remove_all(folder);
}

}  // namespace
}  // namespace formwork
