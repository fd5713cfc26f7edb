// SPDX-License-Identifier: MIT
// Python binding of curvature-domain shape processing (thesis 3.6):
// formwork.process_curvature(mesh, filters, progress) -> (Mesh, report). The filters are the
// curvature filters file's document as a dict.
#include <exception>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/curvature_processing.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {

void BindCurvatureProcessing(py::module_& m) {
  m.def(
      "process_curvature",
      [](const Mesh& mesh, const py::object& filters_document, const py::object& progress) {
        // Through JSON text: the dict is validated by exactly the parser of filters files.
        const std::string text = py::module_::import("json").attr("dumps")(filters_document).cast<std::string>();
        CurvatureProcessingSpec spec = ParseCurvatureProcessingSpec(nlohmann::json::parse(text), mesh, "filters");
        std::exception_ptr callback_error;
        if (!progress.is_none()) {
          spec.solver.callback = [&progress, &callback_error](const IterationReport& r) {
            py::gil_scoped_acquire gil;
            try {
              py::dict report;
              report["iteration"] = r.iteration;
              report["cost"] = r.cost;
              report["max_gradient"] = r.max_gradient;
              report["step_size"] = r.step_size;
              const py::object answer = progress(report);
              return answer.is_none() || answer.cast<bool>();
            } catch (...) {
              // A Python exception must not unwind through the solver: cancel, re-raise below.
              callback_error = std::current_exception();
              return false;
            }
          };
        }
        CurvatureProcessingResult result;
        {
          py::gil_scoped_release release;
          result = ProcessCurvature(mesh, spec, GlobalPluginRegistry());
        }
        if (callback_error) std::rethrow_exception(callback_error);
        return py::make_tuple(result.mesh, JsonToPython(result.ToJson()));
      },
      py::arg("mesh"), py::arg("filters"), py::arg("progress") = py::none(), R"doc(
Curvature-domain shape processing (thesis 3.6), as `formwork curvature MESH --filters` does.

mesh: the input Mesh. filters: a dict with the keys of a curvature filters file: "filters" (a
list of {"type": scale | constant | negate | clamp | cross_scale | enhance | bilateral, "region":
vertex selector, ...}), optionally "scales" (more target layers at coarser scales), "fixed"
(vertex selectors), "weights" (conformal, areal, curvature, position) and "solver"
(max_iterations, function_tolerance, reinitializations, threads); errors name the entry, e.g.
"filters: filters[1] (scale): unknown key 'kappa3' ...". progress: optional callable taking a
dict (iteration, cost, max_gradient, step_size) after every iteration; returning False cancels.

Returns (Mesh, report): the reconstructed mesh and a dict with sigma (eq. 3.23), iterations,
seconds, solves, converged, termination and per-layer target and achieved statistics.
)doc");
}

}  // namespace formwork::python
