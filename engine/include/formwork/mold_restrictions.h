// SPDX-License-Identifier: MIT
// Restrictions on mold reuse (thesis 4.4): at most so many panels per mold, molds that serve
// one zone of the assembly schedule only, and panel types allowed per segment. The discrete
// step of paneling keeps them in its set cover (set_cover.h capacities, one set per zone); this
// is the independent check of a result against a design.
#pragma once

#include <string>
#include <vector>

#include "formwork/paneling.h"
#include "formwork/paneling_design.h"

namespace formwork {

/// Every way `result` breaks `design.mold_reuse`, one line each, e.g. "mold 3 makes 13 panels
/// (max_panels_per_mold 12)", "mold 5 makes panels of zones 0 and 2 (segments 4 and 9)",
/// "segment 7 is a panel.torus panel, which its list does not allow (panel.plane)". Empty
/// when the result keeps them all. Custom molds count like any other.
std::vector<std::string> MoldRestrictionViolations(const PanelingResult& result, const PanelingDesign& design);

}  // namespace formwork
