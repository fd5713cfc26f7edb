// SPDX-License-Identifier: MIT
// The thesis's Gauss-Newton minimizer (section 2.2.1 with the implementation choices of 2.2.3):
// normal equations (J^T J) d = -J^T f by sparse Cholesky (item 4), the halving line search of
// item 5, and the stopping criteria 2.45 (gradient, before solving), 2.46 (step, during the line
// search) and 2.47 (function, after it) of item 8. Residuals, J^T f and J^T J come from the
// solver's own evaluator (residual_evaluator.h), not from ceres::Problem::Evaluate.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include "cholmod_normal_equations.h"
#include "residual_evaluator.h"
#include "solver_internal.h"
#include "sparsified_cg_normal_equations.h"

namespace formwork {
namespace internal {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

SolverSummary SolveGaussNewton(ceres::Problem& problem, const SolverOptions& options,
                               const std::vector<NamedResidualGroup>& groups) {
  const auto solve_start = Clock::now();
  SolverSummary summary;
  summary.minimizer = "gauss_newton";

  const FreeParameters free(problem);
  CholmodNormalEquations normal_equations(options.num_threads);
  const bool sparsified_cg = options.linear_solver == SolverOptions::LinearSolver::kSparsifiedCg;
  CholmodNormalEquations::Reuse reuse;
  const char* reuse_override = std::getenv("FORMWORK_FACTORIZATION_REUSE");
  reuse.enabled = options.reuse_factorization && !sparsified_cg &&
                  !(reuse_override != nullptr && std::string(reuse_override) == "0");
  reuse.tolerance = options.linear_tolerance;
  if (const char* tolerance = std::getenv("FORMWORK_LINEAR_TOLERANCE")) {
    reuse.tolerance = std::atof(tolerance);  // benchmarks; not validated beyond > 0
    if (!(reuse.tolerance > 0.0 && reuse.tolerance < 1.0)) reuse.tolerance = options.linear_tolerance;
  }
  reuse.max_iterations = options.max_linear_iterations;
  normal_equations.SetReuse(reuse);
  // The symbolic analysis of J^T J (METIS: 1.1 s on the 150k-vertex Loop bunny) needs only the
  // pattern, so it starts on a thread of its own as soon as the evaluator has the pattern, and
  // runs while the evaluator finishes its set-up and evaluates the initial point (0.4-0.6 s
  // there, on both cores). The sparsified solve analyses its fallback only if a step needs it.
  // FORMWORK_NO_EARLY_ANALYSIS=1 leaves the analysis to the first step (benchmarks).
  auto start_analysis = [&](const ResidualEvaluator& pattern) {
    normal_equations.SetPattern(pattern.num_columns(), pattern.column_starts(),
                                pattern.row_indices(), pattern.block_starts());
    if (!sparsified_cg && options.max_iterations > 0 && std::getenv("FORMWORK_NO_EARLY_ANALYSIS") == nullptr) {
      normal_equations.StartAnalysis();
    }
  };
  // The evaluator's columns are exactly the free blocks' tangent coordinates, so the normal
  // equations are over the optimization variables x.
  ResidualEvaluator evaluator(problem, free, options.num_threads, start_analysis);
  evaluator.SetGroups(groups);
  // The inexact solve, and its preconditioner's pattern: the face energies' block pairs. The
  // exact factorization above is then only the fallback, analysed if a step first needs it.
  std::optional<SparsifiedCgNormalEquations> inexact;
  if (sparsified_cg) {
    inexact.emplace(options.sparsified_cg_tolerance, options.sparsified_cg_max_iterations,
                    options.num_threads);
    inexact->SetPattern(evaluator.num_columns(), evaluator.column_starts(), evaluator.row_indices(),
                        evaluator.block_starts(), NarrowStencilBlockPairs(problem, free));
  }

  std::vector<double> x;  // the last accepted iterate (ambient coordinates)
  free.Save(&x);
  double energy = kInfinity;
  ResidualEvaluator::NormalEquations equations;
  const std::vector<double>& gradient = equations.gradient;

  auto finish = [&](bool converged, std::string termination) {
    free.Load(x);  // the line search leaves trial values in the blocks
    summary.converged = converged;
    summary.termination = std::move(termination);
    summary.final_cost = energy;
    summary.symbolic_factorizations = normal_equations.symbolic_factorizations();
    summary.numeric_factorizations = normal_equations.numeric_factorizations();
    summary.seconds = SecondsSince(solve_start);
    return summary;
  };
  // Reports an iteration (the evaluator still holds the per-block energies of the point just
  // evaluated with its Jacobian), runs the user's callback; false means cancelled.
  auto report = [&](IterationReport&& iteration) {
    iteration.block_energies = evaluator.GroupEnergies();
    summary.iterations_report.push_back(std::move(iteration));
    return !options.callback || options.callback(summary.iterations_report.back());
  };
  // Residuals, J^T f and J^T J at the blocks' current values. False if a cost function
  // refuses the point or anything comes back non-finite: such a point is never accepted.
  const auto& admissible = options.point_is_admissible;
  auto evaluate = [&](IterationReport* iteration) {
    if (admissible && !admissible()) return false;
    const bool ok = evaluator.Evaluate(&equations);
    iteration->evaluate_seconds += equations.evaluate_seconds;
    iteration->assemble_seconds += equations.assemble_seconds;
    if (ok) energy = equations.energy;
    return ok;
  };

  try {
    IterationReport initial;
    if (!evaluate(&initial)) {
      energy = kInfinity;
      summary.initial_cost = kInfinity;
      return finish(false,
                    "failed: the residuals or Jacobian cannot be evaluated (or are not "
                    "finite) at the initial point");
    }
    summary.initial_cost = energy;
    initial.iteration = 0;
    initial.cost = energy;
    initial.max_gradient = MaxAbs(gradient);
    initial.assemble_seconds = 0.0;  // iteration 0 solves nothing; its J^T J is step 1's
    if (!report(std::move(initial))) return finish(false, "cancelled");

    std::vector<double> rhs(static_cast<size_t>(free.tangent_size()));
    std::vector<double> step(rhs.size());
    double pending_assemble = equations.assemble_seconds;  // forming this step's J^T J
    bool exact_next = false;  // the next step is solved exactly (see the line search)
    for (int k = 1;; ++k) {
      // 2.45, before solving: the objective is too shallow to go on.
      const double max_gradient = MaxAbs(gradient);
      if (max_gradient <= options.gradient_tolerance * (1.0 + energy)) {
        return finish(true, "gradient");
      }
      if (k > options.max_iterations) return finish(false, "max_iterations");

      IterationReport iteration;
      iteration.iteration = k;

      // The right-hand side -J^T f; J^T J was accumulated with it at the current point.
      auto start = Clock::now();
      for (size_t i = 0; i < rhs.size(); ++i) rhs[i] = -gradient[i];
      iteration.assemble_seconds = pending_assemble + SecondsSince(start);

      // An inexact step (LinearSolver::kSparsifiedCg) is only trusted to descend, not to be the
      // Gauss-Newton step: when its line search finds no better point (2.46) the step is solved
      // again exactly before the solve stops, and 2.47 is tested only after exact steps.
      bool solved_inexactly = false;
      double alpha = 1.0;
      double trial = kInfinity;
      double d_norm = 0.0;
      for (;;) {
        if (inexact && !exact_next) {
          const SparsifiedCgNormalEquations::Result cg =
              inexact->Solve(equations.jtj.data(), rhs.data(), step.data());
          iteration.factor_seconds += cg.seconds;
          iteration.linear_iterations += cg.iterations;
          solved_inexactly = cg.converged;
          // CG out of budget: the preconditioner is too weak near this point, and the next steps
          // would pay the failed CG and the factorization again. The rest of the solve takes
          // exact steps (bunny00's curvature processing: cross-scale 74 s instead of 98 s of
          // CPU for sigma 0.9909 against 0.9894, clamp 83 s instead of 127 s for 0.9954 against
          // 0.9916; BENCHMARKS.md, issue 4).
          if (!cg.converged) inexact.reset();
        }
        exact_next = false;
        if (!solved_inexactly) {
          const CholmodNormalEquations::Result solved =
              normal_equations.Solve(equations.jtj.data(), rhs.data(), step.data());
          iteration.factor_seconds += solved.factor_seconds;
          iteration.regularization = solved.regularization;
          iteration.linear_iterations += solved.cg_iterations;
          iteration.factorized = solved.factorized;
          if (!solved.ok) return finish(false, "failed: " + solved.error);
        }

        // Line search, 2.2.3 item 5. Only F is evaluated here, no Jacobian.
        start = Clock::now();
        const double x_norm = EuclideanNorm(x);
        d_norm = EuclideanNorm(step);
        const double negligible = options.step_tolerance * (x_norm + options.step_tolerance);
        auto trial_energy = [&](double a) {
          ++iteration.line_search_evaluations;
          if (!free.LoadStep(x, a, step)) return kInfinity;
          if (admissible && !admissible()) return kInfinity;
          return evaluator.Energy();
        };
        alpha = 1.0;  // a)
        trial = trial_energy(alpha);
        // b) only accept an alpha that does not make F worse; +inf (rejected point) never passes.
        bool no_descent = false;
        while (trial > energy) {
          alpha *= 0.5;
          // 2.46: the step is too small to change x but still no better point: converged.
          if (alpha * d_norm <= negligible) {
            no_descent = true;
            break;
          }
          trial = trial_energy(alpha);
        }
        if (no_descent) {
          iteration.evaluate_seconds += SecondsSince(start);
          if (!solved_inexactly) return finish(true, "step");
          solved_inexactly = false;
          exact_next = true;  // the same step again, solved exactly
          continue;
        }
        // c) F along the line is often locally quadratic: keep halving while that still lowers
        // F. The extra stop when alpha/2 would not change x keeps c) finite on a flat line.
        for (;;) {
          const double half = 0.5 * alpha;
          if (half * d_norm <= negligible) break;
          const double half_trial = trial_energy(half);
          if (!(trial > half_trial)) break;
          alpha = half;
          trial = half_trial;
        }
        break;
      }
      iteration.evaluate_seconds += SecondsSince(start);

      // Accept x + alpha d, and evaluate J there for the next iteration (and this report).
      if (!free.LoadStep(x, alpha, step)) return finish(false, "failed: the step is not finite");
      const double previous_energy = energy;
      std::vector<double> previous_x = x;
      free.Save(&x);
      IterationReport next;  // collects the timing of the evaluation at x_k
      if (!evaluate(&next)) {
        // The line search accepted the point on its residuals alone; without a Jacobian it is
        // no use, so fall back to the previous (valid) iterate.
        x = std::move(previous_x);
        energy = previous_energy;
        return finish(false, "failed: the Jacobian cannot be evaluated at an accepted point");
      }
      // The residuals and Jacobian at x_k count as this iteration's evaluation; the J^T J
      // formed with them is the next step's assembly.
      iteration.evaluate_seconds += next.evaluate_seconds;
      pending_assemble = next.assemble_seconds;
      iteration.cost = energy;
      iteration.max_gradient = MaxAbs(gradient);
      iteration.step_size = alpha;
      iteration.step_norm = alpha * d_norm;
      summary.iterations = k;
      if (!report(std::move(iteration))) return finish(false, "cancelled");

      // 2.47, after the line search: no significant improvement. After an inexact step that
      // may be the step's fault, not the minimum's: the next step is solved exactly and decides.
      if (std::abs(energy - previous_energy) <= options.function_tolerance * previous_energy) {
        if (!solved_inexactly) return finish(true, "function");
        exact_next = true;
      }
    }
  } catch (...) {
    // A cost function or callback threw: leave the user's memory at the last accepted iterate.
    free.Load(x);
    throw;
  }
}

}  // namespace internal
}  // namespace formwork
