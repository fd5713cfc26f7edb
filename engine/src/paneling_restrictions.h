// SPDX-License-Identifier: MIT
// Internal to formwork_engine: the mold-reuse restrictions of a design (MoldReuseSpec) in the
// form the steps of paneling use them, and the pieces of the discrete step that respect them:
// which types a segment may use, which molds a segment may join, the set-cover sets of
// candidate molds (one per mold, zone and copy), and the fallback for uncovered segments.
#pragma once

#include <string>
#include <vector>

#include "formwork/panel_registration.h"
#include "formwork/paneling_design.h"
#include "formwork/set_cover.h"

namespace formwork::paneling {

struct State;
struct TypeEntry;
struct Mold;

struct SegmentRestrictions {
  int max_panels = 0;                       ///< per mold; 0: no limit
  std::vector<int> zones;                   ///< per segment, or empty (one zone)
  /// Per segment: per index into State::types, whether the type is allowed there; an empty
  /// row: TypeEntry::allowed decides (the design's global list).
  std::vector<std::vector<char>> allowed;
};

/// From the design's spec, with `types` the State's (every id of a per-segment list must be
/// among them; MakeTypes adds them).
SegmentRestrictions MakeSegmentRestrictions(const PanelingDesign& design, const std::vector<TypeEntry>& types);

/// Whether `segment` may be a panel of type `type` (an index into State::types).
bool TypeAllowed(const State& state, int segment, int type);
/// Whether some segment may use `type`.
bool TypeAllowedAnywhere(const State& state, int type);
/// Whether `segment` may be made with mold `mold` of state.molds besides the panels already
/// using it: room under the panel limit (the segment's own panel does not count) and the same
/// zone as those panels.
bool MoldAccepts(const State& state, int mold, int segment);

/// Adds to `problem` the sets of the discrete step's candidate molds: candidate k with the
/// segments `segments[k]` (ascending) it meets the thresholds on. One set per zone among those
/// segments, so no mold crosses zones; with a panel limit, ceil(#segments / limit) copies of
/// each, every copy with that capacity, so a mold that fits more segments than it may make is
/// bought again. `costs[k]` is the candidate's (set cost, element cost). Appends to `owner`
/// the candidate of every set added.
void AddRestrictedSets(const State& state, const std::vector<std::vector<int>>& segments,
                       const std::vector<SetCoverSet>& costs, SetCoverProblem* problem, std::vector<int>* owner);

/// The mold for a segment no set covered: a custom best-fit cubic, unless the segment has a
/// panel type list of its own without panel.cubic; then a new mold of the listed type with the
/// smallest divergence (it misses the thresholds, and is reported so). False if nothing could
/// be fitted.
bool FallbackMold(const State& state, int segment, Mold* mold, PanelPlacement* placement);

}  // namespace formwork::paneling
