// SPDX-License-Identifier: MIT
// energy.position (thesis eq. 3.19), loaded from the build tree's plugin folder: analytic
// Jacobian against finite differences, the value on a plane grid of known area, targets,
// zero-area vertices, and the scale invariance the thesis claims for the normalized energy.
#include <ceres/gradient_checker.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace {

const EnergyBlockDescriptor& Position() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const EnergyBlockDescriptor* descriptor = registry.FindEnergyBlock("energy.position");
  if (!descriptor) {
    ADD_FAILURE() << "energy.position not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  return *descriptor;
}

std::unique_ptr<EnergyBlock> MakeBlock(double weight) {
  const EnergyBlockDescriptor& descriptor = Position();
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", weight}}));
}

struct Evaluation {
  double energy = 0;  // sum of squared residuals = k E_pos
  int blocks = 0;
};

Evaluation Evaluate(const Mesh& reference, Positions deformed, double weight,
                    const Positions* targets = nullptr) {
  ceres::Problem problem;
  EnergyContext context;
  context.reference = &reference;
  context.positions = deformed.data();
  context.targets = targets ? targets->data() : nullptr;
  Evaluation result;
  result.blocks = MakeBlock(weight)->AddResiduals(context, &problem);
  EXPECT_EQ(result.blocks, problem.NumResidualBlocks());
  double cost = 0;  // ceres reports 1/2 sum |r|^2
  if (problem.NumResidualBlocks() > 0) {
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  }
  result.energy = 2 * cost;
  return result;
}

// The parts of eq. (3.19) computed here from the triangles, independently of the plugin and of
// geometry.cc: sum_i A_vi |v'_i - vhat_i|^2 and A_M.
struct Equation319 {
  double weighted_sum = 0;
  double total_area = 0;
  double Energy(double weight) const { return weight * weighted_sum / (total_area * total_area); }
};

Equation319 Terms(const Mesh& mesh, const Positions& deformed, const Positions& targets) {
  const Positions p = mesh.positions();
  const FaceIndices f = mesh.faces();
  Eigen::VectorXd vertex_area = Eigen::VectorXd::Zero(mesh.num_vertices());
  Equation319 terms;
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::Vector3d a = p.row(f(i, 0)), b = p.row(f(i, 1)), c = p.row(f(i, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    terms.total_area += area;
    for (int k = 0; k < 3; ++k) vertex_area[f(i, k)] += area / 3;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    terms.weighted_sum += vertex_area[v] * (deformed.row(v) - targets.row(v)).squaredNorm();
  }
  return terms;
}

double ReferenceEnergy(const Mesh& mesh, const Positions& deformed, const Positions& targets,
                       double weight) {
  return Terms(mesh, deformed, targets).Energy(weight);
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

TEST(EnergyPosition, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Position();
  EXPECT_EQ(descriptor.id, "energy.position");
  EXPECT_FALSE(descriptor.label.empty());
  EXPECT_NE(descriptor.description.find("3.19"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  const ParameterSpec& weight = descriptor.parameters[0];
  EXPECT_EQ(weight.name, "weight");
  EXPECT_EQ(weight.type, ParameterType::kDouble);
  EXPECT_EQ(std::get<double>(weight.default_value), 0.001);
  ASSERT_TRUE(weight.minimum.has_value());
  EXPECT_EQ(*weight.minimum, 0.0);
  EXPECT_EQ(weight.unit, "");
  EXPECT_FALSE(weight.tooltip.empty());
  EXPECT_THROW(ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", -1.0}}), Error);
}

TEST(EnergyPosition, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh reference = MakeIcosphere(0.5, 1);
  Positions deformed = reference.positions() + RandomDisplacement(reference.num_vertices(), 0.2, 1);
  ceres::Problem problem;
  EnergyContext context{&reference, deformed.data(), nullptr};
  const int blocks = MakeBlock(0.7)->AddResiduals(context, &problem);
  ASSERT_EQ(blocks, reference.num_vertices());
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem.GetResidualBlocks(&residual_blocks);
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  ceres::NumericDiffOptions options;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
    ASSERT_EQ(cost->num_residuals(), 3);
    ASSERT_EQ(cost->parameter_block_sizes(), std::vector<int32_t>{3});
    const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
    ceres::GradientChecker checker(cost, no_manifolds, options);
    for (int trial = 0; trial < 3; ++trial) {
      double point[3] = {uniform(generator), uniform(generator), uniform(generator)};
      const double* parameters[] = {point};
      ceres::GradientChecker::ProbeResults results;
      EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
      // Residuals are not all zero at a random point, so the check compared something.
      EXPECT_GT(results.residuals.norm(), 0);
      EXPECT_GT(results.jacobians[0].norm(), 0);
    }
  }
}

TEST(EnergyPosition, TranslatedPlaneGridHasKnownEnergy) {
  // 2 x 3 grid: A_M = 6, and the barycentric areas sum to A_M, so a uniform translation d
  // gives k / A_M^2 * A_M |d|^2 = k |d|^2 / A_M.
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Eigen::RowVector3d d(0.1, -0.2, 0.3);
  const Positions deformed = grid.positions().rowwise() + d;
  const double weight = 0.5;
  const Evaluation result = Evaluate(grid, deformed, weight);
  EXPECT_EQ(result.blocks, grid.num_vertices());
  EXPECT_NEAR(result.energy, weight * d.squaredNorm() / 6.0, 1e-14);
}

TEST(EnergyPosition, MatchesEquation319ForAnyDisplacement) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Positions deformed = grid.positions() + RandomDisplacement(grid.num_vertices(), 0.3, 2);
  const double expected = ReferenceEnergy(grid, deformed, grid.positions(), 0.001);
  EXPECT_GT(expected, 0);
  EXPECT_NEAR(Evaluate(grid, deformed, 0.001).energy, expected, 1e-12 * expected);
  // Default weight 0.001 through ResolveParameters without "weight".
  const EnergyBlockDescriptor& descriptor = Position();
  Positions positions = deformed;
  ceres::Problem problem;
  EnergyContext context{&grid, positions.data(), nullptr};
  descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {}))
      ->AddResiduals(context, &problem);
  double cost = 0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  EXPECT_NEAR(2 * cost, expected, 1e-12 * expected);
}

TEST(EnergyPosition, UsesGivenTargets) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  const Positions targets = sphere.positions() * 1.5;
  EXPECT_NEAR(Evaluate(sphere, targets, 1.0, &targets).energy, 0.0, 1e-24);
  const Positions deformed = sphere.positions();
  const double expected = ReferenceEnergy(sphere, deformed, targets, 1.0);
  EXPECT_NEAR(Evaluate(sphere, deformed, 1.0, &targets).energy, expected, 1e-12 * expected);
  EXPECT_NEAR(Evaluate(sphere, deformed, 1.0).energy, 0.0, 1e-24) << "no targets: rest positions";
}

