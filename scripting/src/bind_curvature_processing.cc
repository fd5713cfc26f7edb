// SPDX-License-Identifier: MIT
// Python binding of curvature-domain shape processing (thesis 3.6):
// formwork.process_curvature(mesh, filters, progress) -> (Mesh, report). The filters are the
// curvature filters file's document as a dict.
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
        CurvatureProcessingSpec spec = ParseCurvatureProcessingSpec(PythonToJson(filters_document), mesh, "filters");
        ProgressBridge bridge(progress);
        spec.solver.callback = bridge.Callback();
        CurvatureProcessingResult result;
        {
          py::gil_scoped_release release;
          result = ProcessCurvature(mesh, spec, GlobalPluginRegistry());
        }
        bridge.RethrowIfFailed();
        return py::make_tuple(result.mesh, JsonToPython(result.ToJson()));
      },
      py::arg("mesh"), py::arg("filters"), py::arg("progress") = py::none(), R"doc(
Curvature-domain shape processing (thesis 3.6), as `formwork curvature MESH --filters` does.

mesh: the input Mesh. filters: a dict with the keys of a curvature filters file: "filters" (a
list of {"type": scale | constant | negate | clamp | cross_scale | enhance | bilateral, "region":
vertex selector, ...}), optionally "scales" (more target layers at coarser scales), "fixed"
(vertex selectors), "weights" (conformal, areal, curvature, position) and "solver"
(max_iterations, function_tolerance, reinitializations, threads, sigma_tolerance, sigma_window:
the stopping rule on sigma; sigma_goal: stop once sigma reaches it); errors name the entry, e.g.
"filters: filters[1] (scale): unknown key 'kappa3' ...". progress: optional callable taking a
dict (iteration, cost, max_gradient, step_size) after every iteration; returning False cancels.

Returns (Mesh, report): the reconstructed mesh and a dict with sigma (eq. 3.23), iterations,
seconds, solves, converged, termination, per-layer target and achieved statistics, and rounds
(per solve: iterations, sigma, seconds, kept, termination, sigma_trace per iteration).
)doc");
}

}  // namespace formwork::python
