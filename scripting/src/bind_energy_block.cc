// SPDX-License-Identifier: MIT
// Python binding of energy blocks (formwork/energy_block.h) created generically from the plugin
// registry with parameters checked against their declaration (formwork/parameter.h):
// formwork.make_energy(id, **parameters) -> formwork.Energy, whose evaluate() and measure()
// give a term's energy and the quantity it constrains on any geometry.
#include <cmath>
#include <cstdint>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>

#include "bindings.h"
#include "energy_terms.h"
#include "parameter_conversion.h"
#include "formwork/energy_problem.h"
#include "formwork/error.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {
namespace {

std::vector<int> CheckedIndices(const py::object& object, const std::string& what, int count, const char* element) {
  std::vector<int> indices = IndicesFromArray(object, what);
  for (int i : indices) {
    if (i < 0 || i >= count) throw Error(what, fmt::format("{} {} is out of range, the mesh has {}", element, i, count));
  }
  return indices;
}

std::optional<double> FiniteNumber(const py::object& object, const std::string& what) {
  if (object.is_none()) return std::nullopt;
  if (py::isinstance<py::bool_>(object) || py::isinstance<py::str>(object) ||
      !(PyFloat_Check(object.ptr()) || PyIndex_Check(object.ptr()) || py::hasattr(object, "__float__"))) {
    throw Error(what, "expected a number, got " + TypeName(object));
  }
  const double value = py::float_(object).cast<double>();
  if (!std::isfinite(value)) throw Error(what, fmt::format("must be finite, got {}", value));
  return value;
}

// The geometry to evaluate at: the reference's own, or `positions` (#V x 3, finite).
Positions GeometryFromPython(const Mesh& reference, const py::object& positions) {
  if (positions.is_none()) return reference.positions();
  Positions p = PositionsFromArray(positions, "positions");
  if (p.rows() != reference.num_vertices()) {
    throw Error("positions", fmt::format("{} rows for a mesh with {} vertices", p.rows(), reference.num_vertices()));
  }
  if (!p.allFinite()) throw Error("positions", "every coordinate must be finite");
  return p;
}

}  // namespace

EnergySelection PythonSelection::View() const {
  EnergySelection selection;
  if (path) selection.path = &*path;
  if (faces) selection.faces = &*faces;
  if (vertices) selection.vertices = &*vertices;
  selection.target = target.value_or(0.0);
  if (element_targets) selection.targets_per_element = &*element_targets;
  return selection;
}

PythonSelection MakeSelection(const Mesh& reference, const std::string& where, const py::object& path,
                              const py::object& faces, const py::object& vertices, const py::object& target,
                              const py::object& factor, const py::object& target_positions,
                              const py::object& element_targets) {
  const std::string prefix = where.empty() ? "" : where + ".";
  PythonSelection s;
  if (!path.is_none()) {
    if (!py::isinstance<SurfacePath>(path)) {
      throw Error(prefix + "path", "expected a formwork.SurfacePath, got " + TypeName(path));
    }
    s.path = path.cast<SurfacePath>();
    for (size_t i = 0; i < s.path->points.size(); ++i) {
      const int face = s.path->points[i].face;
      if (face < 0 || face >= reference.num_faces()) {
        throw Error(prefix + "path", fmt::format("point {} has face {}, out of range for a mesh with {} faces", i,
                                                 face, reference.num_faces()));
      }
    }
  }
  // Order is kept: per-element targets follow it.
  if (!faces.is_none()) s.faces = CheckedIndices(faces, prefix + "faces", reference.num_faces(), "face");
  if (!vertices.is_none()) s.vertices = CheckedIndices(vertices, prefix + "vertices", reference.num_vertices(), "vertex");
  s.target = FiniteNumber(target, prefix + "target");
  s.factor = FiniteNumber(factor, prefix + "factor");
  if (s.target && s.factor) throw Error(prefix + "target", "give target or factor, not both");
  if (!target_positions.is_none()) {
    Positions p = PositionsFromArray(target_positions, prefix + "target_positions");
    if (p.rows() != reference.num_vertices()) {
      throw Error(prefix + "target_positions",
                  fmt::format("{} rows for a mesh with {} vertices", p.rows(), reference.num_vertices()));
    }
    if (!p.allFinite()) throw Error(prefix + "target_positions", "every coordinate must be finite");
    s.target_positions = std::move(p);
  }
  if (!element_targets.is_none()) {
    py::array array = py::array::ensure(element_targets);
    if (!array || array.ndim() != 1) {
      throw Error(prefix + "element_targets", "expected a one-dimensional array of numbers");
    }
    s.element_targets = VectorFromArray(array, prefix + "element_targets", array.shape(0));
    if (!s.element_targets->allFinite()) throw Error(prefix + "element_targets", "every value must be finite");
  }
  return s;
}

