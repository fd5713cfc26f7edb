// SPDX-License-Identifier: MIT
// Python binding of the shipped derivative checker (formwork/derivative_check.h):
// formwork.check_derivatives(energy, reference, ...) -> formwork.DerivativeCheckReport, for
// energy blocks from formwork.make_energy, with the selections Energy.evaluate takes.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "energy_terms.h"
#include "formwork/derivative_check.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

py::dict BlockToPython(const ResidualBlockCheck& b) {
  py::dict d;
  d["configuration"] = b.configuration;
  d["residual_block"] = b.residual_block;
  d["num_residuals"] = b.num_residuals;
  d["evaluated"] = b.evaluated;
  d["max_absolute_error"] = b.max_absolute_error;
  d["max_relative_error"] = b.max_relative_error;
  d["worst_residual"] = b.worst_residual;
  d["worst_vertex"] = b.worst_vertex;
  d["worst_coordinate"] = b.worst_coordinate;
  d["worst_analytic"] = b.worst_analytic;
  d["worst_finite_difference"] = b.worst_finite_difference;
  d["passed"] = b.passed;
  return d;
}

py::list BlocksToPython(const std::vector<ResidualBlockCheck>& blocks) {
  py::list list;
  for (const ResidualBlockCheck& b : blocks) list.append(BlockToPython(b));
  return list;
}

}  // namespace

void BindDerivativeCheck(py::module_& m) {
  py::class_<DerivativeCheckReport> report(m, "DerivativeCheckReport", R"doc(
The result of formwork.check_derivatives: every residual block's analytic Jacobian against
central finite differences at random configurations. bool(report) is report.passed; str(report)
is the one-line summary, naming the energy and, for a failure, the worst residual block, the
residual row and the vertex coordinate.
)doc");
  report.def_readonly("energy", &DerivativeCheckReport::energy, "The energy block's id.")
      .def_readonly("tolerance", &DerivativeCheckReport::tolerance)
      .def_readonly("scale", &DerivativeCheckReport::scale,
                    "The mesh scale steps and displacements are relative to: the reference's mean edge length.")
      .def_readonly("num_configurations", &DerivativeCheckReport::num_configurations)
      .def_readonly("num_residual_blocks", &DerivativeCheckReport::num_residual_blocks,
                    "Residual blocks the energy added per configuration.")
      .def_readonly("num_checked", &DerivativeCheckReport::num_checked,
                    "Residual blocks probed over all configurations.")
      .def_readonly("num_failed", &DerivativeCheckReport::num_failed)
      .def_readonly("max_absolute_error", &DerivativeCheckReport::max_absolute_error)
      .def_readonly("max_relative_error", &DerivativeCheckReport::max_relative_error,
                    "max over blocks of max|J - J_fd| / max(max|J|, max|J_fd|, max|r| / scale).")
      .def_property_readonly("passed", &DerivativeCheckReport::passed,
                             "True if some residual block was probed and none failed.")
      .def_property_readonly("summary", &DerivativeCheckReport::Summary)
      .def_property_readonly(
          "blocks", [](const DerivativeCheckReport& r) { return BlocksToPython(r.blocks); },
          "Every probed residual block as a dict (configuration, residual_block, num_residuals, evaluated, "
          "max_absolute_error, max_relative_error, worst_residual, worst_vertex, worst_coordinate, "
          "worst_analytic, worst_finite_difference, passed).")
      .def_property_readonly(
          "failures", [](const DerivativeCheckReport& r) { return BlocksToPython(r.failures()); },
          "The failing blocks, as in `blocks`.")
      .def("__bool__", &DerivativeCheckReport::passed)
      .def("__str__", &DerivativeCheckReport::Summary)
      .def("__repr__", [](const DerivativeCheckReport& r) { return "<DerivativeCheckReport " + r.Summary() + ">"; });

  m.def(
      "check_derivatives",
      [](const PythonEnergy& energy, const Mesh& reference, int configurations, double displacement, double step,
         double tolerance, unsigned seed, const py::object& positions, const py::object& path,
         const py::object& faces, const py::object& vertices, const py::object& target, const py::object& factor,
         const py::object& target_positions, const py::object& element_targets, const py::object& vertex_weights) {
        PythonSelection selection = MakeSelection(reference, "", path, faces, vertices, target, factor,
                                                  target_positions, element_targets);
        ResolveTarget(energy, reference, "", selection);
        const std::optional<Eigen::VectorXd> weights = VertexWeightsFromPython(reference, vertex_weights);
        DerivativeCheckOptions options;
        options.num_configurations = configurations;
        options.displacement = displacement;
        options.step = step;
        options.tolerance = tolerance;
        options.seed = seed;
        const std::unique_ptr<EnergyBlock> block = energy.Create();
        if (!positions.is_none()) {
          Positions x = PositionsFromArray(positions, "positions");
          if (x.rows() != reference.num_vertices()) {
            throw Error("positions",
                        fmt::format("{} rows for a mesh with {} vertices", x.rows(), reference.num_vertices()));
          }
          DerivativeCheckReport report = BeginDerivativeCheck(energy.descriptor.id, reference, options);
          py::gil_scoped_release release;
          CheckDerivativesAt(*block, reference, x, selection.View(), options, &report, selection.targets(),
                             weights ? &*weights : nullptr);
          return report;
        }
        py::gil_scoped_release release;
        return CheckDerivatives(energy.descriptor.id, *block, reference, selection.View(), options,
                                selection.targets(), weights ? &*weights : nullptr);
      },
      py::arg("energy"), py::arg("reference"), py::kw_only(), py::arg("configurations") = 3,
      py::arg("displacement") = 0.1, py::arg("step") = 1e-6, py::arg("tolerance") = 1e-6, py::arg("seed") = 1,
      py::arg("positions") = py::none(), py::arg("path") = py::none(), py::arg("faces") = py::none(),
      py::arg("vertices") = py::none(), py::arg("target") = py::none(), py::arg("factor") = py::none(),
      py::arg("target_positions") = py::none(), py::arg("element_targets") = py::none(),
      py::arg("vertex_weights") = py::none(), R"doc(
Checks an energy block's analytic Jacobians against central finite differences (the shipped
derivative checker, formwork/derivative_check.h) and returns a DerivativeCheckReport.

energy: a formwork.Energy (make_energy); reference: the undeformed Mesh. The block's residual
blocks are added to a problem at `configurations` random configurations: the reference
positions plus a seeded (`seed`) uniform displacement of up to `displacement` x the mesh scale
(the reference's mean edge length) per coordinate. Or, with `positions` (#V x 3), at that one
configuration only. Each Jacobian entry is compared with (r(x + h) - r(x - h)) / 2h,
h = step x scale; a residual block fails if its relative error exceeds `tolerance`.
Selection keywords (path, faces, vertices, target, factor, target_positions, element_targets)
and vertex_weights as in Energy.evaluate.

    report = formwork.check_derivatives(formwork.make_energy("energy.areal"), mesh)
    assert report, report.summary
)doc");
}

}  // namespace formwork::python
