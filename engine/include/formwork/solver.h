// SPDX-License-Identifier: MIT
// The minimizer of the deformation energy: the thesis's Gauss-Newton method (section 2.2, with
// the line search of 2.2.3 item 5 and the stopping criteria 2.45-2.47) or Ceres' trust-region
// Levenberg-Marquardt, behind one options struct and one summary. Energy blocks fill a
// ceres::Problem; Solve() minimizes it in place and reports every iteration.
#pragma once

#include <ceres/problem.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace formwork {

/// Convention used throughout this header: the energy is F(x) = sum_i r_i(x)^2, the thesis's
/// F (eq. 2.23) and the one energy_block.h documents, WITHOUT Ceres' factor 1/2. Every cost in
/// IterationReport and SolverSummary is this F (twice Ceres' "cost"). The gradient reported is
/// J^T f, i.e. half the gradient of F, exactly the vector that 2.45 tests.

/// What one iteration did. Iteration 0 is the initial point (no step); iteration k >= 1 is the
/// step from x_{k-1} to x_k, and cost / max_gradient / block_energies are measured at x_k.
struct IterationReport {
  int iteration = 0;
  /// F(x_k) = sum r^2 (no 1/2 factor), always finite.
  double cost = 0.0;
  /// max |J^T f| at x_k (infinity norm of the gradient of F/2), the left side of 2.45.
  double max_gradient = 0.0;
  /// Gauss-Newton: the line-search step size alpha of this step (1, 1/2, 1/4, ...; 0 at
  /// iteration 0). Levenberg-Marquardt: 1 if the trust-region step was accepted, 0 if rejected
  /// (there the damping, not a step length, controls the step).
  double step_size = 0.0;
  /// |x_k - x_{k-1}| (Euclidean norm, in the tangent space), the left side of 2.46.
  double step_norm = 0.0;
  /// Wall seconds spent evaluating residuals and Jacobians (line search included).
  double evaluate_seconds = 0.0;
  /// Wall seconds spent assembling the normal equations of this step: accumulating J^T J and
  /// the right-hand side -J^T f from each residual block's Jacobian (done while evaluating at
  /// x_{k-1}, so counted here and not in that evaluation). Levenberg-Marquardt: 0, Ceres times
  /// assembly together with the factorization.
  double assemble_seconds = 0.0;
  /// Wall seconds in sparse Cholesky: symbolic analysis (when done), numeric factorization and
  /// the triangular solves. Levenberg-Marquardt: Ceres' whole step-solver time.
  double factor_seconds = 0.0;
  /// Gauss-Newton only: the diagonal shift lambda of (J^T J + lambda I) used for this step;
  /// 0 unless the plain normal equations could not be factorized (rank-deficient J).
  double regularization = 0.0;
  /// Gauss-Newton only: how many trial points the line search evaluated for this step.
  int line_search_evaluations = 0;
  /// Gauss-Newton only: conjugate-gradient iterations of this step's linear solve when the
  /// last factorization was reused (SolverOptions::reuse_factorization) or with
  /// LinearSolver::kSparsifiedCg (counted also when CG gave up and the step was factorized);
  /// 0 for a direct solve.
  int linear_iterations = 0;
  /// Gauss-Newton only: whether this step did a numeric factorization of its own J^T J.
  bool factorized = false;
  /// Energy of each NamedResidualGroup passed to Solve, in the same order, as sum r^2 over the
  /// group's residual blocks at x_k. Gauss-Newton fills it on every iteration; for
  /// Levenberg-Marquardt Ceres forbids evaluating during its solve, so it is filled only in the
  /// last report (at the returned point).
  std::vector<std::pair<std::string, double>> block_energies;
};

