// SPDX-License-Identifier: MIT
// ResidualEvaluator (see residual_evaluator.h): residual blocks enumerated once, the J^T J
// pattern fixed once, then per evaluation each thread runs the cost functions of its range of
// blocks and adds every block's J_b^T f_b and J_b^T J_b into its own copy of the arrays.
#include "residual_evaluator.h"

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>
#include <unordered_map>

#include "formwork/error.h"

namespace formwork {
namespace internal {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool AllFinite(const double* v, int n) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

// Checks v[0, n) like AllFinite and ORs into `nonzero` whether any entry is not zero.
bool AllFiniteNoteNonzero(const double* v, int n, bool* nonzero) {
  bool any = false;
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) return false;
    any = any || v[k] != 0.0;
  }
  *nonzero = *nonzero || any;
  return true;
}

// The assembly time is measured on one residual block in kTimingStride (and scaled up): two
// clock readings per block cost about as much as assembling a small one.
constexpr int kTimingStride = 16;

// Ceres' loss-function correction (the Triggs correction, as in ceres/internal/corrector.cc):
// with rho = (rho(s), rho'(s), rho''(s)) at s = |r|^2 the robustified problem is a least-squares
// problem in r~ = scaling r and J~ = sqrt(rho') (I - alpha/s r r^T) J, so that the same
// Gauss-Newton machinery applies. Reproduced here so that this evaluator gives exactly
// Problem::Evaluate's gradient and Jacobian.
struct Corrector {
  Corrector(double sq_norm, const double rho[3]) {
    sqrt_rho1 = std::sqrt(rho[1]);
    if (sq_norm == 0.0 || rho[2] <= 0.0) {
      residual_scaling = sqrt_rho1;
      alpha_sq_norm = 0.0;
      return;
    }
    // The smaller root of 1/2 alpha^2 - alpha - rho''/rho' s = 0.
    const double d = 1.0 + 2.0 * sq_norm * rho[2] / rho[1];
    const double alpha = 1.0 - std::sqrt(d);
    residual_scaling = sqrt_rho1 / (1.0 - alpha);
    alpha_sq_norm = alpha / sq_norm;
  }
  // `jacobian` is rows x cols row-major; `residuals` are the UNcorrected residuals.
  void CorrectJacobian(int rows, int cols, const double* residuals, double* jacobian) const {
    if (alpha_sq_norm == 0.0) {
      for (int k = 0; k < rows * cols; ++k) jacobian[k] *= sqrt_rho1;
      return;
    }
    for (int c = 0; c < cols; ++c) {
      double r_transpose_j = 0.0;
      for (int r = 0; r < rows; ++r) r_transpose_j += jacobian[r * cols + c] * residuals[r];
      for (int r = 0; r < rows; ++r) {
        jacobian[r * cols + c] =
            sqrt_rho1 * (jacobian[r * cols + c] - alpha_sq_norm * residuals[r] * r_transpose_j);
      }
    }
  }
  double sqrt_rho1 = 1.0;
  double residual_scaling = 1.0;
  double alpha_sq_norm = 0.0;
};

// G += A^T B for row-major A (rows x ta) and B (rows x tb), written at out[offsets[q] + p]
// (the positions of column q of the block in the CSC values). `upper` keeps only p <= q (a
// diagonal block of the symmetric matrix).
inline void AddGram(int rows, int ta, int tb, const double* a, const double* b, bool upper,
                    const int* offsets, double* out) {
  if (ta == 3 && tb == 3) {
    // Vertex positions: the case that matters, unrolled so the compiler keeps it in registers.
    double g[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int r = 0; r < rows; ++r) {
      const double* ar = a + 3 * r;
      const double* br = b + 3 * r;
      for (int p = 0; p < 3; ++p) {
        g[p][0] += ar[p] * br[0];
        g[p][1] += ar[p] * br[1];
        g[p][2] += ar[p] * br[2];
      }
    }
    for (int q = 0; q < 3; ++q) {
      double* column = out + offsets[q];
      const int last = upper ? q : 2;
      for (int p = 0; p <= last; ++p) column[p] += g[p][q];
    }
    return;
  }
  if (ta == 2 && tb == 2) {
    // Planar vertex positions (two tangent coordinates), unrolled likewise; the same order of
    // summation as the general loop below.
    double g00 = 0, g01 = 0, g10 = 0, g11 = 0;
    for (int r = 0; r < rows; ++r) {
      const double* ar = a + 2 * r;
      const double* br = b + 2 * r;
      g00 += ar[0] * br[0];
      g01 += ar[0] * br[1];
      g10 += ar[1] * br[0];
      g11 += ar[1] * br[1];
    }
    out[offsets[0]] += g00;
    double* column = out + offsets[1];
    column[0] += g01;
    column[1] += g11;
    if (!upper) out[offsets[0] + 1] += g10;
    return;
  }
  for (int q = 0; q < tb; ++q) {
    double* column = out + offsets[q];
    const int last = upper ? q : ta - 1;
    for (int p = 0; p <= last; ++p) {
      double sum = 0.0;
      for (int r = 0; r < rows; ++r) sum += a[r * ta + p] * b[r * tb + q];
      column[p] += sum;
    }
  }
}

}  // namespace

