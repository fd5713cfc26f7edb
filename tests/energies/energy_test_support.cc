// SPDX-License-Identifier: MIT
// Shared fixtures of the energy-block tests (see energy_test_support.h).
#include "energy_test_support.h"

#include <ceres/gradient_checker.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <map>
#include <random>
#include <vector>

#include "formwork/generators.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace testing {

const EnergyBlockDescriptor& LoadEnergyBlock(const std::string& module, const std::string& id) {
  // One registry for the process; each module is loaded at most once (the loader never unloads).
  static PluginRegistry registry;
  static std::map<std::string, PluginLoadReport> reports;
  if (!reports.count(module)) {
    PluginLoadReport& report = reports[module];
    LoadPluginModule(registry, std::string(FORMWORK_PLUGIN_BUILD_DIR) + "/" + module + ".so",
                     report);
  }
  const EnergyBlockDescriptor* descriptor = registry.FindEnergyBlock(id);
  if (!descriptor) {
    ADD_FAILURE() << id << " not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << "/" << module
                  << ".so:\n"
                  << reports[module].FailureSummary();
    std::abort();
  }
  return *descriptor;
}

std::unique_ptr<EnergyBlock> MakeEnergyBlock(const EnergyBlockDescriptor& descriptor,
                                             const ParameterValues& values) {
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, values));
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

Mesh PerturbedIcosphere(int subdivisions, double amplitude, unsigned seed) {
  Mesh mesh = MakeIcosphere(1.0, subdivisions);
  mesh.SetPositions(mesh.positions() + RandomDisplacement(mesh.num_vertices(), amplitude, seed));
  return mesh;
}

Mesh PerturbedTorus(double amplitude, unsigned seed) {
  Mesh mesh = MakeTorus(1.0, 0.4, 16, 8);
  mesh.SetPositions(mesh.positions() + RandomDisplacement(mesh.num_vertices(), amplitude, seed));
  return mesh;
}

Eigen::Matrix3d RandomRotation(unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(generator), normal(generator), normal(generator), normal(generator));
  return q.normalized().toRotationMatrix();
}

Positions RandomDeformation(const Mesh& mesh, double amplitude, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> stretch(0.7, 1.5);
  const Eigen::Vector3d s(stretch(generator), stretch(generator), stretch(generator));
  const Eigen::Matrix3d linear = RandomRotation(seed + 1000) * s.asDiagonal() *
                                 RandomRotation(seed + 2000);
  const Positions p = mesh.positions();
  Positions deformed = p * linear.transpose();
  return deformed + RandomDisplacement(mesh.num_vertices(), amplitude, seed + 3000);
}

Positions Similarity(const Positions& positions, double scale, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation) {
  Positions result = scale * positions * rotation.transpose();
  return result.rowwise() + translation.transpose();
}

Mesh Scaled(const Mesh& mesh, double scale) {
  Mesh scaled = mesh;
  scaled.SetPositions(mesh.positions() * scale);
  return scaled;
}

EnergyContext MakeContext(const Mesh* reference, double* positions) {
  EnergyContext context;
  context.reference = reference;
  context.positions = positions;
  return context;
}

EnergyEvaluation EvaluateEnergy(const EnergyBlock& block, const Mesh& reference,
                                Positions deformed, const Eigen::VectorXd* vertex_weights) {
  ceres::Problem problem;
  EnergyContext context = MakeContext(&reference, deformed.data());
  context.vertex_weights = vertex_weights;
  EnergyEvaluation result;
  result.blocks = block.AddResiduals(context, &problem);
  EXPECT_EQ(result.blocks, problem.NumResidualBlocks());
  if (problem.NumResidualBlocks() == 0) {
    result.ok = true;
    return result;
  }
  double cost = 0;  // Ceres reports 1/2 sum |r|^2
  result.ok = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  result.energy = 2 * cost;
  return result;
}

JacobianCheck CheckJacobians(const EnergyBlock& block, const Mesh& reference, Positions deformed,
                             double relative_precision) {
  ceres::Problem problem;
  const EnergyContext context = MakeContext(&reference, deformed.data());
  block.AddResiduals(context, &problem);
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem.GetResidualBlocks(&residual_blocks);
  ceres::NumericDiffOptions options;
  // Ridders' first step is this fraction of |x|. The default 1e-2 is a step of ~0.01 on meshes
  // of unit size, comparable to a tenth of an edge, where the 1/A' terms are far from
  // polynomial and the extrapolation stops early with errors up to 1e-1 on correct Jacobians
  // (checked against plain central differences). Starting at 1e-4 of |x| the estimates agree
  // with the analytic Jacobians to about 1e-10.
  options.ridders_relative_initial_step_size = 1e-4;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  JacobianCheck check;
  for (ceres::ResidualBlockId id : residual_blocks) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
    std::vector<double*> parameter_blocks;
    problem.GetParameterBlocksForResidualBlock(id, &parameter_blocks);
    std::vector<const double*> parameters(parameter_blocks.begin(), parameter_blocks.end());
    ceres::GradientChecker checker(cost, no_manifolds, options);
    ceres::GradientChecker::ProbeResults results;
    const bool passed = checker.Probe(parameters.data(), relative_precision, &results);
    ++check.blocks;
    if (!passed) {
      if (check.failed == 0) check.first_error_log = results.error_log;
      ++check.failed;
    }
    if (results.return_value) {
      check.max_relative_error = std::max(check.max_relative_error, results.maximum_relative_error);
    }
  }
  return check;
}

}  // namespace testing
}  // namespace formwork
