// SPDX-License-Identifier: MIT
// Filters in the curvature domain (thesis 3.6, Figs. 3.19 to 3.24): per-vertex target principal
// curvatures (kappa-hat_1, kappa-hat_2) computed from a mesh's curvatures by a list of filters,
// each optionally restricted to a vertex region, and the curvature filters file that describes
// them (the `formwork curvature --filters` JSON). The targets are reconstructed into a surface
// by curvature_processing.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"
#include "formwork/solver.h"

namespace formwork {

/// Per-vertex principal curvature targets, 1/length: a point (kappa-hat_1, kappa-hat_2) per
/// vertex, or, after a clamp with `as_bound`, an interval per curvature,
/// [kappa1, kappa1_upper] and [kappa2, kappa2_upper], which the curvature energy and the score
/// sigma (3.23) measure by the distance to the interval (zero inside).
struct CurvatureTargets {
  Eigen::VectorXd kappa1;  ///< `#V`, the larger target (the interval's lower end if bounded)
  Eigen::VectorXd kappa2;  ///< `#V`, the smaller target (the interval's lower end if bounded)
  /// Empty for point targets; else `#V` each, the upper ends (>= kappa1, kappa2 elementwise).
  Eigen::VectorXd kappa1_upper, kappa2_upper;

  /// True when the targets are intervals (the upper ends are set).
  bool bounded() const { return kappa1_upper.size() > 0; }
  /// `2 #V` interleaved (kappa1, kappa2) per vertex, the layout of energy.curvature's
  /// selection.targets_per_element (the lower ends if bounded).
  Eigen::VectorXd Interleaved() const;
  /// `2 #V` interleaved upper ends, energy.curvature's selection.upper_targets_per_element;
  /// empty for point targets.
  Eigen::VectorXd InterleavedUpper() const;
  /// Per vertex, d1^2 + d2^2 with d_j the distance of `curvatures`' kappa_j to target j: the
  /// point's |kappa_j - kappa-hat_j|, or an interval's distance (zero inside). The summand of
  /// eq. (3.12) and of both sums of (3.23) without the area. `curvatures` is point-valued,
  /// `#V` like these targets.
  Eigen::ArrayXd SquaredDistance(const CurvatureTargets& curvatures) const;
  /// Per vertex and curvature, the point of the target nearest to `curvatures` (the target
  /// itself for points, the curvature clamped to the interval otherwise); point-valued.
  CurvatureTargets NearestTo(const CurvatureTargets& curvatures) const;
};

/// One filter of the list. Which fields count depends on `type`:
/// - "scale": kappa_j -> factor_j kappa_j (`kappa1`, `kappa2`, default 1), e.g. kappa1 -> 2 kappa1.
/// - "constant": kappa_j -> value_j for the values given (`kappa1`, `kappa2`), e.g. kappa2 -> 0.
/// - "negate": kappa_j -> -kappa_j for j in `negate1`, `negate2`, e.g. kappa2 -> -kappa2.
/// - "clamp": both curvatures clamped to [`min`, `max`]; a missing bound is infinite, so
///   {min: -5} is the one-sided clamp [-5, inf] of Fig. 3.23. With `as_bound` the bounds become
///   inequalities instead of targets: each target t turns into an interval, for a lower bound m
///   [m, m] if t < m and [m, t] otherwise (free to bend down to the bound, not up); for an
///   upper bound M [M, M] if t > M and [t, M] otherwise; with both, [m, M] for t inside. With
///   `reach` (multiples of the average one-ring radius) only vertices within that distance of a
///   pinned one (a target beyond a bound; the distance within the connected ball, as the
///   curvature regions B) get free ends, the others keep their point targets. Such a clamp must
///   be the last filter of its list (ApplyCurvatureFilter refuses bounded targets).
/// - "cross_scale": the input mesh's curvatures at the scale `radius` (multiples of the average
///   one-ring radius; the thesis uses 4) become the targets (Fig. 3.21). Reads the mesh, not the
///   targets of the filters before it.
/// - "enhance": feature enhancement (Fig. 3.21): the principal curvature of larger absolute
///   value, kappa_a, is increased in magnitude by `amount` times the difference of the absolute
///   values: kappa_a -> kappa_a + sign(kappa_a) amount (|kappa_a| - |kappa_b|). Enhances convex
///   ridges and concave valleys alike; umbilic points are unchanged.
/// - "bilateral": eq. (3.22), `steps` times: each target becomes the average of the targets of
///   the vertices within 2 `sigma_spatial` (connected through the ball, as the curvature regions
///   B), weighted by a spatial Gaussian phi_c of the distance with deviation `sigma_spatial`
///   (multiples of the average one-ring radius) and a range Gaussian phi_s of the curvature
///   difference with deviation `sigma_curvature` (1/length), for kappa1 and kappa2 separately.
struct CurvatureFilter {
  std::string type;
  std::string label;  ///< for messages: "filters[2] (clamp)"
  /// Vertices the filter changes; empty means all. Filters that average (bilateral) read every
  /// vertex's targets but write only the region.
  std::vector<int> region;
  bool restricted = false;  ///< a region was given (an empty given region changes nothing)
  double kappa1 = 1, kappa2 = 1;                  ///< scale factors
  std::optional<double> value1, value2;           ///< constant values
  bool negate1 = false, negate2 = false;          ///< negate
  std::optional<double> min, max;                 ///< clamp bounds
  bool as_bound = false;                          ///< clamp: bounds as inequalities
  std::optional<double> reach;                    ///< clamp with as_bound: one-ring radii
  double radius = 4;                              ///< cross_scale, one-ring radii
  double amount = 0.5;                            ///< enhance
  double sigma_spatial = 2, sigma_curvature = 0.5;  ///< bilateral
  int steps = 1;                                  ///< bilateral
};

/// One target layer: targets at one scale of the curvature energy. Several layers are the
/// multi-scale targets of Fig. 3.22 (b), one curvature energy each.
struct CurvatureLayer {
  /// Scale of the region B in multiples of the average one-ring radius; 0 is the barycentric
  /// region (the smallest scale).
  double radius = 0;
  double weight = 1;  ///< k_pc of this layer's curvature energy
  std::vector<CurvatureFilter> filters;
};

/// What a curvature filters file asks for: the layers, fixed vertices, weights, solver.
struct CurvatureProcessingSpec {
  std::vector<CurvatureLayer> layers;  ///< at least one
  std::vector<int> fixed;              ///< vertices held in place (sorted, unique)
  /// k_conf, dominant (3.6). E_conf is normalized by the surface area (3.10) and is 2 at the
  /// identity; E_pc (3.12) is not: on the tube of the tests it starts at 62 (kappa2 ->
  /// -kappa2) and 22 (kappa1 -> 2). At k_conf = 1 Gauss-Newton then bends the tube into a
  /// worse local minimum. Measured sigma for those two rows: 0.825 and 0.865 at k_conf = 1,
  /// 0.841 and 0.890 at 3, 0.955 and 0.966 at 10, 0.887 and 0.665 at 30.
  double conformal = 10.0;
  /// k_areal, very small (3.6: "a very small optimization weight k_areal for all our examples").
  double areal = 1e-4;
  /// k_pos of soft positions of all vertices (3.19). Unset: 0 when vertices are fixed, else
  /// 1e-3 against rigid drift (3.6: "fixed ... or soft position constraints ... small weight").
  std::optional<double> position;
  /// Extra solves with the metric energies re-initialized on the result (3.4); the curvature
  /// targets stay.
  int reinitializations = 2;
  /// The stopping rule on the score sigma (3.23). After every Gauss-Newton iteration sigma is
  /// read off the curvature energy (1 - E_pc / E_pc at the input, exact in the first solve;
  /// a re-initialized solve weights E_pc with its own reference's areas, so there the fraction
  /// of E_pc removed is applied to the error left at its start, an estimate): a solve stops
  /// when sigma rose by less than `sigma_tolerance` over the last `sigma_window` iterations, and
  /// the re-initialization rounds stop once a round raised the true sigma by less than
  /// `sigma_tolerance` (that round is kept if it raised sigma at all). 0 turns the rule off:
  /// each solve runs to the solver's own criteria, and rounds go on while they raise sigma.
  /// Off by default because sigma can stall and then rise again: on the tests' tube, kappa1 ->
  /// 2 ends at 0.693 with 1e-3 over 5 iterations instead of 0.966, and kappa2 -> -kappa2's
  /// first solve sits at 0.62 to 0.64 for 10 iterations before it climbs to 0.83. Where it
  /// holds it saves iterations: bunny00's clamp, 35 iterations in 2 solves (sigma 0.9939)
  /// instead of 44 in 3 (0.994); the tube's kappa2 -> -kappa2, 67 instead of 78 (0.9577 both).
  double sigma_tolerance = 0.0;
  int sigma_window = 5;  ///< >= 1 iterations
  /// A goal for sigma: the solve stops after the first iteration whose sigma (read off the
  /// curvature energy as for `sigma_tolerance`) reaches it, and no re-initialization round
  /// follows. For a known quality bar ("realize 95% of the edit"), and for comparing timings at
  /// equal quality. 0 (the default) turns it off; at most 1.
  double sigma_goal = 0.0;
  SolverOptions solver = [] {
    SolverOptions options;
    options.function_tolerance = 1e-7;
    options.max_iterations = 50;
    // Conjugate gradients preconditioned by the last factorization rarely reach the step here:
    // on bunny00 (97,944 unknowns, the curvature energy couples two rings: 12.2 GFlop per
    // factorization) 37 of 45 attempts in four clamp and cross-scale runs stopped unconverged
    // after 18 iterations, each costing about half a factorization before the factorization
    // that follows anyway (BENCHMARKS.md, issue 4).
    options.reuse_factorization = false;
    return options;
  }();
};

/// The input mesh's principal curvatures at scale `radius` (multiples of AverageOneRingRadius of
/// curvature_field.h, the unit of all filter radii and spatial sigmas; 0 = barycentric) as
/// targets: the start of each layer's filter list. B is the connected part of the ball, the
/// region energy.curvature uses (CurvatureRegions), so a layer's targets and its energy agree.
CurvatureTargets MeshCurvatureTargets(const Mesh& mesh, double radius);

/// Applies one filter to `targets` (both `#V`) in place; `mesh` is the input mesh (positions
/// for bilateral distances, curvatures for cross_scale). Throws formwork::Error naming
/// `filter.label` for an unknown type or out-of-range vertex, and for targets that are already
/// intervals (nothing may follow a clamp with `as_bound`: what scaling, averaging or negating
/// an interval should mean is not defined). Targets are left as the filter makes them (kappa1
/// may drop below kappa2); `ApplyCurvatureFilters` orders them at the end.
void ApplyCurvatureFilter(const Mesh& mesh, const CurvatureFilter& filter, CurvatureTargets& targets);

/// Runs `filters` in order on `start` and then orders each vertex's pair so that
/// kappa1 >= kappa2: the energy matches the larger achieved curvature with kappa-hat_1, and a
/// pair is realizable only in that order (kappa2 -> -kappa2 on a saddle swaps them). Intervals
/// are ordered by their ends separately (kappa1 gets the larger lower and the larger upper
/// end): for independent k_a in I_a and k_b in I_b, max(k_a, k_b) ranges over exactly that
/// interval and min(k_a, k_b) over the other. Throws formwork::Error naming the filter if one
/// follows a clamp with `as_bound`.
CurvatureTargets ApplyCurvatureFilters(const Mesh& mesh, const std::vector<CurvatureFilter>& filters,
                                       CurvatureTargets start);

/// The targets of one layer: MeshCurvatureTargets at the layer's radius, then its filters.
CurvatureTargets LayerTargets(const Mesh& mesh, const CurvatureLayer& layer);

/// Builds a spec from a curvature filters document:
/// {"fixed": [vertex selectors], "filters": [filters], "scales": [{"radius", "weight",
/// "filters"}], "weights": {"conformal", "areal", "curvature", "position"}, "solver":
/// {"minimizer", "max_iterations", "function_tolerance", "reinitializations", "threads",
/// "sigma_tolerance", "sigma_window"},
/// "description"}.
/// "filters" is the barycentric layer (weight weights.curvature, default 1); each "scales"
/// entry one more layer. A filter is {"type", "region": vertex selector, ...its parameters}.
/// Throws formwork::Error with one line naming `source`, the entry ("filters[1] (scale).kappa1")
/// and the problem: unknown keys or types, wrong value types, empty regions, no layer.
CurvatureProcessingSpec ParseCurvatureProcessingSpec(const nlohmann::json& document, const Mesh& mesh,
                                                     const std::string& source);

/// Reads and parses a filters file; JSON syntax errors name the line.
CurvatureProcessingSpec ReadCurvatureProcessingSpec(const std::string& path, const Mesh& mesh);

}  // namespace formwork
