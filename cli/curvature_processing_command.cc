// SPDX-License-Identifier: MIT
// `formwork curvature MESH --filters FILE.json --out OUT [--report REPORT.json]`: curvature-
// domain shape processing (thesis 3.6) with per-iteration progress on stderr.
#include "curvature_processing_command.h"

#include <iostream>

#include <fmt/format.h>

#include "commands.h"
#include "output_files.h"
#include "formwork/curvature_processing.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"

namespace formwork::cli {

void AddCurvatureProcessingOptions(CLI::App* command, CurvatureProcessingCliOptions* options) {
  command->add_option("--filters", options->filters,
                      "Process: a curvature filters file (JSON: fixed, filters, scales, weights, "
                      "solver); reconstructs the surface towards the filtered curvatures");
  command->add_option("--out,-o", options->out, "Processing: the reconstructed mesh (needs --filters)");
  command->add_option("--report,-r", options->report,
                      "Processing: write the report (sigma of eq. 3.23, iterations, seconds, target "
                      "and achieved statistics) as JSON");
  command->add_flag("--quiet,-q", options->quiet, "Processing: no per-iteration progress on stderr");
}

void CheckCurvatureProcessingOutputs(const CurvatureProcessingCliOptions& options, const std::string& mesh_path,
                                     bool overwrite) {
  if (options.filters.empty()) {
    if (!options.out.empty()) throw Error("--out", "needs --filters (the processing path)");
    if (!options.report.empty()) throw Error("--report", "needs --filters (the processing path)");
    return;
  }
  if (options.out.empty()) throw Error("--filters", "needs --out for the reconstructed mesh");
  CheckOutputs({{"--out", options.out}, {"--report", options.report}}, {{"mesh", mesh_path}}, overwrite);
}

int RunCurvatureProcessing(const CurvatureProcessingCliOptions& options, const std::string& mesh_path,
                           const Mesh& mesh, bool json, bool overwrite) {
  CurvatureProcessingSpec spec = ReadCurvatureProcessingSpec(options.filters, mesh);
  if (!options.quiet) spec.solver.callback = ProgressPrinter();
  const CurvatureProcessingResult result = ProcessCurvature(mesh, spec, GlobalPluginRegistry());
  MeshWriteOptions write_options;
  write_options.allow_overwrite = overwrite;
  WriteMesh(result.mesh, options.out, write_options);
  nlohmann::json report = result.ToJson();
  report["mesh"] = mesh_path;
  report["filters"] = options.filters;
  report["out"] = options.out;
  if (!options.report.empty()) WriteReportFile(options.report, report);
  if (json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << fmt::format("sigma {:.4f} after {} iterations in {} solves, {:.2f} s ({})\n", result.sigma,
                             result.iterations, result.solves, result.seconds,
                             result.deformation.summary.termination);
    for (size_t k = 0; k < result.layers.size(); ++k) {
      const CurvatureLayerOutcome& o = result.layers[k];
      std::cout << fmt::format("  scale {:g}: sigma {:.4f}; mean kappa1 {:.4g} -> target {:.4g}, achieved {:.4g}; "
                               "mean kappa2 {:.4g} -> target {:.4g}, achieved {:.4g}\n",
                               o.radius, o.sigma, o.original1.mean, o.target1.mean, o.achieved1.mean,
                               o.original2.mean, o.target2.mean, o.achieved2.mean);
    }
    std::cout << "wrote " << options.out << "\n";
  }
  return result.deformation.summary.termination.rfind("failed", 0) == 0 ? kExitError : kExitOk;
}

}  // namespace formwork::cli
