// SPDX-License-Identifier: MIT
// energy.areal (thesis eqs. 3.8 and 3.10), loaded from the build tree's plugin folder: analytic
// Jacobian against finite differences on random meshes and deformations, the value against
// (3.10) computed here from the triangles, zero residuals at the rest shape, scale invariance
// (3.3.3), rotation invariance and sensitivity to scaling the deformed mesh only, and the
// rejection of collapsed triangles that the solver's line search relies on.
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <iostream>
#include <limits>

#include "energy_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using testing::EvaluateEnergy;

const EnergyBlockDescriptor& Areal() {
  return testing::LoadEnergyBlock("energy_areal", "energy.areal");
}

std::unique_ptr<EnergyBlock> MakeAreal(double weight) {
  return testing::MakeEnergyBlock(Areal(), {{"weight", weight}});
}

// E_areal_M of (3.10), computed here from the triangles independently of the plugin and of
// geometry.cc: 1 / A_M sum_f A_f (A_f / A'_f + A'_f / A_f). With per-vertex weights, face f's
// term is multiplied by the mean weight of its vertices, and the result is the weighted sum of
// E_areal_f - 2 (what the residuals add up to).
double Equation310(const Mesh& reference, const Positions& deformed) {
  const Positions p = reference.positions();
  const FaceIndices f = reference.faces();
  double total_area = 0, weighted_sum = 0;
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::Vector3d a = p.row(f(i, 0)), b = p.row(f(i, 1)), c = p.row(f(i, 2));
    const Eigen::Vector3d a2 = deformed.row(f(i, 0)), b2 = deformed.row(f(i, 1)),
                          c2 = deformed.row(f(i, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double deformed_area = 0.5 * (b2 - a2).cross(c2 - a2).norm();
    total_area += area;
    weighted_sum += area * (area / deformed_area + deformed_area / area);
  }
  return weighted_sum / total_area;
}

double WeightedExcess310(const Mesh& reference, const Positions& deformed,
                         const Eigen::VectorXd& vertex_weights) {
  const Positions p = reference.positions();
  const FaceIndices f = reference.faces();
  double total_area = 0, weighted_sum = 0;
  for (int i = 0; i < f.rows(); ++i) {
    const double area = 0.5 * (p.row(f(i, 1)) - p.row(f(i, 0)))
                                  .cross(p.row(f(i, 2)) - p.row(f(i, 0))).norm();
    const double deformed_area = 0.5 * (deformed.row(f(i, 1)) - deformed.row(f(i, 0)))
                                           .cross(deformed.row(f(i, 2)) - deformed.row(f(i, 0)))
                                           .norm();
    const double mean_weight =
        (vertex_weights[f(i, 0)] + vertex_weights[f(i, 1)] + vertex_weights[f(i, 2)]) / 3;
    total_area += area;
    weighted_sum += mean_weight * area * (area / deformed_area + deformed_area / area - 2);
  }
  return weighted_sum / total_area;
}

TEST(EnergyAreal, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Areal();
  EXPECT_EQ(descriptor.id, "energy.areal");
  EXPECT_FALSE(descriptor.label.empty());
  EXPECT_NE(descriptor.description.find("3.8"), std::string::npos);
  EXPECT_NE(descriptor.description.find("3.10"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  const ParameterSpec& weight = descriptor.parameters[0];
  EXPECT_EQ(weight.name, "weight");
  EXPECT_EQ(weight.type, ParameterType::kDouble);
  EXPECT_EQ(std::get<double>(weight.default_value), 1.0);
  ASSERT_TRUE(weight.minimum.has_value());
  EXPECT_EQ(*weight.minimum, 0.0);
  EXPECT_THROW(ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", -1.0}}), Error);
}

TEST(EnergyAreal, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh meshes[] = {testing::PerturbedIcosphere(2, 0.03, 11),
                         testing::PerturbedTorus(0.03, 12)};
  const char* names[] = {"icosphere", "torus"};
  for (int m = 0; m < 2; ++m) {
    for (unsigned seed : {1u, 2u}) {
      const Positions deformed = testing::RandomDeformation(meshes[m], 0.03, seed);
      const testing::JacobianCheck check =
          testing::CheckJacobians(*MakeAreal(0.7), meshes[m], deformed, 1e-6);
      std::cout << "energy.areal Jacobian on " << names[m] << " (seed " << seed << "): "
                << check.blocks << " blocks, max relative error " << check.max_relative_error
                << "\n";
      RecordProperty(std::string("max_relative_error_") + names[m] + std::to_string(seed),
                     std::to_string(check.max_relative_error));
      EXPECT_EQ(check.blocks, meshes[m].num_faces());
      EXPECT_EQ(check.failed, 0) << check.first_error_log;
      EXPECT_LE(check.max_relative_error, 1e-6);
    }
  }
}

TEST(EnergyAreal, ZeroAtTheRestShape) {
  const Mesh mesh = testing::PerturbedIcosphere(2, 0.03, 3);
  const testing::EnergyEvaluation rest = EvaluateEnergy(*MakeAreal(1.0), mesh, mesh.positions());
  ASSERT_TRUE(rest.ok);
  EXPECT_EQ(rest.blocks, mesh.num_faces());
  // The residual drops the constant minimum 2 of (3.8): sum r^2 = k (E_areal_M - 2).
  std::cout << "energy.areal at the identity: sum r^2 = " << rest.energy
            << ", E_areal_M (3.10) = " << Equation310(mesh, mesh.positions()) << "\n";
  EXPECT_LE(rest.energy, 1e-28);
  EXPECT_NEAR(Equation310(mesh, mesh.positions()), 2.0, 1e-14);
  // A rotated and translated copy has the same areas: still zero.
  const Positions moved = testing::Similarity(mesh.positions(), 1.0, testing::RandomRotation(4),
                                              Eigen::Vector3d(0.3, -2, 5));
  EXPECT_LE(EvaluateEnergy(*MakeAreal(1.0), mesh, moved).energy, 1e-26);
}

TEST(EnergyAreal, MatchesEquation310) {
  for (unsigned seed : {5u, 6u, 7u}) {
    const Mesh mesh = testing::PerturbedTorus(0.03, seed);
    const Positions deformed = testing::RandomDeformation(mesh, 0.03, seed);
    const double weight = 0.6;
    const testing::EnergyEvaluation result = EvaluateEnergy(*MakeAreal(weight), mesh, deformed);
    ASSERT_TRUE(result.ok);
    const double expected = weight * (Equation310(mesh, deformed) - 2.0);
    std::cout << "energy.areal random deformation (seed " << seed
              << "): sum r^2 = " << result.energy
              << ", k (E_areal_M - 2) from (3.10) = " << expected << "\n";
    EXPECT_GT(expected, 1e-3);
    EXPECT_NEAR(result.energy, expected, 1e-10 * expected);
  }
  // The default weight is 1.
  const Mesh mesh = testing::PerturbedIcosphere(1, 0.02, 8);
  const Positions deformed = testing::RandomDeformation(mesh, 0.02, 9);
  const double expected = Equation310(mesh, deformed) - 2.0;
  EXPECT_NEAR(EvaluateEnergy(*testing::MakeEnergyBlock(Areal(), {}), mesh, deformed).energy,
              expected, 1e-10 * expected);
}

TEST(EnergyAreal, ScaleInvariant) {
  // 3.3.3 (iii): A_f / A_M and A'_f / A_f are unchanged when both meshes are scaled together.
  const Mesh mesh = testing::PerturbedIcosphere(2, 0.03, 21);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 22);
  const double energy = EvaluateEnergy(*MakeAreal(1.0), mesh, deformed).energy;
  ASSERT_GT(energy, 1e-3);
  for (double scale : {1e-3, 1e3}) {
    const testing::EnergyEvaluation scaled =
        EvaluateEnergy(*MakeAreal(1.0), testing::Scaled(mesh, scale), deformed * scale);
    ASSERT_TRUE(scaled.ok);
    std::cout << "energy.areal scale " << scale << ": " << scaled.energy << " (unscaled " << energy
              << ", relative change " << std::abs(scaled.energy - energy) / energy << ")\n";
    EXPECT_NEAR(scaled.energy, energy, 1e-9 * energy) << "scale " << scale;
  }
}

TEST(EnergyAreal, InvariantUnderRotationNotUnderScalingOfTheDeformedMesh) {
  const Mesh mesh = testing::PerturbedTorus(0.03, 31);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 32);
  const double energy = EvaluateEnergy(*MakeAreal(1.0), mesh, deformed).energy;
  const Positions rotated = testing::Similarity(deformed, 1.0, testing::RandomRotation(33),
                                                Eigen::Vector3d(1, 2, 3));
  const double rotated_energy = EvaluateEnergy(*MakeAreal(1.0), mesh, rotated).energy;
  std::cout << "energy.areal rotated deformed mesh: " << rotated_energy << " (before " << energy
            << ")\n";
  EXPECT_NEAR(rotated_energy, energy, 1e-10 * energy);

  // Scaling the deformed rest shape by s multiplies every area by s^2: each face has
  // r^2 = k A_f / A_M (s - 1/s)^2, so the sum is k (s - 1/s)^2.
  for (double s : {0.5, 1.1, 3.0}) {
    const double scaled = EvaluateEnergy(*MakeAreal(0.8), mesh, mesh.positions() * s).energy;
    const double expected = 0.8 * (s - 1 / s) * (s - 1 / s);
    std::cout << "energy.areal deformed mesh scaled by " << s << ": " << scaled
              << " (expected k (s - 1/s)^2 = " << expected << ")\n";
    EXPECT_NEAR(scaled, expected, 1e-12 * expected);
  }
}

TEST(EnergyAreal, CollapsedTriangleIsRejected) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  const FaceIndices faces = grid.faces();
  const Positions rest = grid.positions();
  // Move face 0's first vertex onto the line through the other two: A' = 0.
  Positions collapsed = rest;
  const Eigen::RowVector3d b = rest.row(faces(0, 1)), c = rest.row(faces(0, 2));
  collapsed.row(faces(0, 0)) = 0.5 * (b + c);
  EXPECT_FALSE(EvaluateEnergy(*MakeAreal(1.0), grid, collapsed).ok);

  // On the straight path from the rest shape through the collapse to the flipped triangle, the
  // energy grows without bound before A' reaches 0: a line search cannot step across.
  const Eigen::RowVector3d a = rest.row(faces(0, 0));
  const Eigen::RowVector3d flipped = a + 2.0 * (0.5 * (b + c) - a);
  double previous = 0;
  for (double t : {0.0, 0.25, 0.4, 0.45, 0.49, 0.499}) {
    Positions moved = rest;
    moved.row(faces(0, 0)) = a + t * (flipped - a);
    const testing::EnergyEvaluation result = EvaluateEnergy(*MakeAreal(1.0), grid, moved);
    ASSERT_TRUE(result.ok) << "t = " << t;
    EXPECT_GE(result.energy, previous) << "t = " << t;
    previous = result.energy;
  }
  std::cout << "energy.areal one triangle at 0.2% of its area: " << previous << "\n";
  EXPECT_GT(previous, 10.0);

  // Non-finite positions are rejected too, not turned into a NaN energy.
  Positions broken = rest;
  broken(faces(0, 0), 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(EvaluateEnergy(*MakeAreal(1.0), grid, broken).ok);
}

TEST(EnergyAreal, PerVertexWeightsScaleFacesByTheirMean) {
  const Mesh mesh = testing::PerturbedTorus(0.03, 41);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 42);
  auto block = MakeAreal(0.5);
  const double unweighted = EvaluateEnergy(*block, mesh, deformed).energy;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.num_vertices());
  EXPECT_NEAR(EvaluateEnergy(*block, mesh, deformed, &ones).energy, unweighted, 1e-12 * unweighted);
  // Weights 0 on the lower half of the torus (z < 0), random in [0, 3] elsewhere.
  Eigen::VectorXd weights =
      testing::RandomDisplacement(mesh.num_vertices(), 1.5, 43).col(0).array() + 1.5;
  int zero_faces = 0;
  const Positions rest = mesh.positions();
  const FaceIndices faces = mesh.faces();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (rest(v, 2) < 0) weights[v] = 0;
  }
  for (int f = 0; f < faces.rows(); ++f) {
    if (weights[faces(f, 0)] + weights[faces(f, 1)] + weights[faces(f, 2)] == 0) ++zero_faces;
  }
  const testing::EnergyEvaluation weighted = EvaluateEnergy(*block, mesh, deformed, &weights);
  const double expected = 0.5 * WeightedExcess310(mesh, deformed, weights);
  std::cout << "energy.areal with per-vertex weights: " << weighted.energy << " (expected "
            << expected << "), " << weighted.blocks << " blocks, " << zero_faces
            << " faces of weight 0 skipped\n";
  ASSERT_GT(zero_faces, 0);
  EXPECT_EQ(weighted.blocks, mesh.num_faces() - zero_faces);
  EXPECT_NEAR(weighted.energy, expected, 1e-10 * expected);
  // Bad weights are errors, raised before any residual is added.
  Positions positions = deformed;
  const Eigen::VectorXd short_weights = Eigen::VectorXd::Ones(3);
  const Eigen::VectorXd negative = [&ones] {
    Eigen::VectorXd w = ones;
    w[5] = -1;
    return w;
  }();
  for (const Eigen::VectorXd* bad : {&short_weights, &negative}) {
    ceres::Problem problem;
    EnergyContext context = testing::MakeContext(&mesh, positions.data());
    context.vertex_weights = bad;
    EXPECT_THROW(block->AddResiduals(context, &problem), Error);
    EXPECT_EQ(problem.NumResidualBlocks(), 0);
  }
}

TEST(EnergyAreal, ZeroWeightAndIncompleteContext) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  EXPECT_EQ(EvaluateEnergy(*MakeAreal(0.0), grid, grid.positions()).blocks, 0);
  Positions positions = grid.positions();
  ceres::Problem problem;
  auto block = MakeAreal(1.0);
  EXPECT_THROW(block->AddResiduals(testing::MakeContext(nullptr, positions.data()), &problem),
               Error);
  EXPECT_THROW(block->AddResiduals(testing::MakeContext(&grid, nullptr), &problem), Error);
  EXPECT_THROW(block->AddResiduals(testing::MakeContext(&grid, positions.data()), nullptr), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

}  // namespace
}  // namespace formwork