ResidualEvaluator::ResidualEvaluator(
    ceres::Problem& problem, const FreeParameters& free, int num_threads,
    const std::function<void(const ResidualEvaluator&)>& pattern_ready)
    : problem_(problem), free_(free) {
  // Columns: the tangent coordinates of the free blocks, in FreeParameters' order (the order
  // of x, d and the gradient everywhere in the solver).
  const std::vector<double*>& free_blocks = free.blocks();
  const int num_free = static_cast<int>(free_blocks.size());
  std::unordered_map<const double*, int> free_index;
  free_index.reserve(free_blocks.size());
  std::vector<int> block_column(free_blocks.size()), block_tangent(free_blocks.size());
  manifolds_.assign(free_blocks.size(), nullptr);
  plus_jacobian_offsets_.assign(free_blocks.size(), -1);
  int plus_size = 0;
  for (int k = 0; k < num_free; ++k) {
    double* values = free_blocks[k];
    free_index.emplace(values, k);
    block_column[k] = num_columns_;
    block_tangent[k] = free.block_tangent_size(static_cast<size_t>(k));
    num_columns_ += block_tangent[k];
    manifolds_[k] = free.block_manifold(static_cast<size_t>(k));
    if (manifolds_[k] != nullptr) {
      any_manifold_ = true;
      plus_jacobian_offsets_[k] = plus_size;
      plus_size += free.block_size(static_cast<size_t>(k)) * block_tangent[k];
    }
  }
  plus_jacobians_.assign(static_cast<size_t>(plus_size), 0.0);
  plus_selection_.assign(static_cast<size_t>(plus_size), -1);
  plus_is_selection_.assign(free_blocks.size(), 0);
  block_starts_ = block_column;
  block_starts_.push_back(num_columns_);

  // Residual blocks, and the references to their parameter blocks.
  problem.GetResidualBlocks(&ids_);
  blocks_.reserve(ids_.size());
  std::vector<double*> block_parameters;
  for (ceres::ResidualBlockId id : ids_) {
    Block block;
    block.cost = problem.GetCostFunctionForResidualBlock(id);
    block.loss = problem.GetLossFunctionForResidualBlock(id);
    block.num_residuals = block.cost->num_residuals();
    problem.GetParameterBlocksForResidualBlock(id, &block_parameters);
    block.first_parameter = static_cast<int>(parameters_.size());
    block.num_parameters = static_cast<int>(block_parameters.size());
    int tangent_total = 0;
    // The cost function's sizes are the blocks' (Ceres checks that when the block is added),
    // and reading them avoids a lookup in the problem's parameter map per parameter.
    const std::vector<int32_t>& sizes = block.cost->parameter_block_sizes();
    for (size_t i = 0; i < block_parameters.size(); ++i) {
      double* values = block_parameters[i];
      ParameterRef ref;
      ref.values = values;
      ref.ambient_size = sizes[i];
      const auto found = free_index.find(values);
      if (found == free_index.end()) {
        ref.tangent_size = 0;
        ref.column = -1;
        ref.free_index = -1;
      } else {
        ref.free_index = found->second;
        ref.tangent_size = block_tangent[found->second];
        ref.column = block_column[found->second];
        tangent_total += ref.tangent_size;
      }
      parameters_.push_back(ref);
    }
    block.first_offset = -1;  // filled below, once the pattern is known
    block.work = block.num_residuals * (1.0 + tangent_total) + 0.5 * tangent_total * tangent_total;
    blocks_.push_back(block);
  }

  // Per free block, the free blocks it meets in some residual block with a column <= its own
  // (itself included): the block rows of its column of the upper triangle. One flat array in
  // compressed form, counted first and then filled (a vector per block cost a third of the
  // set-up in allocations), then sorted and made unique within each block's range.
  auto free_refs = [&](const Block& block, auto&& visit) {
    const ParameterRef* refs = &parameters_[static_cast<size_t>(block.first_parameter)];
    for (int i = 0; i < block.num_parameters; ++i) {
      if (refs[i].free_index < 0) continue;
      for (int j = 0; j < block.num_parameters; ++j) {
        if (refs[j].free_index < 0 || refs[i].column > refs[j].column) continue;
        visit(refs[i].free_index, refs[j].free_index);  // row block, column block
      }
    }
  };
  std::vector<int> row_block_begin(static_cast<size_t>(num_free) + 1, 0);
  for (int k = 0; k < num_free; ++k) row_block_begin[k + 1] = 1;  // the diagonal, always
  for (const Block& block : blocks_) {
    free_refs(block, [&](int, int column_block) { ++row_block_begin[column_block + 1]; });
  }
  for (int k = 0; k < num_free; ++k) row_block_begin[k + 1] += row_block_begin[k];
  std::vector<int> row_blocks(static_cast<size_t>(row_block_begin[num_free]));
  {
    std::vector<int> fill(row_block_begin.begin(), row_block_begin.end() - 1);
    for (int k = 0; k < num_free; ++k) row_blocks[fill[k]++] = k;
    for (const Block& block : blocks_) {
      free_refs(block, [&](int row_block, int column_block) {
        row_blocks[fill[column_block]++] = row_block;
      });
    }
  }
  // Compacted in place: block k's distinct row blocks, in column order, are
  // row_blocks[row_start[k], row_start[k + 1]).
  std::vector<int> row_start(static_cast<size_t>(num_free) + 1, 0);
  {
    int write = 0;
    for (int k = 0; k < num_free; ++k) {
      const auto first = row_blocks.begin() + row_block_begin[k];
      const auto last = row_blocks.begin() + row_block_begin[k + 1];
      std::sort(first, last, [&](int a, int b) {
        return block_column[a] < block_column[b] || (block_column[a] == block_column[b] && a < b);
      });
      const auto unique_end = std::unique(first, last);
      row_start[k] = write;
      write = static_cast<int>(std::copy(first, unique_end, row_blocks.begin() + write) -
                               row_blocks.begin());
    }
    row_start[num_free] = write;
    row_blocks.resize(static_cast<size_t>(write));
  }

  // The scalar pattern: column c of free block k holds, for each of its row blocks a (in
  // column order), the rows of a; for a = k only the rows up to c (upper triangle).
  // row_height[e] is the offset, within each column of block k, of row block row_blocks[e].
  std::vector<int> row_height(row_blocks.size());
  column_starts_.assign(static_cast<size_t>(num_columns_) + 1, 0);
  for (int k = 0; k < num_free; ++k) {
    int height = 0;
    for (int e = row_start[k]; e < row_start[k + 1]; ++e) {
      row_height[e] = height;
      if (row_blocks[e] != k) height += block_tangent[row_blocks[e]];
    }
    // Column q (0-based within the block) has `height` off-diagonal rows plus q + 1.
    for (int q = 0; q < block_tangent[k]; ++q) {
      column_starts_[block_column[k] + q + 1] = height + q + 1;
    }
  }
  for (int c = 0; c < num_columns_; ++c) column_starts_[c + 1] += column_starts_[c];
  row_indices_.resize(static_cast<size_t>(column_starts_[num_columns_]));
  for (int k = 0; k < num_free; ++k) {
    for (int q = 0; q < block_tangent[k]; ++q) {
      int position = column_starts_[block_column[k] + q];
      for (int e = row_start[k]; e < row_start[k + 1]; ++e) {
        const int a = row_blocks[e];
        const int height = a == k ? q + 1 : block_tangent[a];
        for (int p = 0; p < height; ++p) row_indices_[position++] = block_column[a] + p;
      }
    }
  }

  if (pattern_ready) pattern_ready(*this);

  // Where each (a <= b) pair of a residual block's free parameters lands: for each column q
  // of the later block, the position of the earlier block's first row. Each block's share of
  // pair_offsets_ is sized first, so the blocks can then be filled on several threads (the
  // fill is a search per pair, a few hundred thousand of them on a 37k-vertex mesh).
  int num_offsets = 0;
  for (Block& block : blocks_) {
    block.first_offset = num_offsets;
    const ParameterRef* refs = &parameters_[static_cast<size_t>(block.first_parameter)];
    for (int i = 0; i < block.num_parameters; ++i) {
      if (refs[i].free_index < 0) continue;
      for (int j = i; j < block.num_parameters; ++j) {
        if (refs[j].free_index < 0) continue;
        num_offsets += refs[i].column <= refs[j].column ? refs[j].tangent_size : refs[i].tangent_size;
      }
    }
  }
  pair_offsets_.resize(static_cast<size_t>(num_offsets));
  auto fill_offsets = [&](size_t begin, size_t end) {
    for (size_t b = begin; b < end; ++b) {
      const Block& block = blocks_[b];
      int* out = pair_offsets_.data() + block.first_offset;
      const ParameterRef* refs = &parameters_[static_cast<size_t>(block.first_parameter)];
      for (int i = 0; i < block.num_parameters; ++i) {
        if (refs[i].free_index < 0) continue;
        for (int j = i; j < block.num_parameters; ++j) {
          if (refs[j].free_index < 0) continue;
          const bool i_first = refs[i].column <= refs[j].column;
          const ParameterRef& row = i_first ? refs[i] : refs[j];
          const ParameterRef& column = i_first ? refs[j] : refs[i];
          const int k = column.free_index;
          const auto first = row_blocks.begin() + row_start[k];
          const auto last = row_blocks.begin() + row_start[k + 1];
          const auto it = std::lower_bound(first, last, row.free_index, [&](int a, int r) {
            return block_column[a] < block_column[r] || (block_column[a] == block_column[r] && a < r);
          });
          const int height = row_height[static_cast<size_t>(it - row_blocks.begin())];
          for (int q = 0; q < column.tangent_size; ++q) {
            *out++ = column_starts_[column.column + q] + height;
          }
        }
      }
    }
  };
  {
    const size_t helpers = static_cast<size_t>(
        std::max(0, std::min(num_threads, static_cast<int>(blocks_.size()) / 10000 + 1) - 1));
    const size_t parts = helpers + 1;
    std::vector<std::thread> threads;
    threads.reserve(helpers);
    for (size_t t = 1; t < parts; ++t) {
      threads.emplace_back(fill_offsets, blocks_.size() * t / parts, blocks_.size() * (t + 1) / parts);
    }
    fill_offsets(0, blocks_.size() / parts);
    for (std::thread& thread : threads) thread.join();
  }

  // Contiguous ranges of about equal work, one per thread.
  const int threads =
      std::max(1, std::min(num_threads, static_cast<int>(std::max<size_t>(blocks_.size(), 1))));
  double total_work = 0.0;
  for (const Block& block : blocks_) total_work += block.work;
  thread_ranges_.assign(static_cast<size_t>(threads) + 1, static_cast<int>(blocks_.size()));
  thread_ranges_[0] = 0;
  double work = 0.0;
  int t = 1;
  for (size_t b = 0; b < blocks_.size() && t < threads; ++b) {
    work += blocks_[b].work;
    if (work >= total_work * t / threads) thread_ranges_[t++] = static_cast<int>(b) + 1;
  }

  // Scratch big enough for any block.
  size_t max_residuals = 1, max_ambient = 1, max_tangent = 1, max_parameters = 1;
  for (const Block& block : blocks_) {
    size_t ambient = 0, tangent = 0;
    for (int i = 0; i < block.num_parameters; ++i) {
      const ParameterRef& ref = parameters_[static_cast<size_t>(block.first_parameter + i)];
      ambient += static_cast<size_t>(block.num_residuals) * ref.ambient_size;
      tangent += static_cast<size_t>(block.num_residuals) * ref.tangent_size;
    }
    max_residuals = std::max(max_residuals, static_cast<size_t>(block.num_residuals));
    max_ambient = std::max(max_ambient, ambient);
    max_tangent = std::max(max_tangent, tangent);
    max_parameters = std::max(max_parameters, static_cast<size_t>(block.num_parameters));
  }
  workspaces_.resize(static_cast<size_t>(threads));
  for (Workspace& ws : workspaces_) {
    ws.residuals.resize(max_residuals);
    ws.uncorrected.resize(max_residuals);
    ws.ambient.resize(max_ambient);
    ws.tangent.resize(max_tangent);
    ws.parameters.resize(max_parameters);
    ws.jacobians.resize(max_parameters);
  }
  block_energies_.assign(blocks_.size(), 0.0);
}

