// SPDX-License-Identifier: MIT
// The design-file entries of paneling for sharp features and for restrictions on mold reuse
// (thesis 4.4), as read from the design (docs/paneling.md, "creases" and "mold_reuse"). What
// they do: crease_detection.h, and the discrete step (paneling_discrete.cc).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace formwork {

/// Sharp features: layout edges that are creases of the design.
struct CreaseSpec {
  /// Listed crease edges as layout vertex index pairs (0-based), the smaller first; each one is
  /// an edge of the layout (checked when the design is read).
  std::vector<std::array<int, 2>> edges;
  /// Radians; > 0: every interior layout edge across which F's dihedral angle exceeds this is a
  /// crease too. 0: no detection.
  double detect_angle = 0.0;
};

/// Restrictions on mold reuse that the set cover of the discrete step respects.
struct MoldReuseSpec {
  /// At most this many panels per mold (>= 1); 0: no limit.
  int max_panels_per_mold = 0;
  /// Empty, or one zone id per layout face: a mold makes panels of one zone only (assembly
  /// schedule). Ids are any integers.
  std::vector<int> zones;
  /// Empty, or one entry per layout face: the panel type ids allowed for that segment, in place
  /// of PanelingDesign::panel_types (an empty entry: the global list).
  std::vector<std::vector<std::string>> segment_panel_types;
  /// For messages: the design entry that set segment_panel_types of each face ("" if none),
  /// e.g. "mold_reuse.segment_panel_types[1].panel_types".
  std::vector<std::string> segment_panel_types_entry;
};

}  // namespace formwork
