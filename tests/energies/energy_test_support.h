// SPDX-License-Identifier: MIT
// Shared fixtures of the energy-block tests: loading one plugin module, random meshes and
// deformations, evaluating a block's energy through a ceres::Problem, and checking every
// residual block's analytic Jacobian with the shipped checker (formwork/derivative_check.h).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <string>

#include "formwork/energy_block.h"
#include "formwork/mesh.h"

namespace formwork {
namespace testing {

/// The descriptor `id` from the module `<FORMWORK_PLUGIN_BUILD_DIR>/<module>.so`, loaded once per
/// process. Aborts the test program (with the loader's report) if the module or id is missing.
const EnergyBlockDescriptor& LoadEnergyBlock(const std::string& module, const std::string& id);

/// A block of `descriptor` from the given (unresolved) parameter values.
std::unique_ptr<EnergyBlock> MakeEnergyBlock(const EnergyBlockDescriptor& descriptor,
                                             const ParameterValues& values);

/// Icosphere of radius 1 (`subdivisions`), each vertex moved by a uniform random vector of
/// components in [-amplitude, amplitude]: irregular triangles, some obtuse.
Mesh PerturbedIcosphere(int subdivisions, double amplitude, unsigned seed);
/// Torus (R = 1, r = 0.4, 16 x 8 segments), vertices moved as in PerturbedIcosphere.
Mesh PerturbedTorus(double amplitude, unsigned seed);

/// `rows x 3` uniform random values in [-amplitude, amplitude].
Positions RandomDisplacement(int rows, double amplitude, unsigned seed);
/// A random deformation of `mesh`: a random linear map (stretch up to 1.5 in random directions)
/// plus a random per-vertex displacement of `amplitude`.
Positions RandomDeformation(const Mesh& mesh, double amplitude, unsigned seed);
/// A random rotation matrix.
Eigen::Matrix3d RandomRotation(unsigned seed);
/// scale * R * p + translation for every row p.
Positions Similarity(const Positions& positions, double scale, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation);
/// `mesh` with all positions multiplied by `scale`.
Mesh Scaled(const Mesh& mesh, double scale);

struct EnergyEvaluation {
  bool ok = false;     ///< false if some residual block's Evaluate returned false
  double energy = 0;   ///< sum of squared residuals (twice Ceres' cost)
  int blocks = 0;      ///< residual blocks the energy block added
};
/// Adds `block`'s residuals for `deformed` (and the optional `#V` per-vertex weights) to a fresh
/// problem and evaluates it.
EnergyEvaluation EvaluateEnergy(const EnergyBlock& block, const Mesh& reference,
                                Positions deformed,
                                const Eigen::VectorXd* vertex_weights = nullptr);

/// An EnergyContext with only the reference and the positions set.
EnergyContext MakeContext(const Mesh* reference, double* positions);

struct JacobianCheck {
  int blocks = 0;                   ///< residual blocks probed
  int failed = 0;                   ///< blocks whose check failed or whose Evaluate failed
  double max_relative_error = 0;    ///< over all probed blocks
  std::string first_error_log;      ///< the checker's summary if a block failed
};
/// Probes every residual block of `block` at `deformed` with formwork::CheckDerivativesAt
/// (relative error as DerivativeCheckReport defines it, against `relative_precision`).
JacobianCheck CheckJacobians(const EnergyBlock& block, const Mesh& reference, Positions deformed,
                             double relative_precision);

}  // namespace testing
}  // namespace formwork