void ResidualEvaluator::SetGroups(const std::vector<NamedResidualGroup>& groups) {
  std::unordered_map<ceres::ResidualBlockId, int> index;
  index.reserve(ids_.size());
  for (size_t b = 0; b < ids_.size(); ++b) index.emplace(ids_[b], static_cast<int>(b));
  group_names_.clear();
  group_blocks_.clear();
  for (const NamedResidualGroup& group : groups) {
    std::vector<int> blocks;
    blocks.reserve(group.residual_blocks.size());
    for (size_t k = 0; k < group.residual_blocks.size(); ++k) {
      const auto found = index.find(group.residual_blocks[k]);
      if (found == index.end()) {
        throw Error("Solve: group '" + group.name + "'",
                    "residual block " + std::to_string(k) + " is not in the problem");
      }
      blocks.push_back(found->second);
    }
    group_names_.push_back(group.name);
    group_blocks_.push_back(std::move(blocks));
  }
}

std::vector<std::pair<std::string, double>> ResidualEvaluator::GroupEnergies() const {
  std::vector<std::pair<std::string, double>> energies;
  energies.reserve(group_names_.size());
  for (size_t g = 0; g < group_names_.size(); ++g) {
    double energy = 0.0;
    for (int b : group_blocks_[g]) energy += block_energies_[static_cast<size_t>(b)];
    energies.emplace_back(group_names_[g], energy);
  }
  return energies;
}

