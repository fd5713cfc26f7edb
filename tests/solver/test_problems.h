// SPDX-License-Identifier: MIT
// Small least-squares problems with analytic Jacobians for the solver tests: linear differences
// and anchors, Rosenbrock, an exponential curve fit, springs with a rest length on a 3D lattice,
// and a cost function that refuses part of its domain (returns false or NaN), the way energy
// blocks refuse inverted triangles.
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace formwork_test {

/// r = x_i - x_j - c (3 residuals, two 3D blocks): linear.
class Difference : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  explicit Difference(const double* c) : c_{c[0], c[1], c[2]} {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    for (int k = 0; k < 3; ++k) r[k] = p[0][k] - p[1][k] - c_[k];
    for (int b = 0; b < 2; ++b) {
      if (jacobians == nullptr || jacobians[b] == nullptr) continue;
      for (int k = 0; k < 9; ++k) jacobians[b][k] = 0.0;
      for (int k = 0; k < 3; ++k) jacobians[b][4 * k] = b == 0 ? 1.0 : -1.0;
    }
    return true;
  }

 private:
  double c_[3];
};

/// r = w (x - p) (3 residuals, one 3D block): a soft position.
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

/// r = (10 (x2 - x1^2), 1 - x1): minimum F = 0 at (1, 1).
class Rosenbrock : public ceres::SizedCostFunction<2, 2> {
 public:
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    const double x1 = p[0][0], x2 = p[0][1];
    r[0] = 10.0 * (x2 - x1 * x1);
    r[1] = 1.0 - x1;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      double* j = jacobians[0];
      j[0] = -20.0 * x1;
      j[1] = 10.0;
      j[2] = -1.0;
      j[3] = 0.0;
    }
    return true;
  }
};

/// r = y - exp(m t + c) over one data point, block (m, c).
class ExponentialResidual : public ceres::SizedCostFunction<1, 2> {
 public:
  ExponentialResidual(double t, double y) : t_(t), y_(y) {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    const double e = std::exp(p[0][0] * t_ + p[0][1]);
    r[0] = y_ - e;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      jacobians[0][0] = -t_ * e;
      jacobians[0][1] = -e;
    }
    return true;
  }

 private:
  double t_, y_;
};

/// r = |a - b| - rest: a spring between two 3D blocks. Refuses a = b (no direction), like an
/// energy refusing a degenerate triangle; with an `orientation` it also refuses
/// (b - a) . orientation <= 0, like an energy refusing an inverted triangle.
class Spring : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  explicit Spring(double rest, const double* orientation = nullptr) : rest_(rest) {
    if (orientation != nullptr) {
      oriented_ = true;
      for (int k = 0; k < 3; ++k) orientation_[k] = orientation[k];
    }
  }
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    const double d[3] = {p[0][0] - p[1][0], p[0][1] - p[1][1], p[0][2] - p[1][2]};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length > 0.0)) return false;
    if (oriented_ &&
        -(d[0] * orientation_[0] + d[1] * orientation_[1] + d[2] * orientation_[2]) <= 0.0) {
      return false;
    }
    r[0] = length - rest_;
    for (int b = 0; b < 2; ++b) {
      if (jacobians == nullptr || jacobians[b] == nullptr) continue;
      for (int k = 0; k < 3; ++k) jacobians[b][k] = (b == 0 ? 1.0 : -1.0) * d[k] / length;
    }
    return true;
  }

 private:
  double rest_;
  bool oriented_ = false;
  double orientation_[3] = {0.0, 0.0, 0.0};
};

/// r = x - target on one scalar block, but only defined for x <= limit: above it the function
/// returns false (kRefuse) or a NaN residual (kNaN). With target > limit the unconstrained
/// Gauss-Newton step always lands in the refused region.
class OneSided : public ceres::SizedCostFunction<1, 1> {
 public:
  enum Mode { kRefuse, kNaN };
  OneSided(double target, double limit, Mode mode) : target_(target), limit_(limit), mode_(mode) {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    if (p[0][0] > limit_) {
      if (mode_ == kRefuse) return false;
      r[0] = std::numeric_limits<double>::quiet_NaN();
      if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0;
      return true;
    }
    r[0] = p[0][0] - target_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0;
    return true;
  }

 private:
  double target_, limit_;
  Mode mode_;
};

/// A nx x ny x nz lattice of 3D points joined along the axes by springs whose rest length is
/// `stretch` times the spacing 1, each point softly anchored (weight `anchor_weight`) to its
/// lattice position so the problem has a unique minimum. Positions start at the lattice plus
/// uniform noise of amplitude `noise`. Nonlinear; J^T J has the mesh-like sparsity of a grid.
struct SpringLattice {
  SpringLattice(int nx, int ny, int nz, double stretch, double anchor_weight, double noise,
                unsigned seed = 7) {
    num_vertices = nx * ny * nz;
    positions.resize(3 * static_cast<size_t>(num_vertices));
    rest.resize(positions.size());
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-noise, noise);
    auto index = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          double* r = &rest[3 * index(i, j, k)];
          r[0] = i;
          r[1] = j;
          r[2] = k;
          for (int c = 0; c < 3; ++c) positions[3 * index(i, j, k) + c] = r[c] + jitter(rng);
        }
      }
    }
    for (int v = 0; v < num_vertices; ++v) {
      anchors.push_back(problem.AddResidualBlock(new Anchor(&rest[3 * v], anchor_weight),
                                                 nullptr, &positions[3 * v]));
    }
    auto spring = [&](int a, int b) {
      springs.push_back(problem.AddResidualBlock(new Spring(stretch), nullptr,
                                                 &positions[3 * a], &positions[3 * b]));
    };
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          if (i + 1 < nx) spring(index(i, j, k), index(i + 1, j, k));
          if (j + 1 < ny) spring(index(i, j, k), index(i, j + 1, k));
          if (k + 1 < nz) spring(index(i, j, k), index(i, j, k + 1));
        }
      }
    }
  }

  int num_vertices = 0;
  std::vector<double> positions;  ///< #V x 3, the parameter blocks
  std::vector<double> rest;       ///< #V x 3 lattice positions (anchor targets)
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> springs, anchors;
};

/// F = sum r^2 of `problem` at its current values, independently of formwork::Solve.
inline double Energy(ceres::Problem& problem) {
  double cost = 0.0;
  ceres::Problem::EvaluateOptions options;
  if (!problem.Evaluate(options, &cost, nullptr, nullptr, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  return 2.0 * cost;
}

}  // namespace formwork_test