PythonSelection SelectionFromPython(const Mesh& reference, const std::string& where, const py::handle& selection) {
  if (py::isinstance<SurfacePath>(selection)) {
    return MakeSelection(reference, where, py::reinterpret_borrow<py::object>(selection), py::none(), py::none(),
                         py::none(), py::none(), py::none(), py::none());
  }
  if (!py::isinstance<py::dict>(selection)) {
    throw Error(where, "expected a selection dict or a formwork.SurfacePath, got " + TypeName(selection));
  }
  static const char* const kKeys[] = {"path", "faces", "vertices", "target", "factor", "target_positions",
                                      "element_targets"};
  const py::dict dict = py::reinterpret_borrow<py::dict>(selection);
  for (const auto& [key, value] : dict) {
    const std::string name = py::str(key).cast<std::string>();
    bool known = false;
    for (const char* k : kKeys) known = known || name == k;
    if (!known) {
      throw Error(where, "unknown selection key '" + name +
                             "' (known: path, faces, vertices, target, factor, target_positions, element_targets)");
    }
  }
  auto get = [&](const char* key) -> py::object {
    return dict.contains(key) ? py::reinterpret_borrow<py::object>(dict[key]) : py::none();
  };
  return MakeSelection(reference, where, get("path"), get("faces"), get("vertices"), get("target"), get("factor"),
                       get("target_positions"), get("element_targets"));
}

void ResolveTarget(const PythonEnergy& energy, const Mesh& reference, const std::string& where,
                   PythonSelection& selection) {
  if (!selection.factor) return;
  Positions rest = reference.positions();
  EnergyContext context;
  context.reference = &reference;
  context.positions = rest.data();
  context.targets = selection.targets();
  context.selection = selection.View();
  const std::optional<double> initial = energy.Create()->Measure(context);
  if (!initial) {
    throw Error(where.empty() ? "factor" : where + ".factor",
                energy.descriptor.id + " measures no quantity to scale: give 'target'");
  }
  selection.target = *selection.factor * *initial;
}

std::optional<Eigen::VectorXd> VertexWeightsFromPython(const Mesh& reference, const py::object& weights) {
  if (weights.is_none()) return std::nullopt;
  Eigen::VectorXd w = VectorFromArray(weights, "vertex_weights", reference.num_vertices());
  if (!w.allFinite() || (w.array() < 0).any()) {
    throw Error("vertex_weights", "every weight must be finite and >= 0");
  }
  return w;
}

