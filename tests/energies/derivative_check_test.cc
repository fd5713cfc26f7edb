// SPDX-License-Identifier: MIT
// The shipped derivative checker (formwork/derivative_check.h): a block with a correct Jacobian
// passes, the same block with its Jacobian scaled by 1.1 fails with the block and the worst
// entry named, a block whose cost function rejects the point fails as not evaluated, and the
// built-in metric energies pass at random configurations.
#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <memory>

#include "energy_test_support.h"
#include "formwork/derivative_check.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"

namespace formwork {
namespace {

// r = |p_a - p_b| - rest per edge, with an analytic Jacobian multiplied by `jacobian_scale`
// (1 is correct) and, if `reject` is set, an Evaluate that fails.
class EdgeCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  EdgeCost(double rest, double jacobian_scale, bool reject)
      : rest_(rest), jacobian_scale_(jacobian_scale), reject_(reject) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (reject_) return false;
    const Eigen::Map<const Eigen::Vector3d> a(parameters[0]), b(parameters[1]);
    const Eigen::Vector3d d = a - b;
    const double length = d.norm();
    residuals[0] = length - rest_;
    if (jacobians) {
      const Eigen::Vector3d g = jacobian_scale_ * d / length;
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = g;
      if (jacobians[1]) Eigen::Map<Eigen::Vector3d>{jacobians[1]} = -g;
    }
    return true;
  }

 private:
  double rest_, jacobian_scale_;
  bool reject_;
};

class EdgeEnergy final : public EnergyBlock {
 public:
  EdgeEnergy(double jacobian_scale, bool reject) : jacobian_scale_(jacobian_scale), reject_(reject) {}
  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    const Mesh& mesh = *context.reference;
    const Positions p = mesh.positions();
    const FaceIndices faces = mesh.faces();
    int added = 0;
    for (int f = 0; f < faces.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int a = faces(f, k), b = faces(f, (k + 1) % 3);
        if (a > b) continue;  // each interior edge once (the other face has it as b, a)
        problem->AddResidualBlock(new EdgeCost((p.row(a) - p.row(b)).norm(), jacobian_scale_, reject_), nullptr,
                                  context.positions + 3 * a, context.positions + 3 * b);
        ++added;
      }
    }
    return added;
  }

 private:
  double jacobian_scale_;
  bool reject_;
};

class NoResiduals final : public EnergyBlock {
 public:
  int AddResiduals(const EnergyContext&, ceres::Problem*) const override { return 0; }
};

TEST(DerivativeCheck, CorrectJacobianPasses) {
  const Mesh mesh = MakeIcosphere(1.0, 1);
  DerivativeCheckOptions options;
  options.num_configurations = 4;
  const DerivativeCheckReport report = CheckDerivatives("test.edge", EdgeEnergy(1.0, false), mesh, {}, options);
  EXPECT_TRUE(report.passed()) << report.Summary();
  EXPECT_EQ(report.num_configurations, 4);
  EXPECT_GT(report.num_residual_blocks, 0);
  EXPECT_EQ(report.num_checked, 4 * report.num_residual_blocks);
  EXPECT_EQ(static_cast<int>(report.blocks.size()), report.num_checked);
  EXPECT_LT(report.max_relative_error, 1e-8);
  EXPECT_GT(report.max_relative_error, 0);  // finite differences are never exact
  EXPECT_NEAR(report.scale, EdgeLengths(mesh).mean(), 1e-15);
  EXPECT_NE(report.Summary().find("test.edge: passed, 4 configurations"), std::string::npos) << report.Summary();
}

TEST(DerivativeCheck, JacobianScaledBy1Point1FailsNamingTheBlockAndTheEntry) {
  const Mesh mesh = MakeIcosphere(1.0, 1);
  const DerivativeCheckReport report = CheckDerivatives("test.scaled_jacobian", EdgeEnergy(1.1, false), mesh);
  EXPECT_FALSE(report.passed());
  EXPECT_EQ(report.num_failed, report.num_checked);  // every block is 10% off
  // |1.1 g - g| / (1.1 |g|) = 0.1 / 1.1 for the largest entry.
  EXPECT_NEAR(report.max_relative_error, 0.1 / 1.1, 1e-6);
  const std::string summary = report.Summary();
  EXPECT_EQ(summary.rfind("test.scaled_jacobian: FAILED", 0), 0u) << summary;
  EXPECT_NE(summary.find("residual block"), std::string::npos) << summary;
  EXPECT_NE(summary.find("vertex"), std::string::npos) << summary;
  const std::vector<ResidualBlockCheck> failures = report.failures();
  ASSERT_FALSE(failures.empty());
  const ResidualBlockCheck& first = failures.front();
  EXPECT_TRUE(first.evaluated);
  EXPECT_EQ(first.worst_residual, 0);
  EXPECT_GE(first.worst_vertex, 0);
  EXPECT_LT(first.worst_vertex, mesh.num_vertices());
  EXPECT_NEAR(first.worst_analytic, 1.1 * first.worst_finite_difference, 1e-6);
}

