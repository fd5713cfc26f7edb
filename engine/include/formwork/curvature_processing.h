// SPDX-License-Identifier: MIT
// Curvature-domain shape processing (thesis 3.6, Fig. 3.19): target principal curvatures from
// filters (curvature_filter.h) are reconstructed into a surface by the deformation pipeline with
// the principal-curvature energy (3.12) towards the targets, a dominant conformal energy, a very
// small areal weight, fixed vertices or weak soft positions, and the iterative metric
// re-initialization of 3.4; the score sigma (3.23) says how well the targets were met.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/curvature_filter.h"
#include "formwork/deformation.h"
#include "formwork/mesh.h"
#include "formwork/plugin_registry.h"

namespace formwork {

/// The score of eq. (3.23):
///   sigma = 1 - sum_i A_vi |kappa-hat_i - kappa'_i|^2 / sum_i A_vi |kappa-hat_i - kappa_i|^2,
/// with |.|^2 over both principal curvatures, kappa the original model's and kappa' the result's
/// curvatures, A_vi the barycentric areas of the original model. With interval targets (a clamp
/// with as_bound) |kappa-hat_i - kappa_i| is the distance to the interval in both sums
/// (CurvatureTargets::SquaredDistance), so vertices whose original curvature is inside count in
/// the denominator with zero. 1 means the targets are met; 0
/// that the result is as far from them as the original; negative, farther. Scale and sampling
/// invariant. If the targets equal the original curvatures (an empty denominator) sigma is 1
/// when the result also matches them, else -inf. All vectors `#V`.
double CurvatureScore(const Eigen::VectorXd& areas, const CurvatureTargets& targets,
                      const CurvatureTargets& original, const CurvatureTargets& achieved);

/// Summary statistics of a per-vertex quantity, area-weighted where it matters.
struct CurvatureStatistics {
  double min = 0, max = 0, mean = 0;  ///< mean weighted by A_vi
  double rms = 0;                     ///< sqrt(sum A_vi x^2 / sum A_vi)
  nlohmann::json ToJson() const;
};
CurvatureStatistics ComputeCurvatureStatistics(const Eigen::VectorXd& values, const Eigen::VectorXd& areas);

/// How one target layer came out.
struct CurvatureLayerOutcome {
  double radius = 0;  ///< one-ring radii
  double weight = 1;
  double sigma = 0;   ///< eq. (3.23) for this layer
  CurvatureTargets original, targets, achieved;  ///< at this layer's scale
  /// kappa1 and kappa2 statistics of each; error = |kappa-hat - kappa'| per vertex over both
  /// (the distance to the intervals if bounded). For interval targets, target1/2 are of the
  /// point of each interval nearest the original curvature (CurvatureTargets::NearestTo).
  CurvatureStatistics original1, original2, target1, target2, achieved1, achieved2, error;
  /// Interval targets only: statistics of the lower and upper ends.
  CurvatureStatistics lower1, lower2, upper1, upper2;
  /// Vertices whose curvature at this scale no solve can change (they and every vertex their
  /// tensor depends on are fixed): their targets are their original curvatures, whatever the
  /// filters asked, so they count in neither sum of sigma.
  int frozen = 0;
};

/// One solve of `ProcessCurvature`: the first, then each re-initialization round (3.4).
struct CurvatureSolveOutcome {
  int iterations = 0;
  double sigma = 0;     ///< eq. (3.23) over all layers for this solve's result
  double seconds = 0;   ///< wall time of the solve
  bool kept = false;    ///< false: it did not raise sigma and was discarded
  /// The solver's termination, or "sigma" when the stopping rule on sigma ended the solve
  /// (CurvatureProcessingSpec::sigma_tolerance).
  std::string termination;
  /// Sigma after each iteration, iteration 0 (the solve's start) first, read off the curvature
  /// energy as the stopping rule reads it (CurvatureProcessingSpec::sigma_tolerance): exact in
  /// the first solve; in later ones it starts at the previous solve's sigma and is an estimate.
  std::vector<double> sigma_trace;
  /// Per Gauss-Newton step (iteration 1 first): the CG iterations of its linear solve
  /// (IterationReport::linear_iterations), and how many steps factorized J^T J exactly.
  std::vector<int> linear_iterations;
  int factorizations = 0;
  /// Wall seconds of the solve's steps: residuals and Jacobians (line search included),
  /// assembly of J^T J, and the linear solves (IterationReport's split, summed).
  double evaluate_seconds = 0, assemble_seconds = 0, factor_seconds = 0;
};

struct CurvatureProcessingResult {
  Mesh mesh;  ///< the reconstructed surface (connectivity of the input)
  /// Eq. (3.23) over all layers together (sums of numerators and denominators): equal to the
  /// one layer's sigma in single-scale processing.
  double sigma = 0;
  std::vector<CurvatureLayerOutcome> layers;
  DeformationResult deformation;  ///< of the last kept solve
  int iterations = 0;     ///< Gauss-Newton iterations over all solves
  int solves = 0;         ///< solves performed: 1 + re-initializations tried
  /// Solves whose result was kept: a re-initialization round that does not raise sigma is
  /// discarded and ends the iteration (3.4 "until convergence").
  int kept_solves = 0;
  std::vector<CurvatureSolveOutcome> rounds;  ///< one per solve performed, in order
  double seconds = 0;     ///< wall time of the whole processing (targets, solves, scoring)
  double solve_seconds = 0;  ///< of the solves alone
  int num_vertices = 0, num_fixed = 0;

  /// The report of `formwork curvature --report`: sigma, iterations, seconds, solve_seconds,
  /// solves, kept_solves, converged, termination, vertices, fixed, layers [{radius, weight, sigma,
  /// frozen, original, target, achieved: {kappa1, kappa2: {min, max, mean, rms}}, error, and for
  /// interval targets target_lower, target_upper}],
  /// final_cost, rounds [{iterations, sigma, seconds, kept, termination, sigma_trace}].
  nlohmann::json ToJson() const;
};

/// The DeformationSetup of one solve of `ProcessCurvature`: one "curvature" constraint per layer
/// (its targets interleaved), weights conformal / areal / position of `spec`, fixed vertices,
/// reinitializations and solver options. `targets` holds one entry per layer.
DeformationSetup CurvatureDeformationSetup(const Mesh& mesh, const CurvatureProcessingSpec& spec,
                                           const std::vector<CurvatureTargets>& targets);

/// Per vertex, whether its curvature at `absolute_radius` (mesh length units; 0 = barycentric)
/// is out of reach of the solve: the vertex and all vertices its tensor (3.13) depends on
/// (CurvatureStencil::vertices) are in `fixed` (sorted, unique). With no fixed vertex, none.
std::vector<bool> FrozenCurvatures(const Mesh& mesh, const std::vector<int>& fixed, double absolute_radius);

/// Computes each layer's targets on `mesh` (a frozen vertex, see FrozenCurvatures, keeps its
/// original curvatures as targets), reconstructs with up to `spec.reinitializations`
/// re-initialization rounds (3.4), stopping early when a round does not raise sigma (or, with
/// `spec.sigma_tolerance`, raises it by less than that; solves stop by the same rule), and
/// scores. Throws formwork::Error if `spec.sigma_tolerance` < 0 or `spec.sigma_window` < 1. Energy blocks come from
/// `registry` (energy.curvature, energy.conformal, energy.areal, energy.position). Throws
/// formwork::Error if a block is missing or the spec has no layer.
CurvatureProcessingResult ProcessCurvature(const Mesh& mesh, const CurvatureProcessingSpec& spec,
                                           const PluginRegistry& registry);

}  // namespace formwork
