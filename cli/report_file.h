// SPDX-License-Identifier: MIT
// Writing the JSON report of a subcommand (--report FILE): the same text --json prints, written
// to a temporary file beside FILE and renamed into place.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace formwork::cli {

/// Writes `report` (indented by 2, newline-terminated) to `path` atomically. The caller has
/// already decided whether an existing file may be replaced. Throws formwork::Error naming
/// `path` on failure.
void WriteReportFile(const std::string& path, const nlohmann::json& report);

}  // namespace formwork::cli