void ResidualEvaluator::Prepare(bool jacobians) {
  // The problem's EvaluationCallback (shared per-point quantities) is private to Ceres; the
  // documented way to run it is to evaluate one residual block through the Problem, which
  // calls PrepareForEvaluation(jacobians requested, new point) first.
  if (!ids_.empty()) {
    Workspace& ws = workspaces_[0];
    const Block& block = blocks_[0];
    double* ambient = ws.ambient.data();
    for (int i = 0; i < block.num_parameters; ++i) {
      const ParameterRef& ref = parameters_[static_cast<size_t>(block.first_parameter + i)];
      // Ceres refuses a Jacobian request for a constant block.
      ws.jacobians[i] = ref.tangent_size > 0 ? ambient : nullptr;
      ambient += static_cast<size_t>(block.num_residuals) * ref.ambient_size;
    }
    double cost = 0.0;
    // Its result does not matter: Run evaluates this block again, like every other.
    problem_.EvaluateResidualBlock(ids_[0], true, &cost, ws.residuals.data(),
                                   jacobians ? ws.jacobians.data() : nullptr);
  }
  if (jacobians && any_manifold_) UpdatePlusJacobians();
}

void ResidualEvaluator::UpdatePlusJacobians() {
  const std::vector<double*>& blocks = free_.blocks();
  for (size_t k = 0; k < blocks.size(); ++k) {
    if (manifolds_[k] == nullptr) continue;
    double* plus = plus_jacobians_.data() + plus_jacobian_offsets_[k];
    manifolds_[k]->PlusJacobian(blocks[k], plus);
    const int ambient = free_.block_size(k), tangent = free_.block_tangent_size(k);
    bool selection = true;
    for (int c = 0; c < tangent && selection; ++c) {
      int picked = -1;
      for (int a = 0; a < ambient && selection; ++a) {
        const double v = plus[a * tangent + c];
        if (v == 1.0 && picked < 0) {
          picked = a;
        } else if (v != 0.0) {
          selection = false;
        }
      }
      selection = selection && picked >= 0;
      plus_selection_[static_cast<size_t>(plus_jacobian_offsets_[k] + c)] = picked;
    }
    plus_is_selection_[k] = selection ? 1 : 0;
  }
}

