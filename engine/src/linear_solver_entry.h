// SPDX-License-Identifier: MIT
// The linear-solver keys of a "solver" object, shared by the constraints file
// (deformation_setup.cc) and the curvature filters file (curvature_filter_io.cc):
//   "linear_solver": "cholesky" | "sparsified_cg"     (SolverOptions::linear_solver)
//   "sparsified_cg_tolerance": number in (0, 1)       (SolverOptions::sparsified_cg_tolerance)
//   "sparsified_cg_max_iterations": integer >= 1      (SolverOptions::sparsified_cg_max_iterations)
// Internal to formwork_engine.
#pragma once

#include <set>
#include <string>

#include "formwork/solver.h"
#include "json_entry.h"

namespace formwork {
namespace json_entry {

/// The keys ParseLinearSolverKeys reads, for the caller's RequireObject.
const std::set<std::string>& LinearSolverKeys();

/// Reads the keys above from the "solver" object `entry` into `options` (absent keys leave it
/// unchanged). Fails with the entry's location for an unknown solver name or a value out of
/// range.
void ParseLinearSolverKeys(const Entry& entry, SolverOptions& options);

}  // namespace json_entry
}  // namespace formwork
