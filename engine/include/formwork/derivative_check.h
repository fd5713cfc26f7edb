// SPDX-License-Identifier: MIT
// The shipped derivative check for energy blocks, the project's own and plugins': every residual
// block's analytic Jacobian against central finite differences, at random configurations near
// the reference geometry. What Ceres' GradientChecker is to a cost function, for a whole block.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "formwork/energy_block.h"
#include "formwork/mesh.h"
#include "formwork/parameter.h"

namespace formwork {

/// How the check probes. Lengths are relative to the mesh scale, the mean edge length of the
/// reference mesh, so the same options fit a mesh in millimetres and one in metres.
struct DerivativeCheckOptions {
  /// Random configurations: the reference positions plus a uniform random displacement per
  /// coordinate in [-displacement, displacement] x scale, seeded by `seed` + configuration.
  int num_configurations = 3;
  double displacement = 0.1;
  unsigned seed = 1;
  /// Central differences (r(x + h e) - r(x - h e)) / 2h with h = step x scale. 1e-6 of an edge
  /// keeps both the truncation error (~ (h / edge)^2) and the rounding error (~ 1e-16 edge / h)
  /// near 1e-10 of the Jacobian's size.
  double step = 1e-6;
  /// A residual block passes if its relative error (ResidualBlockCheck) is at most this.
  double tolerance = 1e-6;
  /// Threads of the evaluation cache's refresh (energy_support.h).
  int num_threads = 1;
};

/// One residual block at one configuration.
struct ResidualBlockCheck {
  int configuration = 0;   ///< 0 .. num_configurations - 1 (or the caller's index)
  int residual_block = 0;  ///< index in the order the energy block added its residual blocks
  int num_residuals = 0;
  /// False if the cost function's Evaluate returned false at the configuration or at one of
  /// the finite-difference points; such a block fails.
  bool evaluated = true;
  /// max |J_analytic - J_fd| over the block's entries, in residual units per length unit.
  double max_absolute_error = 0;
  /// max_absolute_error / max(max |J_analytic|, max |J_fd|, max |r| / scale): the error
  /// relative to the block's largest entry (entrywise relative errors are noise where an
  /// entry is near zero); the |r| / scale floor keeps a block whose Jacobian vanishes from
  /// failing on rounding noise.
  double max_relative_error = 0;
  /// The worst entry: residual row, vertex (the parameter block positions + 3 vertex) and
  /// coordinate 0..2 (x, y, z); -1 where the block has no entries or did not evaluate.
  int worst_residual = -1;
  int worst_vertex = -1;
  int worst_coordinate = -1;
  double worst_analytic = 0;  ///< J_analytic and J_fd at the worst entry
  double worst_finite_difference = 0;
  bool passed = true;
};

/// The result of checking one energy block. Copyable data.
struct DerivativeCheckReport {
  std::string energy;   ///< the name given to the check, usually the block's id
  double tolerance = 0;
  double scale = 0;     ///< mean edge length of the reference
  int num_configurations = 0;
  int num_residual_blocks = 0;  ///< residual blocks the energy block added per configuration
  int num_checked = 0;          ///< residual blocks probed, over all configurations
  int num_failed = 0;
  double max_absolute_error = 0;  ///< over all probed blocks
  double max_relative_error = 0;
  /// Every probed residual block, configuration by configuration.
  std::vector<ResidualBlockCheck> blocks;

  /// True if at least one residual block was probed and none failed. An energy block that adds
  /// no residual blocks (e.g. an empty selection) does not pass: nothing was checked.
  bool passed() const { return num_checked > 0 && num_failed == 0; }
  /// The failing blocks, in order.
  std::vector<ResidualBlockCheck> failures() const;
  /// One line, e.g. "energy.areal: passed, 3 configurations x 1280 residual blocks, max
  /// relative error 2.1e-10 (tolerance 1e-06)", or for a failure "energy.x: FAILED, 12 of 3840
  /// ... worst: configuration 0, residual block 17, residual 0, vertex 5 y: analytic 1.1 vs
  /// finite difference 1 (relative error 0.091)".
  std::string Summary() const;
};

/// Checks `block` (reported as `name`) on `reference` with `selection` (and optional `#V x 3`
/// row-major soft-position `targets` and `#V` `vertex_weights`, as EnergyContext): at each of
/// `options.num_configurations` random configurations it adds the block's residuals to a fresh
/// ceres::Problem with an EvaluationCache (as EnergyProblem builds a term), refreshes the cache,
/// evaluates every residual block's analytic Jacobian and compares it with central
/// differences, which call the cost functions on perturbed copies of their parameters (outside
/// a cache refresh, so they exercise the path where a cost function computes everything
/// itself). `selection`, `targets` and `vertex_weights` must stay valid during the call.
/// Throws what AddResiduals throws (formwork::Error for a context that does not fit) and
/// formwork::Error for options out of range (no configuration, step or tolerance not > 0) or
/// a reference without edges.
DerivativeCheckReport CheckDerivatives(const std::string& name, const EnergyBlock& block,
                                       const Mesh& reference, const EnergySelection& selection = {},
                                       const DerivativeCheckOptions& options = {},
                                       const double* targets = nullptr,
                                       const Eigen::VectorXd* vertex_weights = nullptr);

/// The same for a registered block type: creates the block from `values` (unresolved: checked
/// and completed with defaults by ResolveParameters) and reports it under `descriptor.id`.
DerivativeCheckReport CheckDerivatives(const EnergyBlockDescriptor& descriptor,
                                       const ParameterValues& values, const Mesh& reference,
                                       const EnergySelection& selection = {},
                                       const DerivativeCheckOptions& options = {},
                                       const double* targets = nullptr,
                                       const Eigen::VectorXd* vertex_weights = nullptr);

/// One configuration given by the caller: `positions` (`#V x 3`), checked as above and
/// appended to `report` (which must have been started by BeginDerivativeCheck) as
/// configuration `report->num_configurations`. For tests that probe their own deformations
/// (large stretches, near-degenerate triangles) rather than random displacements.
void CheckDerivativesAt(const EnergyBlock& block, const Mesh& reference, const Positions& positions,
                        const EnergySelection& selection, const DerivativeCheckOptions& options,
                        DerivativeCheckReport* report, const double* targets = nullptr,
                        const Eigen::VectorXd* vertex_weights = nullptr);

/// An empty report for `name` on `reference` (scale and tolerance set) for CheckDerivativesAt.
DerivativeCheckReport BeginDerivativeCheck(const std::string& name, const Mesh& reference,
                                           const DerivativeCheckOptions& options);

}  // namespace formwork
