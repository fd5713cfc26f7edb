// SPDX-License-Identifier: MIT
// Internal to the Python module: a Python progress callable as PanelingOptions::progress.
#pragma once

#include <cmath>
#include <exception>
#include <functional>

#include <pybind11/pybind11.h>

#include "formwork/paneling.h"

namespace formwork::python {

/// The paneling callback runs on the calling thread between steps, with the GIL released: it
/// re-acquires the GIL, checks for Ctrl-C (PyErr_CheckSignals) and calls the Python callable
/// with a dict (iteration, num_iterations, stage, divergence_mm, kink_deg, cost, molds,
/// seconds); the callable returns False to cancel (None or True continue). A Python exception
/// (KeyboardInterrupt included) must not unwind through the engine: it is kept, the run is
/// cancelled, and Rethrow() raises it once RunPaneling has returned.
class PanelingProgressBridge {
 public:
  explicit PanelingProgressBridge(pybind11::object progress) : progress_(std::move(progress)) {}

  std::function<bool(const PanelingProgress&)> Callback() {
    return [this](const PanelingProgress& p) {
      pybind11::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
        if (progress_.is_none()) return true;
        pybind11::dict report;
        report["iteration"] = p.iteration;
        report["num_iterations"] = p.num_iterations;
        report["stage"] = p.stage;
        report["divergence_mm"] = 1000.0 * p.thresholds.divergence;
        report["kink_deg"] = p.thresholds.kink * 180.0 / M_PI;
        report["cost"] = p.cost;
        report["molds"] = p.molds;
        report["seconds"] = p.seconds;
        const pybind11::object answer = progress_(report);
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
  pybind11::object progress_;
  std::exception_ptr error_;
};

}  // namespace formwork::python
