// SPDX-License-Identifier: MIT
// The Cohen-Steiner-Morvan tensor of eq. (3.13): principal curvatures on a sphere, a cylinder
// and a saddle against their analytic values, the direction swap of THESIS-NOTES.md, the
// region fractions B_f and B_e of A.11 and A.16, scaling, larger scales, robustness on boundary
// and isolated vertices, and the tensor derivatives (A.7 to A.16) against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>
#include <set>

#include "formwork/curvature_tensor.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"

namespace formwork {
namespace {

struct Range {
  double min = INFINITY, max = -INFINITY, sum = 0;
  int count = 0;
  void Add(double x) {
    min = std::min(min, x);
    max = std::max(max, x);
    sum += x;
    ++count;
  }
  double mean() const { return count ? sum / count : 0; }
};

bool IsBoundaryVertex(const Mesh& mesh, int v) {
  return mesh.om().is_boundary(mesh.om().vertex_handle(v));
}

Positions RandomDisplacement(int rows, double amplitude, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Positions d(rows, 3);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < 3; ++k) d(i, k) = uniform(generator);
  }
  return d;
}

// z = x^2 - y^2 over [-h, h]^2: principal curvatures at the origin are +2 and -2 (normal +z,
// concave along x, convex along y).
Mesh Saddle(double half_size, int cells) {
  Mesh grid = MakePlaneGrid(2 * half_size, 2 * half_size, cells, cells);
  Positions p = grid.positions();
  for (int i = 0; i < p.rows(); ++i) {
    const double x = p(i, 0) - half_size, y = p(i, 1) - half_size;
    p.row(i) << x, y, x * x - y * y;
  }
  grid.SetPositions(p);
  return grid;
}

int ClosestVertex(const Mesh& mesh, const Eigen::Vector3d& point) {
  const Positions p = mesh.positions();
  int best = 0;
  for (int i = 1; i < p.rows(); ++i) {
    if ((p.row(i).transpose() - point).norm() < (p.row(best).transpose() - point).norm()) best = i;
  }
  return best;
}

TEST(CurvatureTensor, SphereRadiusHalfHasBothCurvaturesTwo) {
  const Mesh sphere = MakeIcosphere(0.5, 5);
  ASSERT_EQ(sphere.num_vertices(), 10242);
  const Positions p = sphere.positions();
  const Eigen::VectorXd areas = BarycentricVertexAreas(sphere);
  const double edge = AverageEdgeLength(sphere);
  // Barycentric scale (the energy's), then the union of barycentric regions within 2 edges.
  for (double radius : {0.0, 2 * edge}) {
    CurvatureOptions options;
    options.radius = radius;
    const PrincipalCurvatureField field = EstimatePrincipalCurvatures(sphere, options);
    Range k1, k2, tangent, error;
    int within = 0;
    std::vector<double> errors;
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      k1.Add(field.kappa1[v]);
      k2.Add(field.kappa2[v]);
      EXPECT_GE(field.kappa1[v], field.kappa2[v]);
      const double relative =
          std::max(std::abs(field.kappa1[v] - 2), std::abs(field.kappa2[v] - 2)) / 2;
      errors.push_back(relative);
      within += relative <= 0.02;
      const Eigen::Vector3d radial = p.row(v).normalized();
      // Principal directions are tangent; the discarded eigenvector is the normal.
      tangent.Add(std::max(std::abs(field.direction1.row(v).dot(radial)),
                           std::abs(field.direction2.row(v).dot(radial))));
      EXPECT_NEAR(std::abs(field.normal.row(v).dot(radial)), 1.0, 1e-3) << v;
      EXPECT_EQ(field.flags[v], 0);
    }
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2];
    std::printf("sphere r=0.5, %d vertices, radius %.4f: kappa1 in [%.5f, %.5f] mean %.5f; "
                "kappa2 in [%.5f, %.5f] mean %.5f; within 2%%: %d (%.2f%%), median error "
                "%.3f%%, worst %.2f%%; max |direction . normal| %.1e\n",
                sphere.num_vertices(), radius, k1.min, k1.max, k1.mean(), k2.min, k2.max,
                k2.mean(), within, 100.0 * within / sphere.num_vertices(), 100 * median,
                100 * errors.back(), tangent.max);
    EXPECT_NEAR(k1.mean(), 2.0, 0.005);
    EXPECT_NEAR(k2.mean(), 2.0, 0.005);
    EXPECT_LT(median, 0.005);
    EXPECT_LT(tangent.max, 1e-2);
    if (radius == 0) {
      // At the smallest scale the tensor is within 2% everywhere except around the 12
      // valence-5 vertices of the icosahedron, where the barycentric region is too small for
      // the creases (Rusinkiewicz's low-valence observation, thesis 3.7): about 14.6% there, at
      // any resolution.
      EXPECT_GE(within, sphere.num_vertices() - 12 * 6);
      EXPECT_LT(errors.back(), 0.16);
      // |B| at the barycentric scale is the barycentric vertex area.
      EXPECT_NEAR((field.area - areas).cwiseAbs().maxCoeff(), 0.0, 1e-15);
    } else {
      EXPECT_EQ(within, sphere.num_vertices()) << "every vertex within 2% at 2 edges";
    }
  }
}

