// SPDX-License-Identifier: MIT
// Shared fixtures of the energy-block tests (see energy_test_support.h).
#include "energy_test_support.h"

#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <map>
#include <random>
#include <vector>

#include "formwork/derivative_check.h"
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
  // The shipped checker (formwork/derivative_check.h), at the test's own deformation.
  DerivativeCheckOptions options;
  options.tolerance = relative_precision;
  DerivativeCheckReport report = BeginDerivativeCheck("energy block", reference, options);
  CheckDerivativesAt(block, reference, deformed, EnergySelection(), options, &report);
  JacobianCheck check;
  check.blocks = report.num_checked;
  check.failed = report.num_failed;
  check.max_relative_error = report.max_relative_error;
  if (!report.passed()) check.first_error_log = report.Summary();
  return check;
}

}  // namespace testing
}  // namespace formwork
