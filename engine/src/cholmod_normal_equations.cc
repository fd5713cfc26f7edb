// SPDX-License-Identifier: MIT
// CHOLMOD supernodal Cholesky of a caller-assembled J^T J, with the symbolic analysis done once
// per pattern (see cholmod_normal_equations.h).
#include "cholmod_normal_equations.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "symmetric_upper_product.h"

namespace formwork {
namespace internal {
namespace {

// How many threads the BLAS under CHOLMOD uses. Debian's CHOLMOD calls whatever libblas.so.3
// the alternatives system selects; with libopenblas0-pthread that is OpenBLAS, which by default
// starts one thread per core and keeps them spinning after each call, so they compete with the
// evaluator's own threads. Looked up at run time: with another BLAS (ATLAS, the reference BLAS)
// the symbols are absent and nothing is changed. The setting is process-wide, so the caller's
// value is restored when the factorization is done. FORMWORK_BLAS_THREADS overrides
// (benchmarks).
//
// After a multi-threaded factorization or solve the worker threads are also stopped
// (OpenBLAS's blas_thread_shutdown_, what it runs itself before a fork; its next threaded call
// starts them again, for about a millisecond). Left alone they poll with sched_yield for
// about 2^28 cycles after every call, i.e. through the first tenth of a second of the next
// evaluation and line search, where the evaluator wants both cores, and through whatever the
// other processes of a shared machine run. FORMWORK_BLAS_KEEP_THREADS=1 leaves them running
// (benchmarks: the before/after comparison).
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int num_threads) {
    using SetThreads = void (*)(int);
    using GetThreads = int (*)();
    using Shutdown = int (*)();
    static const SetThreads set_threads =
        reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    static const GetThreads get_threads =
        reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    static const Shutdown shutdown = std::getenv("FORMWORK_BLAS_KEEP_THREADS") != nullptr
                                         ? nullptr
                                         : reinterpret_cast<Shutdown>(
                                               dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"));
    if (set_threads == nullptr || get_threads == nullptr) return;
    if (const char* forced = std::getenv("FORMWORK_BLAS_THREADS")) {
      const int value = std::atoi(forced);
      if (value > 0) num_threads = value;
    }
    set_ = set_threads;
    previous_ = get_threads();
    used_ = std::max(1, num_threads);
    if (previous_ != used_) set_(used_);
    if (used_ > 1) shutdown_ = shutdown;
  }
  ~ScopedBlasThreads() {
    if (set_ != nullptr && previous_ > 0 && previous_ != used_) set_(previous_);
    if (shutdown_ != nullptr) shutdown_();
  }
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int (*shutdown_)() = nullptr;
  int previous_ = 0;
  int used_ = 1;
};

// OpenMP inside CHOLMOD: its supernodal factorization runs some loops (scattering A into the
// supernodes) as parallel regions of a compile-time CHOLMOD_OMP_NUM_THREADS = 4 threads, more
// than the machine's cores, whose barriers then spin against the BLAS and the evaluator. Every
// factorization makes the regions inactive (one thread) by setting the limit of active
// parallel levels to 0, and restores the limit afterwards: the regions only copy and clear
// memory, a few thousand times per factorization (once per supernode, 9,052 on bunny00's
// drag), so their fork and barrier cost more than the copies. One bunny00 factorization
// (1.32 GFlop) took 0.30 s of CPU with them on one BLAS thread, 0.14 s without (0.42-1.3 s
// against 0.15 s on two BLAS threads), and the factor is bit for bit the same, since the
// loops write disjoint entries. The BLAS threads stay where they pay. Like the BLAS setting it is
// process-wide (libgomp keeps one limit), and looked up at run time: without libgomp nothing
// is changed.
class ScopedSerialOpenMp {
 public:
  explicit ScopedSerialOpenMp(bool serial) {
    using SetLevels = void (*)(int);
    using GetLevels = int (*)();
    static const SetLevels set_levels =
        reinterpret_cast<SetLevels>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
    static const GetLevels get_levels =
        reinterpret_cast<GetLevels>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
    if (!serial || set_levels == nullptr || get_levels == nullptr) return;
    set_ = set_levels;
    previous_ = get_levels();
    set_(0);
  }
  ~ScopedSerialOpenMp() {
    if (set_ != nullptr) set_(previous_);
  }
  ScopedSerialOpenMp(const ScopedSerialOpenMp&) = delete;
  ScopedSerialOpenMp& operator=(const ScopedSerialOpenMp&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int previous_ = 0;
};

// A CHOLMOD view, without values and without a copy, of the symmetric n x n pattern stored as
// its upper triangle in sorted compressed columns `starts` / `rows` (which must outlive it).
cholmod_sparse UpperPatternView(int n, std::vector<int>& starts, std::vector<int>& rows) {
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<size_t>(n);
  view.nzmax = rows.size();
  view.p = starts.data();
  view.i = rows.data();
  view.stype = 1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

}  // namespace

bool CholmodNormalEquations::CannotConverge(int iterations, double relative_residual,
                                            int max_iterations) const {
  // A failed CG costs as much as the factorization that follows it (bunny00's drag: 6
  // iterations, 0.13-0.2 s; the 150k-vertex Loop bunny: 11 iterations, 1.2-4.8 s against a
  // 1.5-1.9 s factorization), and the failures come on the first, large Gauss-Newton steps,
  // where the residual stalls after two or three iterations. So CG gives up once the mean
  // contraction per iteration so far, kept up for the rest of the budget, would still leave
  // the residual kHopelessFactor times above the tolerance. CG's convergence speeds up as it
  // goes rather than slowing down, so the projection errs on the side of hope. On bunny00's
  // drag (30 steps) the attempts that converged were never projected above 3.1 times the
  // tolerance, the failed ones at 34 and 60 times by their second or third iteration.
  constexpr double kHopelessFactor = 10.0;
  if (iterations < 2 || iterations >= max_iterations) return false;
  const double rate = std::pow(relative_residual, 1.0 / iterations);
  const double projected = relative_residual * std::pow(rate, max_iterations - iterations);
  return projected > kHopelessFactor * reuse_.tolerance;
}

CholmodNormalEquations::CholmodNormalEquations(int num_threads) : num_threads_(num_threads) {
  cholmod_start(&common_);
  // Always supernodal: the BLAS-3 kernels are what make large mesh problems fast (with
  // OpenBLAS, DEPENDENCIES.md). Small problems lose nothing noticeable.
  common_.supernodal = CHOLMOD_SUPERNODAL;
  // A non-positive-definite J^T J is an expected, handled event (we regularize); keep CHOLMOD
  // from printing about it.
  common_.print = 0;
  common_.error_handler = nullptr;
}

CholmodNormalEquations::~CholmodNormalEquations() {
  if (analysis_.joinable()) analysis_.join();
  if (solve_x_ != nullptr) cholmod_free_dense(&solve_x_, &common_);
  if (solve_y_ != nullptr) cholmod_free_dense(&solve_y_, &common_);
  if (solve_e_ != nullptr) cholmod_free_dense(&solve_e_, &common_);
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  cholmod_finish(&common_);
}

void CholmodNormalEquations::SetPattern(int n, const std::vector<int>& column_starts,
                                        const std::vector<int>& row_indices,
                                        const std::vector<int>& block_starts) {
  FinishAnalysis();
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  have_factor_ = false;
  n_ = n;
  column_starts_ = column_starts;
  row_indices_ = row_indices;
  block_starts_.clear();
  // Only non-empty blocks are nodes of the block graph.
  for (size_t b = 0; b + 1 < block_starts.size(); ++b) {
    if (block_starts[b + 1] > block_starts[b]) block_starts_.push_back(block_starts[b]);
  }
  if (!block_starts_.empty()) block_starts_.push_back(n);
}

cholmod_factor* CholmodNormalEquations::Analyze(cholmod_sparse* jtj) {
  // Mesh problems: nested dissection gives markedly less fill than AMD (bunny00's drag, 96k
  // unknowns: 1.23-1.26 GFlop per factorization against AMD's 1.70), but METIS on the scalar
  // pattern costs 0.6-0.9 s, several factorizations' worth of savings. Its graph has one node
  // per coordinate; the 3 coordinates of a vertex always share their pattern, so METIS runs on
  // the block graph (one node per parameter block, 9x fewer edges) and the block order is
  // expanded back. Small problems keep CHOLMOD's default (AMD), which is cheap and as good.
  const int num_blocks = block_starts_.empty() ? 0 : static_cast<int>(block_starts_.size()) - 1;
  const bool metis_candidate = num_blocks >= kMinBlocksForMetis && num_blocks < n_;
  if (metis_candidate && n_ <= kMaxColumnsForAmdProbe) {
    // METIS saves a quarter of the flops or so, which pays for its analysis only when a
    // factorization is expensive. On problems this size AMD's analysis costs a third of
    // METIS's (a 2D image of 20k unknowns: 0.014 s against 0.047 s, for 1.1e8 flops either
    // way), so AMD is analysed first and kept when its factorization is cheap.
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_AMD;
    cholmod_factor* factor = cholmod_analyze(jtj, &common_);
    common_.nmethods = 0;
    if (factor != nullptr && common_.fl < kMinFlopsForMetis) return factor;
    if (factor != nullptr) cholmod_free_factor(&factor, &common_);
  }
  if (metis_candidate) {
    std::vector<int> block_of_column(static_cast<size_t>(n_), -1);
    for (int b = 0; b < num_blocks; ++b) {
      for (int c = block_starts_[b]; c < block_starts_[b + 1]; ++c) block_of_column[c] = b;
    }
    // The last column of a block holds every row block of the block column (upper triangle).
    std::vector<int> starts(static_cast<size_t>(num_blocks) + 1, 0), rows;
    rows.reserve(row_indices_.size() / 4);
    for (int b = 0; b < num_blocks; ++b) {
      const int last = block_starts_[b + 1] - 1;
      int previous = -1;
      for (int k = column_starts_[last]; k < column_starts_[last + 1]; ++k) {
        const int row_block = block_of_column[row_indices_[k]];
        if (row_block != previous && row_block >= 0) rows.push_back(row_block);
        previous = row_block;
      }
      starts[b + 1] = static_cast<int>(rows.size());
    }
    cholmod_sparse graph = UpperPatternView(num_blocks, starts, rows);
    std::vector<int> block_order(static_cast<size_t>(num_blocks));
    if (cholmod_metis(&graph, nullptr, 0, 1, block_order.data(), &common_)) {
      std::vector<int> order;
      order.reserve(static_cast<size_t>(n_));
      for (int b : block_order) {
        for (int c = block_starts_[b]; c < block_starts_[b + 1]; ++c) order.push_back(c);
      }
      if (static_cast<int>(order.size()) == n_) {
        common_.nmethods = 1;
        common_.method[0].ordering = CHOLMOD_GIVEN;
        cholmod_factor* factor = cholmod_analyze_p(jtj, order.data(), nullptr, 0, &common_);
        common_.nmethods = 0;  // back to CHOLMOD's default choice
        if (factor != nullptr) return factor;
      }
    }
    // METIS missing (CHOLMOD built without it) or failed: the default analysis below.
  }
  return cholmod_analyze(jtj, &common_);
}

void CholmodNormalEquations::AnalyzePattern() {
  const auto start = std::chrono::steady_clock::now();
  // The analysis reads the pattern only.
  cholmod_sparse pattern = UpperPatternView(n_, column_starts_, row_indices_);
  factor_ = Analyze(&pattern);
  analysis_ok_ = factor_ != nullptr;
  if (analysis_ok_) {
    factorization_flops_ = common_.fl;
    lnz_ = common_.lnz;
  }
  analysis_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  analysis_pending_ = true;
}

void CholmodNormalEquations::StartAnalysis() {
  FinishAnalysis();
  if (factor_ != nullptr || n_ == 0) return;
  // METIS and CHOLMOD's analysis are serial and touch only common_ and factor_, which nothing
  // else uses until FinishAnalysis has joined.
  analysis_ = std::thread([this] { AnalyzePattern(); });
}

void CholmodNormalEquations::FinishAnalysis() {
  const auto wait_start = std::chrono::steady_clock::now();
  const bool waited = analysis_.joinable();
  if (waited) analysis_.join();
  if (!analysis_pending_) return;
  analysis_pending_ = false;
  if (!analysis_ok_) return;
  ++symbolic_factorizations_;
  if (std::getenv("FORMWORK_CHOLMOD_STATS")) {
    std::fprintf(stderr,
                 "cholmod: n %d nnz(upper) %zu lnz %.0f flops %.3g ordering %d analysis %.3f s%s\n",
                 n_, row_indices_.size(), lnz_, factorization_flops_, factor_->ordering,
                 analysis_seconds_,
                 waited ? (" (in the background; the first solve waited " +
                           std::to_string(std::chrono::duration<double>(
                                              std::chrono::steady_clock::now() - wait_start)
                                              .count()) +
                           " s for it)")
                              .c_str()
                        : "");
  }
}

CholmodNormalEquations::Result CholmodNormalEquations::Solve(const double* values,
                                                             const double* rhs,
                                                             double* solution) {
  const auto start = std::chrono::steady_clock::now();
  FinishAnalysis();
  Result result;
  const int n = n_;
  // A view of the caller's values on our pattern: upper triangle, symmetric (stype 1).
  cholmod_sparse jtj = UpperPatternView(n, column_starts_, row_indices_);
  jtj.x = const_cast<double*>(values);
  jtj.xtype = CHOLMOD_REAL;

  // The BLAS and OpenMP threads follow the factorization's size, known after the analysis.
  std::optional<ScopedBlasThreads> blas_threads;
  std::optional<ScopedSerialOpenMp> serial_openmp;
  if (factor_ != nullptr) {
    blas_threads.emplace(BlasThreads());
    serial_openmp.emplace(true);
  }
  const int num_blocks = block_starts_.empty() ? n : static_cast<int>(block_starts_.size()) - 1;
  // The reuse policy counts work, not wall time, so that a solve is deterministic whatever the
  // load: one CG iteration (two triangular solves through L and one product with J^T J) is
  // taken to cost kTriangularSlowdown times its flops against the factorization's flops, since
  // the solves run at BLAS-2, memory-bound speed and the factorization at BLAS-3 speed (on
  // bunny00: 1.32 GFlop factorized in about 0.35 s, CG iterations of 32 MFlop in 20-40 ms).
  constexpr double kTriangularSlowdown = 3.0;
  const double iteration_flops =
      kTriangularSlowdown * (4.0 * lnz_ + 4.0 * static_cast<double>(row_indices_.size()) + 12.0 * n);
  const int per_factorization =
      iteration_flops > 0 ? static_cast<int>(factorization_flops_ / iteration_flops) : 0;
  const bool skip = skip_steps_ > 0;
  if (skip) --skip_steps_;
  // One CG gets at most half a factorization's work, and is tried only while the CG work since
  // the last factorization leaves that much below one factorization's: a fresh preconditioner
  // is then cheaper than slow CG.
  const int half = std::max(1, per_factorization / 2);
  if (reuse_.enabled && have_factor_ && num_blocks >= reuse_.min_blocks && !skip &&
      per_factorization - cg_iterations_ >= half) {
    const int budget = std::min(reuse_.max_iterations, half);
    const auto cg_start = std::chrono::steady_clock::now();
    const bool solved = SolveByReuse(values, rhs, solution, budget, &result);
    const double cg_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - cg_start).count();
    cg_iterations_ += result.cg_iterations;
    if (std::getenv("FORMWORK_CHOLMOD_STATS")) {
      std::fprintf(stderr, "cholmod: CG with the last factorization: %s after %d iterations, %.3f s\n",
                   solved ? "converged" : "not converged", result.cg_iterations, cg_seconds);
    }
    // After a failure the next 1, 2, 4, ... steps (consecutive failures) factorize directly.
    failures_ = solved ? 0 : std::min(failures_ + 1, 10);
    if (!solved) skip_steps_ = 1 << (failures_ - 1);
    if (solved) {
      result.ok = true;
      result.factor_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return result;
    }
    // Not converged: factorize this matrix below (the CG time is still counted).
  }
  if (factor_ == nullptr) {
    AnalyzePattern();
    FinishAnalysis();
    if (factor_ == nullptr) {
      result.error = "CHOLMOD could not analyse J^T J (status " +
                     std::to_string(common_.status) + ")";
      return result;
    }
    blas_threads.emplace(BlasThreads());
    serial_openmp.emplace(true);
  }