TEST(CurvatureTensor, CylinderRadiusOneHasCurvaturesOneAndZeroWithSwappedDirections) {
  // 96 segments around (edge 0.065), 40 rings over height 2.6 (edge 0.065): near-isotropic cells.
  const Mesh cylinder = MakeCylinder(1.0, 2.6, 40, 96);
  const PrincipalCurvatureField field = EstimatePrincipalCurvatures(cylinder);
  Range k1, k2, axis_alignment, around_alignment;
  int interior = 0, boundary = 0;
  const Positions p = cylinder.positions();
  for (int v = 0; v < cylinder.num_vertices(); ++v) {
    EXPECT_TRUE(std::isfinite(field.kappa1[v]) && std::isfinite(field.kappa2[v]));
    if (IsBoundaryVertex(cylinder, v)) {
      EXPECT_TRUE(field.flags[v] & kCurvatureBoundary) << v;
      ++boundary;
      continue;
    }
    EXPECT_EQ(field.flags[v], 0) << v;
    ++interior;
    k1.Add(field.kappa1[v]);
    k2.Add(field.kappa2[v]);
    // kappa1 = 1 bends around the axis: its direction is the circumferential tangent, although
    // the tensor's eigenvector of the eigenvalue 1 is the axis (THESIS-NOTES.md).
    const Eigen::Vector3d around = Eigen::Vector3d(-p(v, 1), p(v, 0), 0).normalized();
    around_alignment.Add(std::abs(field.direction1.row(v).dot(around)));
    axis_alignment.Add(std::abs(field.direction2.row(v).z()));
  }
  std::printf("cylinder r=1, %d interior vertices: kappa1 in [%.5f, %.5f] mean %.5f; kappa2 in "
              "[%.2e, %.2e]; min |d1 . around| %.6f, min |d2 . axis| %.6f (%d boundary)\n",
              interior, k1.min, k1.max, k1.mean(), k2.min, k2.max, around_alignment.min,
              axis_alignment.min, boundary);
  EXPECT_GT(k1.min, 0.98);
  EXPECT_LT(k1.max, 1.02);
  EXPECT_LT(std::max(std::abs(k2.min), std::abs(k2.max)), 0.02);
  EXPECT_GT(around_alignment.min, 0.99);
  EXPECT_GT(axis_alignment.min, 0.99);
  EXPECT_EQ(boundary, 2 * 96);
}

