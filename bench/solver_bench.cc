// SPDX-License-Identifier: MIT
// Gauss-Newton (thesis 2.2, CHOLMOD) against Ceres' Levenberg-Marquardt on a mesh-like problem:
// an n x n triangulated grid of 3D vertices (n = 100: 10k parameter blocks), each edge a spring
// that wants 0.8 times its rest length, each vertex softly anchored to its rest position, the
// start perturbed by noise. The J^T J sparsity is a triangle mesh's vertex adjacency.
// Counters: iterations, initial and final F (= sum r^2), whether a stopping criterion was met,
// and the wall seconds spent in evaluation and in the linear solver, per solve.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "formwork/solver.h"

namespace {

using formwork::SolverOptions;
using Minimizer = formwork::SolverOptions::Minimizer;

class Spring : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  explicit Spring(double rest) : rest_(rest) {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    const double d[3] = {p[0][0] - p[1][0], p[0][1] - p[1][1], p[0][2] - p[1][2]};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length > 0.0)) return false;  // degenerate edge: refused, as energies do
    r[0] = length - rest_;
    for (int b = 0; b < 2; ++b) {
      if (jacobians == nullptr || jacobians[b] == nullptr) continue;
      for (int k = 0; k < 3; ++k) jacobians[b][k] = (b == 0 ? 1.0 : -1.0) * d[k] / length;
    }
    return true;
  }

 private:
  double rest_;
};

class Anchor : public ceres::SizedCostFunction<3, 3> {
 public:
  Anchor(const double* target, double weight)
      : target_{target[0], target[1], target[2]}, weight_(weight) {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    for (int k = 0; k < 3; ++k) r[k] = weight_ * (p[0][k] - target_[k]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int k = 0; k < 9; ++k) jacobians[0][k] = 0.0;
      for (int k = 0; k < 3; ++k) jacobians[0][4 * k] = weight_;
    }
    return true;
  }

 private:
  double target_[3];
  double weight_;
};

// The grid z = 0.1 sin(x) cos(y) (curved, like a mesh), spacing 1, edges along x, y and one
// diagonal per quad.
struct SpringGrid {
  explicit SpringGrid(int n) {
    positions.resize(3 * static_cast<size_t>(n) * n);
    rest.resize(positions.size());
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> noise(-0.3, 0.3);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        double* r = &rest[3 * (j * n + i)];
        r[0] = i;
        r[1] = j;
        r[2] = 0.1 * std::sin(0.3 * i) * std::cos(0.3 * j) * n;
        for (int k = 0; k < 3; ++k) positions[3 * (j * n + i) + k] = r[k] + noise(rng);
      }
    }
    for (int v = 0; v < n * n; ++v) {
      problem.AddResidualBlock(new Anchor(&rest[3 * v], 0.3), nullptr, &positions[3 * v]);
    }
    auto edge = [&](int a, int b) {
      double length = 0.0;
      for (int k = 0; k < 3; ++k) length += std::pow(rest[3 * a + k] - rest[3 * b + k], 2);
      problem.AddResidualBlock(new Spring(0.8 * std::sqrt(length)), nullptr, &positions[3 * a],
                               &positions[3 * b]);
    };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int v = j * n + i;
        if (i + 1 < n) edge(v, v + 1);
        if (j + 1 < n) edge(v, v + n);
        if (i + 1 < n && j + 1 < n) edge(v, v + n + 1);
      }
    }
  }
  std::vector<double> positions, rest;
  ceres::Problem problem;
};

void BM_SolveSpringGrid(benchmark::State& state, Minimizer minimizer) {
  const int n = static_cast<int>(state.range(0));
  formwork::SolverSummary summary;
  double evaluate = 0.0, linear = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto grid = std::make_unique<SpringGrid>(n);
    SolverOptions options;
    options.minimizer = minimizer;
    options.max_iterations = 200;
    options.num_threads = 2;
    state.ResumeTiming();
    summary = formwork::Solve(grid->problem, options);
    state.PauseTiming();
    evaluate = linear = 0.0;
    for (const auto& r : summary.iterations_report) {
      evaluate += r.evaluate_seconds;
      linear += r.assemble_seconds + r.factor_seconds;
    }
    grid.reset();
    state.ResumeTiming();
  }
  state.counters["blocks"] = static_cast<double>(n) * n;
  state.counters["iterations"] = summary.iterations;
  state.counters["converged"] = summary.converged ? 1 : 0;
  state.counters["F0"] = summary.initial_cost;
  state.counters["F"] = summary.final_cost;
  state.counters["evaluate_s"] = evaluate;
  state.counters["linear_s"] = linear;
  state.counters["symbolic"] = summary.symbolic_factorizations;
  state.SetLabel(summary.minimizer + " " + summary.termination);
}

BENCHMARK_CAPTURE(BM_SolveSpringGrid, gauss_newton, Minimizer::kGaussNewton)
    ->Arg(32)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_SolveSpringGrid, levenberg_marquardt, Minimizer::kLevenbergMarquardt)
    ->Arg(32)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