  // diag(J^T J) scales the regularization, so it is relative to the problem's own units. The
  // diagonal is the last entry of each sorted upper column.
  double max_diagonal = 0.0;
  for (int c = 0; c < n; ++c) {
    if (column_starts_[c + 1] > column_starts_[c]) {
      max_diagonal = std::max(max_diagonal, values[column_starts_[c + 1] - 1]);
    }
  }
  if (!(max_diagonal > 0.0) || !std::isfinite(max_diagonal)) max_diagonal = 1.0;

  // First the plain normal equations; only if they are not positive definite (or the solve is
  // not finite), progressively larger but still tiny shifts lambda I.
  const double relative_shifts[] = {0.0, 1e-12, 1e-10, 1e-8, 1e-6};
  cholmod_dense b{};
  b.nrow = static_cast<size_t>(n);
  b.ncol = 1;
  b.nzmax = static_cast<size_t>(n);
  b.d = static_cast<size_t>(n);
  b.x = const_cast<double*>(rhs);
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  std::string last_error = "J^T J is not positive definite";
  have_factor_ = false;
  for (double shift : relative_shifts) {
    const double lambda = shift * max_diagonal;
    double beta[2] = {lambda, 0.0};
    const auto factorize_start = std::chrono::steady_clock::now();
    const int ok = cholmod_factorize_p(&jtj, beta, nullptr, 0, factor_, &common_);
    ++numeric_factorizations_;
    result.factorized = true;
    if (!ok || common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
      last_error = "J^T J + " + std::to_string(lambda) + " I is not positive definite (column " +
                   std::to_string(factor_->minor) + " of " + std::to_string(n) + ")";
      continue;
    }
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, &b, &common_);
    if (x == nullptr) {
      last_error = "CHOLMOD solve failed (status " + std::to_string(common_.status) + ")";
      continue;
    }
    const double* values_x = static_cast<const double*>(x->x);
    const bool finite =
        std::all_of(values_x, values_x + n, [](double v) { return std::isfinite(v); });
    if (finite) std::copy(values_x, values_x + n, solution);
    cholmod_free_dense(&x, &common_);
    if (!finite) {
      last_error = "the solution of the normal equations is not finite";
      continue;
    }
    result.ok = true;
    result.regularization = lambda;
    // The factor (of J^T J + lambda I) is the preconditioner of the next steps.
    have_factor_ = true;
    factorization_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - factorize_start).count();
    cg_iterations_ = 0;
    if (std::getenv("FORMWORK_CHOLMOD_STATS")) {
      std::fprintf(stderr, "cholmod: numeric factorization %.3f s\n", factorization_seconds_);
    }
    break;
  }
  if (!result.ok) result.error = last_error;
  result.factor_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

bool CholmodNormalEquations::SolveFactorized(const double* rhs, double* solution) {
  FinishAnalysis();
  if (!have_factor_ || factor_ == nullptr) return false;
  // One thread: the supernodal solve of one right-hand side is a chain of BLAS-2 calls,
  // memory-bound and small. Left at OpenBLAS's own default (one thread per core) it threaded
  // some of its dgemv calls, so the sparsified preconditioner's result, and every CG iterate
  // after it, depended on the machine's core count, and the workers were left polling.
  ScopedBlasThreads blas_threads(1);
  const size_t size = static_cast<size_t>(n_);
  cholmod_dense b{};
  b.nrow = size;
  b.ncol = 1;
  b.nzmax = size;
  b.d = size;
  b.x = const_cast<double*>(rhs);
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &solve_x_, nullptr, &solve_y_, &solve_e_,
                      &common_)) {
    return false;
  }
  const double* values = static_cast<const double*>(solve_x_->x);
  if (!std::all_of(values, values + n_, [](double v) { return std::isfinite(v); })) return false;
  std::copy(values, values + n_, solution);
  return true;
}