TEST(CurvatureTensor, SaddleHasOppositeSigns) {
  const Mesh saddle = Saddle(0.5, 40);
  const PrincipalCurvatureField field = EstimatePrincipalCurvatures(saddle);
  const int origin = ClosestVertex(saddle, Eigen::Vector3d::Zero());
  ASSERT_LT(saddle.point(origin).norm(), 1e-12);
  std::printf("saddle z = x^2 - y^2 at the origin (h = 0.025): kappa1 %.5f, kappa2 %.5f, "
              "direction1 (%.3f %.3f %.3f), direction2 (%.3f %.3f %.3f)\n",
              field.kappa1[origin], field.kappa2[origin], field.direction1(origin, 0),
              field.direction1(origin, 1), field.direction1(origin, 2),
              field.direction2(origin, 0), field.direction2(origin, 1),
              field.direction2(origin, 2));
  EXPECT_GT(field.kappa1[origin], 0);
  EXPECT_LT(field.kappa2[origin], 0);
  // The barycentric scale on this valence-8 vertex of the alternating-diagonal grid gives about
  // +-1.5; a region of 4 grid steps converges to the analytic +-2.
  CurvatureOptions options;
  options.radius = 0.1;
  const PrincipalCurvatureField wide = EstimatePrincipalCurvatures(saddle, options);
  std::printf("saddle at the origin, radius 0.1: kappa1 %.5f, kappa2 %.5f\n", wide.kappa1[origin],
              wide.kappa2[origin]);
  EXPECT_NEAR(wide.kappa1[origin], 2.0, 0.04);
  EXPECT_NEAR(wide.kappa2[origin], -2.0, 0.04);
  // With the +z normal, z = x^2 bends towards the normal (concave, kappa2 < 0) along x, and
  // z = -y^2 away from it (convex, kappa1 > 0) along y.
  EXPECT_GT(std::abs(field.direction1(origin, 1)), 0.99);
  EXPECT_GT(std::abs(field.direction2(origin, 0)), 0.99);
  // Every vertex near the origin is hyperbolic.
  int near = 0;
  for (int v = 0; v < saddle.num_vertices(); ++v) {
    if (saddle.point(v).head<2>().norm() > 0.2) continue;
    ++near;
    EXPECT_GT(field.kappa1[v], 0) << v;
    EXPECT_LT(field.kappa2[v], 0) << v;
  }
  EXPECT_GT(near, 50);
}

TEST(CurvatureTensor, CurvaturesScaleInverselyWithTheMesh) {
  Mesh torus = MakeTorus(1.0, 0.35, 48, 24);
  torus.SetPositions(torus.positions() + RandomDisplacement(torus.num_vertices(), 0.01, 4));
  const PrincipalCurvatureField field = EstimatePrincipalCurvatures(torus);
  for (double s : {1e-3, 1e3}) {
    Mesh scaled = torus;
    scaled.SetPositions(torus.positions() * s);
    const PrincipalCurvatureField scaled_field = EstimatePrincipalCurvatures(scaled);
    const double e1 = (scaled_field.kappa1 * s - field.kappa1).cwiseAbs().maxCoeff();
    const double e2 = (scaled_field.kappa2 * s - field.kappa2).cwiseAbs().maxCoeff();
    std::printf("scale %g: max |s kappa'_1 - kappa_1| %.2e, |s kappa'_2 - kappa_2| %.2e\n", s, e1,
                e2);
    EXPECT_LT(e1, 1e-9 * field.kappa1.cwiseAbs().maxCoeff());
    EXPECT_LT(e2, 1e-9 * field.kappa1.cwiseAbs().maxCoeff());
    // Same radius in scaled units: same regions, same curvatures.
    CurvatureOptions options;
    options.radius = 0.2 * s;
    CurvatureOptions unscaled_options;
    unscaled_options.radius = 0.2;
    const Eigen::VectorXd big = EstimatePrincipalCurvatures(torus, unscaled_options).kappa1;
    const Eigen::VectorXd big_scaled = EstimatePrincipalCurvatures(scaled, options).kappa1 * s;
    EXPECT_LT((big - big_scaled).cwiseAbs().maxCoeff(), 1e-9 * big.cwiseAbs().maxCoeff());
  }
}

