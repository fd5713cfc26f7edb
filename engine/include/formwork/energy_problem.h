// SPDX-License-Identifier: MIT
// One ceres::Problem over the vertex positions of a mesh, assembled term by term from energy
// blocks, with the per-evaluation cache the blocks share. What Deform() builds for eq. 3.20 and
// what scripts build for energies of their own choosing (formwork.minimize).
#pragma once

#include <ceres/problem.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "formwork/energy_block.h"
#include "formwork/energy_support.h"
#include "formwork/mesh.h"
#include "formwork/solver.h"

namespace formwork {

/// An energy block added to an EnergyProblem, with what its cost functions may refer to.
struct EnergyTerm {
  std::string name;  ///< the group name in SolverSummary reports
  std::unique_ptr<EnergyBlock> block;
  EnergyContext context;
  /// The residual blocks this term added, in the order it added them.
  std::vector<ceres::ResidualBlockId> residual_blocks;
};

/// The problem F(x) = sum of the terms' sum r^2 over `positions` (`#V x 3` row-major, vertex v
/// is the parameter block `positions + 3 v`). The problem's evaluation callback is the cache,
/// which every term gets in EnergyContext::cache (unless FORMWORK_NO_EVALUATION_CACHE=1 is set,
/// for benchmarks of the cache against none; results agree to rounding).
///
/// Lifetimes: `reference`, `positions` and `vertex_weights` (may be null) must outlive the
/// object, and so must whatever a term's selection and targets point to. Not copyable.
class EnergyProblem {
 public:
  /// `num_threads` (>= 1): threads of the cache's refreshes, usually the solver's.
  EnergyProblem(const Mesh& reference, double* positions, const Eigen::VectorXd* vertex_weights,
                int num_threads);
  EnergyProblem(const EnergyProblem&) = delete;
  EnergyProblem& operator=(const EnergyProblem&) = delete;

  /// Adds `block`'s residuals on the context {reference, positions, `targets` (`#V x 3` target
  /// positions or null), vertex_weights, `selection`, cache}. Returns the term (owned here,
  /// stable address). Throws what EnergyBlock::AddResiduals throws; the residual blocks a
  /// failing block added before throwing stay in the problem.
  const EnergyTerm& Add(const std::string& name, std::unique_ptr<EnergyBlock> block,
                        const EnergySelection& selection, const double* targets = nullptr);

  /// Holds vertex `vertex` at its current position (a hard constraint, 3.3.2). A vertex no term
  /// uses is not in the problem (a parameter block without residuals would make J^T J
  /// singular) and keeps its position anyway, so this is then a no-op. Requires 0 <= vertex <
  /// #V of the reference.
  void SetConstant(int vertex);

  /// One group per term that added residual blocks, in the order of Add, for Solve's reports.
  std::vector<NamedResidualGroup> Groups() const;

  /// F = sum r^2 (no 1/2) of each term at the current positions, in the order of Add (terms
  /// without residual blocks: 0); +infinity for a term whose cost functions reject the point.
  std::vector<std::pair<std::string, double>> TermEnergies(int num_threads);

  const std::vector<std::unique_ptr<EnergyTerm>>& terms() const { return terms_; }
  ceres::Problem& problem() { return problem_; }
  const EvaluationCache& cache() const { return *cache_; }

 private:
  const Mesh& reference_;
  double* positions_;
  const Eigen::VectorXd* vertex_weights_;
  std::unique_ptr<EvaluationCache> cache_;  // before problem_, which refers to it
  bool use_cache_;
  ceres::Problem problem_;
  std::vector<std::unique_ptr<EnergyTerm>> terms_;
};

}  // namespace formwork
