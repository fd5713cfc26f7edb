// SPDX-License-Identifier: MIT
// The constraint blocks in real minimizations: Ceres' Levenberg-Marquardt on each block plus
// soft positions (3.19, k_pos = 1e-3 as in the thesis, against rigid drift), from the
// undeformed mesh; the normal curvature also with the conformal energy (energy.conformal). The constrained quantity must reach its target; the numbers are printed.
// (The engine's Gauss-Newton and the preservation energies are tested with the solver.)
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>

#include "constraint_test_support.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

// Minimizes `block` + soft positions (+ `preservation`, if given) from the reference positions.
Positions Solve(const EnergyBlock& block, const Mesh& mesh, const EnergySelection& selection,
                const EnergyBlock* preservation = nullptr) {
  Positions x = mesh.positions();
  ceres::Problem problem;
  EnergyContext context = Context(mesh, x, selection);
  block.AddResiduals(context, &problem);
  MakeBlock("energy.position", {{"weight", 1e-3}})->AddResiduals(context, &problem);
  if (preservation) preservation->AddResiduals(context, &problem);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  std::cout << "  " << summary.BriefReport() << "\n";
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_TRUE(x.allFinite());
  return x;
}

double Area(const Mesh& mesh, const Positions& p, const std::vector<int>& patch) {
  const FaceIndices f = mesh.faces();
  double area = 0;
  for (int i : patch) area += 0.5 * (p.row(f(i, 1)) - p.row(f(i, 0))).cross(p.row(f(i, 2)) - p.row(f(i, 0))).norm();
  return area;
}

TEST(ConstraintSolve, LengthOfTheEquator) {
  const Mesh sphere = MakeUvSphere(0.5, 16, 32);
  const SurfacePath equator = PathThroughVertices(sphere, RingAtHeight(sphere, 0.0), true);
  const double before = PathLength(sphere, sphere.positions(), equator);
  EnergySelection selection;
  selection.path = &equator;
  selection.target = 0.7 * before;
  const Positions x = Solve(*MakeBlock("energy.length"), sphere, selection);
  const double after = PathLength(sphere, x, equator);
  std::cout << std::setprecision(8) << "equator length " << before << " -> " << after << " (target "
            << selection.target << ")\n";
  EXPECT_NEAR(after, selection.target, 0.01 * selection.target);
}

TEST(ConstraintSolve, AreaOfAPatch) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 8, 12);
  std::vector<int> patch;
  const FaceIndices f = grid.faces();
  const Positions p = grid.positions();
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::Vector3d c = (p.row(f(i, 0)) + p.row(f(i, 1)) + p.row(f(i, 2))) / 3;
    if ((c - Eigen::Vector3d(1, 1.5, 0)).norm() < 0.6) patch.push_back(i);
  }
  const double before = Area(grid, p, patch);
  EnergySelection selection;
  selection.faces = &patch;
  selection.target = 2.5 * before;
  const Positions x = Solve(*MakeBlock("energy.area"), grid, selection);
  const double after = Area(grid, x, patch);
  std::cout << "patch area " << before << " -> " << after << " (target " << selection.target << ")\n";
  EXPECT_NEAR(after, selection.target, 0.01 * selection.target);
}

TEST(ConstraintSolve, NormalCurvatureAroundACylinder) {
  // Ask for 1.25 along the middle ring of a cylinder of radius 1, with the conformal energy
  // (k_conf = 1) as in Fig. 3.6: the cylinder has to narrow around the ring. With soft positions
  // alone the curvature is far from determined (small wrinkles turn the normals far more
  // cheaply than a change of radius) and Levenberg-Marquardt crawls: measured 1 -> 1.014 in 100
  // iterations; the thesis always combines constraints with the surface energies.
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 8, 32);
  const SurfacePath ring = PathThroughVertices(cylinder, RingAtHeight(cylinder, 1.0), true);
  EnergySelection selection;
  selection.path = &ring;
  selection.target = 1.25;
  const auto block = MakeBlock("energy.normal_curvature");
  const auto conformal = MakeBlock("energy.conformal");
  const Positions x = Solve(*block, cylinder, selection, conformal.get());
  // Read the achieved curvature back through the block's residuals (target 0 -> r = s kappa).
  EnergySelection zero = selection;
  zero.target = 0;
  const Evaluation at_zero = Evaluate(*block, cylinder, x, zero);
  EnergySelection one = selection;
  one.target = 1;
  const Evaluation at_one = Evaluate(*block, cylinder, x, one);
  double mean = 0;
  for (size_t i = 0; i < at_zero.residuals.size(); ++i) {
    mean += at_zero.residuals[i] / (at_zero.residuals[i] - at_one.residuals[i]);
  }
  mean /= at_zero.residuals.size();
  std::cout << "cylinder ring normal curvature 1 -> " << mean << " (target 1.25)\n";
  EXPECT_NEAR(mean, 1.25, 0.01 * 1.25);
}