void BindEnergyBlock(py::module_& m) {
  // dynamic_attr: each instance carries its block's own __doc__ (help text from the plugin).
  py::class_<PythonEnergy> energy(m, "Energy", py::dynamic_attr(), R"doc(
An energy block from the plugin registry with checked parameters (formwork.make_energy): a term
of a deformation energy, F_term = sum of its squared residuals (thesis eq. 3.20). Use it with
evaluate() and measure() on any geometry, or as a term of formwork.minimize().
An instance's __doc__ is its block's description and declared parameters.

Selections (keyword arguments of evaluate and measure, keys of a selection dict in minimize):
    path: a SurfacePath (length, normal_curvature, path_curvature)
    faces: face indices (area, triangle_metric); vertices: vertex indices (position)
    target: the constrained quantity's absolute target (a length, an area, a curvature in the
        reference mesh's units), or factor: a multiple of its value on the reference geometry
    target_positions: #V x 3 target positions (energy.position; default the reference's)
    element_targets: per-element targets in the block's layout (triangle_metric, curvature)
)doc");
  energy.def_property_readonly("id", [](const PythonEnergy& e) { return e.descriptor.id; });
  energy.def_property_readonly("label", [](const PythonEnergy& e) { return Utf8(e.descriptor.label); });
  energy.def_property_readonly("description", [](const PythonEnergy& e) { return Utf8(e.descriptor.description); });
  energy.def_property_readonly(
      "parameters",
      [](const PythonEnergy& e) {
        return ParametersToPython(e.parameters);
      },
      "The resolved parameters: every declared parameter with its given or default value (a copy).");
  energy.def("__repr__", [](const PythonEnergy& e) { return FactoryRepr("make_energy", e.descriptor.id, e.parameters); });

  energy.def(
      "evaluate",
      [](const PythonEnergy& e, const Mesh& reference, const py::object& positions, const py::object& path,
         const py::object& faces, const py::object& vertices, const py::object& target, const py::object& factor,
         const py::object& target_positions, const py::object& element_targets, const py::object& vertex_weights) {
        PythonSelection selection = MakeSelection(reference, "", path, faces, vertices, target, factor,
                                                  target_positions, element_targets);
        ResolveTarget(e, reference, "", selection);
        const std::optional<Eigen::VectorXd> weights = VertexWeightsFromPython(reference, vertex_weights);
        Positions x = GeometryFromPython(reference, positions);
        py::gil_scoped_release release;
        // The term alone in a problem built as Deform builds its terms (same cache, context).
        EnergyProblem problem(reference, x.data(), weights ? &*weights : nullptr, 1);
        problem.Add(e.descriptor.id, e.Create(), selection.View(), selection.targets());
        return problem.TermEnergies(1).front().second;
      },
      py::arg("reference"), py::arg("positions") = py::none(), py::arg("path") = py::none(),
      py::arg("faces") = py::none(), py::arg("vertices") = py::none(), py::arg("target") = py::none(),
      py::arg("factor") = py::none(), py::arg("target_positions") = py::none(),
      py::arg("element_targets") = py::none(), py::arg("vertex_weights") = py::none(), R"doc(
The term's energy sum r^2 at `positions` (#V x 3; default the reference's own geometry), with
`reference` the undeformed Mesh whose rest geometry the energy compares against. Selection
keywords as in the class documentation; vertex_weights: optional #V adaptive weights.
inf if the block rejects the geometry (e.g. an inverted triangle). Raises formwork.Error naming
the argument or the block for a missing or invalid selection.
)doc");
  energy.def(
      "measure",
      [](const PythonEnergy& e, const Mesh& reference, const py::object& positions, const py::object& path,
         const py::object& faces, const py::object& vertices, const py::object& target_positions,
         const py::object& element_targets) -> py::object {
        PythonSelection selection = MakeSelection(reference, "", path, faces, vertices, py::none(), py::none(),
                                                  target_positions, element_targets);
        Positions x = GeometryFromPython(reference, positions);
        EnergyContext context;
        context.reference = &reference;
        context.positions = x.data();
        context.targets = selection.targets();
        context.selection = selection.View();
        const std::optional<double> value = e.Create()->Measure(context);
        if (!value) return py::none();
        return py::float_(*value);
      },
      py::arg("reference"), py::arg("positions") = py::none(), py::arg("path") = py::none(),
      py::arg("faces") = py::none(), py::arg("vertices") = py::none(), py::arg("target_positions") = py::none(),
      py::arg("element_targets") = py::none(), R"doc(
The quantity a constraint block prescribes (path length, patch area, normal curvature, ...) at
`positions` (default the reference geometry), in the units of `target`; None for preservation
energies (conformal, areal, ...).
)doc");

  m.def(
      "make_energy",
      [](const std::string& id, const py::kwargs& kwargs) {
        const EnergyBlockDescriptor& descriptor = GlobalPluginRegistry().GetEnergyBlock(id);  // lists known ids
        PythonEnergy e{descriptor, ResolveKeywordParameters(id, descriptor.parameters, kwargs)};
        e.Create();  // factories check values the declaration cannot (e.g. an unknown form)
        py::object object = py::cast(std::move(e));
        object.attr("__doc__") =
            Utf8(DeclaredItemDoc(descriptor.label, descriptor.id, descriptor.description, descriptor.parameters));
        return object;
      },
      py::arg("id"), R"doc(
An energy block from the plugin registry, e.g. make_energy("energy.conformal", weight=1.0).
Keyword arguments are the block's declared parameters (formwork.energy_block(id)["parameters"]);
omitted ones take their defaults. An int is accepted for a float parameter, but a bool is not
a number and a str is not an int.

Raises formwork.Error naming the block and the parameter for an unknown name, a wrong type or a
value out of range, and listing the known ids for an unknown id.
)doc");
}

}  // namespace formwork::python
