// SPDX-License-Identifier: MIT
// Python binding of paneling (thesis chapter 4): formwork.panel(design_path, mode, threads,
// progress, out, render, overwrite) -> the report dict of `formwork panel --json` (with `out`,
// also the files of `formwork panel --out`), and formwork.read_panel_design(path) -> a summary
// dict of the checked design.
#include <exception>
#include <filesystem>
#include <optional>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_output_folder.h"
#include "formwork/plugin_loader.h"
#include "paneling_progress_bridge.h"
#ifdef FORMWORK_HAVE_RENDER
#include "formwork/render/curvature_plots.h"  // RequireDisplay
#include "formwork/render/paneling_plots.h"
#endif

namespace formwork::python {

namespace {

// Why panel(out=...) cannot render, or "" if it can.
std::string RenderUnavailableReason([[maybe_unused]] const std::string& folder) {
#ifdef FORMWORK_HAVE_RENDER
  try {
    render::RequireDisplay("out " + folder);
    return {};
  } catch (const Error& e) {
    return e.problem() + "; or pass render=False";
  }
#else
  return "this formwork was built without rendering (configure with -DFORMWORK_BUILD_GUI=ON)";
#endif
}

// The PNGs of the output folder, if `files` names them (PanelingOutputFilesIn with render).
void WritePanelingPlots([[maybe_unused]] const PanelingResult& result, const PanelingOutputFiles& files) {
  if (files.panels_png.empty()) return;
#ifdef FORMWORK_HAVE_RENDER
  render::RenderPanelingPlots(result, GlobalPluginRegistry(), files.panels_png, files.mold_reuse_png);
#endif
}

}  // namespace

void BindPaneling(py::module_& m) {
  m.def(
      "panel",
      [](const std::string& design_path, const std::string& mode, int threads, const py::object& progress,
         const std::optional<std::filesystem::path>& out, bool render, bool overwrite) {
        PanelingOptions options;
        options.mode = ParsePanelingMode(mode, "mode");
        if (threads < 1) throw Error("threads", "must be >= 1, got " + std::to_string(threads));
        options.num_threads = threads;
        // With `out`: the files of `formwork panel --out`, through the same functions; the
        // renders only where they can be drawn, as the CLI (which prints a note) does.
        PanelingOutputFiles files;
        if (out) {
          const std::string folder = out->string();
          const std::string reason = render ? RenderUnavailableReason(folder) : std::string();
          if (render && !reason.empty()) {
            const std::string warning = "formwork.panel: not rendering (" + reason + ")";
            if (PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
          }
          files = PanelingOutputFilesIn(folder, render && reason.empty());
        }
        PanelingProgressBridge bridge(progress);
        options.progress = bridge.Callback();
        PanelingDesign design;
        PanelingResult result;
        nlohmann::json report;
        try {
          py::gil_scoped_release release;
          design = ReadPanelingDesign(design_path);
          if (out) PreparePanelingOutputFolder(files, design_path, overwrite, "out", "pass overwrite=True");
          result = RunPaneling(design, GlobalPluginRegistry(), options);
          if (out && !bridge.failed()) {
            report = WritePanelingOutputFiles(files, result, design, options.mode, GlobalPluginRegistry());
            WritePanelingPlots(result, files);
          }
        } catch (const Error&) {
          // "paneling: cancelled" after a Python exception in the callback: raise that one.
          if (bridge.failed()) bridge.Rethrow();
          throw;
        }
        if (bridge.failed()) bridge.Rethrow();
        if (!out) {
          report = PanelingReportJson(result, design);
          report["mode"] = PanelingModeName(options.mode);
        }
        return JsonToPython(report);
      },
      py::arg("design_path"), py::arg("mode") = "full", py::arg("threads") = 2, py::arg("progress") = py::none(),
      py::arg("out") = py::none(), py::arg("render") = true, py::arg("overwrite") = false,
      R"doc(
Paneling of a freeform design (thesis chapter 4), as `formwork panel DESIGN --json` does.

design_path: a design file (docs/paneling.md). mode: "full" (the interleaved optimization of
4.3.3), "single-discrete" (one set cover at the target thresholds) or "greedy" (one mold per
segment, no reuse). threads: worker threads. progress: optional callable taking a dict after
every step (iteration, num_iterations, stage, divergence_mm, kink_deg, cost, molds, seconds);
returning False cancels (formwork.Error "paneling: cancelled"); Ctrl-C raises KeyboardInterrupt
at the next step. Raises formwork.Error naming the file and entry for bad input.

out: a folder (created if missing) to write exactly the files of `formwork panel DESIGN --out
DIR`: report.json (the returned dict), panels.obj + panels.mtl and, if render is True and
rendering is built and an X display is available (else a RuntimeWarning says why not),
panels.png (panels coloured by type) and mold_reuse.png (Fig. 4.10). Existing files of those
names are refused with formwork.Error, before the run, unless overwrite=True; other files in the
folder are left alone.

Returns the report dict: totals (panels, molds, cost, mold_cost, panel_cost, by_type,
max_divergence_mm, max_kink_deg, max_gap_mm, within_thresholds_pct, custom_molds,
max_deviation_mm, mean_deviation_mm, samples, pruning_share, seconds), panel_results,
mold_results, steps, thresholds, weights, design, mode and mold_reuse_histogram (Fig. 4.10).
)doc");

  m.def(
      "read_panel_design",
      [](const std::string& path) {
        PanelingDesign design;
        {
          py::gil_scoped_release release;
          design = ReadPanelingDesign(path);
        }
        return JsonToPython(PanelingDesignSummaryJson(design));
      },
      py::arg("path"), R"doc(
Reads and checks a paneling design file (docs/paneling.md) and returns a summary dict: path,
reference (vertices, faces), layout (path, vertices, segments), thresholds (divergence_mm,
kink_deg), panel_types, cost_set, weights, samples_per_edge, iterations,
divergence_start_offset_mm, kink_start_offset_deg, continuous_iterations. Raises formwork.Error
naming the file and the entry for every problem.
)doc");
}

}  // namespace formwork::python
