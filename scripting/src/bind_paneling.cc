// SPDX-License-Identifier: MIT
// Python binding of paneling (thesis chapter 4): formwork.panel(design_path, mode, threads,
// progress) -> the report dict of `formwork panel --json`, and formwork.read_panel_design(path)
// -> a summary dict of the checked design.
#include <exception>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {

namespace {

// The paneling callback runs on the calling thread between steps, with the GIL released: it
// re-acquires the GIL, checks for Ctrl-C (PyErr_CheckSignals) and calls the Python callable.
// A Python exception (KeyboardInterrupt included) must not unwind through the engine: it is
// kept, the run is cancelled, and Rethrow() raises it once RunPaneling has returned.
class PanelingProgressBridge {
 public:
  explicit PanelingProgressBridge(py::object progress) : progress_(std::move(progress)) {}

  std::function<bool(const PanelingProgress&)> Callback() {
    return [this](const PanelingProgress& p) {
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (progress_.is_none()) return true;
        py::dict report;
        report["iteration"] = p.iteration;
        report["num_iterations"] = p.num_iterations;
        report["stage"] = p.stage;
        report["divergence_mm"] = 1000.0 * p.thresholds.divergence;
        report["kink_deg"] = p.thresholds.kink * 180.0 / M_PI;
        report["cost"] = p.cost;
        report["molds"] = p.molds;
        report["seconds"] = p.seconds;
        const py::object answer = progress_(report);
        return answer.is_none() || answer.cast<bool>();
      } catch (...) {
        error_ = std::current_exception();
        return false;
      }
    };
  }
  bool failed() const { return static_cast<bool>(error_); }
  [[noreturn]] void Rethrow() const { std::rethrow_exception(error_); }

 private:
  py::object progress_;
  std::exception_ptr error_;
};

}  // namespace

void BindPaneling(py::module_& m) {
  m.def(
      "panel",
      [](const std::string& design_path, const std::string& mode, int threads, const py::object& progress) {
        PanelingOptions options;
        options.mode = ParsePanelingMode(mode, "mode");
        if (threads < 1) throw Error("threads", "must be >= 1, got " + std::to_string(threads));
        options.num_threads = threads;
        PanelingProgressBridge bridge(progress);
        options.progress = bridge.Callback();
        PanelingDesign design;
        PanelingResult result;
        try {
          py::gil_scoped_release release;
          design = ReadPanelingDesign(design_path);
          result = RunPaneling(design, GlobalPluginRegistry(), options);
        } catch (const Error&) {
          // "paneling: cancelled" after a Python exception in the callback: raise that one.
          if (bridge.failed()) bridge.Rethrow();
          throw;
        }
        if (bridge.failed()) bridge.Rethrow();
        nlohmann::json report = PanelingReportJson(result, design);
        report["mode"] = PanelingModeName(options.mode);
        return JsonToPython(report);
      },
      py::arg("design_path"), py::arg("mode") = "full", py::arg("threads") = 2, py::arg("progress") = py::none(),
      R"doc(
Paneling of a freeform design (thesis chapter 4), as `formwork panel DESIGN --json` does.

design_path: a design file (docs/paneling.md). mode: "full" (the interleaved optimization of
4.3.3), "single-discrete" (one set cover at the target thresholds) or "greedy" (one mold per
segment, no reuse). threads: worker threads. progress: optional callable taking a dict after
every step (iteration, num_iterations, stage, divergence_mm, kink_deg, cost, molds, seconds);
returning False cancels (formwork.Error "paneling: cancelled"); Ctrl-C raises KeyboardInterrupt
at the next step. Raises formwork.Error naming the file and entry for bad input.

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