int CholmodNormalEquations::BlasThreads() const {
  // OpenBLAS's idle worker threads keep polling (sched_yield) for a while after every
  // multi-threaded call, so with two cores each factorization leaves a core busy during the
  // next evaluation, whose threads then share one core. The supernodes of a small or planar
  // problem are too small for the BLAS threads to pay that back (fisheye image case, 20k
  // unknowns and 1.1e8 flops per factorization: 2.0 s of system time from the polling over
  // 9 steps, against 0.1 s with one thread, for the same iterates).
  return factorization_flops_ < kMinFlopsForBlasThreads ? 1 : num_threads_;
}

void CholmodNormalEquations::Multiply(const double* values, const double* x, double* y) const {
  MultiplySymmetricUpper(n_, column_starts_, row_indices_, values, x, y);
}

bool CholmodNormalEquations::SolveByReuse(const double* values, const double* rhs,
                                          double* solution, int max_iterations, Result* result) {
  const int n = n_;
  const size_t size = static_cast<size_t>(n);
  auto dot = [n](const double* a, const double* b) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += a[i] * b[i];
    return sum;
  };
  const double rhs_norm = std::sqrt(dot(rhs, rhs));
  if (!std::isfinite(rhs_norm)) return false;
  if (rhs_norm == 0.0) {
    std::fill(solution, solution + n, 0.0);
    return true;
  }
  std::vector<double> r(rhs, rhs + n), z(size), p(size), q(size), x(size, 0.0);
  cholmod_dense b{};
  b.nrow = size;
  b.ncol = 1;
  b.nzmax = size;
  b.d = size;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  // z = M^-1 r with M the last factorization (cholmod_solve2 reuses its workspaces).
  auto precondition = [&]() {
    b.x = r.data();
    if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &solve_x_, nullptr, &solve_y_, &solve_e_,
                        &common_)) {
      return false;
    }
    const double* values_z = static_cast<const double*>(solve_x_->x);
    std::copy(values_z, values_z + n, z.begin());
    return true;
  };
  if (!precondition()) return false;
  p = z;
  double rz = dot(r.data(), z.data());
  const double target = reuse_.tolerance * rhs_norm;
  for (int k = 1; k <= max_iterations; ++k) {
    Multiply(values, p.data(), q.data());
    const double pq = dot(p.data(), q.data());
    if (!(pq > 0.0) || !(rz > 0.0) || !std::isfinite(pq)) return false;  // breakdown
    const double alpha = rz / pq;
    for (int i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    result->cg_iterations = k;
    const double r_norm = std::sqrt(dot(r.data(), r.data()));
    if (!std::isfinite(r_norm)) return false;
    if (r_norm <= target) {
      result->relative_residual = r_norm / rhs_norm;
      std::copy(x.begin(), x.end(), solution);
      return true;
    }
    if (CannotConverge(k, r_norm / rhs_norm, max_iterations)) return false;
    if (!precondition()) return false;
    const double rz_next = dot(r.data(), z.data());
    const double beta = rz_next / rz;
    rz = rz_next;
    for (int i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  return false;
}

}  // namespace internal
}  // namespace formwork
