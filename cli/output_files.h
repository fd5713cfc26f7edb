// SPDX-License-Identifier: MIT
// What the solving subcommands (deform, image, curvature --filters) share: refusing outputs that
// would overwrite an input or an existing file, per-iteration progress on stderr, and writing the
// JSON report atomically.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "formwork/solver.h"

namespace formwork::cli {

/// A file and what it is, for messages: an output with its option ("--out", path), an input
/// with its role ("mesh", path).
using NamedFile = std::pair<std::string, std::string>;

/// Throws formwork::Error "<option> <path>: ..." for an output that is one of `inputs` ("is the
/// input mesh", always refused) or that exists while `overwrite` is false. Empty paths (unset
/// options) are skipped.
void CheckOutputs(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs, bool overwrite);

/// A solver callback printing one line per iteration to stderr (iteration, F, max |J^T f|, step
/// size, evaluate and factor seconds); it never cancels.
std::function<bool(const IterationReport&)> ProgressPrinter();

/// Writes `report` (indented by 2, newline-terminated) to `path` through a temporary file that
/// is renamed into place. Throws formwork::Error naming `path` on failure.
void WriteReportFile(const std::string& path, const nlohmann::json& report);

}  // namespace formwork::cli
