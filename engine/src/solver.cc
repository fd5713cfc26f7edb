// SPDX-License-Identifier: MIT
// formwork::Solve: validates the options and groups, then runs the chosen minimizer
// (gauss_newton.cc or levenberg_marquardt.cc). Also the helpers both share.
#include "formwork/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <fmt/format.h>

#include "formwork/error.h"
#include "solver_internal.h"

namespace formwork {
namespace internal {

FreeParameters::FreeParameters(const ceres::Problem& problem) {
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  for (double* data : all) {
    if (problem.IsParameterBlockConstant(data)) continue;
    Block block;
    block.data = data;
    block.size = problem.ParameterBlockSize(data);
    block.tangent_size = problem.ParameterBlockTangentSize(data);
    block.manifold = problem.GetManifold(data);
    bool bounded = false;
    std::vector<double> lower(static_cast<size_t>(block.size)), upper(lower.size());
    for (int j = 0; j < block.size; ++j) {
      lower[j] = problem.GetParameterLowerBound(data, j);
      upper[j] = problem.GetParameterUpperBound(data, j);
      // Ceres' "no bound" is +-max double, not infinity.
      bounded |= lower[j] > -std::numeric_limits<double>::max() ||
                 upper[j] < std::numeric_limits<double>::max();
    }
    if (bounded) {
      block.lower = std::move(lower);
      block.upper = std::move(upper);
    }
    ambient_size_ += block.size;
    tangent_size_ += block.tangent_size;
    blocks_.push_back(std::move(block));
    pointers_.push_back(data);
  }
}

void FreeParameters::Save(std::vector<double>* ambient) const {
  ambient->resize(static_cast<size_t>(ambient_size_));
  double* out = ambient->data();
  for (const Block& block : blocks_) out = std::copy(block.data, block.data + block.size, out);
}

void FreeParameters::Load(const std::vector<double>& ambient) const {
  const double* in = ambient.data();
  for (const Block& block : blocks_) {
    std::copy(in, in + block.size, block.data);
    in += block.size;
  }
}

bool FreeParameters::LoadStep(const std::vector<double>& x, double alpha,
                              const std::vector<double>& d) const {
  const double* xi = x.data();
  const double* di = d.data();
  std::vector<double> delta;
  bool finite = true;
  for (const Block& block : blocks_) {
    if (block.manifold != nullptr) {
      delta.assign(di, di + block.tangent_size);
      for (double& v : delta) v *= alpha;
      if (!block.manifold->Plus(xi, delta.data(), block.data)) return false;
    } else {
      for (int j = 0; j < block.size; ++j) block.data[j] = xi[j] + alpha * di[j];
    }
    for (int j = 0; j < block.size; ++j) {
      if (!block.lower.empty()) {
        block.data[j] = std::min(std::max(block.data[j], block.lower[j]), block.upper[j]);
      }
      finite = finite && std::isfinite(block.data[j]);
    }
    xi += block.size;
    di += block.tangent_size;
  }
  return finite;
}

bool FreeParameters::AllFinite() const {
  for (const Block& block : blocks_) {
    for (int j = 0; j < block.size; ++j) {
      if (!std::isfinite(block.data[j])) return false;
    }
  }
  return true;
}

double EvaluateEnergy(ceres::Problem& problem, const ceres::Problem::EvaluateOptions& options) {
  double cost = 0.0;
  // A false return is how cost functions reject a configuration (e.g. an inverted triangle):
  // to the line search that is simply an infinitely bad point.
  if (!problem.Evaluate(options, &cost, nullptr, nullptr, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  const double energy = 2.0 * cost;
  return std::isfinite(energy) ? energy : std::numeric_limits<double>::infinity();
}

std::vector<std::pair<std::string, double>> GroupEnergies(
    ceres::Problem& problem, const std::vector<NamedResidualGroup>& groups, int num_threads) {
  std::vector<std::pair<std::string, double>> energies;
  energies.reserve(groups.size());
  for (const NamedResidualGroup& group : groups) {
    double energy = 0.0;
    // An empty residual_blocks list means "all blocks" to Ceres: an empty group has energy 0.
    if (!group.residual_blocks.empty()) {
      ceres::Problem::EvaluateOptions options;
      options.residual_blocks = group.residual_blocks;
      options.num_threads = num_threads;
      energy = EvaluateEnergy(problem, options);
    }
    energies.emplace_back(group.name, energy);
  }
  return energies;
}

double EuclideanNorm(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum);
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace internal

namespace {

void CheckTolerance(const char* name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw Error("SolverOptions." + std::string(name),
                "must be a finite number >= 0, got " + fmt::format("{}", value));
  }
}

void Validate(const ceres::Problem& problem, const SolverOptions& options,
              const std::vector<NamedResidualGroup>& groups) {
  ValidateSolverOptions(options);
  if (groups.empty()) return;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  const std::unordered_set<ceres::ResidualBlockId> known(ids.begin(), ids.end());
  for (const NamedResidualGroup& group : groups) {
    for (size_t k = 0; k < group.residual_blocks.size(); ++k) {
      if (known.count(group.residual_blocks[k]) == 0) {
        throw Error("Solve: group '" + group.name + "'",
                    "residual block " + std::to_string(k) + " is not in the problem");
      }
    }
  }
}

// Nothing to optimize (every block constant, or no blocks): both minimizers would trip over
// Ceres' "empty list means all blocks" conventions, and the answer is known: the gradient over
// zero variables is empty, so 2.45 holds at the initial point.
SolverSummary SolveWithoutFreeParameters(ceres::Problem& problem, const SolverOptions& options,
                                         const std::vector<NamedResidualGroup>& groups) {
  const auto start = std::chrono::steady_clock::now();
  SolverSummary summary;
  summary.minimizer = options.minimizer == SolverOptions::Minimizer::kGaussNewton
                          ? "gauss_newton"
                          : "levenberg_marquardt";
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.num_threads = options.num_threads;
  const double energy = internal::EvaluateEnergy(problem, evaluate);
  summary.initial_cost = summary.final_cost = energy;
  if (!std::isfinite(energy)) {
    summary.termination = "failed: the residuals cannot be evaluated at the initial point";
  } else {
    IterationReport report;
    report.cost = energy;
    report.evaluate_seconds = internal::SecondsSince(start);
    report.block_energies = internal::GroupEnergies(problem, groups, options.num_threads);
    summary.iterations_report.push_back(std::move(report));
    if (options.callback && !options.callback(summary.iterations_report.back())) {
      summary.termination = "cancelled";
    } else {
      summary.converged = true;
      summary.termination = "gradient";
    }
  }
  summary.seconds = internal::SecondsSince(start);
  return summary;
}

}  // namespace

void ValidateSolverOptions(const SolverOptions& options) {
  if (options.max_iterations < 0) {
    throw Error("SolverOptions.max_iterations",
                "must be >= 0, got " + std::to_string(options.max_iterations));
  }
  if (options.num_threads < 1) {
    throw Error("SolverOptions.num_threads",
                "must be >= 1, got " + std::to_string(options.num_threads));
  }
  CheckTolerance("gradient_tolerance", options.gradient_tolerance);
  CheckTolerance("step_tolerance", options.step_tolerance);
  CheckTolerance("function_tolerance", options.function_tolerance);
  if (!(options.linear_tolerance > 0.0 && options.linear_tolerance < 1.0)) {
    throw Error("SolverOptions.linear_tolerance",
                "must be in (0, 1), got " + fmt::format("{}", options.linear_tolerance));
  }
  if (options.max_linear_iterations < 1) {
    throw Error("SolverOptions.max_linear_iterations",
                "must be >= 1, got " + std::to_string(options.max_linear_iterations));
  }
  if (!(options.sparsified_cg_tolerance > 0.0 && options.sparsified_cg_tolerance < 1.0)) {
    throw Error("SolverOptions.sparsified_cg_tolerance",
                "must be in (0, 1), got " + fmt::format("{}", options.sparsified_cg_tolerance));
  }
  if (options.sparsified_cg_max_iterations < 1) {
    throw Error("SolverOptions.sparsified_cg_max_iterations",
                "must be >= 1, got " + std::to_string(options.sparsified_cg_max_iterations));
  }
}

SolverSummary Solve(ceres::Problem& problem, const SolverOptions& options,
                    const std::vector<NamedResidualGroup>& groups) {
  Validate(problem, options, groups);
  // Only whether some block is free: FreeParameters would also read every bound, and the
  // minimizer builds its own.
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  const bool any_free = std::any_of(blocks.begin(), blocks.end(),
                                    [&](double* b) { return !problem.IsParameterBlockConstant(b); });
  if (!any_free) {
    return SolveWithoutFreeParameters(problem, options, groups);
  }
  switch (options.minimizer) {
    case SolverOptions::Minimizer::kGaussNewton:
      return internal::SolveGaussNewton(problem, options, groups);
    case SolverOptions::Minimizer::kLevenbergMarquardt:
      return internal::SolveLevenbergMarquardt(problem, options, groups);
  }
  throw Error("SolverOptions.minimizer", "unknown minimizer");
}

}  // namespace formwork