TEST(CurvatureTensor, BarycentricStencilUsesHalfEdgesAndThirdFaces) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const Eigen::VectorXd areas = BarycentricVertexAreas(sphere);
  const Positions p = sphere.positions();
  for (int v : {0, 17, 100}) {
    const CurvatureStencil stencil = BuildCurvatureStencil(sphere, v, {v});
    const int valence = static_cast<int>(sphere.om().valence(sphere.om().vertex_handle(v)));
    ASSERT_EQ(static_cast<int>(stencil.edges.size()), valence);
    ASSERT_EQ(static_cast<int>(stencil.faces.size()), valence);
    ASSERT_EQ(static_cast<int>(stencil.vertices.size()), valence + 1);
    EXPECT_EQ(stencil.vertices[0], v);
    for (const auto& e : stencil.edges) {
      EXPECT_EQ(e.fraction, 0.5);
      EXPECT_TRUE(e.a == 0 || e.b == 0) << "only edges incident to the centre";
    }
    for (const auto& f : stencil.faces) EXPECT_NEAR(f.fraction, 1.0 / 3.0, 1e-16);
    std::vector<const double*> pointers;
    for (int g : stencil.vertices) pointers.push_back(p.data() + 3 * g);
    CurvatureTensorValue value;
    EvaluateCurvatureTensor(stencil, pointers.data(), false, &value);
    EXPECT_NEAR(value.area, areas[v], 1e-15);
  }
}

TEST(CurvatureTensor, LargerScaleIsTheUnionOfBarycentricRegions) {
  const Mesh sphere = MakeIcosphere(0.5, 4);
  const double edge = AverageEdgeLength(sphere);
  const Eigen::VectorXd areas = BarycentricVertexAreas(sphere);
  const std::vector<std::vector<int>> regions = CurvatureRegions(sphere, 3 * edge);
  const Positions p = sphere.positions();
  std::vector<const double*> pointers;
  for (int v : {0, 500, 2000}) {
    const std::vector<int>& region = regions[v];
    const std::set<int> members(region.begin(), region.end());
    EXPECT_EQ(members.size(), region.size()) << "no repeated vertices";
    EXPECT_GT(region.size(), 19u);
    double area = 0;
    for (int u : region) {
      EXPECT_LE((p.row(u) - p.row(v)).norm(), 3 * edge);
      area += areas[u];
    }
    const CurvatureStencil stencil = BuildCurvatureStencil(sphere, v, region);
    pointers.clear();
    for (int g : stencil.vertices) pointers.push_back(p.data() + 3 * g);
    CurvatureTensorValue value;
    EvaluateCurvatureTensor(stencil, pointers.data(), false, &value);
    EXPECT_NEAR(value.area, area, 1e-14) << "|B| = sum of the members' barycentric areas";
    int inner = 0, outer = 0;
    for (const auto& e : stencil.edges) {
      const bool a_in = members.count(stencil.vertices[e.a]) > 0;
      const bool b_in = members.count(stencil.vertices[e.b]) > 0;
      EXPECT_EQ(e.fraction, (a_in + b_in) / 2.0);
      (e.fraction == 1.0 ? inner : outer)++;
    }
    EXPECT_GT(inner, 0);
    EXPECT_GT(outer, 0);
    // Within 4%: the CSM tensor over a spherical cap of radius r carries a bias of order
    // (r kappa)^2 / 4 (the tangent projectors of the cap's edges tilt away from v's plane).
    const PrincipalCurvatures pc = SelectPrincipalCurvatures(value.tensor, value.normal);
    EXPECT_NEAR(pc.kappa1, 2.0, 0.08);
    EXPECT_NEAR(pc.kappa2, 2.0, 0.08);
    EXPECT_LT(pc.kappa1, 2.0) << "the bias shrinks the estimate";
  }
  // A radius covering the whole closed sphere: B is the whole surface, every edge inside.
  const std::vector<std::vector<int>> all = CurvatureRegions(sphere, 10.0);
  EXPECT_EQ(static_cast<int>(all[3].size()), sphere.num_vertices());
}

