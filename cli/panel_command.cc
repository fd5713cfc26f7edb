// SPDX-License-Identifier: MIT
// `formwork panel DESIGN.json --out DIR [--json] [--mode full|single-discrete|greedy]
// [--threads N] [--no-render] [--overwrite] [--quiet]`: paneling of a freeform design (thesis
// chapter 4) with one progress line per step on stderr; writes DIR/report.json, DIR/panels.obj
// (+ panels.mtl) and, when rendering is built and a display is available, DIR/panels.png and
// DIR/mold_reuse.png (Fig. 4.10).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_output_folder.h"
#include "formwork/plugin_loader.h"
#ifdef FORMWORK_HAVE_RENDER
#include "formwork/render/curvature_plots.h"  // RequireDisplay
#include "formwork/render/paneling_plots.h"
#endif

namespace formwork::cli {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

// One line per step: a bar of the iterations done, the stage, the current (epsilon', delta'),
// cost and mold count. Lines rather than a carriage-return bar, so logs and CI output keep
// every step.
std::function<bool(const PanelingProgress&)> PanelingProgressPrinter() {
  return [](const PanelingProgress& p) {
    const int total = std::max(1, p.num_iterations);
    const int done = std::clamp(p.iteration, 0, total);
    constexpr int kWidth = 20;
    const int filled = kWidth * done / total;
    std::cerr << fmt::format("paneling [{}{}] {:>3}/{:<3} {:<12} eps {:7.3f} mm  delta {:6.3f} deg  cost {:<12.6g} molds {:<6} {:8.2f} s\n",
                             std::string(filled, '#'), std::string(kWidth - filled, '.'), p.iteration,
                             p.num_iterations, p.stage, 1000.0 * p.thresholds.divergence,
                             kDegreesPerRadian * p.thresholds.kink, p.cost, p.molds, p.seconds);
    return true;
  };
}

std::string Summary(const nlohmann::json& report, const std::string& mode) {
  auto number = [](const nlohmann::json& value, const char* format) {
    return value.is_number() ? fmt::format(fmt::runtime(format), value.get<double>()) : std::string("-");
  };
  std::string text = fmt::format("{}: {} panels, {} molds ({} custom), mode {}\n", report["design"].get<std::string>(),
                                 report["panels"].get<int>(), report["molds"].get<int>(),
                                 report["custom_molds"].get<int>(), mode);
  text += fmt::format("cost {} (molds {}, panels {})\n", number(report["cost"], "{:.6g}"),
                      number(report["mold_cost"], "{:.6g}"), number(report["panel_cost"], "{:.6g}"));
  text += fmt::format("  {:<20} {:>8} {:>8}\n", "type", "panels", "molds");
  for (const auto& [type, count] : report["by_type"].items()) {
    text += fmt::format("  {:<20} {:>8} {:>8}\n", type, count["panels"].get<int>(), count["molds"].get<int>());
  }
  text += fmt::format("max divergence {} mm, max kink {} deg (thresholds {} mm, {} deg)\n",
                      number(report["max_divergence_mm"], "{:.3f}"), number(report["max_kink_deg"], "{:.3f}"),
                      number(report["thresholds"]["divergence_mm"], "{:g}"),
                      number(report["thresholds"]["kink_deg"], "{:g}"));
  if (report.contains("sample_thresholds")) {
    const nlohmann::json& t = report["sample_thresholds"];
    text += fmt::format("per-sample thresholds: kink {} to {} deg ({}), divergence {} to {} mm ({}); {} of {} samples meet them\n",
                        number(t["kink_deg"]["min"], "{:.3g}"), number(t["kink_deg"]["max"], "{:.3g}"),
                        t["kink_deg"]["source"].get<std::string>(), number(t["divergence_mm"]["min"], "{:.3g}"),
                        number(t["divergence_mm"]["max"], "{:.3g}"), t["divergence_mm"]["source"].get<std::string>(),
                        t["samples_met"].get<int>(), t["samples"].get<int>());
  }
  text += fmt::format("within thresholds {}% of panels; {} s\n", number(report["within_thresholds_pct"], "{:.1f}"),
                      number(report["seconds"], "{:.2f}"));
  text += fmt::format("deviation from the reference surface: max {} mm, mean {} mm\n",
                      number(report["max_deviation_mm"], "{:.3f}"), number(report["mean_deviation_mm"], "{:.3f}"));
  if (report.contains("creases") && !report["creases"]["edges"].empty()) {
    const nlohmann::json& c = report["creases"];
    text += fmt::format("{} crease edges: kink across them {} to {} deg, elsewhere at most {} deg\n", c["edges"].size(),
                        number(c["crease"]["min_kink_deg"], "{:.3f}"), number(c["crease"]["max_kink_deg"], "{:.3f}"),
                        number(c["smooth"]["max_kink_deg"], "{:.3f}"));
  }
  return text;
}

}  // namespace

