// SPDX-License-Identifier: MIT
// Python binding of energy problems (formwork/energy_problem.h): formwork.minimize(reference,
// terms, ...) puts formwork.Energy terms into one problem the way Deform() does (shared cache,
// constant blocks for fixed vertices) and minimizes it with formwork::Solve.
#include <fmt/format.h>
#include <pybind11/functional.h>

#include "bindings.h"
#include "energy_terms.h"
#include "formwork/deformation_setup.h"
#include "formwork/energy_problem.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

struct Term {
  py::object holder;  // keeps `energy` alive when `terms` is a generator
  const PythonEnergy* energy;
  std::string name;
  PythonSelection selection;
};

std::optional<double> MeasureAt(const Term& term, const Mesh& reference, double* positions,
                                const Eigen::VectorXd* weights) {
  EnergyContext context;
  context.reference = &reference;
  context.positions = positions;
  context.targets = term.selection.targets();
  context.vertex_weights = weights;
  context.selection = term.selection.View();
  return term.energy->Create()->Measure(context);
}

py::object Number(const std::optional<double>& value) {
  return value ? py::object(py::float_(*value)) : py::object(py::none());
}

}  // namespace

void BindEnergyProblem(py::module_& m) {
  m.def(
      "minimize",
      [](const Mesh& reference, const py::iterable& term_objects, const py::object& fixed_object,
         const py::object& options_object, const py::object& progress, const py::object& vertex_weights) {
        if (reference.num_faces() == 0) throw Error("reference", "the mesh has no faces");
        // Everything is checked before the problem exists, so errors name the term.
        std::vector<Term> terms;
        for (const py::handle item : term_objects) {
          const std::string where = fmt::format("terms[{}]", terms.size());
          Term term;
          py::object energy = py::reinterpret_borrow<py::object>(item);
          if (py::isinstance<py::tuple>(item)) {
            const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
            if (pair.size() != 2) throw Error(where, fmt::format("expected (Energy, selection), got a tuple of {}", pair.size()));
            energy = pair[0];
            term.selection = SelectionFromPython(reference, where, pair[1]);
          }
          if (!py::isinstance<PythonEnergy>(energy)) {
            throw Error(where, "expected a formwork.Energy or an (Energy, selection) pair, got " +
                                   py::str(py::type::handle_of(energy).attr("__name__")).cast<std::string>());
          }
          term.holder = energy;
          term.energy = &energy.cast<const PythonEnergy&>();
          term.name = fmt::format("{} ({})", where, term.energy->descriptor.id);
          ResolveTarget(*term.energy, reference, where, term.selection);
          terms.push_back(std::move(term));
        }
        if (terms.empty()) throw Error("terms", "no energy terms to minimize");
        const std::vector<int> fixed =
            fixed_object.is_none() ? std::vector<int>() : IndicesFromArray(fixed_object, "fixed");
        for (int v : fixed) {
          if (v < 0 || v >= reference.num_vertices()) {
            throw Error("fixed", fmt::format("vertex {} is out of range, the mesh has {} vertices", v, reference.num_vertices()));
          }
        }
        const std::optional<Eigen::VectorXd> weights = VertexWeightsFromPython(reference, vertex_weights);
        const Eigen::VectorXd* weights_pointer = weights ? &*weights : nullptr;
        SolverOptions options = SolverOptionsFromPython(options_object, DeformationSetup().solver, "options");
        ProgressBridge bridge(progress);
        options.callback = bridge.Callback();

        Positions x = reference.positions();
        SolverSummary summary;
        std::vector<std::pair<std::string, double>> initial, final_energies;
        std::vector<std::optional<double>> initial_measure, final_measure;
        {
          py::gil_scoped_release release;
          EnergyProblem problem(reference, x.data(), weights_pointer, options.num_threads);
          for (const Term& term : terms) {
            problem.Add(term.name, term.energy->Create(), term.selection.View(), term.selection.targets());
          }
          for (int v : fixed) problem.SetConstant(v);
          for (const Term& term : terms) initial_measure.push_back(MeasureAt(term, reference, x.data(), weights_pointer));
          initial = problem.TermEnergies(options.num_threads);
          summary = Solve(problem.problem(), options, problem.Groups());
          final_energies = problem.TermEnergies(options.num_threads);
          for (const Term& term : terms) final_measure.push_back(MeasureAt(term, reference, x.data(), weights_pointer));
        }
        bridge.RethrowIfFailed();
        if (!x.allFinite()) throw Error("minimize", "the solver returned non-finite positions");

        py::dict report = SolverSummaryToPython(summary);
        py::list term_reports;
        for (size_t i = 0; i < terms.size(); ++i) {
          py::dict t;
          t["name"] = terms[i].name;
          t["id"] = terms[i].energy->descriptor.id;
          t["initial_energy"] = initial[i].second;
          t["energy"] = final_energies[i].second;
          t["target"] = Number(terms[i].selection.target);
          t["initial"] = Number(initial_measure[i]);
          t["achieved"] = Number(final_measure[i]);
          term_reports.append(t);
        }
        report["terms"] = term_reports;
        Mesh result = reference;
        result.SetPositions(x);
        return py::make_tuple(result, report);
      },
      py::arg("reference"), py::arg("terms"), py::arg("fixed") = py::tuple(), py::arg("options") = py::none(),
      py::arg("progress") = py::none(), py::arg("vertex_weights") = py::none(), R"doc(
Minimizes the sum of energy terms over the vertex positions, starting from the reference
geometry (the same problem Deform builds for eq. 3.20, with terms of your choosing).

reference: the undeformed Mesh. terms: a list of formwork.Energy (preservation energies) or
(Energy, selection) pairs, selection a SurfacePath or a dict with the keys path, faces,
vertices, target, factor (target = factor x the value on the reference), target_positions,
element_targets (see formwork.Energy). fixed: vertex indices held at their reference
positions (None: none). options: a formwork.SolverOptions (default SolverOptions.for_deformation()).
progress: optional callable taking a dict per iteration (iteration, cost, max_gradient,
step_size, evaluate_seconds, factor_seconds); returning False cancels. Ctrl-C stops the solve
at the next iteration and raises KeyboardInterrupt. vertex_weights: optional #V adaptive
weights.

Returns (Mesh, report): the minimizer's summary (converged, termination, iterations,
initial_cost, final_cost, seconds, minimizer, iterations_report, ...) and "terms", one dict per
term in order: name ("terms[i] (id)"), id, initial_energy and energy (sum r^2 before and
after), target, and initial / achieved (the measured quantity, None for preservation
energies). Raises formwork.Error naming the term and key for an invalid term or selection.
)doc");
}

}  // namespace formwork::python
