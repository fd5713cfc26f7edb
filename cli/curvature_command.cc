// SPDX-License-Identifier: MIT
// `formwork curvature MESH [--scale R] [--quantity Q] [--export FILE.ply|.csv] [--render PNG]
// [--histogram PNG] [--json]`: the principal-curvature field of a mesh at a scale (thesis 3.6),
// its statistics, per-vertex export and plots (colour-mapped render, log-scale histogram as in
// Fig. 3.23). Rendering needs formwork_render (built with the GUI) and an X display.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "commands.h"
#include "curvature_processing_command.h"
#include "formwork/curvature_field.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#ifdef FORMWORK_HAVE_RENDER
#include "formwork/render/curvature_plots.h"
#endif

namespace formwork::cli {

namespace {

struct CurvatureCommandOptions {
  std::string mesh;
  // Analysis.
  double scale = 0;
  std::string neighbourhood = "ball";
  std::string quantity = "mean";
  std::string histogram_quantity = "kappa2";
  std::string export_path, render_path, histogram_path;
  std::string size = "1024x768";
  int bins = 64;
  double range_percentile = 98;
  bool json = false, overwrite = false;
  // The processing path (--filters FILE --out OUT --report REPORT, issue 4 items 2 and 3):
  // curvature_processing_command.cc.
  CurvatureProcessingCliOptions processing;
};

// Refuses an output that is the input mesh (even with --overwrite) or that exists without
// --overwrite, before any work is done.
void CheckOutput(const std::string& output, const std::string& option,
                 const CurvatureCommandOptions& options) {
  if (output.empty()) return;
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(output, error) && fs::equivalent(output, options.mesh, error)) {
    throw Error(option + " " + output, "is the input mesh; refusing to overwrite the input");
  }
  if (fs::exists(output, error) && !options.overwrite) {
    throw Error(option + " " + output, "the file exists; refusing to overwrite it (pass --overwrite)");
  }
}

void ParseSize(const std::string& text, int* width, int* height) {
  char x = 0;
  std::istringstream stream(text);
  if (!(stream >> *width >> x >> *height) || (x != 'x' && x != 'X') || !stream.eof() ||
      *width < 16 || *height < 16 || *width > 8192 || *height > 8192) {
    throw Error("--size", "expected WIDTHxHEIGHT between 16 and 8192 pixels, got '" + text + "'");
  }
}

std::string QuantityTitle(CurvatureQuantity quantity) {
  switch (quantity) {
    case CurvatureQuantity::kKappa1:
      return "kappa1";
    case CurvatureQuantity::kKappa2:
      return "kappa2";
    case CurvatureQuantity::kMean:
      return "mean curvature H";
    case CurvatureQuantity::kGaussian:
      return "Gaussian curvature K";
  }
  return "";
}

std::string StatisticsText(const std::string& mesh_path, const CurvatureField& field,
                           const CurvatureFieldStatistics& statistics) {
  std::string text = fmt::format(
      "{}: {} vertices, scale {:g} ({}), one-ring radius {:.6g}{}\n", mesh_path,
      statistics.vertices, field.scale,
      field.scale == 0 ? "barycentric" : CurvatureNeighbourhoodName(field.neighbourhood),
      field.one_ring_radius,
      field.radius > 0 ? fmt::format(", radius {:.6g}", field.radius) : std::string());
  text += fmt::format("{:<9} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n", "", "min", "p01",
                      "p05", "median", "p95", "p99", "max");
  const std::pair<const char*, const ValueSummary*> rows[] = {{"kappa1", &statistics.kappa1},
                                                              {"kappa2", &statistics.kappa2},
                                                              {"mean", &statistics.mean},
                                                              {"gaussian", &statistics.gaussian}};
  for (const auto& [name, s] : rows) {
    text += fmt::format("{:<9} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} "
                        "{:>12.5g}   mean {:.5g}\n",
                        name, s->min, s->p01, s->p05, s->p50, s->p95, s->p99, s->max, s->mean);
  }
  text += fmt::format("flags: boundary {}, isolated {}, low valence {}, degenerate {}\n",
                      statistics.boundary, statistics.isolated, statistics.low_valence,
                      statistics.degenerate);
  return text;
}

// The analysis path: field, statistics, export, plots. Returns the exit code.
int RunCurvatureAnalysis(const CurvatureCommandOptions& options, const Mesh& mesh) {
  CurvatureFieldOptions field_options;
  field_options.scale = options.scale;
  field_options.neighbourhood = ParseCurvatureNeighbourhood(options.neighbourhood, "--neighbourhood");
  const CurvatureQuantity quantity = ParseCurvatureQuantity(options.quantity, "--quantity");
  const CurvatureQuantity histogram_quantity =
      ParseCurvatureQuantity(options.histogram_quantity, "--histogram-quantity");
  int width = 0, height = 0;
  ParseSize(options.size, &width, &height);
  const bool plots = !options.render_path.empty() || !options.histogram_path.empty();
#ifdef FORMWORK_HAVE_RENDER
  // Before the (possibly long) computation: no display means no plots.
  if (plots) {
    render::RequireDisplay(!options.render_path.empty() ? "--render " + options.render_path
                                                        : "--histogram " + options.histogram_path);
  }
#else
  if (plots) {
    throw Error(!options.render_path.empty() ? "--render" : "--histogram",
                "this formwork was built without rendering (configure with "
                "-DFORMWORK_BUILD_GUI=ON and VTK)");
  }
#endif

  const CurvatureField field = ComputeCurvatureField(mesh, field_options);
  const CurvatureFieldStatistics statistics = SummarizeCurvatureField(field);
  nlohmann::json report = statistics.ToJson(field);
  report["mesh"] = options.mesh;
  nlohmann::json outputs = nlohmann::json::object();

  if (!options.export_path.empty()) {
    ExportCurvatureField(mesh, field, options.export_path, options.overwrite);
    outputs["export"] = options.export_path;
  }
#ifdef FORMWORK_HAVE_RENDER
  std::vector<bool> measured(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    measured[v] = !(field.flags[v] & kCurvatureFieldIsolated);
  }
  if (!options.render_path.empty()) {
    render::ScalarFieldRenderOptions render_options;
    render_options.width = width;
    render_options.height = height;
    render_options.title = QuantityTitle(quantity);
    render_options.range_percentile = options.range_percentile;
    render_options.mask = measured;
    const double range = render::RenderScalarField(mesh, CurvatureQuantityValues(field, quantity),
                                                   options.render_path, render_options);
    outputs["render"] = {{"path", options.render_path},
                         {"quantity", CurvatureQuantityName(quantity)},
                         {"range", {-range, range}}};
  }
  if (!options.histogram_path.empty()) {
    const render::Histogram histogram = render::ComputeHistogram(
        CurvatureQuantityValues(field, histogram_quantity), measured, options.bins);
    render::HistogramRenderOptions histogram_options;
    histogram_options.width = width;
    histogram_options.height = height;
    histogram_options.x_label = CurvatureQuantityName(histogram_quantity);
    histogram_options.title = fmt::format("{} ({} vertices, scale {:g})",
                                          CurvatureQuantityName(histogram_quantity),
                                          histogram.total(), field.scale);
    render::RenderHistogram(histogram, options.histogram_path, histogram_options);
    outputs["histogram"] = {{"path", options.histogram_path},
                            {"quantity", CurvatureQuantityName(histogram_quantity)},
                            {"bins", options.bins},
                            {"range", {histogram.min, histogram.max}},
                            {"counts", histogram.counts}};
  }
#else
  (void)quantity;
  (void)histogram_quantity;
#endif
  report["outputs"] = outputs;

  if (options.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << StatisticsText(options.mesh, field, statistics);
    for (const auto& [kind, value] : outputs.items()) {
      std::cout << "wrote " << (value.is_string() ? value.get<std::string>()
                                                  : value["path"].get<std::string>())
                << " (" << kind << ")\n";
    }
  }
  return kExitOk;
}

}  // namespace