/// Options of Solve(). Defaults follow the thesis; tolerances are dimensionless.
struct SolverOptions {
  enum class Minimizer {
    kGaussNewton,         ///< the thesis's method: normal equations + line search (2.2.1, 2.2.3)
    kLevenbergMarquardt,  ///< ceres::Solve, TRUST_REGION / LEVENBERG_MARQUARDT
  };
  Minimizer minimizer = Minimizer::kGaussNewton;
  /// Maximum number of steps (iteration 0, the initial evaluation, does not count). >= 0.
  int max_iterations = 50;
  /// eps_grad of 2.45: stop before solving when max |J^T f| <= eps_grad (1 + F).
  /// (Levenberg-Marquardt passes it as Ceres' gradient_tolerance, which has no (1 + F).)
  double gradient_tolerance = 1e-10;
  /// eps_x of 2.46: stop in the line search when |alpha d| <= eps_x (|x| + eps_x) while the
  /// trial point is still worse than x (Ceres' parameter_tolerance has the same form).
  double step_tolerance = 1e-12;
  /// eps_F of 2.47: stop after the line search when |F_new - F| <= eps_F F (Ceres'
  /// function_tolerance has the same form).
  double function_tolerance = 1e-12;
  /// Gauss-Newton: on problems with at least 2000 free parameter blocks, solve each step's
  /// normal equations by conjugate gradients preconditioned with the last numeric
  /// factorization, and factorize the new J^T J only when CG does not reach
  /// `linear_tolerance` within `max_linear_iterations` (or half a factorization's work), or
  /// when the CG work since the last factorization reaches that factorization's (work from
  /// flop counts, so the iterates do not depend on the load); after k consecutive failed CG
  /// attempts the next 2^(k-1) steps factorize directly. The step is the Gauss-Newton step to
  /// the relative residual |J^T J d + J^T f| <= linear_tolerance |J^T f|, so the method (and
  /// the line search and stopping tests on it) is unchanged; only the work per step is.
  /// false: one factorization per step. FORMWORK_FACTORIZATION_REUSE=0 in the environment
  /// turns it off too (benchmarks).
  bool reuse_factorization = true;
  /// In (0, 1). 1e-3: the step is the Gauss-Newton step to 3 digits, while Gauss-Newton itself
  /// converges linearly on these energies (F at 30 iterations of the bunny00 drag agrees with
  /// exact steps to 6 digits); 1e-6 needed as many CG iterations as a factorization costs.
  double linear_tolerance = 1e-3;
  int max_linear_iterations = 20;  ///< >= 1

  /// Gauss-Newton: how each step's normal equations (J^T J) d = -J^T f are solved.
  enum class LinearSolver {
    /// Exactly, by one CHOLMOD factorization of J^T J per step (or the reuse above).
    kCholesky,
    /// Inexactly: conjugate gradients on J^T J to the relative residual
    /// `sparsified_cg_tolerance`, preconditioned by the Cholesky factor of J^T J sparsified to
    /// the block pairs that share a residual block of at most 3 parameter blocks (vertices of
    /// one face, in a problem of face energies), each dropped off-diagonal block C moved onto
    /// the two diagonal blocks as ||C||_2 I, which keeps the preconditioner positive definite
    /// and above J^T J. For wide-stencil energies (the principal-curvature energy couples two
    /// rings in J^T J) that factor has far less fill. The step is still a descent direction,
    /// and the line search and stopping rules are unchanged. A step whose CG does not reach
    /// the tolerance within `sparsified_cg_max_iterations` is solved exactly instead
    /// (IterationReport::factorized), and so are all later steps of the solve. Factorization
    /// reuse does not apply.
    kSparsifiedCg,
  };
  LinearSolver linear_solver = LinearSolver::kCholesky;
  /// In (0, 1): the relative residual |J^T J d + J^T f| <= tolerance |J^T f| of kSparsifiedCg.
  double sparsified_cg_tolerance = 1e-2;
  int sparsified_cg_max_iterations = 50;  ///< >= 1

