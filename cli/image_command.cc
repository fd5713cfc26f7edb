// SPDX-License-Identifier: MIT
// `formwork image PHOTO --constraints FILE.json --out OUT.png [--report REPORT.json] [--json]
// [--mesh DEFORMED.obj] [--rest-mesh REST.obj] [--displacement MAP.pfm]`: image deformation
// (thesis 3.5) with per-iteration progress on stderr.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "output_files.h"
#include "formwork/error.h"
#include "formwork/image_deformation.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"

namespace formwork::cli {

Runner AddImageCommand(CLI::App& app) {
  struct Options {
    std::string photo, constraints, out, report, mesh, rest_mesh, displacement;
    bool json = false, quiet = false, overwrite = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "image", "Image deformation: straighten lines, pin points, prescribe lengths and areas on a photo "
               "(constraints in pixels: docs/image_deformation.md) and render the deformed photo");
  command->add_option("photo", options->photo, "Input photo (PNG or JPEG)")->required();
  command->add_option("--constraints,-c", options->constraints, "Image constraints file (JSON)")->required();
  command->add_option("--out,-o", options->out, "Output image (.png, .jpg)")->required();
  command->add_option("--report,-r", options->report, "Write the report (JSON) to this file");
  command->add_option("--mesh", options->mesh, "Write the deformed triangulation (pixels, z = 0)");
  command->add_option("--rest-mesh", options->rest_mesh, "Write the undeformed triangulation of the photo");
  command->add_option("--displacement", options->displacement,
                      "Write the displacement map (.pfm: per output pixel dx, dy to the photo pixel it shows, valid)");
  command->add_flag("--json", options->json, "Print the report as one JSON object on stdout");
  command->add_flag("--quiet,-q", options->quiet, "No per-iteration progress on stderr");
  command->add_flag("--overwrite", options->overwrite, "Replace existing output files");
  return [options]() {
    CheckOutputs({{"--out", options->out},
                  {"--report", options->report},
                  {"--mesh", options->mesh},
                  {"--rest-mesh", options->rest_mesh},
                  {"--displacement", options->displacement}},
                 {{"photo", options->photo}, {"constraints file", options->constraints}}, options->overwrite);
    const Image photo = ReadImage(options->photo);
    ImageDeformationSetup setup = ReadImageDeformationSetup(options->constraints, photo.width, photo.height);
    if (!options->quiet) setup.deformation.solver.callback = ProgressPrinter();
    const ImageDeformationResult result = DeformImage(photo, setup, GlobalPluginRegistry());
    WriteImage(result.warp.image, options->out);
    MeshWriteOptions write_options;
    write_options.allow_overwrite = options->overwrite;
    if (!options->mesh.empty()) {
      Mesh deformed = result.mesh.mesh;
      deformed.SetPositions(result.deformed);
      WriteMesh(deformed, options->mesh, write_options);
    }
    if (!options->rest_mesh.empty()) WriteMesh(result.mesh.mesh, options->rest_mesh, write_options);
    if (!options->displacement.empty()) WriteDisplacementMap(result.warp, options->displacement);
    for (const std::string& warning : result.deformation.warnings) {
      std::cerr << "formwork image: warning: " << warning << "\n";
    }
    const nlohmann::json report = result.ToJson();
    if (!options->report.empty()) WriteReportFile(options->report, report);
    if (options->json) {
      std::cout << report.dump(2) << "\n";
    } else {
      const SolverSummary& summary = result.deformation.summary;
      std::cout << fmt::format("mesh {} vertices, {} faces; {} after {} iterations ({}); F {:.6e} -> {:.6e}\n",
                               result.mesh.mesh.num_vertices(), result.mesh.mesh.num_faces(),
                               summary.converged ? "converged" : "stopped", summary.iterations,
                               summary.termination, summary.initial_cost, summary.final_cost);
      std::cout << fmt::format("time: triangulate {:.3f} s, solve {:.3f} s, render {:.3f} s, total {:.3f} s\n",
                               result.triangulate_seconds, result.solve_seconds, result.render_seconds,
                               result.total_seconds);
      for (const ImageConstraintOutcome& c : result.constraints) {
        std::string line = fmt::format("  {:<28} target {:<11.6g} initial {:<11.6g} achieved {:<11.6g} error {:.3g}",
                                       c.label, c.target, c.initial, c.achieved, c.relative_error);
        if (c.type == "straight" || c.type == "path_curvature") {
          line += fmt::format("  deviation rms {:.3f} px max {:.3f} px (was {:.3f} / {:.3f})", c.rms_deviation_px,
                              c.max_deviation_px, c.initial_rms_deviation_px, c.initial_max_deviation_px);
        }
        std::cout << line << "\n";
      }
      std::cout << fmt::format("wrote {} ({}x{}, {:.1f}% covered)\n", options->out, result.warp.image.width,
                               result.warp.image.height, 100 * result.warp.coverage);
    }
    return result.deformation.summary.termination.rfind("failed", 0) == 0 ? kExitError : kExitOk;
  };
}

}  // namespace formwork::cli
