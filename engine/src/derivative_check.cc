// SPDX-License-Identifier: MIT
// The shipped derivative check (derivative_check.h): analytic Jacobians of every residual block
// against central differences at random configurations.
#include "formwork/derivative_check.h"

#include <ceres/cost_function.h>
#include <ceres/problem.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "formwork/energy_support.h"
#include "formwork/error.h"
#include "formwork/geometry.h"

namespace formwork {
namespace {

constexpr const char* kOwner = "CheckDerivatives";

void CheckOptions(const DerivativeCheckOptions& options) {
  if (options.num_configurations < 1) {
    throw Error(kOwner, fmt::format("num_configurations must be at least 1, got {}", options.num_configurations));
  }
  if (!(options.displacement >= 0) || !std::isfinite(options.displacement)) {
    throw Error(kOwner, fmt::format("displacement must be finite and >= 0, got {}", options.displacement));
  }
  if (!(options.step > 0) || !std::isfinite(options.step)) {
    throw Error(kOwner, fmt::format("step must be finite and > 0, got {}", options.step));
  }
  if (!(options.tolerance > 0)) {
    throw Error(kOwner, fmt::format("tolerance must be > 0, got {}", options.tolerance));
  }
  if (options.num_threads < 1) {
    throw Error(kOwner, fmt::format("num_threads must be at least 1, got {}", options.num_threads));
  }
}

const char kAxis[] = {'x', 'y', 'z'};

// Probes one residual block: analytic Jacobian at the parameter blocks themselves (where the
// cache was just refreshed), central differences on copies.
ResidualBlockCheck ProbeBlock(const ceres::CostFunction& cost, const std::vector<double*>& blocks,
                              const double* positions, double scale, double step, double tolerance) {
  ResidualBlockCheck check;
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  const size_t n = blocks.size();
  check.num_residuals = m;

  Eigen::VectorXd residuals(m);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> analytic(n);
  std::vector<double*> jacobian_pointers(n);
  for (size_t k = 0; k < n; ++k) {
    analytic[k].setZero(m, sizes[k]);
    jacobian_pointers[k] = analytic[k].data();
  }
  if (!cost.Evaluate(blocks.data(), residuals.data(), jacobian_pointers.data())) {
    check.evaluated = false;
    check.passed = false;
    return check;
  }

  std::vector<std::vector<double>> copies(n);
  std::vector<double*> copy_pointers(n);
  for (size_t k = 0; k < n; ++k) {
    copies[k].assign(blocks[k], blocks[k] + sizes[k]);
    copy_pointers[k] = copies[k].data();
  }
  const double h = step * scale;
  Eigen::VectorXd plus(m), minus(m);
  double max_entry = residuals.size() ? residuals.cwiseAbs().maxCoeff() / scale : 0.0;
  for (size_t k = 0; k < n; ++k) {
    for (int j = 0; j < sizes[k]; ++j) {
      const double x = copies[k][j];
      copies[k][j] = x + h;
      const bool ok_plus = cost.Evaluate(copy_pointers.data(), plus.data(), nullptr);
      copies[k][j] = x - h;
      const bool ok_minus = cost.Evaluate(copy_pointers.data(), minus.data(), nullptr);
      copies[k][j] = x;
      if (!ok_plus || !ok_minus) {
        check.evaluated = false;
        check.passed = false;
        return check;
      }
      for (int i = 0; i < m; ++i) {
        const double fd = (plus[i] - minus[i]) / (2 * h);
        const double a = analytic[k](i, j);
        max_entry = std::max({max_entry, std::abs(fd), std::abs(a)});
        const double error = std::abs(a - fd);
        if (check.worst_residual < 0 || error > check.max_absolute_error || !std::isfinite(error)) {
          check.max_absolute_error = std::isfinite(error) ? error : std::numeric_limits<double>::infinity();
          check.worst_residual = i;
          // Parameter blocks are vertex positions (EnergyContext): vertex = offset / 3.
          const std::ptrdiff_t offset = blocks[k] - positions;
          check.worst_vertex = sizes[k] == 3 && offset % 3 == 0 ? static_cast<int>(offset / 3) : -1;
          check.worst_coordinate = j;
          check.worst_analytic = a;
          check.worst_finite_difference = fd;
        }
      }
    }
  }
  check.max_relative_error =
      check.max_absolute_error / std::max(max_entry, std::numeric_limits<double>::min());
  check.passed = check.max_relative_error <= tolerance;  // false for NaN
  return check;
}

std::string Describe(const ResidualBlockCheck& b) {
  if (!b.evaluated) {
    return fmt::format("configuration {}, residual block {}: Evaluate returned false", b.configuration,
                       b.residual_block);
  }
  const std::string where = b.worst_vertex >= 0
                                ? fmt::format("vertex {} {}", b.worst_vertex, kAxis[b.worst_coordinate])
                                : fmt::format("parameter {}", b.worst_coordinate);
  return fmt::format(
      "configuration {}, residual block {}, residual {}, {}: analytic {:.6g} vs finite difference {:.6g} "
      "(relative error {:.2g})",
      b.configuration, b.residual_block, b.worst_residual, where, b.worst_analytic, b.worst_finite_difference,
      b.max_relative_error);
}

}  // namespace

std::vector<ResidualBlockCheck> DerivativeCheckReport::failures() const {
  std::vector<ResidualBlockCheck> result;
  for (const ResidualBlockCheck& b : blocks) {
    if (!b.passed) result.push_back(b);
  }
  return result;
}

std::string DerivativeCheckReport::Summary() const {
  if (num_checked == 0) {
    return fmt::format("{}: FAILED, no residual blocks to check ({} configurations)", energy, num_configurations);
  }
  if (num_failed == 0) {
    return fmt::format(
        "{}: passed, {} configurations, {} residual blocks checked, max relative error {:.2g} (tolerance {:.2g})",
        energy, num_configurations, num_checked, max_relative_error, tolerance);
  }
  // The worst failure: one that did not evaluate, else the largest relative error.
  const ResidualBlockCheck* worst = nullptr;
  for (const ResidualBlockCheck& b : blocks) {
    if (b.passed) continue;
    if (!worst || (!b.evaluated && worst->evaluated) ||
        (b.evaluated == worst->evaluated && b.max_relative_error > worst->max_relative_error)) {
      worst = &b;
    }
  }
  return fmt::format("{}: FAILED, {} of {} residual blocks over {} configurations exceed tolerance {:.2g}; worst: {}",
                     energy, num_failed, num_checked, num_configurations, tolerance, Describe(*worst));
}

DerivativeCheckReport BeginDerivativeCheck(const std::string& name, const Mesh& reference,
                                           const DerivativeCheckOptions& options) {
  CheckOptions(options);
  const Eigen::VectorXd lengths = EdgeLengths(reference);
  if (lengths.size() == 0) throw Error(kOwner, name + ": the reference mesh has no edges");
  DerivativeCheckReport report;
  report.energy = name;
  report.tolerance = options.tolerance;
  report.scale = lengths.mean();
  if (!(report.scale > 0) || !std::isfinite(report.scale)) {
    throw Error(kOwner, fmt::format("{}: the reference's mean edge length is {}, not a usable scale", name,
                                    report.scale));
  }
  return report;
}

void CheckDerivativesAt(const EnergyBlock& block, const Mesh& reference, const Positions& positions,
                        const EnergySelection& selection, const DerivativeCheckOptions& options,
                        DerivativeCheckReport* report, const double* targets,
                        const Eigen::VectorXd* vertex_weights) {
  CheckOptions(options);
  if (positions.rows() != reference.num_vertices()) {
    throw Error(kOwner, fmt::format("{}: {} positions for a mesh with {} vertices", report->energy, positions.rows(),
                                    reference.num_vertices()));
  }
  Positions x = positions;
  EvaluationCache cache(options.num_threads);
  ceres::Problem::Options problem_options;
  problem_options.evaluation_callback = &cache;
  ceres::Problem problem(problem_options);
  EnergyContext context;
  context.reference = &reference;
  context.positions = x.data();
  context.targets = targets;
  context.vertex_weights = vertex_weights;
  context.selection = selection;
  context.cache = &cache;
  block.AddResiduals(context, &problem);
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);  // in the order they were added
  const int configuration = report->num_configurations++;
  report->num_residual_blocks = static_cast<int>(ids.size());
  // Shared quantities at x, with derivatives, as a minimizer's evaluation would prepare them.
  cache.PrepareForEvaluation(true, true);
  for (size_t b = 0; b < ids.size(); ++b) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(ids[b]);
    std::vector<double*> parameters;
    problem.GetParameterBlocksForResidualBlock(ids[b], &parameters);
    ResidualBlockCheck check =
        ProbeBlock(*cost, parameters, x.data(), report->scale, options.step, options.tolerance);
    check.configuration = configuration;
    check.residual_block = static_cast<int>(b);
    ++report->num_checked;
    if (!check.passed) ++report->num_failed;
    if (check.evaluated) {
      report->max_absolute_error = std::max(report->max_absolute_error, check.max_absolute_error);
      report->max_relative_error = std::max(report->max_relative_error, check.max_relative_error);
    }
    report->blocks.push_back(check);
  }
}