TEST(CurvatureTensor, LargerScaleSmoothsNoise) {
  Mesh sphere = MakeIcosphere(0.5, 4);
  const double edge = AverageEdgeLength(sphere);
  sphere.SetPositions(sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.1 * edge, 5));
  auto rms_error = [&](double radius) {
    CurvatureOptions options;
    options.radius = radius;
    const PrincipalCurvatureField field = EstimatePrincipalCurvatures(sphere, options);
    return std::sqrt(((field.kappa1.array() - 2).square() + (field.kappa2.array() - 2).square())
                         .mean() / 2);
  };
  const double small = rms_error(0), large = rms_error(4 * edge);
  std::printf("noisy sphere (10%% of an edge): rms curvature error %.4f barycentric, %.4f at "
              "radius 4 edges\n", small, large);
  EXPECT_LT(large, 0.1 * small);
  EXPECT_LT(large, 0.25);
}

TEST(CurvatureTensor, BoundaryAndIsolatedVerticesStayFinite) {
  // A plane grid with one bump, plus an isolated vertex and a sliver triangle.
  Mesh grid = MakePlaneGrid(1.0, 1.0, 6, 6);
  Positions p = grid.positions();
  FaceIndices f = grid.faces();
  p(24, 2) = 0.2;  // interior vertex (3, 3) raised
  Positions with_extra(p.rows() + 4, 3);
  with_extra << p, Eigen::RowVector3d(5, 5, 5),  // isolated
      Eigen::RowVector3d(2, 0, 0), Eigen::RowVector3d(3, 0, 0),
      Eigen::RowVector3d(2.5, 0, 0);  // a collinear sliver of zero area
  FaceIndices faces(f.rows() + 1, 3);
  faces << f, Eigen::RowVector3i(static_cast<int>(p.rows()) + 1, static_cast<int>(p.rows()) + 2,
                                 static_cast<int>(p.rows()) + 3);
  const Mesh mesh = Mesh::FromArrays(with_extra, faces);
  const int isolated = static_cast<int>(p.rows());
  for (double radius : {0.0, 0.4}) {
    CurvatureOptions options;
    options.radius = radius;
    const PrincipalCurvatureField field = EstimatePrincipalCurvatures(mesh, options);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      EXPECT_TRUE(std::isfinite(field.kappa1[v]) && std::isfinite(field.kappa2[v])) << v;
      EXPECT_TRUE(field.direction1.row(v).allFinite() && field.direction2.row(v).allFinite());
      EXPECT_TRUE(field.tensors[v].allFinite());
      EXPECT_NEAR(field.direction1.row(v).norm(), 1.0, 1e-12);
    }
    EXPECT_TRUE(field.flags[isolated] & kCurvatureIsolated);
    EXPECT_EQ(field.kappa1[isolated], 0);
    EXPECT_EQ(field.kappa2[isolated], 0);
    EXPECT_TRUE(field.flags[0] & kCurvatureBoundary);
    EXPECT_FALSE(field.flags[24] & kCurvatureIsolated);
    // The raised vertex is a convex bump at the smallest scale.
    if (radius == 0) EXPECT_GT(field.kappa1[24], 0);
  }
  // Derivatives at the isolated vertex and the sliver are zero, not NaN.
  for (int v : {isolated, isolated + 1}) {
    const CurvatureStencil stencil = BuildCurvatureStencil(mesh, v, {v});
    std::vector<const double*> pointers;
    for (int g : stencil.vertices) pointers.push_back(with_extra.data() + 3 * g);
    CurvatureTensorValue value;
    EvaluateCurvatureTensor(stencil, pointers.data(), true, &value);
    ASSERT_EQ(value.derivatives.size(), 3 * stencil.vertices.size());
    for (const Eigen::Matrix3d& d : value.derivatives) EXPECT_TRUE(d.allFinite());
    EXPECT_TRUE(value.tensor.allFinite());
  }
}

