// SPDX-License-Identifier: MIT
// Per-sample thresholds of paneling (thesis 4.4, Figs. 4.14-4.16): instead of one global
// (epsilon, delta), every curve-network sample gets its own kink, divergence and deviation
// thresholds, from a list in the design, from a per-vertex field on the reference surface F,
// or from how visible the sample is from ground paths. Schema: docs/paneling.md.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/visibility.h"

namespace formwork {

struct PanelingDesign;
struct CurveNetwork;
class ReferenceSurface;

/// Where one kind of per-sample threshold comes from.
enum class ThresholdSource {
  kGlobal,      ///< the design's global value for every sample ("thresholds"; no deviation limit)
  kList,        ///< one value per sample, in sample order
  kField,       ///< one value per vertex of F, interpolated at the sample's closest point on F
  kVisibility,  ///< VisibilityThreshold of the sample's visibility, between a min and a max
};

/// "global", "list", "field", "visibility".
std::string ThresholdSourceName(ThresholdSource source);

/// The input of one kind of threshold (kink, divergence or deviation), in metres or radians.
struct ThresholdInput {
  ThresholdSource source = ThresholdSource::kGlobal;
  /// The design-file entry it came from ("adaptive_thresholds.kink_deg.list"), for messages.
  std::string entry;
  /// kList: one per curve-network sample; kField: one per vertex of F (a per-vertex array, as a
  /// brush painting on F would write it). Finite and > 0.
  std::vector<double> values;
  /// kVisibility: the tightest and the loosest value, 0 < min <= max.
  double min = 0.0, max = 0.0;
};

/// How visibility is computed and mapped (VisibilityThreshold).
struct VisibilitySettings {
  std::vector<GroundPath> paths;
  double viewpoint_spacing = 2.0;  ///< metres along each path
  /// Distances (metres): seen from nearer than `near` counts fully, from `far` or farther not
  /// at all; far <= 0 means "the bounding-box diagonal of F".
  double near = 0.0, far = -1.0;
  /// The share of viewpoints at which a sample counts as fully visible, in (0, 1].
  double full_visibility = 0.5;
};

/// The "adaptive_thresholds" entry of a design.
struct AdaptiveThresholdDesign {
  ThresholdInput kink, divergence, deviation;
  VisibilitySettings visibility;
  bool uses_visibility() const {
    return kink.source == ThresholdSource::kVisibility || divergence.source == ThresholdSource::kVisibility ||
           deviation.source == ThresholdSource::kVisibility;
  }
};

/// The monotone map from visibility to a threshold: with
///   w = min(1, visibility / full_visibility) * clamp((far - nearest) / (far - near), 0, 1)
/// (w = 1 for nearest <= near when far == near), the threshold is max - w (max - min). Seen by
/// many viewpoints from near: min (tight); unseen (visibility 0, nearest infinite) or seen from
/// `far` only: max (loose). Non-increasing in visibility, non-decreasing in nearest.
double VisibilityThreshold(double visibility, double nearest, double min, double max, double near, double far,
                           double full_visibility);

/// The thresholds every sample of a curve network is held to (the targets of 4.3.3; the
/// schedule adds its offsets to each), with where they came from.
struct SampleThresholds {
  Eigen::VectorXd divergence;  ///< L, metres
  Eigen::VectorXd kink;        ///< L, radians
  Eigen::VectorXd deviation;   ///< L, metres: bound on |d_l|; +infinity = no limit
  ThresholdSource divergence_source = ThresholdSource::kGlobal, kink_source = ThresholdSource::kGlobal,
                  deviation_source = ThresholdSource::kGlobal;
  /// Filled when some source is kVisibility (else empty): per sample, PointVisibility's values.
  Eigen::VectorXd visibility, nearest;
  int num_viewpoints = 0;
  double visibility_seconds = 0.0;  ///< wall time of ComputeVisibility
  /// Every sample the design's global (epsilon, delta) and no deviation limit.
  static SampleThresholds Global(int num_samples, double divergence, double kink);
};

/// Resolves `design.adaptive` on the design's curve network (rest positions on F). Throws
/// formwork::Error "<design>: <entry>: problem" for a list whose length is not the number of
/// samples, a field whose length is not F's number of vertices, and non-finite or
/// non-positive values.
SampleThresholds ResolveSampleThresholds(const PanelingDesign& design, const ReferenceSurface& reference,
                                         const CurveNetwork& network, int num_threads);

/// One sample of a paneling result against its thresholds.
struct SampleOutcome {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< c_l, final
  double visibility = -1.0;  ///< share of viewpoints, -1 when not computed
  double nearest = -1.0;     ///< metres; +infinity unseen, -1 when not computed
  double divergence_threshold = 0, kink_threshold = 0, deviation_threshold = 0;  ///< metres, radians, metres
  /// Achieved: the largest distance from c_l to its panels, the largest kink between two of
  /// them at c_l, and |d_l| (the sample's distance from its rest position on F, along n'_l).
  double divergence = 0, kink = 0, deviation = 0;
  bool met = false;  ///< all three within their thresholds
};

/// The thresholds a paneling result was held to, summarized, and every sample's outcome.
struct SampleThresholdReport {
  struct Summary {
    std::string source;  ///< ThresholdSourceName
    double min = 0, max = 0, mean = 0;
  };
  Summary divergence, kink, deviation;  ///< metres, radians, metres (deviation max/mean may be inf)
  int samples_met = 0;
  int num_viewpoints = 0;
  double visibility_seconds = 0.0;
  std::vector<SampleOutcome> samples;
};

}  // namespace formwork
