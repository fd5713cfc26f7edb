// SPDX-License-Identifier: MIT
// Internal to formwork_engine: the per-sample thresholds (adaptive_thresholds.h) as the steps
// of paneling use them. The schedule of 4.3.3 loosens the design's global targets by offsets;
// a sample's current threshold is its own target plus the same offsets, so a step passes the
// current global thresholds ("current") and the per-sample values follow from State::targets.
#pragma once

#include <ceres/problem.h>

#include "formwork/adaptive_thresholds.h"
#include "paneling_state.h"

namespace formwork::paneling {

/// Sample l's current divergence (metres) and kink (radians) thresholds.
double SampleDivergenceThreshold(const State& state, int l, const PanelingThresholds& current);
double SampleKinkThreshold(const State& state, int l, const PanelingThresholds& current);

/// The loosest current thresholds over the samples of `segment` (registration reach).
PanelingThresholds LoosestThresholds(const State& state, int segment, const PanelingThresholds& current);
/// The loosest current divergence threshold over all samples (the pruning radius: a tighter
/// radius would drop pairs that pass at the loosest samples).
double LoosestDivergence(const State& state, const PanelingThresholds& current);

/// Whether panel `panel` of the current solution meets every one of its samples' targets:
/// its divergence and its kinks at sample l within sample l's target thresholds.
bool PanelWithinTargets(const State& state, const SolutionMeasure& measure, int panel);

/// Share of the current solution's panels within their targets (PanelWithinTargets), percent.
double WithinTargetsPct(const State& state);

/// The per-sample outcome of the current solution against the targets.
SampleThresholdReport MakeSampleThresholdReport(const State& state, const SolutionMeasure& measure);

/// Bounds every d_l of `problem` (a block of one double at &d[l], d one entry per sample) to
/// |d_l| <= the sample's deviation threshold where that is finite, first clamping d_l into
/// the bound.
void BoundDeviations(const State& state, double* d, ceres::Problem* problem);

}  // namespace formwork::paneling
