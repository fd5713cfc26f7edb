// SPDX-License-Identifier: MIT
// EnergyProblem: terms from energy blocks in one ceres::Problem with the shared per-evaluation
// cache, and the bookkeeping of which residual blocks belong to which term.
#include "formwork/energy_problem.h"

#include <cstdlib>

#include "formwork/error.h"
#include "solver_internal.h"

namespace formwork {
namespace {

// Shared per-evaluation quantities (normals, areas, curvature tensors) are computed once per
// evaluation point by the cache, which the problem runs before every evaluation.
ceres::Problem::Options ProblemOptions(EvaluationCache* cache) {
  ceres::Problem::Options options;
  options.evaluation_callback = cache;
  return options;
}

}  // namespace

EnergyProblem::EnergyProblem(const Mesh& reference, double* positions,
                             const Eigen::VectorXd* vertex_weights, int num_threads)
    : reference_(reference), positions_(positions), vertex_weights_(vertex_weights),
      cache_(std::make_unique<EvaluationCache>(num_threads)),
      use_cache_(std::getenv("FORMWORK_NO_EVALUATION_CACHE") == nullptr),
      problem_(ProblemOptions(cache_.get())) {}

const EnergyTerm& EnergyProblem::Add(const std::string& name, std::unique_ptr<EnergyBlock> block,
                                     const EnergySelection& selection, const double* targets) {
  auto term = std::make_unique<EnergyTerm>();
  term->name = name;
  term->block = std::move(block);
  term->context.reference = &reference_;
  term->context.positions = positions_;
  term->context.targets = targets;
  term->context.vertex_weights = vertex_weights_;
  term->context.selection = selection;
  term->context.cache = use_cache_ ? cache_.get() : nullptr;
  // Ceres lists residual blocks in the order they were added (nothing is ever removed here),
  // so this term's blocks are the tail after the call. (A set difference over all blocks per
  // term cost 0.3 s on an image with 20 straight lines and 170k residual blocks.)
  const size_t before = static_cast<size_t>(problem_.NumResidualBlocks());
  term->block->AddResiduals(term->context, &problem_);
  std::vector<ceres::ResidualBlockId> all;
  problem_.GetResidualBlocks(&all);
  term->residual_blocks.assign(all.begin() + static_cast<std::ptrdiff_t>(before), all.end());
  terms_.push_back(std::move(term));
  return *terms_.back();
}

void EnergyProblem::SetConstant(int vertex) {
  if (vertex < 0 || vertex >= reference_.num_vertices()) {
    throw Error("EnergyProblem", "vertex " + std::to_string(vertex) + " is out of range, the mesh has " +
                                     std::to_string(reference_.num_vertices()) + " vertices");
  }
  if (problem_.HasParameterBlock(positions_ + 3 * vertex)) {
    problem_.SetParameterBlockConstant(positions_ + 3 * vertex);
  }
}

std::vector<NamedResidualGroup> EnergyProblem::Groups() const {
  std::vector<NamedResidualGroup> groups;
  for (const auto& term : terms_) {
    if (!term->residual_blocks.empty()) groups.push_back({term->name, term->residual_blocks});
  }
  return groups;
}

std::vector<std::pair<std::string, double>> EnergyProblem::TermEnergies(int num_threads) {
  std::vector<NamedResidualGroup> groups;
  for (const auto& term : terms_) groups.push_back({term->name, term->residual_blocks});
  return internal::GroupEnergies(problem_, groups, num_threads);
}

}  // namespace formwork
