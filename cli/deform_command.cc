// SPDX-License-Identifier: MIT
// `formwork deform MESH --constraints FILE.json --out OUT [--report REPORT.json] [--json]`:
// constraint-based deformation (thesis 3.3, 3.4) with per-iteration progress on stderr.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "output_files.h"
#include "formwork/deformation.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"

namespace formwork::cli {

Runner AddDeformCommand(CLI::App& app) {
  struct Options {
    std::string mesh, constraints, out, report;
    bool json = false, quiet = false, overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "deform", "Constraint-based deformation: prescribe lengths, areas, curvatures and positions "
                "(constraints file: docs/constraints.md) and solve for the shape");
  command->add_option("mesh", options->mesh, "Input mesh (.off, .obj, .ply, .stl)")->required();
  command->add_option("--constraints,-c", options->constraints, "Constraints file (JSON)")->required();
  command->add_option("--out,-o", options->out, "Output mesh (format by extension)")->required();
  command->add_option("--report,-r", options->report, "Write the report (JSON) to this file");
  command->add_flag("--json", options->json, "Print the report as one JSON object on stdout");
  command->add_flag("--quiet,-q", options->quiet, "No per-iteration progress on stderr");
  command->add_flag("--overwrite", options->overwrite, "Replace existing output files");
  return [options]() {
    CheckOutputs({{"--out", options->out}, {"--report", options->report}}, {{"mesh", options->mesh}},
                 options->overwrite);
    const Mesh mesh = ReadMesh(options->mesh);
    DeformationSetup setup = ReadDeformationSetup(options->constraints, mesh);
    if (!options->quiet) setup.solver.callback = ProgressPrinter();
    const DeformationResult result = Deform(mesh, setup, GlobalPluginRegistry());
    Mesh deformed = mesh;
    deformed.SetPositions(result.positions);
    MeshWriteOptions write_options;
    write_options.allow_overwrite = options->overwrite;
    WriteMesh(deformed, options->out, write_options);
    for (const std::string& warning : result.warnings) std::cerr << "formwork deform: warning: " << warning << "\n";
    const nlohmann::json report = result.ToJson();
    if (!options->report.empty()) WriteReportFile(options->report, report);
    if (options->json) {
      std::cout << report.dump(2) << "\n";
    } else {
      std::cout << fmt::format("{} after {} iterations ({}), {:.2f} s, F {:.6e} -> {:.6e}\n",
                               result.summary.converged ? "converged" : "stopped", result.summary.iterations,
                               result.summary.termination, result.summary.seconds,
                               result.summary.initial_cost, result.summary.final_cost);
      for (const ConstraintOutcome& c : result.constraints) {
        std::cout << fmt::format("  {:<40} target {:<12.6g} initial {:<12.6g} achieved {:<12.6g} error {:.3g}\n",
                                 c.label, c.target, c.initial, c.achieved, c.relative_error);
      }
      std::cout << "wrote " << options->out << "\n";
    }
    return result.summary.termination.rfind("failed", 0) == 0 ? kExitError : kExitOk;
  };
}

}  // namespace formwork::cli
