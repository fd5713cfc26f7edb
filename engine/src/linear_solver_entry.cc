// SPDX-License-Identifier: MIT
// The linear-solver keys of a "solver" object (see linear_solver_entry.h).
#include "linear_solver_entry.h"

namespace formwork {
namespace json_entry {

const std::set<std::string>& LinearSolverKeys() {
  static const std::set<std::string> keys = {"linear_solver", "sparsified_cg_tolerance",
                                             "sparsified_cg_max_iterations"};
  return keys;
}

void ParseLinearSolverKeys(const Entry& entry, SolverOptions& options) {
  if (entry.Has("linear_solver")) {
    const Entry e = entry.Child("linear_solver");
    const std::string name = e.String();
    if (name == "cholesky") {
      options.linear_solver = SolverOptions::LinearSolver::kCholesky;
    } else if (name == "sparsified_cg") {
      options.linear_solver = SolverOptions::LinearSolver::kSparsifiedCg;
    } else {
      e.Fail(fmt::format("unknown linear_solver '{}' (expected cholesky or sparsified_cg)", name));
    }
  }
  if (entry.Has("sparsified_cg_tolerance")) {
    const Entry e = entry.Child("sparsified_cg_tolerance");
    const double tolerance = e.Number();
    if (!(tolerance > 0.0 && tolerance < 1.0)) e.Fail(fmt::format("must be in (0, 1), got {}", tolerance));
    options.sparsified_cg_tolerance = tolerance;
  }
  if (entry.Has("sparsified_cg_max_iterations")) {
    const Entry e = entry.Child("sparsified_cg_max_iterations");
    options.sparsified_cg_max_iterations = e.Integer();
    if (options.sparsified_cg_max_iterations < 1) e.Fail("must be at least 1");
  }
}

}  // namespace json_entry
}  // namespace formwork
