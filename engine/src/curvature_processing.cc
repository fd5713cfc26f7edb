// SPDX-License-Identifier: MIT
// Curvature-domain processing (thesis 3.6): targets -> DeformationSetup -> Deform -> sigma (3.23).
#include "formwork/curvature_processing.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "formwork/curvature_field.h"
#include "formwork/curvature_tensor.h"
#include "formwork/error.h"
#include "formwork/geometry.h"

namespace formwork {

namespace {

// Numerator or denominator of (3.23): sum_i A_vi [d1^2 + d2^2], d_j the distance of the
// curvature kappa_j to target j (|kappa_j - kappa-hat_j| for a point target; for an interval
// of a bound clamp its distance to the interval, as the curvature energy measures it).
double WeightedSquaredDistance(const Eigen::VectorXd& areas, const CurvatureTargets& targets,
                               const CurvatureTargets& curvatures) {
  return (areas.array() * targets.SquaredDistance(curvatures)).sum();
}

// Radius of B in the mesh's length units for a layer radius in one-ring radii.
double AbsoluteRadius(const Mesh& mesh, double radius) { return radius * AverageOneRingRadius(mesh); }

CurvatureTargets CurvaturesAt(const Mesh& mesh, double absolute_radius) {
  CurvatureOptions options;
  options.radius = absolute_radius;
  const PrincipalCurvatureField field = EstimatePrincipalCurvatures(mesh, options);
  return {field.kappa1, field.kappa2, {}, {}};
}

}  // namespace

std::vector<bool> FrozenCurvatures(const Mesh& mesh, const std::vector<int>& fixed, double absolute_radius) {
  const int n = mesh.num_vertices();
  std::vector<bool> frozen(static_cast<size_t>(n), false);
  if (fixed.empty()) return frozen;
  std::vector<bool> is_fixed(static_cast<size_t>(n), false);
  for (int v : fixed) {
    if (v >= 0 && v < n) is_fixed[static_cast<size_t>(v)] = true;
  }
  const std::vector<std::vector<int>> regions = CurvatureRegions(mesh, absolute_radius);
  for (int v = 0; v < n; ++v) {
    if (!is_fixed[static_cast<size_t>(v)]) continue;
    const CurvatureStencil stencil = BuildCurvatureStencil(mesh, v, regions[static_cast<size_t>(v)]);
    bool all = true;
    for (int u : stencil.vertices) all = all && is_fixed[static_cast<size_t>(u)];
    frozen[static_cast<size_t>(v)] = all;
  }
  return frozen;
}

double CurvatureScore(const Eigen::VectorXd& areas, const CurvatureTargets& targets,
                      const CurvatureTargets& original, const CurvatureTargets& achieved) {
  const double remaining = WeightedSquaredDistance(areas, targets, achieved);
  const double initial = WeightedSquaredDistance(areas, targets, original);
  if (initial > 0) return 1.0 - remaining / initial;
  return remaining > 0 ? -std::numeric_limits<double>::infinity() : 1.0;
}

CurvatureStatistics ComputeCurvatureStatistics(const Eigen::VectorXd& values, const Eigen::VectorXd& areas) {
  CurvatureStatistics s;
  if (values.size() == 0) return s;
  s.min = values.minCoeff();
  s.max = values.maxCoeff();
  const double total = areas.sum();
  if (total > 0) {
    s.mean = (areas.array() * values.array()).sum() / total;
    s.rms = std::sqrt((areas.array() * values.array().square()).sum() / total);
  }
  return s;
}

nlohmann::json CurvatureStatistics::ToJson() const {
  return {{"min", min}, {"max", max}, {"mean", mean}, {"rms", rms}};
}

DeformationSetup CurvatureDeformationSetup(const Mesh& mesh, const CurvatureProcessingSpec& spec,
                                           const std::vector<CurvatureTargets>& targets) {
  if (spec.layers.empty()) throw Error("curvature processing", "no target layer");
  if (targets.size() != spec.layers.size()) {
    throw Error("curvature processing", fmt::format("{} target sets for {} layers", targets.size(), spec.layers.size()));
  }
  DeformationSetup setup;
  setup.weights.conformal = spec.conformal;
  setup.weights.areal = spec.areal;
  // The preservation energy of curvature stays off: the curvature terms are the targets.
  setup.weights.curvature = 0;
  // Surface energies are invariant under rigid motions (3.6): without fixed vertices, weak soft
  // positions keep the solution from drifting.
  setup.weights.position = spec.position.value_or(spec.fixed.empty() ? 1e-3 : 0.0);
  setup.fixed = spec.fixed;
  setup.solver = spec.solver;
  setup.reinitializations = spec.reinitializations;
  // energy.curvature measures its radius in mean edge lengths; layers in one-ring radii.
  const double edge = AverageEdgeLength(mesh);
  for (size_t k = 0; k < spec.layers.size(); ++k) {
    const CurvatureLayer& layer = spec.layers[k];
    DeformationConstraint c;
    c.type = "curvature";
    c.label = fmt::format("curvature targets at scale {}", layer.radius);
    c.element_targets = targets[k].Interleaved();
    c.element_upper_targets = targets[k].InterleavedUpper();  // empty for point targets
    c.scale = edge > 0 ? AbsoluteRadius(mesh, layer.radius) / edge : 0.0;
    c.weight = layer.weight;
    setup.constraints.push_back(std::move(c));
  }
  return setup;
}

CurvatureProcessingResult ProcessCurvature(const Mesh& mesh, const CurvatureProcessingSpec& spec,
                                           const PluginRegistry& registry) {
  const auto start = std::chrono::steady_clock::now();
  if (spec.layers.empty()) throw Error("curvature processing", "no target layer");
  if (!(spec.sigma_tolerance >= 0) || !std::isfinite(spec.sigma_tolerance)) {
    throw Error("curvature processing", fmt::format("sigma_tolerance must be finite and >= 0, got {}", spec.sigma_tolerance));
  }
  if (!(spec.sigma_goal >= 0 && spec.sigma_goal <= 1)) {
    throw Error("curvature processing", fmt::format("sigma_goal must be in [0, 1], got {}", spec.sigma_goal));
  }
  if (spec.sigma_window < 1) {
    throw Error("curvature processing", fmt::format("sigma_window must be at least 1, got {}", spec.sigma_window));
  }
  CurvatureProcessingResult result;
  result.num_vertices = mesh.num_vertices();
  result.num_fixed = static_cast<int>(spec.fixed.size());
  std::vector<CurvatureTargets> targets;
  std::vector<CurvatureTargets> originals;
  std::vector<int> frozen_counts;
  for (const CurvatureLayer& layer : spec.layers) {
    originals.push_back(CurvaturesAt(mesh, AbsoluteRadius(mesh, layer.radius)));
    targets.push_back(ApplyCurvatureFilters(mesh, layer.filters, originals.back()));
    // A target where nothing can move is not an edit but a constant term: on bunny00 with its
    // base fixed, cross-scale targets on the base's interior made up a quarter of sigma's
    // denominator and 99 % of what was left after the solve.
    const std::vector<bool> frozen = FrozenCurvatures(mesh, spec.fixed, AbsoluteRadius(mesh, layer.radius));
    int count = 0;
    CurvatureTargets& t = targets.back();
    for (size_t v = 0; v < frozen.size(); ++v) {
      if (!frozen[v]) continue;
      const Eigen::Index i = static_cast<Eigen::Index>(v);
      t.kappa1[i] = originals.back().kappa1[i];
      t.kappa2[i] = originals.back().kappa2[i];
      if (t.bounded()) {
        t.kappa1_upper[i] = t.kappa1[i];
        t.kappa2_upper[i] = t.kappa2[i];
      }
      ++count;
    }
    frozen_counts.push_back(count);
  }
  // A_vi of (3.23) are the original model's barycentric areas, as in E_pc (3.12).
  const Eigen::VectorXd areas = BarycentricVertexAreas(mesh);
  // Combined (3.23) over the layers of a candidate surface.
  auto score = [&](const Mesh& candidate) {
    double remaining = 0, initial = 0;
    for (size_t k = 0; k < spec.layers.size(); ++k) {
      const CurvatureTargets achieved = CurvaturesAt(candidate, AbsoluteRadius(mesh, spec.layers[k].radius));
      remaining += WeightedSquaredDistance(areas, targets[k], achieved);
      initial += WeightedSquaredDistance(areas, targets[k], originals[k]);
    }
    return initial > 0 ? 1.0 - remaining / initial
                       : (remaining > 0 ? -std::numeric_limits<double>::infinity() : 1.0);
  };

  // The re-initialization of 3.4, run here rather than inside Deform so that it stops at
  // convergence: each round solves once with the metric energies (and the weak soft positions,
  // which only hold off rigid drift) re-initialized on the previous round's result, the
  // curvature targets unchanged; a round that does not raise sigma is discarded and ends the
  // iteration. Without this, a conflict between targets and metric can let the metric drift
  // round after round away from the targets (kappa2 -> -kappa2 on the tube of the tests with
  // k_conf = 1: 0.83
  // after one solve, -0.55 after three).
  DeformationSetup setup = CurvatureDeformationSetup(mesh, spec, targets);
  setup.reinitializations = 0;

  // Sigma after each iteration from the curvature blocks' energies. Block k's energy is
  // weight_k sum_i A_vi |kappa'_i - kappa-hat_i|^2, sigma's numerator for layer k but with the
  // barycentric areas of the solve's reference: the input's in the first solve, so there
  // 1 - E / E_input is sigma exactly; a re-initialized solve's reference has other areas (on the
  // tests' tube up to a uniform factor of about 9), so there the fraction of E_pc the solve has
  // removed is applied to the error left at its start: sigma_k = s0 + (1 - s0)(1 - E_k / E_0).
  auto curvature_error = [&](const IterationReport& report) {
    double remaining = 0;
    size_t layer = 0;  // the curvature groups come in the order of setup.constraints
    for (const auto& [name, energy] : report.block_energies) {
      if (layer < spec.layers.size() && name == setup.constraints[layer].label) {
        remaining += energy / spec.layers[layer].weight;
        ++layer;
      }
    }
    // Levenberg-Marquardt reports block energies only at its last iteration.
    return layer < spec.layers.size() ? std::numeric_limits<double>::quiet_NaN() : remaining;
  };
  double start_sigma = 0, start_error = 0;  // of the current solve's iteration 0
  const std::function<bool(const IterationReport&)> user_callback = spec.solver.callback;
  std::vector<double> trace;
  CurvatureSolveOutcome steps;  // the linear solves and time split of the current solve
  bool stalled = false;
  bool reached_goal = false;
  setup.solver.callback = [&](const IterationReport& report) {
    if (report.iteration > 0) {
      steps.linear_iterations.push_back(report.linear_iterations);
      steps.factorizations += report.factorized ? 1 : 0;
    }
    steps.evaluate_seconds += report.evaluate_seconds;
    steps.assemble_seconds += report.assemble_seconds;
    steps.factor_seconds += report.factor_seconds;
    if (user_callback && !user_callback(report)) return false;
    const double error = curvature_error(report);
    if (trace.empty()) start_error = error;
    trace.push_back(start_error > 0 ? start_sigma + (1 - start_sigma) * (1 - error / start_error) : start_sigma);
    if (spec.sigma_goal > 0 && trace.back() >= spec.sigma_goal) {
      reached_goal = true;
      return false;  // as below: this iterate is the result, "sigma_goal"
    }
    const size_t window = static_cast<size_t>(spec.sigma_window);
    // (false for NaN: no estimate, no stop)
    if (spec.sigma_tolerance > 0 && trace.size() > window &&
        trace.back() - trace[trace.size() - 1 - window] < spec.sigma_tolerance) {
      stalled = true;
      return false;  // Solve returns this iterate, "cancelled"; renamed "sigma" below
    }
    return true;
  };

  const auto solve_start = std::chrono::steady_clock::now();
  Mesh current = mesh;
  double best = -std::numeric_limits<double>::infinity();
  result.solves = 0;
  for (int round = 0; round <= spec.reinitializations; ++round) {
    trace.clear();
    steps = CurvatureSolveOutcome();
    stalled = false;
    reached_goal = false;
    start_sigma = round == 0 ? 0.0 : best;  // sigma of the input is 0 by (3.23)
    const auto round_start = std::chrono::steady_clock::now();
    DeformationResult deformation = Deform(current, setup, registry);
    if (stalled || reached_goal) {
      deformation.summary.termination = reached_goal ? "sigma_goal" : "sigma";
      deformation.summary.converged = true;
    }
    ++result.solves;
    result.iterations += deformation.total_iterations;
    Mesh candidate = mesh;
    candidate.SetPositions(deformation.positions);
    const double sigma = score(candidate);
    CurvatureSolveOutcome outcome = std::move(steps);
    outcome.iterations = deformation.total_iterations;
    outcome.sigma = sigma;
    outcome.termination = deformation.summary.termination;
    outcome.sigma_trace = trace;
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - round_start).count();
    const std::string& termination = deformation.summary.termination;
    const bool stopped = termination == "cancelled" || termination.rfind("failed", 0) == 0;
    const bool raised = round == 0 || sigma > best;
    outcome.kept = raised;
    result.rounds.push_back(std::move(outcome));
    if (!raised) break;
    const double gain = sigma - best;
    best = sigma;
    result.kept_solves = round + 1;
    result.deformation = std::move(deformation);
    current = std::move(candidate);
    if (stopped || reached_goal) break;
    // The rule on sigma: a round that barely raised it ends the re-initialization.
    if (round > 0 && spec.sigma_tolerance > 0 && gain < spec.sigma_tolerance) break;
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count();
  result.mesh = current;

  double remaining = 0, initial = 0;
  for (size_t k = 0; k < spec.layers.size(); ++k) {
    CurvatureLayerOutcome o;
    o.radius = spec.layers[k].radius;
    o.weight = spec.layers[k].weight;
    o.frozen = frozen_counts[k];
    o.original = originals[k];
    o.targets = targets[k];
    o.achieved = CurvaturesAt(result.mesh, AbsoluteRadius(mesh, o.radius));
    o.sigma = CurvatureScore(areas, o.targets, o.original, o.achieved);
    remaining += WeightedSquaredDistance(areas, o.targets, o.achieved);
    initial += WeightedSquaredDistance(areas, o.targets, o.original);
    o.original1 = ComputeCurvatureStatistics(o.original.kappa1, areas);
    o.original2 = ComputeCurvatureStatistics(o.original.kappa2, areas);
    // For intervals, "the target" is the point of each interval nearest the original: what the
    // solve has to move the surface to, and for a one-sided bound clamp the plain clamp's target.
    const CurvatureTargets effective = o.targets.NearestTo(o.original);
    o.target1 = ComputeCurvatureStatistics(effective.kappa1, areas);
    o.target2 = ComputeCurvatureStatistics(effective.kappa2, areas);
    if (o.targets.bounded()) {
      o.lower1 = ComputeCurvatureStatistics(o.targets.kappa1, areas);
      o.lower2 = ComputeCurvatureStatistics(o.targets.kappa2, areas);
      o.upper1 = ComputeCurvatureStatistics(o.targets.kappa1_upper, areas);
      o.upper2 = ComputeCurvatureStatistics(o.targets.kappa2_upper, areas);
    }
    o.achieved1 = ComputeCurvatureStatistics(o.achieved.kappa1, areas);
    o.achieved2 = ComputeCurvatureStatistics(o.achieved.kappa2, areas);
    const Eigen::VectorXd error = o.targets.SquaredDistance(o.achieved).sqrt().matrix();
    o.error = ComputeCurvatureStatistics(error, areas);
    result.layers.push_back(std::move(o));
  }
  result.sigma = initial > 0 ? 1.0 - remaining / initial
                             : (remaining > 0 ? -std::numeric_limits<double>::infinity() : 1.0);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::json CurvatureProcessingResult::ToJson() const {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json json;
  json["sigma"] = number(sigma);
  json["iterations"] = iterations;
  json["seconds"] = seconds;
  json["solve_seconds"] = solve_seconds;
  json["solves"] = solves;
  json["kept_solves"] = kept_solves;
  json["converged"] = deformation.summary.converged;
  json["termination"] = deformation.summary.termination;
  json["final_cost"] = deformation.summary.final_cost;
  json["vertices"] = num_vertices;
  json["fixed"] = num_fixed;
  json["rounds"] = nlohmann::json::array();
  for (const CurvatureSolveOutcome& r : rounds) {
    nlohmann::json trace = nlohmann::json::array();
    for (double v : r.sigma_trace) trace.push_back(number(v));
    json["rounds"].push_back({{"iterations", r.iterations},
                              {"sigma", number(r.sigma)},
                              {"seconds", r.seconds},
                              {"kept", r.kept},
                              {"termination", r.termination},
                              {"sigma_trace", trace},
                              {"linear_iterations", r.linear_iterations},
                              {"factorizations", r.factorizations},
                              {"evaluate_seconds", r.evaluate_seconds},
                              {"assemble_seconds", r.assemble_seconds},
                              {"factor_seconds", r.factor_seconds}});
  }
  json["layers"] = nlohmann::json::array();
  for (const CurvatureLayerOutcome& o : layers) {
    nlohmann::json layer = {{"radius", o.radius},
                            {"weight", o.weight},
                            {"sigma", number(o.sigma)},
                            {"frozen", o.frozen},
                            {"original", {{"kappa1", o.original1.ToJson()}, {"kappa2", o.original2.ToJson()}}},
                            {"target", {{"kappa1", o.target1.ToJson()}, {"kappa2", o.target2.ToJson()}}},
                            {"achieved", {{"kappa1", o.achieved1.ToJson()}, {"kappa2", o.achieved2.ToJson()}}},
                            {"error", o.error.ToJson()}};
    if (o.targets.bounded()) {
      layer["target_lower"] = {{"kappa1", o.lower1.ToJson()}, {"kappa2", o.lower2.ToJson()}};
      layer["target_upper"] = {{"kappa1", o.upper1.ToJson()}, {"kappa2", o.upper2.ToJson()}};
    }
    json["layers"].push_back(std::move(layer));
  }
  return json;
}

}  // namespace formwork