TEST(ConstraintSolve, PathCurvatureStraightensAnArc) {
  // A quarter circle of radius 0.8 drawn on a plane grid through face interiors, made straight.
  const Mesh grid = MakePlaneGrid(2.0, 2.0, 10, 10);
  SurfacePath arc;
  for (int i = 0; i <= 12; ++i) {
    const double t = 0.5 * M_PI * i / 12;
    arc.points.push_back(OnPlane(grid, 0.1 + 0.8 * (1 - std::cos(t)), 0.1 + 0.8 * std::sin(t)));
  }
  EnergySelection selection;
  selection.path = &arc;
  selection.target = 0;
  const auto block = MakeBlock("energy.path_curvature");
  const double before = Evaluate(*block, grid, grid.positions(), selection).energy;
  const Positions x = Solve(*block, grid, selection);
  const double after = Evaluate(*block, grid, x, selection).energy;
  std::cout << "arc path-curvature energy " << before << " -> " << after << "\n";
  EXPECT_LT(after, 1e-4 * before);
}

TEST(ConstraintSolve, SixtyDegreeTrianglesLikeFig318) {
  // Fig. 3.18: on a 2D mesh every angle 60 degrees while the areas are kept. On a grid whose
  // diagonals all run the same way, an area-preserving shear makes every triangle equilateral,
  // so the targets are reachable and the energy must vanish.
  const int n = 6;
  Positions p((n + 1) * (n + 1), 3);
  FaceIndices f(2 * n * n, 3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) p.row(j * (n + 1) + i) << 0.3 * i, 0.3 * j, 0;
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      f.row(2 * (j * n + i)) << a, b, c;
      f.row(2 * (j * n + i) + 1) << a, c, d;
    }
  }
  const Mesh grid = Mesh::FromArrays(p, f);
  Eigen::VectorXd targets(4 * f.rows());
  for (int i = 0; i < f.rows(); ++i) {
    targets.segment<3>(4 * i).setConstant(M_PI / 3);
    targets[4 * i + 3] = 0.5 * 0.3 * 0.3;
  }
  EnergySelection selection;
  selection.targets_per_element = &targets;
  const auto block = MakeBlock("energy.triangle_metric");
  const double before = Evaluate(*block, grid, p, selection).energy;
  const Positions x = Solve(*block, grid, selection);
  const double after = Evaluate(*block, grid, x, selection).energy;
  double worst_angle = 0, worst_area = 0;
  for (int i = 0; i < f.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = x.row(f(i, k)), b = x.row(f(i, (k + 1) % 3)), c = x.row(f(i, (k + 2) % 3));
      worst_angle = std::max(worst_angle, std::abs(std::acos((b - a).normalized().dot((c - a).normalized())) - M_PI / 3));
    }
    const double area = 0.5 * (x.row(f(i, 1)) - x.row(f(i, 0))).cross(x.row(f(i, 2)) - x.row(f(i, 0))).norm();
    worst_area = std::max(worst_area, std::abs(area / (0.5 * 0.3 * 0.3) - 1));
  }
  std::cout << "60-degree targets: energy " << before << " -> " << after << ", worst angle error "
            << worst_angle * 180 / M_PI << " degrees (45 before), worst relative area error " << worst_area << "\n";
  EXPECT_LT(after, 1e-6 * before);
  EXPECT_LT(worst_angle * 180 / M_PI, 0.1);
  EXPECT_LT(worst_area, 1e-3);
}

}  // namespace
}  // namespace formwork