TEST(EnergyPosition, ScaleInvariant) {
  // Eq. (3.19): A_vi ~ s^2, |v' - vhat|^2 ~ s^2, A_M^2 ~ s^4, so E_pos does not change when
  // the mesh and the displacement are scaled together.
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.05, 3);
  const double energy = Evaluate(sphere, sphere.positions() + displacement, 1.0).energy;
  ASSERT_GT(energy, 0);
  for (double scale : {1e-3, 1e3}) {
    Mesh scaled = sphere;
    scaled.SetPositions(sphere.positions() * scale);
    const Positions deformed = (sphere.positions() + displacement) * scale;
    const double scaled_energy = Evaluate(scaled, deformed, 1.0).energy;
    EXPECT_NEAR(scaled_energy, energy, 1e-9 * energy) << "scale " << scale;
    // Without the 1 / A_M^2 normalization the sum would change by scale^4: the test can tell.
    const double unnormalized_ratio =
        Terms(scaled, deformed, scaled.positions()).weighted_sum /
        Terms(sphere, sphere.positions() + displacement, sphere.positions()).weighted_sum;
    EXPECT_NEAR(unnormalized_ratio, std::pow(scale, 4), 1e-6 * std::pow(scale, 4));
  }
}

TEST(EnergyPosition, ZeroAreaVerticesGetNoResidual) {
  Positions positions(4, 3);
  positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5;  // vertex 3 is isolated
  FaceIndices faces(1, 3);
  faces << 0, 1, 2;
  const Mesh mesh = Mesh::FromArrays(positions, faces);
  Positions deformed = positions;
  deformed.row(3) += Eigen::RowVector3d(1, 1, 1);  // moving it costs nothing
  deformed.row(0) += Eigen::RowVector3d(0, 0, 0.1);
  const Evaluation result = Evaluate(mesh, deformed, 1.0);
  EXPECT_EQ(result.blocks, 3);
  // A_M = 1/2, A_v0 = 1/6: E = 1/6 * 0.01 / 0.25.
  EXPECT_NEAR(result.energy, (1.0 / 6.0) * 0.01 / 0.25, 1e-15);
  EXPECT_EQ(Evaluate(mesh, deformed, 0.0).blocks, 0) << "zero weight adds nothing";
}

TEST(EnergyPosition, RejectsIncompleteContext) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 1, 1);
  Positions positions = grid.positions();
  ceres::Problem problem;
  auto block = MakeBlock(1.0);
  EXPECT_THROW(block->AddResiduals(EnergyContext{nullptr, positions.data(), nullptr}, &problem), Error);
  EXPECT_THROW(block->AddResiduals(EnergyContext{&grid, nullptr, nullptr}, &problem), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

}  // namespace
}  // namespace formwork