TEST(DerivativeCheck, SmallErrorsPassOrFailByTheTolerance) {
  const Mesh mesh = MakeIcosphere(1.0, 1);
  DerivativeCheckOptions options;
  options.tolerance = 1e-3;
  EXPECT_FALSE(CheckDerivatives("test.edge", EdgeEnergy(1.01, false), mesh, {}, options).passed());
  options.tolerance = 1e-1;
  EXPECT_TRUE(CheckDerivatives("test.edge", EdgeEnergy(1.01, false), mesh, {}, options).passed());
}

TEST(DerivativeCheck, RejectedPointFailsAsNotEvaluated) {
  const Mesh mesh = MakeIcosphere(1.0, 0);
  const DerivativeCheckReport report = CheckDerivatives("test.reject", EdgeEnergy(1.0, true), mesh);
  EXPECT_FALSE(report.passed());
  ASSERT_FALSE(report.blocks.empty());
  EXPECT_FALSE(report.blocks.front().evaluated);
  EXPECT_NE(report.Summary().find("Evaluate returned false"), std::string::npos) << report.Summary();
}

TEST(DerivativeCheck, NothingToCheckDoesNotPass) {
  const DerivativeCheckReport report = CheckDerivatives("test.empty", NoResiduals(), MakeIcosphere(1.0, 0));
  EXPECT_FALSE(report.passed());
  EXPECT_NE(report.Summary().find("no residual blocks"), std::string::npos) << report.Summary();
}

TEST(DerivativeCheck, ConfigurationsAreSeededAndScaleWithTheMesh) {
  const Mesh mesh = MakeIcosphere(1.0, 1);
  DerivativeCheckOptions options;
  const DerivativeCheckReport a = CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options);
  const DerivativeCheckReport b = CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options);
  EXPECT_EQ(a.max_relative_error, b.max_relative_error);
  options.seed = 7;
  const DerivativeCheckReport c = CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options);
  EXPECT_NE(a.max_relative_error, c.max_relative_error);
  // A mesh in millimetres: steps and displacements follow the scale, relative errors stay small.
  const DerivativeCheckReport small =
      CheckDerivatives("e", EdgeEnergy(1.0, false), testing::Scaled(mesh, 1e-3), {}, options);
  EXPECT_TRUE(small.passed()) << small.Summary();
  EXPECT_NEAR(small.scale, 1e-3 * c.scale, 1e-15);
}

TEST(DerivativeCheck, InvalidOptionsThrow) {
  const Mesh mesh = MakeIcosphere(1.0, 0);
  DerivativeCheckOptions options;
  options.num_configurations = 0;
  EXPECT_THROW(CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options), Error);
  options = {};
  options.step = 0;
  EXPECT_THROW(CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options), Error);
  options = {};
  options.tolerance = -1;
  EXPECT_THROW(CheckDerivatives("e", EdgeEnergy(1.0, false), mesh, {}, options), Error);
}

TEST(DerivativeCheck, BuiltInMetricEnergiesPass) {
  const Mesh mesh = testing::PerturbedIcosphere(2, 0.05, 3);
  for (const char* id : {"energy.areal", "energy.conformal"}) {
    const std::string module = std::string(id) == "energy.areal" ? "energy_areal" : "energy_conformal";
    const EnergyBlockDescriptor& descriptor = testing::LoadEnergyBlock(module, id);
    const DerivativeCheckReport report = CheckDerivatives(descriptor, {}, mesh);
    EXPECT_TRUE(report.passed()) << report.Summary();
    EXPECT_EQ(report.energy, id);
  }
}

}  // namespace
}  // namespace formwork