Runner AddCurvatureCommand(CLI::App& app) {
  auto options = std::make_shared<CurvatureCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "curvature",
      "Principal curvatures (kappa1 >= kappa2), mean and Gaussian curvature per vertex from the "
      "Cohen-Steiner-Morvan tensor at a scale; statistics, PLY/CSV export, a colour-mapped "
      "render and a log-scale histogram (rendering needs an X display, e.g. xvfb-run)");
  command->add_option("mesh", options->mesh, "Input mesh (.off, .obj, .ply, .stl)")->required();
  command->add_option("--scale", options->scale,
                      "Neighbourhood radius in average one-ring radii (mean distance from a "
                      "vertex to its neighbours, averaged over vertices); 0 = barycentric region")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--neighbourhood", options->neighbourhood,
                      "ball (connected part of the Euclidean ball), ball-unconnected, or rings "
                      "(ceil(scale) edge rings)")
      ->check(CLI::IsMember({"ball", "ball-unconnected", "rings"}))
      ->capture_default_str();
  command->add_option("--quantity", options->quantity, "Quantity of the --render image")
      ->check(CLI::IsMember({"kappa1", "kappa2", "mean", "gaussian"}))
      ->capture_default_str();
  command->add_option("--histogram-quantity", options->histogram_quantity,
                      "Quantity of the --histogram (kappa2 as in thesis Fig. 3.23)")
      ->check(CLI::IsMember({"kappa1", "kappa2", "mean", "gaussian"}))
      ->capture_default_str();
  command->add_option("--export", options->export_path,
                      "Write per-vertex kappa1, kappa2, mean, gaussian, flags: .ply (vertex "
                      "attributes) or .csv");
  command->add_option("--render", options->render_path,
                      "Write a colour-mapped render (PNG), diverging map centred at 0");
  command->add_option("--histogram", options->histogram_path,
                      "Write a histogram with a log count scale (PNG)");
  command->add_option("--size", options->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  command->add_option("--bins", options->bins, "Histogram bins")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  command->add_option("--range-percentile", options->range_percentile,
                      "Colour range of --render: +-this percentile of |quantity|")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print the statistics as one JSON object on stdout");
  command->add_flag("--overwrite", options->overwrite, "Replace existing output files");
  AddCurvatureProcessingOptions(command, &options->processing);
  return [options]() {
    CheckCurvatureProcessingOutputs(options->processing, options->mesh, options->overwrite);
    CheckOutput(options->export_path, "--export", *options);
    CheckOutput(options->render_path, "--render", *options);
    CheckOutput(options->histogram_path, "--histogram", *options);
    const Mesh mesh = ReadMesh(options->mesh);
    if (!options->processing.filters.empty()) {
      return RunCurvatureProcessing(options->processing, options->mesh, mesh, options->json, options->overwrite);
    }
    return RunCurvatureAnalysis(*options, mesh);
  };
}

}  // namespace formwork::cli