TEST(CurvatureTensor, NormalRulesAgreeOnSmoothMeshesAndOnlyTheAlignedOneIsContinuous) {
  // On sampled smooth surfaces the eigenvector along the normal has the eigenvalue closest to
  // zero, so the thesis's rule and the aligned rule give the same curvatures.
  const Mesh torus = MakeTorus(1.0, 0.4, 64, 32);
  const Mesh sphere = MakeIcosphere(0.5, 4);
  for (const Mesh* mesh : {&torus, &sphere}) {
    CurvatureOptions thesis;
    thesis.normal_rule = NormalEigenvalueRule::kClosestToZero;
    const PrincipalCurvatureField a = EstimatePrincipalCurvatures(*mesh);
    const PrincipalCurvatureField b = EstimatePrincipalCurvatures(*mesh, thesis);
    EXPECT_LT((a.kappa1 - b.kappa1).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a.kappa2 - b.kappa2).cwiseAbs().maxCoeff(), 1e-12);
  }
  // A tensor whose kappa2 = t crosses minus the normal eigenvalue 0.06: the closest-to-zero
  // rule switches from discarding t to discarding 0.06 (kappa2 jumps from 0.06 to -0.07), the
  // aligned rule follows t.
  const Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  auto tensor = [](double t) { return Eigen::Vector3d(1.0, t, 0.06).asDiagonal().toDenseMatrix(); };
  const PrincipalCurvatures before = SelectPrincipalCurvatures(tensor(-0.05), normal);
  const PrincipalCurvatures after = SelectPrincipalCurvatures(tensor(-0.07), normal);
  EXPECT_DOUBLE_EQ(before.kappa2, -0.05);
  EXPECT_DOUBLE_EQ(after.kappa2, -0.07);
  EXPECT_DOUBLE_EQ(before.normal_eigenvalue, 0.06);
  const auto thesis = NormalEigenvalueRule::kClosestToZero;
  EXPECT_DOUBLE_EQ(SelectPrincipalCurvatures(tensor(-0.05), normal, thesis).kappa2, 0.06);
  EXPECT_DOUBLE_EQ(SelectPrincipalCurvatures(tensor(-0.07), normal, thesis).kappa2, -0.07);
  // Without a normal the aligned rule falls back to the thesis's.
  EXPECT_DOUBLE_EQ(SelectPrincipalCurvatures(tensor(-0.05), Eigen::Vector3d::Zero()).kappa2, 0.06);
}

TEST(CurvatureTensor, DerivativeCasesFollowThePointType) {
  const Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d d;
  d << 0.3, 0.1, 0.2, 0.1, -0.5, 0.4, 0.2, 0.4, 0.7;
  // Generic: A.4 on the eigenvectors (here the axes: kappa1 = 2 on x, kappa2 = -1 on y).
  const PrincipalCurvatures generic =
      SelectPrincipalCurvatures(Eigen::Vector3d(2, -1, 0.01).asDiagonal().toDenseMatrix(), normal);
  ASSERT_EQ(generic.point, CurvaturePoint::kGeneric);
  EXPECT_TRUE(PrincipalCurvatureDerivative(generic, d).isApprox(Eigen::Vector2d(0.3, -0.5)));
  // The swap: kappa1's direction is kappa2's eigenvector.
  EXPECT_NEAR(std::abs(generic.direction1.y()), 1.0, 1e-15);
  // Cylindric: kappa1 = 2 distinct, kappa2 = 0 = normal eigenvalue: d kappa2 = trace - d kappa1
  // (A.5), or A.4 on the rotated vector (y here), without the normal's 0.7.
  const PrincipalCurvatures cylindric =
      SelectPrincipalCurvatures(Eigen::Vector3d(2, 0, 0).asDiagonal().toDenseMatrix(), normal);
  ASSERT_EQ(cylindric.point, CurvaturePoint::kCylindric);
  EXPECT_EQ(cylindric.distinct, 1);
  EXPECT_NEAR(std::abs(cylindric.normal.z()), 1.0, 1e-15) << "basis rotated to the normal";
  EXPECT_TRUE(PrincipalCurvatureDerivative(cylindric, d).isApprox(Eigen::Vector2d(0.3, 0.2)));
  EXPECT_TRUE(PrincipalCurvatureDerivative(cylindric, d, UmbilicDerivative::kTangentAverage,
                                           CylindricDerivative::kRotatedVector)
                  .isApprox(Eigen::Vector2d(0.3, -0.5)));
  // Concave cylinder: the distinct curvature is kappa2.
  const PrincipalCurvatures concave =
      SelectPrincipalCurvatures(Eigen::Vector3d(0, -2, 0).asDiagonal().toDenseMatrix(), normal);
  ASSERT_EQ(concave.point, CurvaturePoint::kCylindric);
  EXPECT_EQ(concave.distinct, 2);
  EXPECT_TRUE(PrincipalCurvatureDerivative(concave, d).isApprox(Eigen::Vector2d(1.0, -0.5)));
  EXPECT_TRUE(PrincipalCurvatureDerivative(concave, d, UmbilicDerivative::kTangentAverage,
                                           CylindricDerivative::kRotatedVector)
                  .isApprox(Eigen::Vector2d(0.3, -0.5)));
  // Umbilic: the tangent average (0.3 - 0.5) / 2, or dH = trace / 2 of eq. (A.6).
  const PrincipalCurvatures umbilic =
      SelectPrincipalCurvatures(Eigen::Vector3d(2, 2, 0.01).asDiagonal().toDenseMatrix(), normal);
  ASSERT_EQ(umbilic.point, CurvaturePoint::kUmbilic);
  EXPECT_TRUE(PrincipalCurvatureDerivative(umbilic, d).isApprox(Eigen::Vector2d(-0.1, -0.1)));
  EXPECT_TRUE(PrincipalCurvatureDerivative(umbilic, d, UmbilicDerivative::kMeanCurvature)
                  .isApprox(Eigen::Vector2d(0.25, 0.25)));
}

