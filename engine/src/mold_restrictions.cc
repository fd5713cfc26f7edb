// SPDX-License-Identifier: MIT
#include "formwork/mold_restrictions.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace formwork {

std::vector<std::string> MoldRestrictionViolations(const PanelingResult& result, const PanelingDesign& design) {
  const MoldReuseSpec& spec = design.mold_reuse;
  std::vector<std::string> problems;
  std::map<int, std::vector<int>> by_mold;  // mold -> its panels' segments
  for (const PanelResult& panel : result.panels) by_mold[panel.mold].push_back(panel.segment);
  for (const auto& [mold, segments] : by_mold) {
    if (spec.max_panels_per_mold > 0 && static_cast<int>(segments.size()) > spec.max_panels_per_mold) {
      problems.push_back(fmt::format("mold {} makes {} panels (max_panels_per_mold {})", mold, segments.size(),
                                     spec.max_panels_per_mold));
    }
    if (spec.zones.empty()) continue;
    for (int s : segments) {
      if (s < 0 || s >= static_cast<int>(spec.zones.size())) {
        problems.push_back(fmt::format("mold {}: segment {} has no zone", mold, s));
      } else if (spec.zones[s] != spec.zones[segments.front()]) {
        problems.push_back(fmt::format("mold {} makes panels of zones {} and {} (segments {} and {})", mold,
                                       spec.zones[segments.front()], spec.zones[s], segments.front(), s));
        break;
      }
    }
  }
  for (const PanelResult& panel : result.panels) {
    if (panel.segment < 0 || panel.segment >= static_cast<int>(spec.segment_panel_types.size())) continue;
    const std::vector<std::string>& allowed = spec.segment_panel_types[panel.segment];
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), panel.type) != allowed.end()) continue;
    problems.push_back(fmt::format("segment {} is a {} panel, which its list does not allow ({})", panel.segment,
                                   panel.type, fmt::join(allowed, ", ")));
  }
  return problems;
}

}  // namespace formwork