Runner AddPanelCommand(CLI::App& app) {
  struct Options {
    std::string design, out, mode = "full";
    int threads = 2;
    bool json = false, no_render = false, overwrite = false, quiet = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "panel",
      "Paneling of a freeform design (thesis chapter 4): choose a mold depot, assign every segment a "
      "mold and register the panels, minimizing cost within the divergence and kink thresholds "
      "(design file: docs/paneling.md)");
  command->add_option("design", options->design, "Design file (JSON)")->required();
  command->add_option("--out,-o", options->out,
                      "Output folder (created if missing): report.json, panels.obj + panels.mtl, "
                      "panels.png and mold_reuse.png")
      ->required();
  command->add_option("--mode", options->mode,
                      "full (the interleaved optimization of 4.3.3), single-discrete (one set cover at the "
                      "target thresholds) or greedy (one mold per segment, no reuse)")
      ->check(CLI::IsMember({"full", "single-discrete", "greedy"}))
      ->capture_default_str();
  command->add_option("--threads,-j", options->threads, "Worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print the report as one JSON object on stdout");
  command->add_flag("--no-render", options->no_render, "Do not render panels.png and mold_reuse.png");
  command->add_flag("--quiet,-q", options->quiet, "No per-step progress on stderr");
  command->add_flag("--overwrite", options->overwrite, "Replace existing output files in the folder");
  return [options]() {
    const PanelingMode mode = ParsePanelingMode(options->mode, "--mode");
    bool render = !options->no_render;
#ifdef FORMWORK_HAVE_RENDER
    // Before the (long) run: without a display the renders are skipped, with a note, since the
    // user did not ask for them by name.
    if (render) {
      try {
        render::RequireDisplay("--out " + PanelingOutputFilesIn(options->out, true).panels_png);
      } catch (const Error& e) {
        std::cerr << "formwork panel: note: not rendering (" << e.problem() << "; or pass --no-render)\n";
        render = false;
      }
    }
#else
    render = false;
#endif
    const PanelingOutputFiles files = PanelingOutputFilesIn(options->out, render);
    const PanelingDesign design = ReadPanelingDesign(options->design);
    PreparePanelingOutputFolder(files, options->design, options->overwrite, "--out", "pass --overwrite");
    PanelingOptions paneling;
    paneling.mode = mode;
    paneling.num_threads = options->threads;
    if (!options->quiet) paneling.progress = PanelingProgressPrinter();
    const PanelingResult result = RunPaneling(design, GlobalPluginRegistry(), paneling);

    const nlohmann::json report = WritePanelingOutputFiles(files, result, design, mode, GlobalPluginRegistry());
#ifdef FORMWORK_HAVE_RENDER
    if (render) render::RenderPanelingPlots(result, GlobalPluginRegistry(), files.panels_png, files.mold_reuse_png);
#endif
    if (options->json) {
      std::cout << report.dump(2) << "\n";
    } else {
      std::cout << Summary(report, options->mode);
      std::cout << "wrote " << files.report << ", " << files.panels_obj << " (+ "
                << std::filesystem::path(files.panels_mtl).filename().string() << "), " << files.samples_csv;
      if (render) std::cout << ", " << files.panels_png << ", " << files.mold_reuse_png;
      std::cout << "\n";
    }
    return kExitOk;
  };
}

}  // namespace formwork::cli
