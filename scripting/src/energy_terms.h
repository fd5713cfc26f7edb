// SPDX-License-Identifier: MIT
// Internal to the Python module: formwork.Energy (a configured energy block) and the selection
// a term acts on, shared by Energy.evaluate/measure (bind_energy_block.cc) and minimize()
// (bind_energy_problem.cc). Not a public header.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/pybind11.h>

#include "formwork/energy_block.h"
#include "formwork/mesh.h"
#include "formwork/parameter.h"
#include "formwork/surface_path.h"

namespace formwork::python {

/// An energy block type with resolved parameters: what formwork.make_energy returns. The
/// descriptor is a copy (the registry never unloads plugins, so its factory stays valid).
struct PythonEnergy {
  EnergyBlockDescriptor descriptor;
  ParameterValues parameters;  ///< resolved: every declared parameter, checked
  /// A fresh block for a problem (EnergyProblem owns what it is given).
  std::unique_ptr<EnergyBlock> Create() const { return descriptor.create(parameters); }
};

/// What one term acts on, owned here (EnergySelection only points): the keyword arguments
/// path, faces, vertices, target, factor, target_positions, element_targets.
struct PythonSelection {
  std::optional<SurfacePath> path;
  std::optional<std::vector<int>> faces;
  std::optional<std::vector<int>> vertices;
  std::optional<double> target;
  std::optional<double> factor;
  std::optional<Positions> target_positions;     ///< #V x 3, for energy.position
  std::optional<Eigen::VectorXd> element_targets;  ///< per-element targets (block's layout)

  /// Pointers into this object; `target` must have been resolved (ResolveTarget).
  EnergySelection View() const;
  /// The #V x 3 row-major targets or null (the reference positions).
  const double* targets() const { return target_positions ? target_positions->data() : nullptr; }
};

/// Builds and checks a selection against `reference` (index ranges, array shapes, finite
/// numbers; target and factor exclusive). `where` prefixes the messages, e.g. "terms[1]".
PythonSelection MakeSelection(const Mesh& reference, const std::string& where, const py::object& path,
                              const py::object& faces, const py::object& vertices, const py::object& target,
                              const py::object& factor, const py::object& target_positions,
                              const py::object& element_targets);

/// A selection given as a dict of those keywords or as a SurfacePath (a path alone).
PythonSelection SelectionFromPython(const Mesh& reference, const std::string& where, const py::handle& selection);

/// Turns `factor` into `target` = factor x the quantity `energy` measures on the reference
/// geometry (as deform does); throws naming `where` if the block measures nothing.
void ResolveTarget(const PythonEnergy& energy, const Mesh& reference, const std::string& where,
                   PythonSelection& selection);

/// Optional #V per-vertex weights (None: null).
std::optional<Eigen::VectorXd> VertexWeightsFromPython(const Mesh& reference, const py::object& weights);

}  // namespace formwork::python
