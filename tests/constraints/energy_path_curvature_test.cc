// SPDX-License-Identifier: MIT
// energy.path_curvature (the fandisk case of thesis Fig. 3.13), loaded from the build tree's
// plugin folder: Jacobians of both residual forms against finite differences, zero on straight
// paths, 1/r on circles (plane and sphere equator), the energy against the formula, scale
// invariance, per-vertex weights, and rejection of degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "constraint_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

constexpr const char* kId = "energy.path_curvature";

EnergySelection PathSelection(const SurfacePath& path, double target,
                              const Eigen::VectorXd* per_point = nullptr) {
  EnergySelection selection;
  selection.path = &path;
  selection.target = target;
  selection.targets_per_element = per_point;
  return selection;
}

double MeshArea(const Mesh& mesh) {
  const Positions p = mesh.positions();
  const FaceIndices f = mesh.faces();
  double area = 0;
  for (int i = 0; i < f.rows(); ++i) {
    area += 0.5 * (p.row(f(i, 1)) - p.row(f(i, 0))).cross(p.row(f(i, 2)) - p.row(f(i, 0))).norm();
  }
  return area;
}

// sum_j lbar_j (kappa_j - kappahat)^2 computed here from the point positions (turning angles by
// acos, independently of the plugin's chord form), for a closed or open path.
double Equation(const Mesh& mesh, const Positions& rest, const Positions& p, const SurfacePath& path,
                double target, double* max_kappa = nullptr) {
  const int n = static_cast<int>(path.points.size());
  double sum = 0, largest = 0;
  for (int j = path.closed ? 0 : 1; j < (path.closed ? n : n - 1); ++j) {
    auto at = [&](const Positions& x, int i) { return PointPosition(mesh, x, path.points[(i + n) % n]); };
    const Eigen::Vector3d e1 = at(p, j) - at(p, j - 1), e2 = at(p, j + 1) - at(p, j);
    const double theta = std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0));
    const double kappa = 2 * std::sin(theta / 2) / (0.5 * (e1.norm() + e2.norm()));
    const double rest_mean = 0.5 * ((at(rest, j) - at(rest, j - 1)).norm() + (at(rest, j + 1) - at(rest, j)).norm());
    sum += rest_mean * std::pow(kappa - target, 2);
    largest = std::max(largest, kappa);
  }
  if (max_kappa) *max_kappa = largest;
  return sum;
}

TEST(EnergyPathCurvature, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Descriptor(kId);
  EXPECT_EQ(descriptor.id, kId);
  EXPECT_NE(descriptor.description.find("3.13"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(std::get<double>(descriptor.parameters[0].default_value), 1.0);
}

TEST(EnergyPathCurvature, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 51);
  const auto block = MakeBlock(kId, {{"weight", 0.8}});
  SurfacePath walk = FaceWalkPath(sphere, 20, 52);
  // Vector form (target 0) and scalar form (target 3), open and closed.
  double worst = CheckGradients(*block, sphere, deformed, PathSelection(walk, 0.0));
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(walk, 3.0)));
  SurfacePath closed = RandomFacePath(sphere, 12, true, 53);
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(closed, 0.0)));
  Eigen::VectorXd mixed(12);
  mixed << 0, 1, 2, 0, 0, 5, 0.5, 0, 1, 0, 3, 0;
  const Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(sphere.num_vertices(), 0.5, 1.5);
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(closed, 0, &mixed), &weights));
  // Points at vertices and on edges.
  SurfacePath vertices = PathThroughVertices(sphere, {0, 12, 13, 14}, false);
  vertices.points[2].barycentric = Eigen::Vector3d(0.5, 0, 0.5);
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(vertices, 0.0)));
  std::cout << "energy.path_curvature worst Jacobian relative error: " << worst << "\n";
  EXPECT_LE(worst, 1e-6);
}

TEST(EnergyPathCurvature, ZeroOnStraightLines) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const auto block = MakeBlock(kId);
  // Unevenly spaced points on a diagonal line through face interiors.
  SurfacePath line;
  for (double t : {0.0, 0.05, 0.2, 0.21, 0.5, 0.77, 0.9, 1.0}) {
    line.points.push_back(OnPlane(grid, 0.1 + 1.8 * t, 0.1 + 2.7 * t));
  }
  const Evaluation e = Evaluate(*block, grid, grid.positions(), PathSelection(line, 0.0));
  EXPECT_EQ(e.blocks, 6);
  std::cout << "straight line: E = " << e.energy << "\n";
  EXPECT_LT(e.energy, 1e-26);
  // Moved rigidly and lifted out of the plane, it stays straight; bent, it does not.
  Positions moved = grid.positions();
  moved.col(2) = 0.3 * moved.col(0) - 0.2 * moved.col(1);  // still a plane: lines stay lines
  EXPECT_LT(Evaluate(*block, grid, moved, PathSelection(line, 0.0)).energy, 1e-26);
  Positions bent = grid.positions();
  bent.col(2) = bent.col(0).array().square();
  EXPECT_GT(Evaluate(*block, grid, bent, PathSelection(line, 0.0)).energy, 1e-3);
}

