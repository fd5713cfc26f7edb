// SPDX-License-Identifier: MIT
// Internal to formwork_engine: reading the "creases" and "mold_reuse" entries of a design file
// (docs/paneling.md) for paneling_design.cc.
#pragma once

#include "formwork/paneling_design.h"
#include "json_entry.h"

namespace formwork {

/// Reads root.creases and root.mold_reuse (both optional) into `design`, whose layout and
/// panel types (and cost set) are already read, so edges, segment indices, list lengths and
/// costs can be checked. Throws formwork::Error naming the file and the entry.
void ReadDesignFeatures(const json_entry::Entry& root, PanelingDesign* design);

}  // namespace formwork