DerivativeCheckReport CheckDerivatives(const std::string& name, const EnergyBlock& block,
                                       const Mesh& reference, const EnergySelection& selection,
                                       const DerivativeCheckOptions& options, const double* targets,
                                       const Eigen::VectorXd* vertex_weights) {
  DerivativeCheckReport report = BeginDerivativeCheck(name, reference, options);
  const Positions rest = reference.positions();
  const double amplitude = options.displacement * report.scale;
  for (int c = 0; c < options.num_configurations; ++c) {
    std::mt19937 generator(options.seed + static_cast<unsigned>(c));
    std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
    Positions x = rest;
    if (amplitude > 0) {
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        for (int k = 0; k < 3; ++k) x(i, k) += uniform(generator);
      }
    }
    CheckDerivativesAt(block, reference, x, selection, options, &report, targets, vertex_weights);
  }
  return report;
}

DerivativeCheckReport CheckDerivatives(const EnergyBlockDescriptor& descriptor,
                                       const ParameterValues& values, const Mesh& reference,
                                       const EnergySelection& selection,
                                       const DerivativeCheckOptions& options, const double* targets,
                                       const Eigen::VectorXd* vertex_weights) {
  const std::unique_ptr<EnergyBlock> block =
      descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, values));
  return CheckDerivatives(descriptor.id, *block, reference, selection, options, targets, vertex_weights);
}

}  // namespace formwork