TEST(EnergyPathCurvature, InverseRadiusOnCircles) {
  const auto block = MakeBlock(kId, {{"weight", 0.5}});
  // A regular 40-gon of radius 0.6 on the plane grid: kappa = 1/r exactly.
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 8, 12);
  SurfacePath polygon;
  polygon.closed = true;
  const int n = 40;
  const double r = 0.6;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    polygon.points.push_back(OnPlane(grid, 1 + r * std::cos(t), 1.5 + r * std::sin(t)));
  }
  const Positions rest = grid.positions();
  const double at_target = Evaluate(*block, grid, rest, PathSelection(polygon, 1 / r)).energy;
  std::cout << std::setprecision(12) << "40-gon r = 0.6, target 1/r: E = " << at_target << "\n";
  EXPECT_LT(at_target, 1e-26);
  // Target 0: E = k sqrt(A_M) * perimeter / r^2 (every lbar = the side, every kappa = 1/r).
  double max_kappa = 0;
  Equation(grid, rest, rest, polygon, 0.0, &max_kappa);
  const double perimeter = 2 * n * r * std::sin(M_PI / n);
  const double expected = 0.5 * std::sqrt(6.0) * perimeter / (r * r);
  const double straight = Evaluate(*block, grid, rest, PathSelection(polygon, 0.0)).energy;
  std::cout << "40-gon: kappa = " << max_kappa << " (1/r = " << 1 / r << "), E(target 0) = " << straight
            << " (expected " << expected << ")\n";
  EXPECT_NEAR(max_kappa, 1 / r, 1e-12);
  EXPECT_NEAR(straight, expected, 1e-12 * expected);
  // The equator of a sphere of radius 0.5 through its vertices: a circle of radius 0.5, so
  // kappa = 2 (the path's own curvature equals the normal curvature on a great circle).
  const Mesh sphere = MakeUvSphere(0.5, 16, 48);
  const SurfacePath equator = PathThroughVertices(sphere, RingAtHeight(sphere, 0.0), true);
  const double equator_energy = Evaluate(*block, sphere, sphere.positions(), PathSelection(equator, 2.0)).energy;
  Equation(sphere, sphere.positions(), sphere.positions(), equator, 2.0, &max_kappa);
  std::cout << "sphere r = 0.5 equator: kappa = " << max_kappa << " (exact 2), E(target 2) = " << equator_energy << "\n";
  EXPECT_NEAR(max_kappa, 2.0, 1e-12);
  EXPECT_LT(equator_energy, 1e-24);
}

TEST(EnergyPathCurvature, MatchesTheFormulaOnRandomPaths) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions rest = sphere.positions();
  const Positions deformed = rest + RandomDisplacement(sphere.num_vertices(), 0.03, 54);
  const SurfacePath walk = FaceWalkPath(sphere, 30, 55);
  const double k = 1.7, area = MeshArea(sphere);
  const auto block = MakeBlock(kId, {{"weight", k}});
  for (double target : {0.0, 2.5}) {
    const double expected = k * std::sqrt(area) * Equation(sphere, rest, deformed, walk, target);
    const double energy = Evaluate(*block, sphere, deformed, PathSelection(walk, target)).energy;
    std::cout << "random walk, target " << target << ": E = " << energy << " (formula " << expected << ")\n";
    EXPECT_NEAR(energy, expected, 1e-10 * expected);
  }
}

