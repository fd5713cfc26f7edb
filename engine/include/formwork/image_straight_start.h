// SPDX-License-Identifier: MIT
// Where the Gauss-Newton solve of an image deformation starts when it straightens lines
// (DeformImage, thesis 3.5, Fig. 3.14). The path-curvature residual (e2^ - e1^) / lbar' is far
// from linear while a line moves by many pixels across triangles of about its edge length, so
// from the photo's own mesh the line search halves the first steps. A quadratic model of the
// same problem, minimized by one sparse solve, puts the lines on straight lines first; the solve
// of the real energies then starts next to its minimum and takes full steps.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "formwork/deformation_setup.h"
#include "formwork/mesh.h"

namespace formwork {

/// A polyline to straighten: its mesh vertices in order along it (at least 3) and the weight k
/// of its path-curvature energy (energy.path_curvature, target 0).
struct StraightChain {
  std::vector<int> vertices;
  double weight = 0;
};

/// A quadratic model of the planar deformation energy of a setup around the rest shape (the
/// mesh's positions, in a plane z = const), as a sum of squared residuals that are linear in
/// the unknowns z: the x and y displacements of every vertex not held by a hard constraint
/// (vertex order, x then y), then per chain the change of its line's angle (radians) and of its
/// offset (pixels). The residuals:
///  - per face f, with H = grad u the displacement gradient and w_f = A_f / A_M times the mean
///    vertex weight of the face (setup.weights.vertex_weights, if any): sqrt(k_conf w_f)
///    (H00 - H11), sqrt(k_conf w_f) (H01 + H10) and sqrt(k_areal w_f) tr(H). Their squares are
///    the conformal and areal energies to second order at the rest shape (the MIPS form of 3.21
///    is 2 + (H00 - H11)^2 + (H01 + H10)^2 + O(|H|^3), A'/A + A/A' is 2 + tr(H)^2 + O(|H|^3));
///  - the position energies of setup.weights.position (0.001 if it is 0, so that the model
///    determines the shape) and of the soft "position" constraints, as energy.position has them
///    (quadratic already); hard positions (setup.fixed and hard "position" constraints) are
///    held at their targets, not unknowns;
///  - per chain vertex, its distance from a straight line whose angle and offset are unknowns,
///    linearized in the angle about the chain's total-least-squares line at rest, weighted by
///    6 min(k, 10) sqrt(A_M) / h^3 (h the chain's mean rest edge length) times the vertex
///    weight: what the path-curvature energy (3.18 with the curvature of
///    energy.path_curvature) charges for moving one vertex off an otherwise straight chain,
///    with k capped because a start needs straight lines, not stiffer ones (a stiffer model
///    only conditions worse).
/// Every other constraint of the setup is left to the real solve. Pixel units as the mesh's.
class StraightLineModel {
 public:
  /// Throws formwork::Error for a chain with fewer than 3 vertices or a vertex out of range, or
  /// a mesh without area. Keeps references to nothing.
  StraightLineModel(const Mesh& mesh, const DeformationSetup& setup, const std::vector<StraightChain>& chains);

  int num_unknowns() const { return num_unknowns_; }
  /// The model energy (sum of the squared residuals) at `z` (num_unknowns() entries).
  double Energy(const Eigen::VectorXd& z) const;
  /// The z minimizing Energy, from the normal equations by one CHOLMOD factorization (the
  /// Gauss-Newton solver's wrapper and BLAS-thread choices); nullopt if there is no finite
  /// solution or the factorization needed regularization (numerically singular).
  std::optional<Eigen::VectorXd> Minimize(int num_threads) const;
  /// `#V x 3` positions: rest + scale * (the displacement in z) for free vertices, hard
  /// vertices at their targets whatever the scale.
  Positions PositionsAt(const Eigen::VectorXd& z, double scale = 1.0) const;

 private:
  // One group of residuals r = rows * (local unknowns) + offset; a local unknown with column
  // -1 is held at its value in `held`.
  struct Term {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 6> rows;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> offset;
    int columns[6];
    double held[6];
  };
  void AddTerm(Term term) { terms_.push_back(std::move(term)); }

  Positions rest_;
  std::vector<int> column_;     // per vertex: its x column, -1 if hard
  Eigen::MatrixX2d held_;       // per vertex: the displacement of a hard vertex
  int num_unknowns_ = 0;
  std::vector<Term> terms_;
};

/// The start DeformImage gives Gauss-Newton: StraightLineModel's minimizer as positions. If it
/// flips a face or shrinks it below a fifth of its rest area, the displacement is halved (up to
/// four times) until no face does. Returns nullopt when there is no chain,
/// setup.weights.conformal is 0 (the model would not determine the shape), or no fold-free
/// start is found; the solve then starts from the rest shape. Throws as StraightLineModel.
std::optional<Positions> StraightLineStart(const Mesh& mesh, const DeformationSetup& setup,
                                           const std::vector<StraightChain>& chains);

}  // namespace formwork
