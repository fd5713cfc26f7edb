// SPDX-License-Identifier: MIT
// Paneling of a freeform design (thesis chapter 4): the interleaved discrete (set cover, 4.3.2)
// and continuous (Gauss-Newton, 4.3.1) optimization of 4.3.3 that picks a mold depot, assigns
// every segment a mold, registers each panel and moves the curve network, to minimize cost
// while meeting the divergence and kink thresholds.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "formwork/crease_detection.h"
#include "formwork/paneling_design.h"
#include "formwork/plugin_registry.h"

namespace formwork {

/// Which algorithm to run. kFull is the thesis's; the other two are the baselines of Fig. 4.11.
enum class PanelingMode {
  kFull,            ///< interleaved iteration of 4.3.3
  kSingleDiscrete,  ///< one discrete step at the target thresholds on the reference network
  kGreedyLocal,     ///< every segment gets its own mold of the cheapest type meeting the
                    ///< thresholds (no reuse; "state-of-the-art commercial tools", Fig. 4.11)
};

/// Progress, reported after every step.
struct PanelingProgress {
  int iteration = 0;        ///< 0 = initialization, 1..iterations, iterations + 1 = final
  int num_iterations = 0;   ///< design.iterations + 1
  std::string stage;        ///< "initialize", "discrete", "continuous", "reinitialize", "final"
  PanelingThresholds thresholds;  ///< the current (epsilon', delta')
  double cost = 0.0;        ///< total cost (4.1) of the current solution
  int molds = 0;
  double seconds = 0.0;     ///< since the start
};

struct PanelingOptions {
  PanelingMode mode = PanelingMode::kFull;
  int num_threads = 2;
  /// Called after every step; return false to cancel (RunPaneling then throws
  /// formwork::Error "paneling: cancelled"). May be empty.
  std::function<bool(const PanelingProgress&)> progress;
};

/// One panel of the result (one per layout face, in layout order).
struct PanelResult {
  int segment = -1;                 ///< layout face index
  std::string type;                 ///< panel type id of its mold
  int mold = -1;                    ///< index into PanelingResult::molds
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();  ///< T_i: mold canonical -> world
  /// The full shape vector to evaluate this panel with (PanelType::ClosestPoint): the mold's
  /// shape with this panel's own placement parameters (PanelType::num_placement_parameters,
  /// e.g. the torus angle sigma) in place. Use this, not MoldResult::shape, for geometry.
  Eigen::VectorXd shape;
  double area = 0.0;                ///< m^2 (of the segment's boundary polygon)
  /// Largest distance from the segment's curve-network samples to the panel (metres): the
  /// divergence of 4.3.1/4.3.2, compared with epsilon.
  double max_divergence = 0.0;
  /// Largest angle (radians) between this panel's normal and a neighbour's at a shared sample,
  /// at the neighbours' closest points to the sample (the kink angle, compared with delta); 0
  /// for a panel without neighbours.
  double max_kink = 0.0;
  /// Largest gap between this panel and a neighbour at a shared sample (metres).
  double max_gap = 0.0;
  /// Divergence and kink within (epsilon_l, delta_l) at each of its samples l (the global
  /// (epsilon, delta) without adaptive thresholds).
  bool within_thresholds = false;
  /// The segment's boundary as curve-network samples (world, final positions), in loop order,
  /// corners included: the trim curve of the panel.
  std::vector<Eigen::Vector3d> boundary;
};

/// One mold of the depot.
struct MoldResult {
  std::string type;
  Eigen::VectorXd shape;            ///< m_k of the panel type (Appendix B)
  int panels = 0;                   ///< panels made with it
  bool custom = false;              ///< a best-fit cubic for a segment no set covered
};

/// What one step did.
struct PanelingStepReport {
  int iteration = 0;
  std::string stage;
  PanelingThresholds thresholds;
  double seconds = 0.0;
  double cost = 0.0;
  int molds = 0;
  int custom_molds = 0;             ///< molds of the solution after the step that are custom
  /// Share of panels within the target thresholds after the step (percent): where the
  /// interleaved iteration gains or loses quality, beside `cost`.
  double within_thresholds_pct = 0.0;
  /// Discrete steps: candidate molds, mold-segment pairs considered (|M'| |S|), pairs left by
  /// the 6D pruning, pairs registered with the nonlinear local registration.
  long long candidates = 0, pairs = 0, pairs_after_pruning = 0, registrations = 0;
  /// Continuous steps: energy (4.7) before and after, Gauss-Newton iterations.
  double energy_before = 0.0, energy_after = 0.0;
  int solver_iterations = 0;
};

struct PanelingResult {
  std::vector<PanelResult> panels;
  std::vector<MoldResult> molds;
  double cost = 0.0;                ///< eq. 4.1 with the design's cost set
  double mold_cost = 0.0, panel_cost = 0.0;
  struct TypeCount {
    int molds = 0;
    int panels = 0;
  };
  std::map<std::string, TypeCount> by_type;  ///< keyed by every allowed panel type id
  double max_divergence = 0.0;      ///< metres, over all panels
  double max_kink = 0.0;            ///< radians
  double max_gap = 0.0;             ///< metres
  double within_thresholds_pct = 0.0;  ///< share of panels within (epsilon, delta), percent
  int custom_molds = 0;
  /// Deviation of the curve network from F (metres): largest and mean distance of the samples
  /// to F (closest points on F by an AABB tree).
  double max_deviation = 0.0, mean_deviation = 0.0;
  int num_samples = 0;              ///< curve-network samples L
  /// Sharp features (crease_detection.h): the crease edges used (listed and detected), and the
  /// kink angles of the pairs of panels at a sample with a crease between them and without.
  std::vector<LayoutEdge> crease_edges;
  KinkStatistics crease_kink, smooth_kink;
  /// Over all discrete steps: pairs after pruning / pairs considered.
  double pruning_share = 0.0;
  double seconds = 0.0;
  std::vector<PanelingStepReport> steps;
  PanelingThresholds target;
  PanelingWeights weights;          ///< as used (kink derived if it was < 0)
  /// kFull: which solution is returned. The interleaved iteration's ("interleaved"), unless a
  /// discrete step at the target thresholds on the reference network (the kSingleDiscrete
  /// solution, computed as a safeguard) has more panels within the thresholds, or as many at a
  /// lower cost ("single_discrete"); the interleaved solution's cost is then in
  /// `interleaved_cost`. Other modes: the mode's own solution ("single_discrete", "greedy").
  std::string selected;
  double interleaved_cost = 0.0;
  double interleaved_within_pct = 0.0;
  /// The per-sample thresholds the result was held to (min, max, mean, source), how many
  /// samples meet them, and every sample's outcome (adaptive_thresholds.h).
  SampleThresholdReport sample_thresholds;
};

/// Runs the paneling. Panel types come from `registry` by the design's ids. Throws
/// formwork::Error for an unknown panel type ("design.json: panel_types[2]: unknown panel type
/// 'panel.cone' (known: ...)"), a layout not lying on F (a layout vertex farther from F than
/// 1% of the layout's bounding-box diagonal, naming the vertex), degenerate segments (zero
/// area, repeated vertices), or cancellation. Never returns non-finite numbers.
PanelingResult RunPaneling(const PanelingDesign& design, const PluginRegistry& registry,
                           const PanelingOptions& options = {});

}  // namespace formwork
