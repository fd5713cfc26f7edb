// SPDX-License-Identifier: MIT
#include "planar_deformation.h"

#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {
namespace {

// Twice the signed area of the triangle (a, b, c) in the xy-plane.
double SignedDoubleArea(const double* a, const double* b, const double* c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
}

// A residual that is always 0 with a zero Jacobian; it only vetoes configurations. Its
// Jacobian entries coincide with those of the metric energies on the same face, so it adds no
// fill to J^T J.
class OrientationGuard final : public ceres::SizedCostFunction<1, 3, 3, 3> {
 public:
  explicit OrientationGuard(double sign) : sign_(sign) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double area = sign_ * SignedDoubleArea(parameters[0], parameters[1], parameters[2]);
    // The negated comparison also rejects NaN.
    if (!(area > 0)) return false;
    residuals[0] = 0;
    if (jacobians) {
      for (int i = 0; i < 3; ++i) {
        if (jacobians[i]) std::fill(jacobians[i], jacobians[i] + 3, 0.0);
      }
    }
    return true;
  }

 private:
  double sign_;
};

}  // namespace

bool PlanarOrientation::Holds(const double* positions) const {
  for (size_t f = 0; f < signs_.size(); ++f) {
    const int* c = &corners_[3 * f];
    const double area = signs_[f] * SignedDoubleArea(positions + 3 * c[0], positions + 3 * c[1], positions + 3 * c[2]);
    if (!(area > 0)) return false;  // the negated comparison also rejects NaN
  }
  return true;
}

void PlanarOrientation::AddGuards(double* positions, ceres::Problem& problem) const {
  for (size_t f = 0; f < signs_.size(); ++f) {
    const int* c = &corners_[3 * f];
    problem.AddResidualBlock(new OrientationGuard(signs_[f]), nullptr, positions + 3 * c[0], positions + 3 * c[1],
                             positions + 3 * c[2]);
  }
}

PlanarOrientation ConstrainToPlane(const Mesh& reference, double* positions, ceres::Problem& problem) {
  PlanarOrientation orientation;
  const Positions& p = reference.positions();
  const FaceIndices faces = reference.faces();
  const int num_vertices = reference.num_vertices();
  if (num_vertices == 0) return orientation;
  const double z = p(0, 2);
  const double extent = (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
  for (int v = 0; v < num_vertices; ++v) {
    if (std::abs(p(v, 2) - z) > 1e-12 * std::max(1.0, extent)) {
      throw Error("deform", fmt::format("planar deformation needs a mesh in a plane z = const, but vertex {} "
                                        "has z = {} and vertex 0 z = {}", v, p(v, 2), z));
    }
  }
  // Per vertex, once: in the problem, and free. (Asked per face corner below, these are map
  // lookups in the problem: six per face.)
  std::vector<char> present(static_cast<size_t>(num_vertices), 0), free(present.size(), 0);
  for (int v = 0; v < num_vertices; ++v) {
    double* block = positions + 3 * v;
    present[v] = problem.HasParameterBlock(block) ? 1 : 0;
    free[v] = present[v] && !problem.IsParameterBlockConstant(block) ? 1 : 0;
    if (free[v]) problem.SetManifold(block, new ceres::SubsetManifold(3, {2}));
  }
  orientation.corners_.reserve(3 * static_cast<size_t>(faces.rows()));
  orientation.signs_.reserve(static_cast<size_t>(faces.rows()));
  for (int f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    const double area = SignedDoubleArea(&p(a, 0), &p(b, 0), &p(c, 0));
    if (area == 0) {
      throw Error("deform", fmt::format("planar deformation: face {} ({} {} {}) has zero area", f, a, b, c));
    }
    // A vertex no energy uses is not in the problem and never moves; a face with such a
    // corner cannot be evaluated by a residual block (it would give the vertex a zero column
    // in J). Faces with all three vertices constant cannot flip.
    const bool all_present = present[a] && present[b] && present[c];
    const bool any_free = free[a] || free[b] || free[c];
    if (!all_present || !any_free) continue;
    orientation.corners_.insert(orientation.corners_.end(), {a, b, c});
    orientation.signs_.push_back(area > 0 ? 1.0 : -1.0);
  }
  return orientation;
}

}  // namespace formwork
