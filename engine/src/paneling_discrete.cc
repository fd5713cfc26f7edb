// SPDX-License-Identifier: MIT
// The discrete step of paneling (thesis 4.3.2): candidate molds (every allowed type fitted to
// every segment, plus the current depot), pruning of mold-segment pairs in the 6D metric space
// of Appendix B, local registration of the survivors, the sets S_k, the greedy set cover of
// A.2, custom cubic molds for uncovered segments, and the gather step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

#include "formwork/error.h"
#include "formwork/panel_metric.h"
#include "formwork/set_cover.h"
#include "paneling_state.h"
#include "paneling_thresholds.h"

namespace formwork::paneling {
namespace {

// A mold-segment pair that meets the thresholds, with the placement registration found.
struct Fit {
  int mold = -1;
  PanelPlacement placement;
  double max_divergence = 0;
};

// Nearest candidates of each panel type kept per segment after the range query: the 6D
// distance estimates the registration error, so the closest ones are the ones worth
// registering, and beyond a few dozen the same molds repeat with tiny differences. The cap is per
// type because fits of different types to similar segments are all near: a common cap let the
// double-curved fits crowd out the cheap cylinders on a cylinder facade.
constexpr int kMaxMatchesPerType = 32;
// Pairs whose initial placement misses the thresholds by more than this factor are not
// registered: registration moves a panel by a fraction of its error, not by several times it.
constexpr double kRegistrationReach = 4.0;
constexpr int kPairRegistrationIterations = 8;
// Values of a placement parameter each mold enters the 6D index with (besides its own).
constexpr int kPlacementSamples = 7;

}  // namespace

PanelingStepReport DiscreteStep(State& state, const PanelingThresholds& thresholds) {
  const auto start = std::chrono::steady_clock::now();
  const int num_segments = state.num_segments();
  PanelingStepReport report;
  report.stage = "discrete";
  report.thresholds = thresholds;

  // Representative cubics C_i (in their principal frames) and half side lengths.
  std::vector<SegmentCubic> representatives(num_segments);
  std::vector<char> has_representative(num_segments, 0);
  std::vector<double> half_sides(num_segments);
  ParallelFor(state.num_threads, num_segments, [&](int i) {
    half_sides[i] = 0.5 * std::sqrt(state.network.segment_areas[i]);
    Eigen::MatrixX3d points, normals;
    state.FitPoints(i, &points, &normals);
    try {
      representatives[i] = FitSegmentCubic(points, normals);
      has_representative[i] = 1;
    } catch (const Error&) {
    }
  });

  // Candidate molds M': the current depot, then one new mold per allowed type and segment
  // (types without shape parameters are one mold whatever segment they are fitted to).
  std::vector<Mold> candidates;
  for (const Mold& mold : state.molds) candidates.push_back(mold);
  std::vector<std::vector<Fit>> fits(num_segments);
  std::map<int, int> shapeless_mold;  // type -> candidate index
  for (size_t t = 0; t < state.types.size(); ++t) {
    if (!TypeAllowedAnywhere(state, static_cast<int>(t)) || state.types[t].type->num_shape_parameters() != 0) continue;
    int index = -1;
    for (size_t k = 0; k < candidates.size(); ++k) {
      if (candidates[k].type == static_cast<int>(t)) index = static_cast<int>(k);
    }
    if (index < 0) {
      index = static_cast<int>(candidates.size());
      candidates.push_back({static_cast<int>(t), Eigen::VectorXd(0), false});
    }
    shapeless_mold[static_cast<int>(t)] = index;
  }
  struct NewFit {
    int type;
    Fit fit;
    bool meets;  // within the thresholds on the segment it was fitted to
  };
  std::vector<std::vector<NewFit>> new_fits(num_segments);
  std::vector<Fit> current_fits(num_segments);
  ParallelFor(state.num_threads, num_segments, [&](int i) {
    for (size_t t = 0; t < state.types.size(); ++t) {
      if (!TypeAllowed(state, i, static_cast<int>(t))) continue;
      Fit fit;
      PlacementMeasure measure;
      if (!FitNewMold(state, static_cast<int>(t), i, &fit.placement, &measure)) continue;
      fit.max_divergence = measure.max_divergence;
      // Kept as a candidate even when it misses the thresholds here: it may suit others.
      new_fits[i].push_back({static_cast<int>(t), fit, MeetsThresholds(state, i, measure, thresholds)});
    }
  });
  for (int i = 0; i < num_segments; ++i) {
    for (auto& [type, fit, meets] : new_fits[i]) {
      auto shapeless = shapeless_mold.find(type);
      if (shapeless != shapeless_mold.end()) {
        fit.mold = shapeless->second;
      } else {
        fit.mold = static_cast<int>(candidates.size());
        candidates.push_back({type, fit.placement.shape, false});
      }
      if (meets) fits[i].push_back(fit);
    }
  }
  // The current solution's own panels: a segment whose panel (as the continuous step left its
  // mold shape and placement) meets the thresholds is in its mold's set S_k with that placement.
  // Found through the 6D index instead, the pair would be placed from the representative's
  // principal frame and registered locally for a few iterations only, which can miss the
  // globally registered placement; the set cover could then lose a mold the current solution
  // reuses and cost more than the solution it started from.
  ParallelFor(state.num_threads, num_segments, [&](int i) {
    const Panel& panel = state.panels[i];
    if (panel.mold < 0 || panel.mold >= static_cast<int>(state.molds.size())) return;
    const Mold& mold = state.molds[panel.mold];
    if (!TypeAllowed(state, i, mold.type)) return;
    const PlacementMeasure measure =
        MeasurePlacement(*state.types[mold.type].type, panel.placement, state.Geometry(i), state.weights);
    if (!MeetsThresholds(state, i, measure, thresholds)) return;
    Fit fit;
    fit.mold = panel.mold;  // the depot comes first among the candidates, in its own order
    fit.placement = panel.placement;
    fit.max_divergence = measure.max_divergence;
    current_fits[i] = std::move(fit);
  });
  for (int i = 0; i < num_segments; ++i) {
    if (current_fits[i].mold >= 0) fits[i].push_back(std::move(current_fits[i]));
  }
  report.candidates = static_cast<long long>(candidates.size());
  report.pairs = report.candidates * num_segments;

  // Pruning: 6D range query around each representative, one index per size class of segments.
  // A mold whose type has placement parameters (the torus angle sigma) can make a panel at any
  // value of them, so it enters the index once per value in a small set: the quantiles of the
  // values its type's candidates were fitted at (a torus at one sigma alone would prune the
  // panels that reuse it further along the meridian, tests/paneling_figures/fig_b1_test.cc).
  struct Entry {
    int mold;
    Eigen::VectorXd shape;
  };
  std::vector<Entry> entries;
  std::map<int, std::vector<double>> placement_values;  // type -> sorted values of its first placement parameter
  for (const Mold& mold : candidates) {
    const int num_placement = state.types[mold.type].type->num_placement_parameters();
    if (num_placement > 0) placement_values[mold.type].push_back(mold.shape[mold.shape.size() - num_placement]);
  }
  for (auto& [type, values] : placement_values) std::sort(values.begin(), values.end());
  for (size_t k = 0; k < candidates.size(); ++k) {
    const Mold& mold = candidates[k];
    entries.push_back({static_cast<int>(k), mold.shape});
    const PanelType& type = *state.types[mold.type].type;
    const int num_placement = type.num_placement_parameters();
    if (num_placement == 0) continue;
    const std::vector<double>& values = placement_values[mold.type];
    for (int q = 0; q < kPlacementSamples; ++q) {
      Eigen::VectorXd shape = mold.shape;
      shape[shape.size() - num_placement] = values[(values.size() - 1) * q / (kPlacementSamples - 1)];
      if (type.IsValidShape(shape)) entries.push_back({static_cast<int>(k), shape});
    }
  }
  // One index per panel type, so that each type's nearest candidates are found directly.
  std::map<int, std::vector<int>> type_entries;  // type -> entries
  std::map<int, std::vector<PanelCubic>> type_taylor;
  for (size_t e = 0; e < entries.size(); ++e) {
    const int type = candidates[entries[e].mold].type;
    type_entries[type].push_back(static_cast<int>(e));
    type_taylor[type].push_back(state.types[type].type->TaylorCubic(entries[e].shape));
  }
  std::map<int, std::vector<int>> size_classes;  // class -> segments
  for (int i = 0; i < num_segments; ++i) {
    if (!has_representative[i]) continue;
    size_classes[static_cast<int>(std::lround(std::log(half_sides[i]) / std::log(1.25)))].push_back(i);
  }
  const double radius = PanelPruningRadius(LoosestDivergence(state, thresholds));
  std::vector<std::vector<PanelMoldMatch>> matches(num_segments);
  std::vector<std::vector<Eigen::VectorXd>> match_shapes(num_segments);  // the entry's shape per match
  for (const auto& [size_class, segments] : size_classes) {
    for (const auto& [type, members] : type_entries) {
      const PanelMetricIndex index(type_taylor[type], std::pow(1.25, size_class));
      // Entries of one mold at several placement values count separately in the query.
      const int per_mold = state.types[type].type->num_placement_parameters() > 0 ? 1 + kPlacementSamples : 1;
      ParallelFor(state.num_threads, static_cast<int>(segments.size()), [&](int s) {
        const int i = segments[s];
        const std::vector<PanelMoldMatch> found =
            index.Query(representatives[i].cubic, radius, kMaxMatchesPerType * per_mold);
        std::vector<int> seen;
        for (PanelMoldMatch match : found) {  // sorted by distance; match.mold indexes `members`
          const int entry = members[match.mold];
          match.mold = entries[entry].mold;
          if (std::find(seen.begin(), seen.end(), match.mold) != seen.end()) continue;  // a nearer entry came first
          if (static_cast<int>(seen.size()) >= kMaxMatchesPerType) break;
          seen.push_back(match.mold);
          matches[i].push_back(match);
          match_shapes[i].push_back(entries[entry].shape);
        }
      });
    }
  }

  // Local registration of the surviving pairs.
  std::vector<long long> pruned_pairs(num_segments, 0), registrations(num_segments, 0);
  ParallelFor(state.num_threads, num_segments, [&](int i) {
    const SegmentGeometry geometry = state.Geometry(i);
    const PanelingThresholds reach = LoosestThresholds(state, i, thresholds);
    for (size_t m = 0; m < matches[i].size(); ++m) {
      const PanelMoldMatch& match = matches[i][m];
      const bool known = std::any_of(fits[i].begin(), fits[i].end(), [&](const Fit& f) { return f.mold == match.mold; });
      if (known || !TypeAllowed(state, i, candidates[match.mold].type)) continue;
      ++pruned_pairs[i];
      const Mold& mold = candidates[match.mold];
      const PanelType& type = *state.types[mold.type].type;
      Fit fit;
      fit.mold = match.mold;
      fit.placement.shape = match_shapes[i][m];
      fit.placement.frame = VariantFrame(representatives[i].frame, match.variant);
      PlacementMeasure measure = MeasurePlacement(type, fit.placement, geometry, state.weights);
      if (!MeetsThresholds(state, i, measure, thresholds)) {
        if (!measure.valid || measure.max_divergence > kRegistrationReach * reach.divergence ||
            measure.max_angle > kRegistrationReach * 0.5 * reach.kink) {
          continue;
        }
        ++registrations[i];
        measure = RegisterPanel(type, geometry, state.weights, ShapeFreedom::kPlacementOnly,
                                kPairRegistrationIterations, &fit.placement);
        if (!MeetsThresholds(state, i, measure, thresholds)) continue;
      }
      fit.max_divergence = measure.max_divergence;
      fits[i].push_back(std::move(fit));
    }
  });
  for (int i = 0; i < num_segments; ++i) {
    report.pairs_after_pruning += pruned_pairs[i];
    report.registrations += registrations[i];
  }
  // Every segment's own fits count as registered pairs too.
  report.pairs_after_pruning += static_cast<long long>(num_segments) * static_cast<long long>(state.types.size());

  // Set cover over the sets S_k. Units are panel areas when some type prices panels per square
  // metre; per-panel prices of the other types are then spread over the mean panel area (the
  // final cost below is exact either way).
  bool per_area = false;
  for (const TypeEntry& entry : state.types) per_area = per_area || entry.cost.panel_per_square_metre;
  double mean_area = 0;
  for (double a : state.network.segment_areas) mean_area += a / num_segments;
  SetCoverProblem problem;
  problem.units.assign(num_segments, 1.0);
  if (per_area) problem.units = state.network.segment_areas;
  std::vector<SetCoverSet> costs(candidates.size());
  for (size_t k = 0; k < candidates.size(); ++k) {
    const PanelCost& cost = state.types[candidates[k].type].cost;
    costs[k].set_cost = cost.mold;
    costs[k].element_cost = per_area && !cost.panel_per_square_metre ? cost.panel / mean_area : cost.panel;
  }
  std::vector<std::vector<int>> candidate_segments(candidates.size());
  for (int i = 0; i < num_segments; ++i) {
    // Of two placements of one mold (e.g. the current panel and a registered pair), the closer.
    std::sort(fits[i].begin(), fits[i].end(), [](const Fit& a, const Fit& b) {
      return a.mold != b.mold ? a.mold < b.mold : a.max_divergence < b.max_divergence;
    });
    fits[i].erase(std::unique(fits[i].begin(), fits[i].end(), [](const Fit& a, const Fit& b) { return a.mold == b.mold; }),
                  fits[i].end());
    for (const Fit& fit : fits[i]) candidate_segments[fit.mold].push_back(i);
  }
  // The sets keep the mold-reuse restrictions: one per candidate and zone, copies with a
  // capacity under a panel limit (paneling_restrictions.h); set_candidate maps them back.
  std::vector<int> set_candidate;
  AddRestrictedSets(state, candidate_segments, costs, &problem, &set_candidate);
  const SetCoverSolution greedy = GreedySetCover(problem);
  std::vector<int> depot;
  for (const SetCoverChoice& choice : greedy.chosen) depot.push_back(choice.set);
  auto find_fit = [&](int i, int mold) -> const Fit* {
    for (const Fit& fit : fits[i]) {
      if (fit.mold == mold) return &fit;
    }
    return nullptr;
  };
  const SetCoverTieKey tie_key = [&](int i, int set) {
    const Fit* fit = find_fit(i, set_candidate[set]);
    return fit ? fit->max_divergence : std::numeric_limits<double>::infinity();
  };
  // With a panel limit the gather step must keep the capacities, so it starts from the greedy
  // assignment instead of reassigning from scratch.
  const SetCoverSolution gathered = state.restrictions.max_panels > 0 ? GatherSetCoverFrom(problem, greedy, tie_key)
                                                                      : GatherSetCover(problem, depot, tie_key);

  // The new depot and assignments; uncovered segments get their own best-fit cubic.
  std::vector<Mold> molds;
  std::map<int, int> depot_index;
  std::vector<Panel> panels(num_segments);
  for (int i = 0; i < num_segments; ++i) {
    const int set = gathered.assignment[i];
    if (set < 0) continue;
    auto [it, inserted] = depot_index.emplace(set, static_cast<int>(molds.size()));
    if (inserted) molds.push_back(candidates[set_candidate[set]]);
    panels[i].mold = it->second;
    panels[i].placement = find_fit(i, set_candidate[set])->placement;
  }
  for (int i : gathered.uncovered) {
    Panel panel;
    Mold fallback;
    if (!FallbackMold(state, i, &fallback, &panel.placement)) {
      // No cubic either (degenerate samples): keep the segment's previous panel and mold.
      panel.placement = state.panels[i].placement;
      Mold previous = state.molds[state.panels[i].mold];
      panel.mold = static_cast<int>(molds.size());
      molds.push_back(previous);
    } else {
      panel.mold = static_cast<int>(molds.size());
      molds.push_back(fallback);
    }
    panels[i] = panel;
  }
  state.molds = std::move(molds);
  state.panels = std::move(panels);
  state.CompactMolds();
  report.cost = state.TotalCost();
  report.molds = state.UsedMolds();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace formwork::paneling
