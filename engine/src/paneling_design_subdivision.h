// SPDX-License-Identifier: MIT
// Internal to formwork_engine: the subdivision-cage form of a design's "reference" and the
// "layout": {"subdivision_level": L} form of its layout (docs/paneling.md), read by
// paneling_design.cc.
#pragma once

#include <filesystem>

#include "formwork/paneling_design.h"
#include "json_entry.h"

namespace formwork {

/// Reads "reference" (an object {"cage", "scheme", "level", "creases", "corners"} or a mesh
/// path) and "layout" (an object {"subdivision_level"} or a polygon mesh path) when at least one
/// of them is an object, into design->reference, design->limit_surface and design->layout, all
/// in metres (`scale` converts the files' model units). Relative paths are relative to `base`.
/// Throws formwork::Error "<design>: <entry>: problem" (a layout refined from the cage needs a
/// cage; levels out of range; the cage's own problems, CheckSubdivisionCage).
void ReadSubdivisionReference(const json_entry::Entry& reference, const json_entry::Entry& layout,
                              const std::filesystem::path& base, double scale, PanelingDesign* design);

}  // namespace formwork