TEST(EnergyPathCurvature, PerPointTargets) {
  const Mesh sphere = MakeUvSphere(0.5, 16, 48);
  const SurfacePath equator = PathThroughVertices(sphere, RingAtHeight(sphere, 0.0), true);
  Eigen::VectorXd targets = Eigen::VectorXd::Constant(48, 2.0);
  const auto block = MakeBlock(kId);
  EXPECT_LT(Evaluate(*block, sphere, sphere.positions(), PathSelection(equator, 0, &targets)).energy, 1e-24);
  // One point asks for 0: only its term remains, sqrt(A_M) lbar 2^2.
  targets[7] = 0;
  const double side = 2 * 0.5 * std::sin(M_PI / 48);
  const double expected = std::sqrt(MeshArea(sphere)) * side * 4;
  EXPECT_NEAR(Evaluate(*block, sphere, sphere.positions(), PathSelection(equator, 0, &targets)).energy, expected,
              1e-10 * expected);
  // Open path: n - 2 targets.
  SurfacePath open = equator;
  open.closed = false;
  Eigen::VectorXd open_targets = Eigen::VectorXd::Constant(46, 2.0);
  EXPECT_LT(Evaluate(*block, sphere, sphere.positions(), PathSelection(open, 0, &open_targets)).energy, 1e-24);
  Positions deformed = sphere.positions();
  ceres::Problem problem;
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, PathSelection(open, 0, &targets)), &problem), Error);
}

TEST(EnergyPathCurvature, MeasuresTheMeanCurvature) {
  const Mesh sphere = MakeUvSphere(0.5, 16, 48);
  Positions p = sphere.positions();
  const SurfacePath equator = PathThroughVertices(sphere, RingAtHeight(sphere, 0.0), true);
  const std::optional<double> kappa = MakeBlock(kId)->Measure(Context(sphere, p, PathSelection(equator, 0.0)));
  ASSERT_TRUE(kappa.has_value());
  std::cout << "Measure on the equator of a sphere r = 0.5: " << *kappa << "\n";
  EXPECT_NEAR(*kappa, 2.0, 1e-12);
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Positions flat = grid.positions();
  SurfacePath line;
  for (double t : {0.0, 0.3, 0.5, 1.0}) line.points.push_back(OnPlane(grid, 0.1 + 1.8 * t, 0.1 + 2.7 * t));
  EXPECT_NEAR(*MakeBlock(kId)->Measure(Context(grid, flat, PathSelection(line, 0.0))), 0.0, 1e-12);
}

TEST(EnergyPathCurvature, ScaleInvariant) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.03, 56);
  const SurfacePath walk = FaceWalkPath(sphere, 25, 57);
  const auto block = MakeBlock(kId);
  for (double target : {0.0, 4.0}) {
    const double base = Evaluate(*block, sphere, sphere.positions() + displacement, PathSelection(walk, target)).energy;
    EXPECT_GT(base, 1e-3);
    for (double s : {1e-3, 1e3}) {
      const Mesh scaled = Scaled(sphere, s);
      const double energy =
          Evaluate(*block, scaled, scaled.positions() + s * displacement, PathSelection(walk, target / s)).energy;
      std::cout << "target " << target << ", scale " << s << ": E = " << energy << " (unscaled " << base << ")\n";
      EXPECT_NEAR(energy, base, 1e-9 * base);
    }
  }
}

TEST(EnergyPathCurvature, VertexWeightsScaleTheTerms) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 58);
  const SurfacePath walk = FaceWalkPath(sphere, 15, 59);
  const auto block = MakeBlock(kId);
  const double base = Evaluate(*block, sphere, deformed, PathSelection(walk, 0.0)).energy;
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(sphere.num_vertices(), 0.5);
  EXPECT_NEAR(Evaluate(*block, sphere, deformed, PathSelection(walk, 0.0), &half).energy, 0.5 * base, 1e-12 * base);
}

TEST(EnergyPathCurvature, DegenerateInput) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const int a = NearestVertex(grid, Eigen::Vector3d(0, 0, 0)), b = NearestVertex(grid, Eigen::Vector3d(0.5, 0, 0)),
            c = NearestVertex(grid, Eigen::Vector3d(1, 0, 0));
  const auto block = MakeBlock(kId);
  Positions collapsed = grid.positions();
  collapsed.row(b) = collapsed.row(a);
  const SurfacePath path = PathThroughVertices(grid, {a, b, c}, false);
  EXPECT_FALSE(Evaluate(*block, grid, collapsed, PathSelection(path, 0.0)).ok);
  // A repeated point is dropped: a, b, b, c is the straight a, b, c.
  const SurfacePath repeated = PathThroughVertices(grid, {a, b, b, c}, false);
  const Evaluation e = Evaluate(*block, grid, grid.positions(), PathSelection(repeated, 0.0));
  EXPECT_EQ(e.blocks, 1);
  EXPECT_LT(e.energy, 1e-28);
  Positions deformed = grid.positions();
  ceres::Problem problem;
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, EnergySelection{}), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(PathThroughVertices(grid, {a, b}, false), 0.0)),
                                   &problem),
               Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(PathThroughVertices(grid, {a, b, b}, false), 0.0)),
                                   &problem),
               Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(path, INFINITY)), &problem), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

}  // namespace
}  // namespace formwork
