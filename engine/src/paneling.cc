// SPDX-License-Identifier: MIT
// RunPaneling: the interleaved iteration of 4.3.3 and the baselines of Fig. 4.11, on top of the
// discrete and continuous steps (paneling_discrete.cc, paneling_continuous.cc).
#include "formwork/paneling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "formwork/error.h"
#include "paneling_state.h"
#include "paneling_thresholds.h"

namespace formwork {
namespace paneling {
namespace {

constexpr const char* kCustomType = "panel.cubic";

double Elapsed(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<TypeEntry> MakeTypes(const PanelingDesign& design, const PluginRegistry& registry, int* cubic_type) {
  std::vector<TypeEntry> types;
  std::vector<std::string> known;
  for (const PanelTypeDescriptor* descriptor : registry.panel_types()) known.push_back(descriptor->id);
  const std::string where = design.path.empty() ? "design" : design.path;
  auto make = [&](const std::string& id, const std::string& entry, bool allowed) {
    const PanelTypeDescriptor* descriptor = registry.FindPanelType(id);
    if (!descriptor) {
      throw Error(where, fmt::format("{}: unknown panel type '{}' (known: {})", entry, id, fmt::join(known, ", ")));
    }
    TypeEntry type;
    type.id = id;
    type.type = descriptor->create(ResolveParameters(descriptor->id, descriptor->parameters, {}));
    if (!type.type) throw Error(where, fmt::format("{}: panel type '{}' could not be created", entry, id));
    auto cost = design.costs.types.find(id);
    if (cost != design.costs.types.end()) {
      type.cost = cost->second;
    } else if (!allowed) {
      // Custom molds when the cubic type is not on the design's list: priced as the dearest
      // type of the set, since a custom freeform mold is never cheaper than any listed one.
      for (const auto& [other, c] : design.costs.types) {
        type.cost.mold = std::max(type.cost.mold, c.mold);
        type.cost.panel = std::max(type.cost.panel, c.panel);
        type.cost.panel_per_square_metre = c.panel_per_square_metre;
      }
    } else {
      throw Error(where, fmt::format("costs: no entry for panel type '{}'", id));
    }
    type.allowed = allowed;
    types.push_back(std::move(type));
  };
  for (size_t k = 0; k < design.panel_types.size(); ++k) {
    const std::string& id = design.panel_types[k];
    for (const TypeEntry& t : types) {
      if (t.id == id) throw Error(where, fmt::format("panel_types[{}]: '{}' is listed twice", k, id));
    }
    make(id, fmt::format("panel_types[{}]", k), true);
  }
  if (types.empty()) throw Error(where, "panel_types: is empty");
  // Types that only per-segment lists allow: known to the steps, not allowed globally.
  const MoldReuseSpec& reuse = design.mold_reuse;
  for (size_t i = 0; i < reuse.segment_panel_types.size(); ++i) {
    for (size_t k = 0; k < reuse.segment_panel_types[i].size(); ++k) {
      const std::string& id = reuse.segment_panel_types[i][k];
      if (std::any_of(types.begin(), types.end(), [&](const TypeEntry& t) { return t.id == id; })) continue;
      make(id, fmt::format("{}[{}]", reuse.segment_panel_types_entry[i], k), true);
      types.back().allowed = false;
    }
  }
  *cubic_type = -1;
  for (size_t t = 0; t < types.size(); ++t) {
    if (types[t].id == kCustomType) *cubic_type = static_cast<int>(t);
  }
  if (*cubic_type < 0) {
    make(kCustomType, "custom molds", false);
    *cubic_type = static_cast<int>(types.size()) - 1;
  }
  return types;
}

// Interior points of F per segment, for fitting: the projection of the boundary's centroid and
// of the points halfway from it to every corner.
void MakeInteriorPoints(State& state, const PolygonLayout& layout) {
  const int n = state.num_segments();
  state.interior_points.resize(n);
  state.interior_normals.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::vector<int>& loop = state.network.segment_loops[i];
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int l : loop) centroid += state.network.rest.row(l).transpose();
    centroid /= static_cast<double>(loop.size());
    const std::vector<int>& corners = layout.faces[i];
    Eigen::MatrixX3d points(corners.size() + 1, 3), normals(corners.size() + 1, 3);
    for (size_t k = 0; k <= corners.size(); ++k) {
      const Eigen::Vector3d p =
          k == 0 ? centroid
                 : Eigen::Vector3d(0.5 * (centroid + state.network.rest.row(state.network.corner_samples[corners[k - 1]]).transpose()));
      const SurfaceFoot foot = state.reference->Closest(p);
      points.row(k) = foot.point.transpose();
      normals.row(k) = foot.normal.transpose();
    }
    state.interior_points[i] = points;
    state.interior_normals[i] = normals;
  }
}

// Types in order of increasing cost of a new mold plus its panel on `segment`.
std::vector<int> TypesByCost(const State& state, int segment) {
  std::vector<int> order;
  for (size_t t = 0; t < state.types.size(); ++t) {
    if (TypeAllowed(state, segment, static_cast<int>(t))) order.push_back(static_cast<int>(t));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return state.types[a].cost.mold + state.PanelCostOf(a, segment) <
           state.types[b].cost.mold + state.PanelCostOf(b, segment);
  });
  return order;
}

// Gives `segment` a mold of its own of the cheapest type that meets `thresholds` locally (the
// shared mold for types without shape parameters), or a custom cubic if none does.
void RefitCheapest(State& state, int segment, const PanelingThresholds& thresholds, std::vector<Mold>* new_molds,
                   std::vector<Panel>* new_panels) {
  for (int type : TypesByCost(state, segment)) {
    PanelPlacement placement;
    PlacementMeasure measure;
    if (!FitNewMold(state, type, segment, &placement, &measure) || !MeetsThresholds(state, segment, measure, thresholds)) {
      continue;
    }
    (*new_panels)[segment].placement = placement;
    (*new_molds)[segment] = {type, placement.shape, false};
    return;
  }
  PanelPlacement placement;
  Mold mold;
  if (FallbackMold(state, segment, &mold, &placement)) {
    (*new_panels)[segment].placement = placement;
    (*new_molds)[segment] = mold;
  }
}

// Adds `mold` to the depot and returns its index; a type without shape parameters has one mold
// that every panel of the type shares (a plane needs no mold of its own), as far as the
// mold-reuse restrictions let `segment` join it.
int AdoptMold(State& state, const Mold& mold, int segment) {
  if (mold.shape.size() == 0) {
    for (size_t k = 0; k < state.molds.size(); ++k) {
      if (state.molds[k].type == mold.type && MoldAccepts(state, static_cast<int>(k), segment)) return static_cast<int>(k);
    }
  }
  state.molds.push_back(mold);
  return static_cast<int>(state.molds.size()) - 1;
}

// The initialization of 4.3.3: panels failing the target thresholds get a separate mold of the
// cheapest type meeting `current`, the thresholds of the discrete step that follows. Returns
// how many were replaced.
int Reinitialize(State& state, const PanelingThresholds& /*target: per sample, State::targets*/,
                const PanelingThresholds& current) {
  const SolutionMeasure measure = MeasureSolution(state);
  state.sample_normals = measure.panel_normals_mean;
  const int n = state.num_segments();
  std::vector<int> failing;
  for (int i = 0; i < n; ++i) {
    if (!PanelWithinTargets(state, measure, i)) failing.push_back(i);
  }
  {
    // The failing panels' samples go back to F with F's normals before the refit: their
    // displacements were optimized for the panels being replaced (planes flatten the network
    // while the thresholds are loose, and no smooth type fits the flattened network later; on
    // the generated hypar this took the interleaved result from 46% to 85% of the panels within
    // the thresholds). The next continuous step re-optimizes them with the new panels.
    for (int i : failing) {
      for (int l : state.network.segment_loops[i]) {
        state.d[l] = 0.0;
        state.sample_normals.row(l) = state.network.normals.row(l);
      }
    }
  }
  std::vector<Mold> new_molds(n);
  std::vector<Panel> new_panels(n);
  ParallelFor(state.num_threads, static_cast<int>(failing.size()),
              [&](int f) { RefitCheapest(state, failing[f], current, &new_molds, &new_panels); });
  for (int i : failing) {
    if (new_molds[i].type < 0) continue;
    state.panels[i] = {AdoptMold(state, new_molds[i], i), new_panels[i].placement};
  }
  state.CompactMolds();
  return static_cast<int>(failing.size());
}

void UpdateSampleNormals(State& state) { state.sample_normals = MeasureSolution(state).panel_normals_mean; }

PanelingResult MakeResult(const State& state, const PanelingDesign& design) {
  PanelingResult result;
  const SolutionMeasure measure = MeasureSolution(state);
  const CurveNetwork& network = state.network;
  result.target = design.thresholds;
  result.weights = state.global_weights;
  result.num_samples = network.num_samples();
  for (const TypeEntry& type : state.types) {
    if (type.allowed) result.by_type[type.id] = {};
  }
  result.molds.resize(state.molds.size());
  for (size_t k = 0; k < state.molds.size(); ++k) {
    const Mold& mold = state.molds[k];
    result.molds[k].type = state.types[mold.type].id;
    result.molds[k].shape = mold.shape;
    result.molds[k].custom = mold.custom;
    result.custom_molds += mold.custom ? 1 : 0;
    result.by_type[result.molds[k].type].molds += 1;
    result.mold_cost += state.types[mold.type].cost.mold;
  }
  const int n = state.num_segments();
  int within = 0;
  for (int i = 0; i < n; ++i) {
    PanelResult panel;
    const Panel& p = state.panels[i];
    panel.segment = i;
    panel.mold = p.mold;
    panel.type = result.molds[p.mold].type;
    panel.frame = p.placement.frame;
    panel.shape = p.placement.shape;
    panel.area = network.segment_areas[i];
    panel.max_divergence = measure.max_divergence[i];
    panel.max_kink = measure.max_kink[i];
    panel.max_gap = measure.max_gap[i];
    panel.within_thresholds = PanelWithinTargets(state, measure, i);
    within += panel.within_thresholds ? 1 : 0;
    for (int l : network.segment_loops[i]) {
      panel.boundary.push_back(network.rest.row(l).transpose() + state.d[l] * network.normals.row(l).transpose());
    }
    result.molds[p.mold].panels += 1;
    result.by_type[panel.type].panels += 1;
    result.panel_cost += state.PanelCostOf(state.molds[p.mold].type, i);
    result.max_divergence = std::max(result.max_divergence, panel.max_divergence);
    result.max_kink = std::max(result.max_kink, panel.max_kink);
    result.max_gap = std::max(result.max_gap, panel.max_gap);
    result.panels.push_back(std::move(panel));
  }
  result.cost = result.mold_cost + result.panel_cost;
  result.within_thresholds_pct = n > 0 ? 100.0 * within / n : 100.0;
  double sum = 0;
  for (int l = 0; l < network.num_samples(); ++l) {
    const Eigen::Vector3d c = network.rest.row(l).transpose() + state.d[l] * network.normals.row(l).transpose();
    const double distance = state.reference->Closest(c).distance;
    result.max_deviation = std::max(result.max_deviation, distance);
    sum += distance;
  }
  result.mean_deviation = network.num_samples() > 0 ? sum / network.num_samples() : 0.0;
  result.crease_edges = state.creases.edges();
  result.crease_kink = MakeKinkStatistics(measure.crease_kinks);
  result.smooth_kink = MakeKinkStatistics(measure.smooth_kinks);
  result.sample_thresholds = MakeSampleThresholdReport(state, measure);
  return result;
}

}  // namespace
}  // namespace paneling

