// SPDX-License-Identifier: MIT
// Mold-reuse restrictions in the steps of paneling (thesis 4.4): panel limits per mold, zones
// a mold may not cross, and panel types allowed per segment.
#include "paneling_restrictions.h"

#include <algorithm>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "formwork/error.h"
#include "paneling_state.h"

namespace formwork::paneling {

SegmentRestrictions MakeSegmentRestrictions(const PanelingDesign& design, const std::vector<TypeEntry>& types) {
  SegmentRestrictions restrictions;
  const MoldReuseSpec& spec = design.mold_reuse;
  restrictions.max_panels = spec.max_panels_per_mold;
  restrictions.zones = spec.zones;
  const size_t num_segments = design.layout.faces.size();
  if (!restrictions.zones.empty() && restrictions.zones.size() != num_segments) {
    throw Error(design.path.empty() ? "design" : design.path,
                fmt::format("mold_reuse.zones: has {} entries, but the layout has {} faces", restrictions.zones.size(),
                            num_segments));
  }
  if (spec.segment_panel_types.empty()) return restrictions;
  if (spec.segment_panel_types.size() != num_segments) {
    throw Error(design.path.empty() ? "design" : design.path,
                fmt::format("mold_reuse.segment_panel_types: covers {} segments, but the layout has {} faces",
                            spec.segment_panel_types.size(), num_segments));
  }
  restrictions.allowed.resize(num_segments);
  for (size_t i = 0; i < num_segments; ++i) {
    if (spec.segment_panel_types[i].empty()) continue;
    restrictions.allowed[i].assign(types.size(), 0);
    for (const std::string& id : spec.segment_panel_types[i]) {
      for (size_t t = 0; t < types.size(); ++t) {
        if (types[t].id == id) restrictions.allowed[i][t] = 1;
      }
    }
  }
  return restrictions;
}

bool TypeAllowed(const State& state, int segment, int type) {
  const auto& allowed = state.restrictions.allowed;
  if (segment >= 0 && segment < static_cast<int>(allowed.size()) && !allowed[segment].empty()) return allowed[segment][type] != 0;
  return state.types[type].allowed;
}

bool TypeAllowedAnywhere(const State& state, int type) {
  if (state.types[type].allowed && state.restrictions.allowed.empty()) return true;
  for (int i = 0; i < state.num_segments(); ++i) {
    if (TypeAllowed(state, i, type)) return true;
  }
  return false;
}

bool MoldAccepts(const State& state, int mold, int segment) {
  const SegmentRestrictions& r = state.restrictions;
  if (r.max_panels <= 0 && r.zones.empty()) return true;
  int panels = 0;
  for (int i = 0; i < static_cast<int>(state.panels.size()); ++i) {
    if (i == segment || state.panels[i].mold != mold) continue;
    ++panels;
    if (!r.zones.empty() && r.zones[i] != r.zones[segment]) return false;
  }
  return r.max_panels <= 0 || panels < r.max_panels;
}

void AddRestrictedSets(const State& state, const std::vector<std::vector<int>>& segments,
                       const std::vector<SetCoverSet>& costs, SetCoverProblem* problem, std::vector<int>* owner) {
  const SegmentRestrictions& r = state.restrictions;
  for (size_t k = 0; k < segments.size(); ++k) {
    // Zone -> its segments, in ascending segment order.
    std::map<int, std::vector<int>> by_zone;
    for (int i : segments[k]) by_zone[r.zones.empty() ? 0 : r.zones[i]].push_back(i);
    if (by_zone.empty()) by_zone[0];  // keeps one (empty) set per candidate
    for (const auto& [zone, members] : by_zone) {
      const int limit = r.max_panels;
      const size_t copies = limit > 0 && !members.empty() ? (members.size() + limit - 1) / static_cast<size_t>(limit) : 1;
      for (size_t c = 0; c < copies; ++c) {
        SetCoverSet set = costs[k];
        set.elements = members;
        set.capacity = limit;
        problem->sets.push_back(std::move(set));
        owner->push_back(static_cast<int>(k));
      }
    }
  }
}

bool FallbackMold(const State& state, int segment, Mold* mold, PanelPlacement* placement) {
  const auto& allowed = state.restrictions.allowed;
  const bool own_list = segment < static_cast<int>(allowed.size()) && !allowed[segment].empty();
  PlacementMeasure measure;
  if (!own_list || allowed[segment][state.cubic_type]) {
    if (!FitNewMold(state, state.cubic_type, segment, placement, &measure)) return false;
    *mold = {state.cubic_type, placement->shape, true};
    return true;
  }
  bool found = false;
  double best = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < state.types.size(); ++t) {
    if (!allowed[segment][t]) continue;
    PanelPlacement candidate;
    if (!FitNewMold(state, static_cast<int>(t), segment, &candidate, &measure)) continue;
    if (found && !(measure.max_divergence < best)) continue;
    found = true;
    best = measure.max_divergence;
    *placement = candidate;
    *mold = {static_cast<int>(t), candidate.shape, false};
  }
  return found;
}

}  // namespace formwork::paneling
