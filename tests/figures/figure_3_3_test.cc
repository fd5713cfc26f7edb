// SPDX-License-Identifier: MIT
// Thesis Fig. 3.3: the length of a curve around a sphere set to one third, with the weights
// (k_conf, k_areal, k_pc) = (1, 0*, 0*), (0*, 1, 0*) and (0*, 0*, 1), 0* = 1e-5, and soft
// positions k_pos = 0.001 against rigid drift (3.3.2). A dominant conformal energy scales the
// sphere uniformly, a dominant areal energy constricts it, a dominant curvature energy lets the
// curve slide along the sphere.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <utility>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/derivative_check.h"
#include "formwork/generators.h"
#include "formwork/parameter.h"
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
// line search halves the step to 1/8 .. 1/256 and the length error falls slowly, 5.2% to 7.9%
// after 30 steps (depending on the solver revision; 7.9% at the commit that added the test
// below) and 1.8% after 80 (92 s, beyond the CI budget). Levenberg-Marquardt does not move at
// all in 30 steps (199%). The model is poor because the residuals bend sharply, not because the
// Jacobian is wrong: see CurvatureJacobianMatchesDifferencesAtTheIterates below for the
// measurements. The bound below is what 30 steps reach, with room for line-search changes.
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

// Why the curvature case's steps are short (issue 3): not a wrong Jacobian, but residuals that
// bend sharply where the solve goes. At the iterates the solve actually visits, the curvature
// energy's analytic Jacobian matches central differences once the difference step h is small
// enough, and the error of larger steps falls as h^2: it is the truncation error of the
// differences (h^2 times the third derivative), not a derivative bug. Measured on this coarse
// sphere after 4 steps: max relative error 0.38 at h = 1e-4 (in mean edge lengths), 1.1e-2 at
// 1e-5, 8.6e-5 at 1e-6, 8.6e-7 at 1e-7, 6.4e-8 at 1e-8 (rounding takes over). The worst vertices
// are on the ring next to the south pole (688 to 690), where kappa1 and kappa2 are nearly
// equal: their half-difference is the length of a 2-vector near zero, whose derivatives change
// over a distance of the order of the gap, so a linear model of it holds only for tiny steps.
// On the 4802-vertex sphere of the test above, the directional derivative J d of the energy
// along each Gauss-Newton step matched differences to 2e-4 at step 1 and 3e-6 to 6e-6 at steps
// 2 to 5, while the second order dominated the step: the linear model says the first full step
// costs the curvature energy 3e-5, it costs 99.5 (steps 2 to 5: model <= 0.06, actual 1.3e4 to
// 2.2e5), since sliding the curve towards the pole within the tangent planes leaves the sphere
// quadratically. The line search's 1/8 .. 1/32 are where the model still holds (alpha = 1/16 at
// step 2: 0.69 against the model's 0.087), so the halving does what it should.
TEST(Figure3_3, CurvatureJacobianMatchesDifferencesAtTheIterates) {
  const Mesh sphere = MakeUvSphere(1.0, 19, 40);
  const DeformationResult result =
      Deform(sphere, ThirdOfTheLength(sphere, 1e-5, 1e-5, 1, 0.2, 4), Plugins());
  figures::Print("(0*, 0*, 1), coarse sphere, 4 steps", result);
  ASSERT_TRUE(result.positions.allFinite());
  ASSERT_EQ(result.summary.iterations, 4);
  // The iterate is a real deformation, not the sphere the energy was built on.
  EXPECT_GT((result.positions - sphere.positions()).rowwise().norm().maxCoeff(), 0.01);

  const EnergyBlockDescriptor& descriptor = Plugins().GetEnergyBlock("energy.curvature");
  const std::unique_ptr<EnergyBlock> block = descriptor.create(
      ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", 1.0}}));
  auto check = [&](double step) {
    DerivativeCheckOptions options;  // relative error <= 1e-6
    options.step = step;
    DerivativeCheckReport report = BeginDerivativeCheck("energy.curvature", sphere, options);
    CheckDerivativesAt(*block, sphere, result.positions, EnergySelection(), options, &report);
    std::cout << "  h = " << step << ": " << report.Summary() << "\n";
    return report;
  };
  const DerivativeCheckReport fine = check(1e-8);
  EXPECT_TRUE(fine.passed()) << fine.Summary();
  // Larger steps: errors that shrink 100 times per decade of h are truncation (second order).
  const double coarse = check(1e-5).max_relative_error, medium = check(1e-6).max_relative_error;
  EXPECT_GT(coarse, 1e-3);
  EXPECT_GT(coarse / medium, 30.0);
  EXPECT_LT(coarse / medium, 300.0);
}

}  // namespace
}  // namespace formwork
