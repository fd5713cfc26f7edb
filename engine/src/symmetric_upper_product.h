// SPDX-License-Identifier: MIT
// Internal to formwork_engine: y = A x for a symmetric matrix stored as its upper triangle in
// compressed columns (the layout of the normal equations J^T J), as the CG solves need it.
#pragma once

#include <algorithm>
#include <vector>

namespace formwork::internal {

/// y = A x, A the n x n symmetric matrix whose upper triangle (diagonal included) is the
/// compressed-column pattern column_starts / row_indices with entries `values`. x and y have n
/// entries and must not overlap.
inline void MultiplySymmetricUpper(int n, const std::vector<int>& column_starts,
                                   const std::vector<int>& row_indices, const double* values,
                                   const double* x, double* y) {
  std::fill(y, y + n, 0.0);
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    double yj = 0.0;
    for (int k = column_starts[j]; k < column_starts[j + 1]; ++k) {
      const int i = row_indices[k];
      const double a = values[k];
      y[i] += a * xj;
      if (i != j) yj += a * x[i];
    }
    y[j] += yj;
  }
}

}  // namespace formwork::internal
