// SPDX-License-Identifier: MIT
// Pieces shared by the two minimizers behind formwork::Solve (solver.cc): the free parameters
// as one vector x, energy evaluation that maps every failure to +infinity, per-group energies.
#pragma once

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "formwork/solver.h"

namespace formwork {
namespace internal {

/// The non-constant parameter blocks of a problem, in the problem's order, seen as one vector:
/// `ambient` coordinates are the blocks' own doubles, `tangent` coordinates are what the
/// Jacobian and gradient of Problem::Evaluate use (they differ only for blocks with a Manifold).
class FreeParameters {
 public:
  explicit FreeParameters(const ceres::Problem& problem);

  const std::vector<double*>& blocks() const { return pointers_; }
  /// Ambient and tangent size and Manifold (null if none) of blocks()[k], as the problem has
  /// them (asking the problem again costs a map lookup per call).
  int block_size(size_t k) const { return blocks_[k].size; }
  int block_tangent_size(size_t k) const { return blocks_[k].tangent_size; }
  const ceres::Manifold* block_manifold(size_t k) const { return blocks_[k].manifold; }
  int ambient_size() const { return ambient_size_; }
  int tangent_size() const { return tangent_size_; }

  /// Copies the blocks' current values into `ambient` (resized).
  void Save(std::vector<double>* ambient) const;
  /// Writes `ambient` back into the blocks.
  void Load(const std::vector<double>& ambient) const;
  /// Writes x (+) alpha d into the blocks (Manifold::Plus where there is one, clamped into any
  /// bounds). Returns false, leaving the blocks in an unspecified state, if the new point is not
  /// finite.
  bool LoadStep(const std::vector<double>& x, double alpha, const std::vector<double>& d) const;
  /// True if every value of every block is finite.
  bool AllFinite() const;

 private:
  struct Block {
    double* data;
    int size;
    int tangent_size;
    const ceres::Manifold* manifold;
    std::vector<double> lower, upper;  // empty when the block has no finite bound
  };
  std::vector<Block> blocks_;
  std::vector<double*> pointers_;
  int ambient_size_ = 0;
  int tangent_size_ = 0;
};

/// F = sum r^2 (twice Ceres' cost) of the residual blocks selected by `options`, at the blocks'
/// current values; +infinity if a cost function returns false or F is not finite.
double EvaluateEnergy(ceres::Problem& problem, const ceres::Problem::EvaluateOptions& options);

/// The energy of each group at the current values (see IterationReport::block_energies).
std::vector<std::pair<std::string, double>> GroupEnergies(
    ceres::Problem& problem, const std::vector<NamedResidualGroup>& groups, int num_threads);

double EuclideanNorm(const std::vector<double>& v);
double MaxAbs(const std::vector<double>& v);

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SolverSummary SolveGaussNewton(ceres::Problem& problem, const SolverOptions& options,
                               const std::vector<NamedResidualGroup>& groups);
SolverSummary SolveLevenbergMarquardt(ceres::Problem& problem, const SolverOptions& options,
                                      const std::vector<NamedResidualGroup>& groups);

}  // namespace internal
}  // namespace formwork
