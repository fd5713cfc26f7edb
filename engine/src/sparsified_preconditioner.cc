// SPDX-License-Identifier: MIT
// The sparsified, diagonally compensated copy B of a Gauss-Newton matrix, factorized with
// CHOLMOD (see sparsified_preconditioner.h).
#include "sparsified_preconditioner.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <unordered_map>

namespace formwork {
namespace internal {

std::vector<std::pair<int, int>> NarrowStencilBlockPairs(const ceres::Problem& problem,
                                                         const FreeParameters& free,
                                                         int max_parameter_blocks) {
  std::unordered_map<const double*, int> index;
  index.reserve(free.blocks().size());
  for (size_t k = 0; k < free.blocks().size(); ++k) index.emplace(free.blocks()[k], static_cast<int>(k));
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem.GetResidualBlocks(&residual_blocks);
  std::vector<std::pair<int, int>> pairs;
  std::vector<double*> parameters;
  std::vector<int> free_blocks;
  for (const ceres::ResidualBlockId id : residual_blocks) {
    problem.GetParameterBlocksForResidualBlock(id, &parameters);
    if (static_cast<int>(parameters.size()) > max_parameter_blocks) continue;
    free_blocks.clear();
    for (const double* p : parameters) {
      const auto it = index.find(p);
      if (it != index.end()) free_blocks.push_back(it->second);
    }
    for (size_t a = 0; a < free_blocks.size(); ++a) {
      for (size_t b = a + 1; b < free_blocks.size(); ++b) {
        const int i = free_blocks[a], j = free_blocks[b];
        if (i != j) pairs.emplace_back(std::min(i, j), std::max(i, j));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

namespace {

// ||C||_2 of a rows x columns row-major block. 3 x 3 (vertex positions) in closed form from the
// eigenvalues of C^T C; other shapes by an SVD.
double SpectralNorm(const double* block, int rows, int columns) {
  if (rows == 3 && columns == 3) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> c(block);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(c.transpose() * c, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, eigen.eigenvalues()(2)));
  }
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> c(
      block, rows, columns);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(c).singularValues()(0);
}

}  // namespace

SparsifiedPreconditioner::SparsifiedPreconditioner(int num_threads) : factor_(num_threads) {}

void SparsifiedPreconditioner::SetPattern(int n, const std::vector<int>& column_starts,
                                          const std::vector<int>& row_indices,
                                          const std::vector<int>& block_starts,
                                          const std::vector<std::pair<int, int>>& kept_pairs) {
  n_ = n;
  block_starts_ = block_starts;
  if (block_starts_.empty()) {
    block_starts_.resize(static_cast<size_t>(n) + 1);
    for (int c = 0; c <= n; ++c) block_starts_[c] = c;
  }
  const int num_blocks = static_cast<int>(block_starts_.size()) - 1;
  std::vector<int> block_of_column(static_cast<size_t>(n), -1);
  for (int b = 0; b < num_blocks; ++b) {
    for (int c = block_starts_[b]; c < block_starts_[b + 1]; ++c) block_of_column[c] = b;
  }
  // Kept partners of each block column (the row block is the smaller index in the upper
  // triangle), sorted, for a binary search per entry.
  std::vector<std::vector<int>> kept_rows(static_cast<size_t>(num_blocks));
  for (const auto& [a, b] : kept_pairs) {
    if (a >= 0 && b < num_blocks && a < b) kept_rows[b].push_back(a);
  }
  for (auto& rows : kept_rows) std::sort(rows.begin(), rows.end());

  column_starts_.assign(1, 0);
  row_indices_.clear();
  source_.clear();
  diagonal_.assign(static_cast<size_t>(n), -1);
  dropped_.clear();
  pairs_.clear();
  int scratch_size = 0;
  // Pair ids of the dropped row blocks of the current block column.
  std::unordered_map<int, int> pair_of_row_block;
  for (int c = 0; c < n; ++c) {
    const int column_block = block_of_column[c];
    if (c == block_starts_[column_block]) pair_of_row_block.clear();
    const std::vector<int>& kept = kept_rows[column_block];
    for (int k = column_starts[c]; k < column_starts[c + 1]; ++k) {
      const int r = row_indices[k];
      const int row_block = block_of_column[r];
      if (row_block == column_block || std::binary_search(kept.begin(), kept.end(), row_block)) {
        if (r == c) diagonal_[c] = static_cast<int>(row_indices_.size());
        row_indices_.push_back(r);
        source_.push_back(k);
        continue;
      }
      auto [it, inserted] = pair_of_row_block.emplace(row_block, static_cast<int>(pairs_.size()));
      if (inserted) {
        DroppedPair pair;
        pair.row_block = row_block;
        pair.column_block = column_block;
        pair.rows = block_starts_[row_block + 1] - block_starts_[row_block];
        pair.columns = block_starts_[column_block + 1] - block_starts_[column_block];
        pair.offset = scratch_size;
        scratch_size += pair.rows * pair.columns;
        pairs_.push_back(pair);
      }
      const DroppedPair& pair = pairs_[it->second];
      const int local_row = r - block_starts_[row_block];
      const int local_column = c - block_starts_[column_block];
      dropped_.push_back({k, it->second, pair.offset + local_row * pair.columns + local_column});
    }
    column_starts_.push_back(static_cast<int>(row_indices_.size()));
  }
  scratch_.assign(static_cast<size_t>(scratch_size), 0.0);
  values_.assign(row_indices_.size(), 0.0);
  zero_.assign(static_cast<size_t>(n), 0.0);
  ignored_.assign(static_cast<size_t>(n), 0.0);
  factor_.SetPattern(n, column_starts_, row_indices_, block_starts_);
}

bool SparsifiedPreconditioner::Factorize(const double* values, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  for (size_t e = 0; e < values_.size(); ++e) values_[e] = values[source_[e]];
  for (const DroppedEntry& d : dropped_) scratch_[d.offset] = values[d.source];
  // The mean diagonal entry of each block, from A (before any compensation).
  const int num_blocks = static_cast<int>(block_starts_.size()) - 1;
  block_diagonal_.assign(static_cast<size_t>(num_blocks), 0.0);
  for (int b = 0; b < num_blocks; ++b) {
    double sum = 0.0;
    for (int c = block_starts_[b]; c < block_starts_[b + 1]; ++c) sum += values_[diagonal_[c]];
    block_diagonal_[b] = sum / std::max(1, block_starts_[b + 1] - block_starts_[b]);
  }
  for (const DroppedPair& pair : pairs_) {
    const double s = SpectralNorm(scratch_.data() + pair.offset, pair.rows, pair.columns);
    // [[s w I, -C], [-C^T, s / w I]] is positive semidefinite for any w > 0 (the product of the
    // two shifts is s^2). w = sqrt(D_i / D_j) shifts both blocks by the same fraction of their
    // own diagonal, s / sqrt(D_i D_j): the plain split of the Jacobi-scaled matrix, which does
    // not swamp a block whose diagonal is small next to its neighbour's.
    const double di = block_diagonal_[pair.row_block], dj = block_diagonal_[pair.column_block];
    const double w = di > 0.0 && dj > 0.0 ? std::sqrt(di / dj) : 1.0;
    for (int c = block_starts_[pair.row_block]; c < block_starts_[pair.row_block + 1]; ++c) {
      values_[diagonal_[c]] += s * w;
    }
    for (int c = block_starts_[pair.column_block]; c < block_starts_[pair.column_block + 1]; ++c) {
      values_[diagonal_[c]] += s / w;
    }
  }
  const CholmodNormalEquations::Result result = factor_.Solve(values_.data(), zero_.data(), ignored_.data());
  factorize_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok && error != nullptr) *error = "the sparsified preconditioner: " + result.error;
  return result.ok;
}

}  // namespace internal
}  // namespace formwork
