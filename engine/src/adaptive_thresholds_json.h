// SPDX-License-Identifier: MIT
// Internal to formwork_engine: reading the "adaptive_thresholds" entry of a design file
// (docs/paneling.md) into AdaptiveThresholdDesign, every problem named by file and entry.
#pragma once

#include <filesystem>

#include "formwork/adaptive_thresholds.h"
#include "json_entry.h"

namespace formwork {

/// `entry` is the "adaptive_thresholds" object of the design file `design_path`; `base` anchors relative field file paths;
/// `scale` turns model units into metres (ground path points); `reference_vertices` is the
/// number of vertices of F, the length every field must have.
AdaptiveThresholdDesign ParseAdaptiveThresholds(const json_entry::Entry& entry, const std::string& design_path,
                                                const std::filesystem::path& base, double scale,
                                                int reference_vertices);

/// Reads a per-vertex field file: one number per line (blank lines and text after '#'
/// ignored). Throws formwork::Error "file:line: problem" for a missing file or a line that is
/// not one finite number.
std::vector<double> ReadVertexField(const std::string& path);

}  // namespace formwork
