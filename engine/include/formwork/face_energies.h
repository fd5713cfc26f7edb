// SPDX-License-Identifier: MIT
// Where on the surface an energy sits: the energy F = sum r^2 of each term of an EnergyProblem
// split over the mesh's faces, so the GUI can show "energy per face" as a colour map and a user
// can see which region a constraint strains. The split keeps every residual block's energy
// whole, so the per-face values of a term sum to the term's energy in the solver's reports.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/energy_problem.h"
#include "formwork/mesh.h"

namespace formwork {

/// The per-face energies of the terms of one problem.
struct FaceEnergies {
  /// The terms' names (EnergyTerm::name), in the order they were added to the problem.
  std::vector<std::string> terms;
  /// `#F x terms.size()`: column t holds term t's share on each face, >= 0 and finite; each
  /// column sums (to rounding) to the term's F = sum r^2 at the evaluated positions.
  Eigen::MatrixXd values;

  /// Row sums: the whole energy per face (`#F`).
  Eigen::VectorXd Total() const { return values.rowwise().sum(); }
};

/// Evaluates every residual block of `problem` at the current contents of `positions` (the
/// problem's `#V x 3` position array; vertex v is the parameter block `positions + 3 v`) and
/// assigns its energy r^2 (loss applied, as the solver counts it) to faces of `mesh` (the
/// problem's reference connectivity):
///  - among the faces that touch a vertex of the block, those holding the most of the block's
///    vertices share it equally. A per-face residual (conformal, areal) thus lands on its own
///    face; a one-ring residual (curvature at a vertex) is spread over the ring's faces; a
///    residual on one vertex or one edge (positions, edge lengths) over the faces around it;
///  - a block on no vertex of the mesh is spread over all faces.
/// Runs the problem's evaluation callback once. Throws formwork::Error "face energies: ..."
/// naming the term if a cost function refuses the positions, or if the mesh has no faces.
FaceEnergies EvaluateFaceEnergies(EnergyProblem& problem, const Mesh& mesh, const double* positions);

}  // namespace formwork