  /// Threads for residual and Jacobian evaluation (Gauss-Newton's own evaluator, or Ceres for
  /// Levenberg-Marquardt), and for the BLAS under CHOLMOD's factorization when it is OpenBLAS.
  /// >= 1.
  int num_threads = 2;
  /// Called after every iteration report is complete, iteration 0 included. Return false to
  /// cancel: Solve then returns at once with termination "cancelled", and the parameters hold
  /// the iterate of that report (a valid, finite point). May be empty.
  std::function<bool(const IterationReport&)> callback;
  /// Gauss-Newton only: a constraint on the iterates that no residual expresses (e.g. "no
  /// triangle folds" in a planar deformation). Called with the candidate already written into
  /// the parameter blocks, before the initial point and every line-search trial is evaluated;
  /// false rejects the point exactly as a cost function refusing it would (F = +inf: the
  /// initial point fails, a trial step is halved), and skips its evaluation. Must not change
  /// the parameters. Levenberg-Marquardt does not call it: there the constraint must be a
  /// residual block whose evaluation fails. May be empty (every finite point is admissible).
  std::function<bool()> point_is_admissible;
};

/// A named set of residual blocks (usually everything one energy block added), so the reports
/// can give the energy of each term. Every id must belong to the problem passed to Solve.
struct NamedResidualGroup {
  std::string name;
  std::vector<ceres::ResidualBlockId> residual_blocks;
};

/// The outcome of Solve().
struct SolverSummary {
  /// True if a stopping criterion (gradient, step or function) was met.
  bool converged = false;
  /// Why the solve stopped: "gradient" (2.45), "step" (2.46), "function" (2.47),
  /// "max_iterations", "cancelled" (the callback returned false), or "failed: <reason>"
  /// (e.g. the residuals cannot be evaluated at the initial point).
  std::string termination;
  /// Number of steps taken (iterations_report.size() - 1 when the initial point evaluated).
  int iterations = 0;
  /// F = sum r^2 at the initial and at the returned point (no 1/2 factor). final_cost <=
  /// initial_cost, both finite unless termination is "failed: ...".
  double initial_cost = 0.0;
  double final_cost = 0.0;
  /// Wall seconds of the whole Solve call.
  double seconds = 0.0;
  /// "gauss_newton" or "levenberg_marquardt" (the spelling of the constraints file).
  std::string minimizer;
  /// Gauss-Newton: how many times the sparsity pattern of J^T J was analysed (ordering and
  /// symbolic factorization) and how many numeric factorizations were done. The pattern is
  /// fixed by the problem's structure, so the analysis should happen once per Solve.
  int symbolic_factorizations = 0;
  int numeric_factorizations = 0;
  /// One report per iteration, iteration 0 (the initial point) first.
  std::vector<IterationReport> iterations_report;
};

/// Throws formwork::Error naming the field ("SolverOptions.max_iterations") and the value if
/// `options` are invalid: max_iterations < 0, num_threads < 1, a tolerance of 2.45-2.47 not
/// finite or < 0, linear_tolerance or sparsified_cg_tolerance outside (0, 1),
/// max_linear_iterations or sparsified_cg_max_iterations < 1. Solve() checks
/// the same; this lets callers refuse options before building a problem.
void ValidateSolverOptions(const SolverOptions& options);

/// Minimizes F(x) = sum r^2 over all non-constant parameter blocks of `problem`, starting from
/// and writing the result into the parameter blocks' own memory (e.g. the `#V x 3` position
/// array of EnergyContext). Constant blocks are never written. The returned point is always the
/// best finite iterate found: trial points where a cost function returns false (how energies
/// reject inverted triangles) or where F is not finite are rejected by the line search, and
/// on any failure the parameters are left at the last accepted iterate.
/// Gauss-Newton ignores parameter bounds except that trial points are clamped into them.
/// Throws formwork::Error for invalid options or a group naming a residual block that is not
/// in the problem. Must not be called from inside another solve of the same problem.
SolverSummary Solve(ceres::Problem& problem, const SolverOptions& options,
                    const std::vector<NamedResidualGroup>& groups = {});

}  // namespace formwork