void ResidualEvaluator::Run(int begin, int end, bool normal, Workspace* ws) {
  const auto run_start = Clock::now();
  double* gradient = nullptr;
  double* jtj = nullptr;
  if (normal) {
    gradient = ws == &workspaces_[0] ? target_->gradient.data() : ws->gradient.data();
    jtj = ws == &workspaces_[0] ? target_->jtj.data() : ws->jtj.data();
    std::fill(gradient, gradient + num_columns_, 0.0);
    std::fill(jtj, jtj + row_indices_.size(), 0.0);
  }
  double energy = 0.0;
  double assemble = 0.0;
  for (int b = begin; b < end; ++b) {
    const Block& block = blocks_[static_cast<size_t>(b)];
    const ParameterRef* refs = &parameters_[static_cast<size_t>(block.first_parameter)];
    const int m = block.num_residuals;
    double* ambient = ws->ambient.data();
    double* tangent = ws->tangent.data();
    for (int i = 0; i < block.num_parameters; ++i) {
      ws->parameters[i] = refs[i].values;
      ws->jacobians[i] = normal && refs[i].tangent_size > 0 ? ambient : nullptr;
      ambient += static_cast<size_t>(m) * refs[i].ambient_size;
    }
    double* residuals = ws->residuals.data();
    if (!block.cost->Evaluate(ws->parameters.data(), residuals,
                              normal ? ws->jacobians.data() : nullptr)) {
      ws->ok = false;
      break;
    }
    double sq_norm = 0.0;
    for (int r = 0; r < m; ++r) sq_norm += residuals[r] * residuals[r];
    double rho[3] = {sq_norm, 1.0, 0.0};
    if (block.loss != nullptr) block.loss->Evaluate(sq_norm, rho);
    if (!std::isfinite(rho[0])) {
      ws->ok = false;
      break;
    }
    block_energies_[static_cast<size_t>(b)] = rho[0];
    energy += rho[0];
    if (!normal) continue;

    const bool timed = (b - begin) % kTimingStride == 0;
    Clock::time_point assemble_start;
    if (timed) assemble_start = Clock::now();
    // A block whose Jacobian is exactly zero (e.g. a constraint that only vetoes points, like
    // the orientation guard of planar deformation) adds nothing to J^T f or J^T J: skipped,
    // which leaves the sums bit for bit as they were.
    bool nonzero = false;
    bool finite = true;
    for (int i = 0; i < block.num_parameters && finite; ++i) {
      if (refs[i].tangent_size == 0) continue;
      finite = AllFiniteNoteNonzero(ws->jacobians[i], m * refs[i].ambient_size, &nonzero);
    }
    if (!finite) {
      ws->ok = false;
      break;
    }
    if (!nonzero) {
      if (timed) assemble += kTimingStride * std::chrono::duration<double>(Clock::now() - assemble_start).count();
      continue;
    }
    // Tangent Jacobians: the cost function's own where there is no manifold, else times the
    // manifold's Plus Jacobian.
    for (int i = 0; i < block.num_parameters; ++i) {
      const ParameterRef& ref = refs[i];
      if (ref.tangent_size == 0) continue;
      const ceres::Manifold* manifold = manifolds_[static_cast<size_t>(ref.free_index)];
      if (manifold != nullptr) {
        const size_t k = static_cast<size_t>(ref.free_index);
        const double* plus = plus_jacobians_.data() + plus_jacobian_offsets_[k];
        const double* a = ws->jacobians[i];
        if (plus_is_selection_[k]) {
          const int* picked = plus_selection_.data() + plus_jacobian_offsets_[k];
          for (int r = 0; r < m; ++r) {
            for (int c = 0; c < ref.tangent_size; ++c) {
              tangent[r * ref.tangent_size + c] = a[r * ref.ambient_size + picked[c]];
            }
          }
          ws->jacobians[i] = tangent;
          tangent += static_cast<size_t>(m) * ref.tangent_size;
          continue;
        }
        for (int r = 0; r < m; ++r) {
          for (int c = 0; c < ref.tangent_size; ++c) {
            double sum = 0.0;
            for (int s = 0; s < ref.ambient_size; ++s) {
              sum += a[r * ref.ambient_size + s] * plus[s * ref.tangent_size + c];
            }
            tangent[r * ref.tangent_size + c] = sum;
          }
        }
        ws->jacobians[i] = tangent;
        tangent += static_cast<size_t>(m) * ref.tangent_size;
      }
    }
    if (block.loss != nullptr) {
      const Corrector corrector(sq_norm, rho);
      std::copy(residuals, residuals + m, ws->uncorrected.data());
      for (int i = 0; i < block.num_parameters; ++i) {
        if (refs[i].tangent_size == 0) continue;
        corrector.CorrectJacobian(m, refs[i].tangent_size, ws->uncorrected.data(),
                                  ws->jacobians[i]);
      }
      for (int r = 0; r < m; ++r) residuals[r] *= corrector.residual_scaling;
    }
    // J_b^T f_b and the upper triangle of J_b^T J_b, pair by pair, in the order the
    // constructor laid out pair_offsets_.
    const int* offsets = pair_offsets_.data() + block.first_offset;
    for (int i = 0; i < block.num_parameters; ++i) {
      const ParameterRef& ri = refs[i];
      if (ri.tangent_size == 0 || ri.column < 0) continue;
      const double* ji = ws->jacobians[i];
      for (int q = 0; q < ri.tangent_size; ++q) {
        double sum = 0.0;
        for (int r = 0; r < m; ++r) sum += ji[r * ri.tangent_size + q] * residuals[r];
        gradient[ri.column + q] += sum;
      }
      for (int j = i; j < block.num_parameters; ++j) {
        const ParameterRef& rj = refs[j];
        if (rj.free_index < 0) continue;
        if (rj.tangent_size == 0) continue;
        const double* jj = ws->jacobians[j];
        if (ri.column <= rj.column) {
          AddGram(m, ri.tangent_size, rj.tangent_size, ji, jj, i == j, offsets, jtj);
          offsets += rj.tangent_size;
        } else {
          AddGram(m, rj.tangent_size, ri.tangent_size, jj, ji, false, offsets, jtj);
          offsets += ri.tangent_size;
        }
      }
    }
    if (timed) assemble += kTimingStride * std::chrono::duration<double>(Clock::now() - assemble_start).count();
  }
  ws->energy = energy;
  ws->assemble_seconds = assemble;
  ws->total_seconds = std::chrono::duration<double>(Clock::now() - run_start).count();
}

