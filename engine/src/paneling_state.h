// SPDX-License-Identifier: MIT
// Internal to formwork_engine: the state the steps of paneling (paneling.cc,
// paneling_discrete.cc, paneling_continuous.cc) share: the curve network and its displacements,
// the panel types with their costs, the mold depot and every panel's mold and placement.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/crease_detection.h"
#include "formwork/curve_network.h"
#include "formwork/panel_registration.h"
#include "formwork/panel_type.h"
#include "formwork/paneling.h"
#include "formwork/reference_surface.h"
#include "paneling_restrictions.h"

namespace formwork::paneling {

struct TypeEntry {
  std::string id;
  std::unique_ptr<PanelType> type;
  PanelCost cost;
  /// On the design's panel_types: false for panel.cubic when it serves custom molds alone, and
  /// for types only per-segment lists allow (TypeAllowed).
  bool allowed = true;
};

struct Mold {
  int type = -1;           ///< index into State::types
  Eigen::VectorXd shape;   ///< full shape; the placement part is that of the segment it came from
  bool custom = false;
};

struct Panel {
  int mold = -1;
  PanelPlacement placement;
};

struct State {
  const PanelingDesign* design = nullptr;
  const ReferenceSurface* reference = nullptr;
  CurveNetwork network;
  Eigen::VectorXd d;                  ///< L displacements along the rest normals
  Eigen::MatrixX3d sample_normals;    ///< L x 3: normals the discrete step registers against
  /// Per segment, interior points of F (and their normals) that join the boundary samples for
  /// fitting only (boundary samples alone do not determine a cubic on a triangle).
  std::vector<Eigen::MatrixX3d> interior_points, interior_normals;
  std::vector<TypeEntry> types;
  int cubic_type = -1;                ///< the type custom molds use
  std::vector<Mold> molds;
  std::vector<Panel> panels;          ///< one per segment
  RegistrationWeights weights;
  PanelingWeights global_weights;
  /// Every sample's target thresholds (paneling_thresholds.h; the global ones when the design
  /// has no adaptive_thresholds).
  SampleThresholds targets;
  int num_threads = 2;
  CreaseSides creases;                ///< sharp features: no kink threshold or energy across them
  SegmentRestrictions restrictions;   ///< mold-reuse restrictions the discrete step keeps

  int num_segments() const { return network.num_segments(); }
  const PanelType& TypeOf(int panel) const { return *types[molds[panels[panel].mold].type].type; }
  /// The segment's boundary samples at their current positions with `sample_normals`.
  SegmentGeometry Geometry(int segment) const;
  /// Boundary samples plus interior points, for PanelType::Fit and FitSegmentCubic.
  void FitPoints(int segment, Eigen::MatrixX3d* points, Eigen::MatrixX3d* normals) const;
  double PanelCostOf(int type, int segment) const;
  /// Total cost (4.1): every used mold once plus every panel.
  double TotalCost() const;
  int UsedMolds() const;
  /// Of those, the custom molds (best-fit cubics of segments no set covered).
  int UsedCustomMolds() const;
  /// Drops molds no panel uses and renumbers.
  void CompactMolds();
};

/// Whether a local measure of `segment` meets the current thresholds at each of its samples:
/// divergence <= epsilon_l and the angle to the sample normal <= delta_l / 2 (two panels each
/// within delta_l / 2 of the common normal kink by at most delta_l), where (epsilon_l, delta_l)
/// are the sample's targets moved by the schedule's offset `current` - the design's targets
/// (paneling_thresholds.cc).
bool MeetsThresholds(const State& state, int segment, const PlacementMeasure& measure,
                     const PanelingThresholds& current);

/// Fits a new mold of `type` to `segment` (PanelType::Fit, then local registration with all
/// shape parameters free). False if the type cannot fit the points.
bool FitNewMold(const State& state, int type, int segment, PanelPlacement* placement, PlacementMeasure* measure);

/// Runs `body(i)` for i in [0, n) on state.num_threads threads.
void ParallelFor(int num_threads, int n, const std::function<void(int)>& body);

/// Per-sample and per-panel quality of the current solution.
struct SolutionMeasure {
  /// Kink angles of every pair of panels at a sample, split by whether a crease separates the
  /// two (those count in no kink statistic below).
  std::vector<double> crease_kinks, smooth_kinks;
  std::vector<double> max_divergence, max_kink, max_gap;  ///< per panel
  Eigen::MatrixX3d panel_normals_mean;  ///< L x 3: mean of the adjacent panels' normals
  /// Per sample l, per adjacent panel (network.sample_segments[l]'s order): the divergence
  /// |c_l - x_i(l)| and the largest kink angle with another adjacent panel at l.
  std::vector<std::vector<double>> sample_divergence, sample_kink;
};
SolutionMeasure MeasureSolution(const State& state);

/// The discrete step of 4.3.2 at thresholds (epsilon', delta'); replaces molds and panels.
PanelingStepReport DiscreteStep(State& state, const PanelingThresholds& thresholds);
/// The continuous step of 4.3.1: Gauss-Newton on (4.7) with the assignments fixed.
PanelingStepReport ContinuousStep(State& state, int max_iterations);

}  // namespace formwork::paneling
