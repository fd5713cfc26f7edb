// SPDX-License-Identifier: MIT
// The alternative minimizer: Ceres' own trust-region Levenberg-Marquardt (thesis 2.2.2), with
// the same options, progress callback, cancellation and summary as the Gauss-Newton minimizer,
// so callers can switch with one enum and compare (bench/solver_bench.cc).
#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "solver_internal.h"

namespace formwork {
namespace internal {
namespace {

// Turns Ceres' per-iteration summaries into IterationReports and the user's "false" into a
// clean stop. It returns SOLVER_TERMINATE_SUCCESSFULLY, not SOLVER_ABORT, on cancellation:
// Ceres then still copies its current (accepted, finite) iterate into the user's blocks,
// which is the same contract as Gauss-Newton's "cancelled".
class ReportForwarder : public ceres::IterationCallback {
 public:
  ReportForwarder(const SolverOptions& options, SolverSummary* summary)
      : options_(options), summary_(summary) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationReport report;
    report.iteration = s.iteration;
    // Ceres' cost is 1/2 sum r^2. For a rejected step it reports the trial point's cost (+inf
    // where a cost function refused it); the iterate did not move, so report the accepted one.
    report.cost = 2.0 * s.cost;
    if ((s.iteration > 0 && !s.step_is_successful) || !std::isfinite(report.cost)) {
      report.cost = accepted_cost_;
    } else {
      accepted_cost_ = report.cost;
    }
    report.max_gradient = s.gradient_max_norm;
    report.step_size = (s.iteration > 0 && s.step_is_successful) ? 1.0 : 0.0;
    report.step_norm = s.iteration > 0 && s.step_is_successful ? s.step_norm : 0.0;
    // Ceres times the step computation (normal equations, damping, factorization, solve) as
    // one; the rest of the iteration is evaluation.
    report.factor_seconds = s.step_solver_time_in_seconds;
    report.evaluate_seconds =
        std::max(0.0, s.iteration_time_in_seconds - s.step_solver_time_in_seconds);
    summary_->iterations_report.push_back(std::move(report));
    if (options_.callback && !options_.callback(summary_->iterations_report.back())) {
      cancelled_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

  bool cancelled() const { return cancelled_; }

 private:
  const SolverOptions& options_;
  SolverSummary* summary_;
  bool cancelled_ = false;
  double accepted_cost_ = std::numeric_limits<double>::infinity();
};

// Ceres says which tolerance stopped it only in its message.
std::string ConvergenceReason(const std::string& message) {
  if (message.find("Gradient tolerance") != std::string::npos) return "gradient";
  if (message.find("Function tolerance") != std::string::npos) return "function";
  // "Parameter tolerance reached" (2.46's form) and "Minimum trust region radius reached"
  // both mean the step no longer changes x.
  return "step";
}

}  // namespace

SolverSummary SolveLevenbergMarquardt(ceres::Problem& problem, const SolverOptions& options,
                                      const std::vector<NamedResidualGroup>& groups) {
  const auto solve_start = std::chrono::steady_clock::now();
  SolverSummary summary;
  summary.minimizer = "levenberg_marquardt";

  const FreeParameters free(problem);
  std::vector<double> initial;
  free.Save(&initial);

  ceres::Solver::Options ceres_options;
  ceres_options.minimizer_type = ceres::TRUST_REGION;
  ceres_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  ceres_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  ceres_options.num_threads = options.num_threads;
  ceres_options.max_num_iterations = options.max_iterations;
  ceres_options.gradient_tolerance = options.gradient_tolerance;
  ceres_options.parameter_tolerance = options.step_tolerance;
  ceres_options.function_tolerance = options.function_tolerance;
  ceres_options.logging_type = ceres::SILENT;
  ceres_options.minimizer_progress_to_stdout = false;
  ReportForwarder forwarder(options, &summary);
  ceres_options.callbacks.push_back(&forwarder);

  ceres::Solver::Summary ceres_summary;
  ceres::Solve(ceres_options, &problem, &ceres_summary);

  summary.iterations = std::max(0, static_cast<int>(summary.iterations_report.size()) - 1);
  summary.initial_cost = 2.0 * ceres_summary.initial_cost;
  switch (ceres_summary.termination_type) {
    case ceres::CONVERGENCE:
      summary.converged = true;
      summary.termination = ConvergenceReason(ceres_summary.message);
      break;
    case ceres::NO_CONVERGENCE:
      summary.termination = "max_iterations";
      break;
    case ceres::USER_SUCCESS:
      summary.termination = forwarder.cancelled() ? "cancelled" : "function";
      summary.converged = !forwarder.cancelled();
      break;
    default:
      summary.termination = "failed: " + ceres_summary.message;
      break;
  }

  // Ceres leaves the blocks untouched on failure; still, never hand back a non-finite state.
  if (!free.AllFinite()) {
    free.Load(initial);
    summary.converged = false;
    summary.termination = "failed: Ceres returned a non-finite state";
  }
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.num_threads = options.num_threads;
  summary.final_cost = EvaluateEnergy(problem, evaluate);
  if (!std::isfinite(summary.initial_cost) || summary.initial_cost < 0.0) {
    // Ceres reports -1 when it could not evaluate the initial point.
    summary.initial_cost = std::numeric_limits<double>::infinity();
  }
  // Ceres forbids Problem::Evaluate inside its solve, so the per-term energies are measured
  // once, at the returned point.
  // Ceres' last summary may describe the point before a final tiny step (|dF| <= eps_F F), so
  // the last report's cost is re-measured too: it then matches the returned parameters and the
  // sum of block_energies exactly.
  if (!summary.iterations_report.empty()) {
    IterationReport& last = summary.iterations_report.back();
    last.block_energies = GroupEnergies(problem, groups, options.num_threads);
    if (std::isfinite(summary.final_cost)) last.cost = summary.final_cost;
  }
  summary.seconds = internal::SecondsSince(solve_start);
  return summary;
}

}  // namespace internal
}  // namespace formwork