void ResidualEvaluator::RunAll(bool normal) {
  const size_t threads = workspaces_.size();
  for (Workspace& ws : workspaces_) {
    ws.ok = true;
    ws.error = nullptr;
    ws.energy = 0.0;
    if (normal && &ws != &workspaces_[0]) {
      ws.gradient.resize(static_cast<size_t>(num_columns_));
      ws.jtj.resize(row_indices_.size());
    }
  }
  auto work = [&](size_t t) {
    try {
      Run(thread_ranges_[t], thread_ranges_[t + 1], normal, &workspaces_[t]);
    } catch (...) {
      workspaces_[t].ok = false;
      workspaces_[t].error = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  helpers.reserve(threads - 1);
  for (size_t t = 1; t < threads; ++t) helpers.emplace_back(work, t);
  work(0);
  for (std::thread& helper : helpers) helper.join();
  for (const Workspace& ws : workspaces_) {
    if (ws.error) std::rethrow_exception(ws.error);
  }
}

double ResidualEvaluator::Energy() {
  Prepare(false);
  RunAll(false);
  double energy = 0.0;
  for (const Workspace& ws : workspaces_) {
    if (!ws.ok) return kInfinity;
    energy += ws.energy;
  }
  return std::isfinite(energy) ? energy : kInfinity;
}

bool ResidualEvaluator::Evaluate(NormalEquations* out) {
  const auto start = Clock::now();
  out->gradient.resize(static_cast<size_t>(num_columns_));
  out->jtj.resize(row_indices_.size());
  target_ = out;
  Prepare(true);
  RunAll(true);
  target_ = nullptr;
  const double run_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  double energy = 0.0;
  bool ok = true;
  for (const Workspace& ws : workspaces_) {
    ok = ok && ws.ok;
    energy += ws.energy;
  }
  if (!ok || !std::isfinite(energy)) return false;
  const auto reduce_start = Clock::now();
  for (size_t t = 1; t < workspaces_.size(); ++t) {
    const Workspace& ws = workspaces_[t];
    for (int c = 0; c < num_columns_; ++c) out->gradient[c] += ws.gradient[c];
    double* jtj = out->jtj.data();
    const double* part = ws.jtj.data();
    for (size_t k = 0; k < row_indices_.size(); ++k) jtj[k] += part[k];
  }
  const double reduce_seconds = std::chrono::duration<double>(Clock::now() - reduce_start).count();
  out->energy = energy;
  // The threads ran side by side: split their wall time by the first thread's shares.
  const Workspace& first = workspaces_[0];
  const double share =
      first.total_seconds > 0.0 ? std::min(1.0, first.assemble_seconds / first.total_seconds) : 0.0;
  out->assemble_seconds = share * run_seconds + reduce_seconds;
  out->evaluate_seconds = (1.0 - share) * run_seconds;
  return AllFinite(out->gradient.data(), num_columns_);
}

}  // namespace internal
}  // namespace formwork