// Central differences of K against the analytic dK of A.7 to A.16, for every coordinate of every
// stencil vertex, at the barycentric scale and a larger one, on a randomly perturbed mesh.
TEST(CurvatureTensor, TensorDerivativesMatchCentralDifferences) {
  Mesh torus = MakeTorus(1.0, 0.4, 16, 10);
  const double edge = AverageEdgeLength(torus);
  Positions p = torus.positions() + RandomDisplacement(torus.num_vertices(), 0.2 * edge, 6);
  torus.SetPositions(p);
  double worst = 0;
  for (double radius : {0.0, 2.5 * edge}) {
    const auto regions = CurvatureRegions(torus, radius);
    for (int v : {0, 33, 77, 120}) {
      const CurvatureStencil stencil = BuildCurvatureStencil(torus, v, regions[v]);
      Positions local(stencil.vertices.size(), 3);
      for (size_t l = 0; l < stencil.vertices.size(); ++l) local.row(l) = p.row(stencil.vertices[l]);
      std::vector<const double*> pointers;
      for (size_t l = 0; l < stencil.vertices.size(); ++l) pointers.push_back(local.data() + 3 * l);
      CurvatureTensorValue value;
      EvaluateCurvatureTensor(stencil, pointers.data(), true, &value);
      const double step = 1e-6 * edge;
      double scale = value.tensor.norm();
      for (size_t l = 0; l < stencil.vertices.size(); ++l) {
        for (int c = 0; c < 3; ++c) {
          CurvatureTensorValue plus, minus;
          const double saved = local(l, c);
          local(l, c) = saved + step;
          EvaluateCurvatureTensor(stencil, pointers.data(), false, &plus);
          local(l, c) = saved - step;
          EvaluateCurvatureTensor(stencil, pointers.data(), false, &minus);
          local(l, c) = saved;
          const Eigen::Matrix3d numeric = (plus.tensor - minus.tensor) / (2 * step);
          const Eigen::Matrix3d& analytic = value.derivatives[3 * l + c];
          const double error = (numeric - analytic).norm() / std::max(analytic.norm(), scale / edge);
          worst = std::max(worst, error);
          EXPECT_LT(error, 1e-6) << "vertex " << v << " local " << l << " coordinate " << c
                                 << " radius " << radius;
        }
      }
    }
  }
  std::printf("tensor derivatives: worst relative error against central differences %.2e\n",
              worst);
}

}  // namespace
}  // namespace formwork
