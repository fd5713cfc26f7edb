// SPDX-License-Identifier: MIT
// The processing path of `formwork curvature MESH --filters FILE.json --out OUT
// [--report REPORT.json]` (thesis 3.6): options and runner, hooked into curvature_command.cc.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "formwork/mesh.h"

namespace formwork::cli {

struct CurvatureProcessingCliOptions {
  std::string filters;  ///< the filters file; non-empty selects the processing path
  std::string out;      ///< the reconstructed mesh
  std::string report;   ///< optional report (JSON)
  bool quiet = false;   ///< no per-iteration progress on stderr
};

/// Adds --filters, --out, --report and --quiet to `command`.
void AddCurvatureProcessingOptions(CLI::App* command, CurvatureProcessingCliOptions* options);

/// Checks the outputs (not the input, not existing without `overwrite`) before any work.
void CheckCurvatureProcessingOutputs(const CurvatureProcessingCliOptions& options,
                                     const std::string& mesh_path, bool overwrite);

/// Reads the filters file, processes `mesh`, writes --out and --report, prints sigma,
/// iterations and seconds (or the report with `json`). Returns the exit code.
int RunCurvatureProcessing(const CurvatureProcessingCliOptions& options, const std::string& mesh_path,
                           const Mesh& mesh, bool json, bool overwrite);

}  // namespace formwork::cli
