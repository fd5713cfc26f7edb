// SPDX-License-Identifier: MIT
// EnergyProblem: every residual block belongs to exactly one term, the per-term energies add
// up to the problem's F, terms without residual blocks have no group, fixed vertices are
// constant blocks, and out-of-range vertices are refused.
#include "formwork/energy_problem.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/plugin_loader.h"
#include "formwork/selection.h"
#include "build_tree_plugins.h"

namespace formwork {
namespace {

const PluginRegistry& Plugins() { return testing::BuildTreePlugins(); }

std::unique_ptr<EnergyBlock> Block(const std::string& id, double weight) {
  return testing::MakeBuildTreeEnergyBlock(id, {{"weight", weight}});
}

TEST(EnergyProblem, TermsPartitionTheResidualBlocksAndTheirEnergiesAddUp) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  Positions x = sphere.positions();
  x.col(0) *= 1.3;  // away from the rest shape, so every term has energy
  const SurfacePath equator = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  EnergySelection length;
  length.path = &equator;
  length.target = 0.5 * equator.Length(sphere);

  EnergyProblem problem(sphere, x.data(), nullptr, 2);
  problem.Add("conformal", Block("energy.conformal", 0.7), {});
  problem.Add("unused", Block("energy.length", 0.0), length);  // weight 0: no residual blocks
  const EnergyTerm& term = problem.Add("length", Block("energy.length", 2.0), length);
  EXPECT_EQ(term.name, "length");
  EXPECT_EQ(term.context.positions, x.data());
  EXPECT_EQ(term.context.selection.path, &equator);
  EXPECT_EQ(term.residual_blocks.size(), 1u);

  std::vector<ceres::ResidualBlockId> all;
  problem.problem().GetResidualBlocks(&all);
  std::set<ceres::ResidualBlockId> seen;
  for (const auto& t : problem.terms()) {
    for (ceres::ResidualBlockId id : t->residual_blocks) EXPECT_TRUE(seen.insert(id).second) << t->name;
  }
  EXPECT_EQ(seen, std::set<ceres::ResidualBlockId>(all.begin(), all.end()));

  const std::vector<NamedResidualGroup> groups = problem.Groups();
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].name, "conformal");
  EXPECT_EQ(groups[1].name, "length");

  const auto energies = problem.TermEnergies(2);
  ASSERT_EQ(energies.size(), 3u);
  EXPECT_EQ(energies[1].first, "unused");
  EXPECT_EQ(energies[1].second, 0.0);
  double cost = 0;
  problem.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  EXPECT_NEAR(energies[0].second + energies[2].second, 2 * cost, 1e-12 * cost);
  // eq. 3.16 on an unchanged-length path: x was stretched, so compare with the measured length.
  const double l = *term.block->Measure(term.context);
  const double rest = equator.Length(sphere);
  EXPECT_NEAR(energies[2].second, 2.0 * (l - length.target) * (l - length.target) / (rest * rest), 1e-12);
}

TEST(EnergyProblem, FixedVerticesAreConstantBlocks) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  Positions x = sphere.positions();
  EnergyProblem problem(sphere, x.data(), nullptr, 1);
  problem.Add("conformal", Block("energy.conformal", 1.0), {});
  problem.SetConstant(3);
  EXPECT_TRUE(problem.problem().IsParameterBlockConstant(x.data() + 9));
  EXPECT_FALSE(problem.problem().IsParameterBlockConstant(x.data() + 12));
  EXPECT_THROW(problem.SetConstant(sphere.num_vertices()), Error);
  EXPECT_THROW(problem.SetConstant(-1), Error);
}

}  // namespace
}  // namespace formwork
