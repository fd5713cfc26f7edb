// SPDX-License-Identifier: MIT
// An energy block: a term of the deformation energy that adds its residual blocks to a
// ceres::Problem. It never solves; the solver owns the problem and the minimization.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formwork/mesh.h"
#include "formwork/parameter.h"
#include "formwork/surface_path.h"

namespace ceres {
class Problem;
}

namespace formwork {

class EvaluationCache;  // energy_support.h

/// What a constraint applies to and what it asks for. Preservation energies ignore it.
struct EnergySelection {
  const SurfacePath* path = nullptr;        ///< length, normal and path curvature constraints
  const std::vector<int>* faces = nullptr;  ///< area constraints, triangle metric targets
  const std::vector<int>* vertices = nullptr;
  /// The constrained quantity's absolute target (a length, an area, a curvature, in the
  /// reference mesh's units); for per-element targets use `targets_per_element`.
  double target = 0;
  const Eigen::VectorXd* targets_per_element = nullptr;
  /// Optional upper ends, in the layout of `targets_per_element`: each element's target is then
  /// the interval [targets_per_element, upper_targets_per_element] and its residual the distance
  /// to the interval (zero inside). Read by energy.curvature (interval targets of a bound
  /// clamp, 3.6); null means point targets.
  const Eigen::VectorXd* upper_targets_per_element = nullptr;
};

/// What an energy block sees when it adds residuals.
struct EnergyContext {
  /// The undeformed mesh: connectivity and rest geometry (areas, angles) the energy preserves.
  const Mesh* reference = nullptr;
  /// `#V x 3` row-major deformed positions: vertex v is the parameter block `positions + 3 v`
  /// (3 doubles). The blocks must be used as given, so all energies share them.
  double* positions = nullptr;
  /// Optional `#V x 3` row-major target positions (soft position constraints); null means the
  /// reference positions.
  const double* targets = nullptr;
  /// Optional `#V` per-vertex weights (adaptive weights); null means 1 everywhere. Blocks with
  /// per-face terms use the mean of the face's three vertex weights.
  const Eigen::VectorXd* vertex_weights = nullptr;
  /// What a constraint block acts on.
  EnergySelection selection;
  /// Optional per-evaluation cache of the problem (energy_support.h), set as the
  /// ceres::Problem's EvaluationCallback by whoever created the problem. Energies whose
  /// residual blocks share work (normals, areas, curvature tensors) may register their shared
  /// quantities with it; null means every cost function computes everything itself.
  EvaluationCache* cache = nullptr;
};

/// A configured energy term. Instances come from EnergyBlockDescriptor::create.
class EnergyBlock {
 public:
  virtual ~EnergyBlock() = default;

  /// Adds this term's residual blocks to `problem`, over the parameter blocks of
  /// `context.positions`. Each residual r contributes |r|^2 to F = sum of squared residuals, so
  /// the term's energy is sum |r|^2. Returns the number of residual blocks added. Throws
  /// formwork::Error if the context does not fit the block (e.g. a missing reference).
  virtual int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const = 0;

  /// The current value of the quantity a constraint block prescribes (a path length, a patch
  /// area, a normal curvature, ...) at `context.positions`, in the units of
  /// `EnergySelection::target`; std::nullopt for preservation energies. The deformation
  /// pipeline uses it to turn a `factor` into a target and to report what was achieved.
  virtual std::optional<double> Measure(const EnergyContext& context) const {
    (void)context;
    return std::nullopt;
  }
};

/// An energy block type: identity, documentation and declared parameters, and a factory.
struct EnergyBlockDescriptor {
  std::string id;           ///< stable dotted lower-case id, e.g. "energy.position"
  std::string label;        ///< short human name, e.g. "Soft position"
  std::string description;  ///< one paragraph, citing the thesis equation
  std::vector<ParameterSpec> parameters;
  /// Creates a block from resolved parameters (see ResolveParameters).
  std::function<std::unique_ptr<EnergyBlock>(const ParameterValues&)> create;
};

}  // namespace formwork
