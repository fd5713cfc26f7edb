// SPDX-License-Identifier: MIT
// Python binding of constraint-based deformation: formwork.deform(mesh, setup, progress).
// The setup is the constraints-file document as a dict (docs/constraints.md).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/deformation.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {

void BindDeformation(py::module_& m) {
  m.def(
      "deform",
      [](const Mesh& mesh, const py::object& setup_document, const py::object& progress,
         const py::object& options) {
        DeformationSetup setup = ParseDeformationSetup(PythonToJson(setup_document), mesh, "setup");
        // Given options replace the setup's solver entry (its reinitializations stay).
        setup.solver = SolverOptionsFromPython(options, setup.solver, "options");
        ProgressBridge bridge(progress);
        setup.solver.callback = bridge.Callback();
        DeformationResult result;
        {
          // Long solves run without the GIL; the callback takes it back for each report.
          py::gil_scoped_release release;
          result = Deform(mesh, setup, GlobalPluginRegistry());
        }
        bridge.RethrowIfFailed();
        Mesh deformed = mesh;
        deformed.SetPositions(result.positions);
        return py::make_tuple(deformed, JsonToPython(result.ToJson()));
      },
      py::arg("mesh"), py::arg("setup"), py::arg("progress") = py::none(), py::arg("options") = py::none(), R"doc(
Constraint-based deformation (thesis 3.3, 3.4), as `formwork deform` does.

mesh: the undeformed Mesh. setup: a dict with the keys of a constraints file (weights, fixed,
constraints, solver; see docs/constraints.md); errors name the entry, e.g.
"setup: constraints[0].path: no selector". progress: optional callable taking a dict
(iteration, cost, max_gradient, step_size, evaluate_seconds, factor_seconds) after every
iteration; returning False cancels (the result is then the last accepted iterate). Ctrl-C
stops the solve at the next iteration and raises KeyboardInterrupt. options: optional
formwork.SolverOptions replacing the setup's "solver" entry (except reinitializations).

Returns (deformed Mesh, report dict): the report has converged, termination, iterations,
seconds, minimizer, initial_cost, final_cost and per constraint type, label, target, initial,
achieved and relative_error. The deformed vertices are `deformed.vertices` (#V x 3 float64).
)doc");
}

}  // namespace formwork::python
