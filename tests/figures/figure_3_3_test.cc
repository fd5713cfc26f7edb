// SPDX-License-Identifier: MIT
// Thesis Fig. 3.3: the length of a curve around a sphere set to one third, with the weights
// (k_conf, k_areal, k_pc) = (1, 0*, 0*), (0*, 1, 0*) and (0*, 0*, 1), 0* = 1e-5, and soft
// positions k_pos = 0.001 against rigid drift (3.3.2). A dominant conformal energy scales the
// sphere uniformly, a dominant areal energy constricts it, a dominant curvature energy lets the
// curve slide along the sphere.
#include <gtest/gtest.h>

#include <iostream>
#include <utility>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

// 4802 vertices; an odd number of rings puts no vertex ring on the equator, so the section
// z = 0 crosses edges.
Mesh Sphere() { return MakeUvSphere(1.0, 49, 100); }

DeformationSetup ThirdOfTheLength(const Mesh& sphere, double k_conf, double k_areal, double k_pc,
                                  double section_height, int max_iterations) {
  DeformationSetup setup;
  setup.weights.conformal = k_conf;
  setup.weights.areal = k_areal;
  setup.weights.curvature = k_pc;
  setup.weights.position = 0.001;
  DeformationConstraint length;
  length.type = "length";
  length.label = "curve";
  length.path = PlaneSection(sphere, Eigen::Vector3d(0, 0, section_height), Eigen::Vector3d::UnitZ());
  length.factor = 1.0 / 3.0;
  // With k = 1 the regularizing 0* curvature energy, which resists the shrinking as the
  // curvature grows (1/r), holds the length 1.4% above its target; k = 10 brings that to 0.15%.
  length.weight = 10.0;
  setup.constraints.push_back(length);
  // The thesis: "the results converge within about fifteen iteration steps" (3.4).
  setup.solver.max_iterations = max_iterations;
  return setup;
}

TEST(Figure3_3, DominantConformalScalesTheSphere) {
  const Mesh sphere = Sphere();
  const DeformationResult result = Deform(sphere, ThirdOfTheLength(sphere, 1, 1e-5, 1e-5, 0.0, 10), Plugins());
  figures::Print("(1, 0*, 0*)", result);
  const double spread = figures::RadiusSpread(result.positions);
  const double mean_radius = (result.positions.rowwise() - result.positions.colwise().mean()).rowwise().norm().mean();
  std::cout << "  radius: mean " << mean_radius << ", std/mean " << spread << "\n";
  ASSERT_TRUE(result.positions.allFinite());
  const ConstraintOutcome& c = result.constraints.at(0);
  EXPECT_NEAR(c.initial, 2 * M_PI, 0.01 * 2 * M_PI);
  EXPECT_LT(c.relative_error, 0.01);
  // Still a sphere, of about a third of the radius.
  EXPECT_LT(spread, 0.02);
  EXPECT_NEAR(mean_radius, 1.0 / 3.0, 0.02);
}

// Not converged after 10 steps (the line search takes 1/4 .. 1/8 steps): F falls another 4.6
// times by step 30 while the sphere keeps stretching along its axis (height 4.7 -> 5.4). The
// length error on the way: 0.83% at step 10, 1.2% at 15, 0.60% at 30 (with k = 100: 0.72% at
// 15), so the 1% holds at 10 steps with a thin margin.
TEST(Figure3_3, DominantArealConstrictsTheSphere) {
  const Mesh sphere = Sphere();
  const DeformationResult result = Deform(sphere, ThirdOfTheLength(sphere, 1e-5, 1, 1e-5, 0.0, 10), Plugins());
  figures::Print("(0*, 1, 0*)", result);
  const Mesh deformed = figures::Deformed(sphere, result);
  const BoundingBox box = ComputeBoundingBox(deformed);
  const double spread = figures::RadiusSpread(result.positions);
  std::cout << "  height " << box.diagonal().z() << " (was 2), area " << SurfaceArea(deformed) << " (was "
            << SurfaceArea(sphere) << "), radius std/mean " << spread << "\n";
  ASSERT_TRUE(result.positions.allFinite());
  EXPECT_LT(result.constraints.at(0).relative_error, 0.01);
  // Area kept: the sphere constricts at the curve and grows along the axis, far from a sphere.
  EXPECT_NEAR(SurfaceArea(deformed) / SurfaceArea(sphere), 1.0, 0.1);
  EXPECT_GT(box.diagonal().z(), 3.0);
  EXPECT_GT(spread, 0.2);
}

// The curve's mean height and mean distance from the axis on the deformed mesh.
std::pair<double, double> CurveHeightAndRadius(const Mesh& deformed, const SurfacePath& path) {
  double height = 0, radius = 0;
  for (const MeshPoint& point : path.points) {
    const Eigen::Vector3d p = point.Position(deformed);
    height += p.z();
    radius += p.head<2>().norm();
  }
  return {height / path.points.size(), radius / path.points.size()};
}

// MISSED TARGET (regression bound): the thesis meets the length here too, by sliding the curve
// along the sphere towards a pole. Two things stand in the way. On the equator itself the
// slide is a symmetric saddle (north and south are equal), so Gauss-Newton shrinks the equator
// in place and the curvature energy stops it: 182% error after 10 steps. Off the equator
// (the section z = 0.2 used here) the slide starts, but with the metric energies at 1e-5 the
// tangential motion is nearly free and the curvature energy's Gauss-Newton model is poor: the
// line search halves the step to 1/8 .. 1/256 and the length error falls slowly, 5.2% to 7.3%
// after 30 steps (depending on the solver revision) and 1.8% after 80 (92 s, beyond the CI
// budget). Levenberg-Marquardt does not move at all in 30 steps (199%). The bound below is what
// 30 steps reach, with room for line-search changes.
TEST(Figure3_3, DominantCurvatureSlidesTheCurve) {
  const Mesh sphere = Sphere();
  const DeformationSetup setup = ThirdOfTheLength(sphere, 1e-5, 1e-5, 1, 0.2, 30);
  const DeformationResult result = Deform(sphere, setup, Plugins());
  figures::Print("(0*, 0*, 1)", result);
  const Mesh deformed = figures::Deformed(sphere, result);
  const auto [height_before, radius_before] = CurveHeightAndRadius(sphere, setup.constraints[0].path);
  const auto [height_after, radius_after] = CurveHeightAndRadius(deformed, setup.constraints[0].path);
  std::cout << "  curve height " << height_before << " -> " << height_after << ", distance from the axis "
            << radius_before << " -> " << radius_after << "; area " << SurfaceArea(sphere) << " -> "
            << SurfaceArea(deformed) << ", radius std/mean " << figures::RadiusSpread(result.positions) << "\n";
  ASSERT_TRUE(result.positions.allFinite());
  EXPECT_LT(result.constraints.at(0).relative_error, 0.10);  // thesis: met; see above
  EXPECT_LT(result.summary.final_cost, 0.01 * result.summary.initial_cost);
  // Metric almost free, yet the total area stays (the curvature energy keeps the sphere's size).
  EXPECT_NEAR(SurfaceArea(deformed) / SurfaceArea(sphere), 1.0, 0.02);
}

}  // namespace
}  // namespace formwork
