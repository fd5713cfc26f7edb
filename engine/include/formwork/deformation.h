// SPDX-License-Identifier: MIT
// Constraint-based deformation (thesis 3.3, 3.4): builds the energy of eq. 3.20 from the
// energy-block plugins for a DeformationSetup, minimizes it, and reports how well each
// constraint was met.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formwork/deformation_setup.h"
#include "formwork/face_energies.h"
#include "formwork/mesh.h"
#include "formwork/plugin_registry.h"
#include "formwork/solver.h"

namespace formwork {

/// How one constraint came out.
struct ConstraintOutcome {
  std::string type;
  std::string label;
  double target = 0;    ///< the absolute target (position: the length of the translation)
  double initial = 0;   ///< measured on the undeformed mesh (position: 0)
  double achieved = 0;  ///< measured on the result (position: mean displacement)
  /// |achieved - target| / |target| (position: the largest distance of a constrained vertex
  /// from its target over the translation length); absolute error where target is 0.
  double relative_error = 0;
};

struct DeformationResult {
  Positions positions;  ///< `#V x 3`, always finite
  SolverSummary summary;  ///< of the last solve (with re-initializations: of the last round)
  int solves = 1;         ///< 1 + re-initializations performed
  int total_iterations = 0;  ///< iterations summed over all solves
  std::vector<ConstraintOutcome> constraints;
  /// One line each: inputs that are allowed but probably not meant (a soft position on a
  /// vertex a hard constraint holds, zero-area faces that carry no energy).
  std::vector<std::string> warnings;

  /// The report of `formwork deform --report`: converged, iterations, seconds, minimizer,
  /// termination, initial_cost, final_cost, constraints [{type, label, target, initial,
  /// achieved, relative_error}], iterations_report [{iteration, cost, max_gradient,
  /// step_size, evaluate_seconds, assemble_seconds, factor_seconds, block_energies}].
  nlohmann::json ToJson() const;
};

/// Deforms `reference` as `setup` asks. Energy blocks come from `registry` by id
/// (energy.conformal, energy.areal, energy.curvature, energy.position, energy.length,
/// energy.area, energy.normal_curvature, energy.path_curvature, energy.triangle_metric); a
/// missing block throws formwork::Error naming it. `setup.solver.callback` receives progress
/// and may cancel. `setup.initial_positions`, if set, is where the solve starts (see there).
DeformationResult Deform(const Mesh& reference, const DeformationSetup& setup,
                         const PluginRegistry& registry);

/// The energy of each term Deform minimizes for `setup` (the preservation energies, then the
/// constraints, named as in IterationReport::block_energies) on each face of `reference`, at
/// `positions` (`#V x 3`, usually DeformationResult::positions); see EvaluateFaceEnergies for
/// how residuals are assigned to faces. The terms are built on `reference` itself, so with
/// setup.reinitializations = 0 the values sum to the report's final_cost (and each column to
/// the last iteration's block energy); after re-initializations they measure the result
/// against the original mesh instead of the last round's. Throws formwork::Error for positions
/// of the wrong size or not finite, and whatever Deform throws for the setup.
FaceEnergies DeformationFaceEnergies(const Mesh& reference, const DeformationSetup& setup,
                                     const Positions& positions, const PluginRegistry& registry);

}  // namespace formwork
