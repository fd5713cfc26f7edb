// SPDX-License-Identifier: MIT
// An energy block: a term of the deformation energy that adds its residual blocks to a
// ceres::Problem. It never solves; the solver owns the problem and the minimization.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formwork/mesh.h"
#include "formwork/parameter.h"

namespace ceres {
class Problem;
}

namespace formwork {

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
