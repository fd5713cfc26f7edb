// SPDX-License-Identifier: MIT
#include "paneling_thresholds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formwork::paneling {
namespace {

// The sample's target relative to the design's global one, added to the current global value:
// with global targets the difference is exactly 0, so the check is the global one bit for bit.
double Shifted(double current, double target, double global) { return current + (target - global); }

SampleThresholdReport::Summary Summarize(const Eigen::VectorXd& values, ThresholdSource source) {
  SampleThresholdReport::Summary summary;
  summary.source = ThresholdSourceName(source);
  if (values.size() == 0) return summary;
  summary.min = values.minCoeff();
  summary.max = values.maxCoeff();
  summary.mean = values.mean();
  return summary;
}

}  // namespace

double SampleDivergenceThreshold(const State& state, int l, const PanelingThresholds& current) {
  return Shifted(current.divergence, state.targets.divergence[l], state.design->thresholds.divergence);
}

double SampleKinkThreshold(const State& state, int l, const PanelingThresholds& current) {
  return Shifted(current.kink, state.targets.kink[l], state.design->thresholds.kink);
}

bool MeetsThresholds(const State& state, int segment, const PlacementMeasure& measure,
                     const PanelingThresholds& current) {
  if (!measure.valid) return false;
  const std::vector<int>& loop = state.network.segment_loops[segment];
  if (measure.divergences.size() != loop.size() || measure.angles.size() != loop.size()) {
    // A measure without per-sample values: hold it to the segment's tightest thresholds.
    double divergence = std::numeric_limits<double>::infinity(), kink = divergence;
    for (int l : loop) {
      divergence = std::min(divergence, SampleDivergenceThreshold(state, l, current));
      kink = std::min(kink, SampleKinkThreshold(state, l, current));
    }
    return measure.max_divergence <= divergence && measure.max_angle <= 0.5 * kink;
  }
  for (size_t k = 0; k < loop.size(); ++k) {
    // Each of the two panels at a sample within half the kink threshold of the common normal
    // keeps their kink within it.
    if (!(measure.divergences[k] <= SampleDivergenceThreshold(state, loop[k], current)) ||
        !(measure.angles[k] <= 0.5 * SampleKinkThreshold(state, loop[k], current))) {
      return false;
    }
  }
  return true;
}

PanelingThresholds LoosestThresholds(const State& state, int segment, const PanelingThresholds& current) {
  PanelingThresholds loosest{0.0, 0.0};
  for (int l : state.network.segment_loops[segment]) {
    loosest.divergence = std::max(loosest.divergence, SampleDivergenceThreshold(state, l, current));
    loosest.kink = std::max(loosest.kink, SampleKinkThreshold(state, l, current));
  }
  return loosest;
}

double LoosestDivergence(const State& state, const PanelingThresholds& current) {
  double loosest = current.divergence;
  for (int l = 0; l < state.network.num_samples(); ++l) {
    loosest = std::max(loosest, SampleDivergenceThreshold(state, l, current));
  }
  return loosest;
}

bool PanelWithinTargets(const State& state, const SolutionMeasure& measure, int panel) {
  const PanelingThresholds& target = state.design->thresholds;
  for (int l : state.network.segment_loops[panel]) {
    const std::vector<int>& adjacent = state.network.sample_segments[l];
    for (size_t a = 0; a < adjacent.size(); ++a) {
      if (adjacent[a] != panel) continue;
      if (!(measure.sample_divergence[l][a] <= SampleDivergenceThreshold(state, l, target)) ||
          !(measure.sample_kink[l][a] <= SampleKinkThreshold(state, l, target))) {
        return false;
      }
    }
  }
  return true;
}

double WithinTargetsPct(const State& state) {
  const int n = state.num_segments();
  if (n == 0) return 100.0;
  const SolutionMeasure measure = MeasureSolution(state);
  int within = 0;
  for (int i = 0; i < n; ++i) within += PanelWithinTargets(state, measure, i) ? 1 : 0;
  return 100.0 * within / n;
}

SampleThresholdReport MakeSampleThresholdReport(const State& state, const SolutionMeasure& measure) {
  const CurveNetwork& network = state.network;
  const SampleThresholds& targets = state.targets;
  SampleThresholdReport report;
  report.divergence = Summarize(targets.divergence, targets.divergence_source);
  report.kink = Summarize(targets.kink, targets.kink_source);
  report.deviation = Summarize(targets.deviation, targets.deviation_source);
  report.num_viewpoints = targets.num_viewpoints;
  report.visibility_seconds = targets.visibility_seconds;
  const bool has_visibility = targets.visibility.size() == network.num_samples();
  report.samples.resize(network.num_samples());
  for (int l = 0; l < network.num_samples(); ++l) {
    SampleOutcome& sample = report.samples[l];
    sample.position = network.rest.row(l).transpose() + state.d[l] * network.normals.row(l).transpose();
    if (has_visibility) {
      sample.visibility = targets.visibility[l];
      sample.nearest = targets.nearest[l];
    }
    sample.divergence_threshold = targets.divergence[l];
    sample.kink_threshold = targets.kink[l];
    sample.deviation_threshold = targets.deviation[l];
    for (double value : measure.sample_divergence[l]) sample.divergence = std::max(sample.divergence, value);
    for (double value : measure.sample_kink[l]) sample.kink = std::max(sample.kink, value);
    sample.deviation = std::abs(state.d[l]);
    // The bound of the continuous step holds |d_l| at the threshold up to rounding.
    sample.met = sample.divergence <= sample.divergence_threshold && sample.kink <= sample.kink_threshold &&
                 sample.deviation <= sample.deviation_threshold * (1 + 1e-9);
    report.samples_met += sample.met ? 1 : 0;
  }
  return report;
}

void BoundDeviations(const State& state, double* d, ceres::Problem* problem) {
  for (int l = 0; l < state.network.num_samples(); ++l) {
    const double bound = state.targets.deviation[l];
    if (!std::isfinite(bound)) continue;
    d[l] = std::clamp(d[l], -bound, bound);
    problem->SetParameterLowerBound(&d[l], 0, -bound);
    problem->SetParameterUpperBound(&d[l], 0, bound);
  }
}

}  // namespace formwork::paneling