PanelingResult RunPaneling(const PanelingDesign& design, const PluginRegistry& registry, const PanelingOptions& options) {
  using namespace paneling;
  const auto start = std::chrono::steady_clock::now();
  const std::string where = design.path.empty() ? "design" : design.path;
  if (!(design.thresholds.divergence > 0) || !(design.thresholds.kink > 0) ||
      !std::isfinite(design.thresholds.divergence) || !std::isfinite(design.thresholds.kink)) {
    throw Error(where, "thresholds must be positive and finite");
  }
  if (options.num_threads < 1) throw Error("paneling", "num_threads must be >= 1");

  State state;
  state.design = &design;
  state.num_threads = options.num_threads;
  state.types = MakeTypes(design, registry, &state.cubic_type);
  state.restrictions = MakeSegmentRestrictions(design, state.types);
  const ReferenceSurface reference = design.limit_surface ? ReferenceSurface(design.limit_surface)
                                                       : ReferenceSurface(design.reference);
  state.reference = &reference;
  state.network = BuildCurveNetwork(reference, design.layout, design.samples_per_edge);
  const int num_samples = state.network.num_samples();
  state.creases = CreaseSides(design.reference, reference, design.layout, state.network,
                              DesignCreaseEdges(design, reference, state.network));
  state.creases.SharpenNormals(design.reference, reference, &state.network);
  state.targets = ResolveSampleThresholds(design, reference, state.network, options.num_threads);
  const int n = state.num_segments();
  state.d = Eigen::VectorXd::Zero(num_samples);
  state.sample_normals = state.network.normals;
  MakeInteriorPoints(state, design.layout);

  state.global_weights = design.weights;
  if (state.global_weights.kink < 0) {
    const double ratio = design.thresholds.divergence / design.thresholds.kink;
    state.global_weights.kink = ratio * ratio * state.global_weights.div;
  }
  state.weights.div = state.global_weights.div;
  state.weights.kink = state.global_weights.kink;
  state.weights.cen = state.global_weights.cen;

  std::vector<PanelingStepReport> steps;
  auto report_step = [&](PanelingStepReport step, int iteration) {
    step.iteration = iteration;
    step.cost = state.TotalCost();
    step.molds = state.UsedMolds();
    step.custom_molds = state.UsedCustomMolds();
    step.within_thresholds_pct = WithinTargetsPct(state);
    steps.push_back(step);
    if (options.progress) {
      PanelingProgress progress;
      progress.iteration = iteration;
      progress.num_iterations = design.iterations + 1;
      progress.stage = step.stage;
      progress.thresholds = step.thresholds;
      progress.cost = step.cost;
      progress.molds = step.molds;
      progress.seconds = Elapsed(start);
      if (!options.progress(progress)) throw Error("paneling", "cancelled");
    }
  };

  const PanelingThresholds target = design.thresholds;
  std::string selected = "greedy";
  PanelingResult interleaved;
  if (options.mode == PanelingMode::kGreedyLocal) {
    // Every segment its own cheapest mold meeting the targets; planes shared (no mold needed).
    const auto step_start = std::chrono::steady_clock::now();
    state.molds.clear();
    state.panels.assign(n, Panel{});
    std::vector<Mold> new_molds(n);
    std::vector<Panel> new_panels(n);
    ParallelFor(state.num_threads, n, [&](int i) { RefitCheapest(state, i, target, &new_molds, &new_panels); });
    for (int i = 0; i < n; ++i) {
      if (new_molds[i].type < 0) throw Error(where, fmt::format("segment {}: no panel type can be fitted to it", i));
      state.panels[i] = {AdoptMold(state, new_molds[i], i), new_panels[i].placement};
    }
    PanelingStepReport step;
    step.stage = "greedy";
    step.thresholds = target;
    step.seconds = Elapsed(step_start);
    report_step(step, 0);
  } else {
    // A depot of one plane: every segment a planar panel.
    const int plane = [&] {
      for (size_t t = 0; t < state.types.size(); ++t) {
        if (state.types[t].allowed && state.types[t].type->num_shape_parameters() == 0) return static_cast<int>(t);
      }
      return -1;
    }();
    const int start_type = plane >= 0 ? plane : TypesByCost(state, 0).front();
    state.molds.clear();
    state.panels.assign(n, Panel{});
    std::vector<char> fitted(n, 0);
    std::vector<PanelPlacement> placements(n);
    std::vector<Eigen::VectorXd> shapes(n);
    ParallelFor(state.num_threads, n, [&](int i) {
      PlacementMeasure measure;
      fitted[i] = FitNewMold(state, start_type, i, &placements[i], &measure) ? 1 : 0;
    });
    for (int i = 0; i < n; ++i) {
      if (!fitted[i]) throw Error(where, fmt::format("segment {}: its samples do not determine a panel", i));
      int mold = -1;
      if (plane >= 0 && !state.molds.empty()) mold = 0;
      if (mold < 0) {
        mold = static_cast<int>(state.molds.size());
        state.molds.push_back({start_type, placements[i].shape, false});
      }
      state.panels[i] = {mold, placements[i]};
    }

    // The planar start, kept for the single discrete step (the baseline, and kFull's safeguard).
    const std::vector<Mold> start_molds = state.molds;
    const std::vector<Panel> start_panels = state.panels;
    const Eigen::MatrixX3d start_normals = state.sample_normals;
    if (options.mode == PanelingMode::kSingleDiscrete) {
      report_step(DiscreteStep(state, target), 1);
      selected = "single_discrete";
    } else {
      // The offsets shrink by equal steps to zero at the final discrete step: with the thesis's
      // 10 iterations and offsets (10 mm, 5 deg) that is its 1 mm and 0.5 deg per iteration. With
      // fewer iterations, fixed 1 mm steps would leave the last iteration at loose thresholds
      // and the final step would jump from there to the targets (3 iterations: from 14 mm and
      // 7 deg to 6 mm and 3 deg), on a network the continuous steps shaped for panels far
      // outside the targets.
      const auto thresholds_at = [&](int iteration) {
        const double remaining =
            design.iterations > 0 ? static_cast<double>(design.iterations - iteration) / design.iterations : 0.0;
        PanelingThresholds t;
        t.divergence = target.divergence + design.divergence_start_offset * remaining;
        t.kink = target.kink + design.kink_start_offset * remaining;
        return t;
      };
      {
        const auto step_start = std::chrono::steady_clock::now();
        PanelingStepReport step;
        step.stage = "initialize";
        step.thresholds = thresholds_at(0);
        Reinitialize(state, target, step.thresholds);
        step.seconds = Elapsed(step_start);
        report_step(step, 0);
        PanelingStepReport continuous = ContinuousStep(state, design.continuous_iterations);
        continuous.thresholds = step.thresholds;
        report_step(continuous, 0);
      }
      for (int iteration = 0; iteration < design.iterations; ++iteration) {
        const PanelingThresholds current = thresholds_at(iteration);
        UpdateSampleNormals(state);
        PanelingStepReport discrete = DiscreteStep(state, current);
        report_step(discrete, iteration + 1);
        PanelingStepReport continuous = ContinuousStep(state, design.continuous_iterations);
        continuous.thresholds = current;
        report_step(continuous, iteration + 1);
        // The initialization of 4.3.3 "is applied before every discrete optimization", so it
        // refits at the thresholds of the discrete step it prepares, as the first one does: the
        // next iteration's, and the targets before the final step. Refitting at this
        // iteration's looser ones left the final step alone to jump to the targets, on a network
        // the continuous steps had shaped for panels that only the loose thresholds admit: on
        // the all-types hypar of tests/paneling the cylinders of 16 to 9.3 mm left 12 segments
        // with no panel within the targets (12 custom molds, cost 1067 against 252 for a
        // single discrete step on F); refitted at the targets, the failing cylinders become
        // paraboloids and tori, the continuous step registers them (E 100 -> 0.48) and the
        // final step finds 6 molds, cost 243.
        const PanelingThresholds next = thresholds_at(iteration + 1);
        const auto step_start = std::chrono::steady_clock::now();
        PanelingStepReport reinit;
        reinit.stage = "reinitialize";
        reinit.thresholds = next;
        Reinitialize(state, target, next);
        reinit.seconds = Elapsed(step_start);
        report_step(reinit, iteration + 1);
        // The initialization ends with a continuous step: the refitted panels and the network
        // are registered together before the next discrete step sees them.
        PanelingStepReport registered = ContinuousStep(state, design.continuous_iterations);
        registered.thresholds = next;
        report_step(registered, iteration + 1);
      }
      UpdateSampleNormals(state);
      PanelingStepReport final_step = DiscreteStep(state, target);
      final_step.stage = "final";
      report_step(final_step, design.iterations + 1);

      // Safeguard: the single discrete step on the reference network. The interleaved
      // iteration can end worse: while the thresholds are loose, cheap planar panels pass and
      // the continuous steps flatten the network towards them, after which no smooth type fits
      // it at the targets (docs/paneling.md, "Limitations").
      interleaved = MakeResult(state, design);
      state.molds = start_molds;
      state.panels = start_panels;
      state.sample_normals = start_normals;
      state.d.setZero();
      PanelingStepReport safeguard = DiscreteStep(state, target);
      safeguard.stage = "safeguard";
      report_step(safeguard, design.iterations + 1);
      selected = "interleaved";
    }
  }

  PanelingResult result = MakeResult(state, design);
  if (selected == "interleaved") {
    const PanelingResult& single = result;
    const bool single_better =
        single.within_thresholds_pct > interleaved.within_thresholds_pct + 1e-9 ||
        (single.within_thresholds_pct >= interleaved.within_thresholds_pct - 1e-9 && single.cost < interleaved.cost);
    if (single_better) {
      result.selected = "single_discrete";
      result.interleaved_cost = interleaved.cost;
      result.interleaved_within_pct = interleaved.within_thresholds_pct;
    } else {
      result = std::move(interleaved);
      result.selected = "interleaved";
    }
  } else {
    result.selected = selected;
  }
  result.steps = steps;
  long long pairs = 0, kept = 0;
  for (const PanelingStepReport& step : steps) {
    pairs += step.pairs;
    kept += step.pairs_after_pruning;
  }
  result.pruning_share = pairs > 0 ? static_cast<double>(kept) / static_cast<double>(pairs) : 0.0;
  result.seconds = Elapsed(start);
  return result;
}

}  // namespace formwork
