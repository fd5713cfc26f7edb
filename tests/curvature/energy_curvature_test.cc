// SPDX-License-Identifier: MIT
// energy.curvature (thesis eq. 3.12), loaded from the build tree's plugin folder: descriptor,
// the value against eq. (3.12) and given targets, zero at the identity, invariance under rigid
// motions and uniform scaling, robustness, and the A.1.2 Jacobians against central differences
// (Ceres' GradientChecker) at generic points (case 1), umbilic points (case 3) and cylindric
// points (case 2).
#include <ceres/crs_matrix.h>
#include <ceres/gradient_checker.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "formwork/curvature_tensor.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace {

const EnergyBlockDescriptor& Curvature() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const EnergyBlockDescriptor* descriptor = registry.FindEnergyBlock("energy.curvature");
  if (!descriptor) {
    ADD_FAILURE() << "energy.curvature not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  return *descriptor;
}

std::unique_ptr<EnergyBlock> MakeBlock(const ParameterValues& given = {}) {
  const EnergyBlockDescriptor& descriptor = Curvature();
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, given));
}

Positions RandomDisplacement(int rows, double amplitude, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Positions d(rows, 3);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < 3; ++k) d(i, k) = uniform(generator);
  }
  return d;
}

Mesh Perturbed(Mesh mesh, double fraction_of_edge, unsigned seed) {
  const double edge = AverageEdgeLength(mesh);
  mesh.SetPositions(mesh.positions() +
                    RandomDisplacement(mesh.num_vertices(), fraction_of_edge * edge, seed));
  return mesh;
}

struct Evaluation {
  double energy = 0;  // sum of squared residuals = k E_pc
  int blocks = 0;
  bool finite = true;
};

Evaluation Evaluate(const Mesh& reference, Positions deformed, const ParameterValues& given = {},
                    const Eigen::VectorXd* targets = nullptr,
                    const Eigen::VectorXd* vertex_weights = nullptr, bool with_jacobian = false) {
  ceres::Problem problem;
  EnergyContext context;
  context.reference = &reference;
  context.positions = deformed.data();
  context.vertex_weights = vertex_weights;
  context.selection.targets_per_element = targets;
  Evaluation result;
  result.blocks = MakeBlock(given)->AddResiduals(context, &problem);
  EXPECT_EQ(result.blocks, problem.NumResidualBlocks());
  if (problem.NumResidualBlocks() == 0) return result;
  double cost = 0;  // ceres reports 1/2 sum |r|^2
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  EXPECT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr,
                               with_jacobian ? &jacobian : nullptr));
  result.energy = 2 * cost;
  for (double r : residuals) result.finite = result.finite && std::isfinite(r);
  for (double j : jacobian.values) result.finite = result.finite && std::isfinite(j);
  return result;
}

// Eq. (3.12) assembled here from the per-vertex curvature estimates of both meshes.
double Equation312(const Mesh& reference, const Positions& deformed, double radius = 0) {
  Mesh moved = reference;
  moved.SetPositions(deformed);
  CurvatureOptions options;
  options.radius = radius;
  const PrincipalCurvatureField rest = EstimatePrincipalCurvatures(reference, options);
  // The deformed mesh's regions must be the reference's (B is fixed on the reference): with a
  // radius they could differ, so this helper is used at the barycentric scale only.
  const PrincipalCurvatureField now = EstimatePrincipalCurvatures(moved, options);
  const Eigen::VectorXd areas = BarycentricVertexAreas(reference);
  double energy = 0;
  for (int v = 0; v < reference.num_vertices(); ++v) {
    energy += areas[v] * (std::pow(now.kappa1[v] - rest.kappa1[v], 2) +
                          std::pow(now.kappa2[v] - rest.kappa2[v], 2));
  }
  return energy;
}

// Jacobian check of one residual block through Ceres' GradientChecker. GradientChecker's own
// maximum_relative_error is per entry, |a - n| / max(|a|, |n|), which is meaningless for
// entries that are zero up to rounding; the asserted measure is the normwise error of each
// residual's gradient row, and entries above 1e-3 of their row's norm are also checked one by one.
struct Check {
  double row_error[2] = {0, 0};  // |a - n| / max(|a|, |n|) over the row's full gradient
  double entry_error = 0;        // worst per-entry relative error of significant entries
  double checker_error = 0;      // GradientChecker's maximum_relative_error
  bool evaluated = false;
};

Check ProbeBlock(const ceres::CostFunction* cost, const std::vector<double*>& blocks,
                 double initial_step = 1e-6) {
  // GradientChecker differentiates by Ridders' extrapolation (Ceres 2.1), starting from a step
  // of ridders_relative_initial_step_size |x|. The default 1e-2 is a tenth of an edge here: on a
  // roughly deformed stencil the eigenvalues vary too fast over such a step (near-crossings
  // of a tangent and the normal eigenvalue) and the extrapolation stops on a wrong estimate,
  // although plain central differences at 1e-7 agree with the analytic Jacobian. Start at 1e-6.
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = initial_step;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(cost, no_manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  std::vector<const double*> parameters(blocks.begin(), blocks.end());
  checker.Probe(parameters.data(), 1e-6, &results);
  Check check;
  check.evaluated = results.return_value || !results.jacobians.empty();
  check.checker_error = results.maximum_relative_error;
  for (int row = 0; row < 2; ++row) {
    double difference = 0, analytic = 0, numeric = 0;
    for (size_t k = 0; k < results.jacobians.size(); ++k) {
      difference += (results.jacobians[k].row(row) - results.numeric_jacobians[k].row(row))
                        .squaredNorm();
      analytic += results.jacobians[k].row(row).squaredNorm();
      numeric += results.numeric_jacobians[k].row(row).squaredNorm();
    }
    const double magnitude = std::sqrt(std::max(analytic, numeric));
    check.row_error[row] = magnitude > 0 ? std::sqrt(difference) / magnitude : std::sqrt(difference);
    for (size_t k = 0; k < results.jacobians.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        const double a = results.jacobians[k](row, c), n = results.numeric_jacobians[k](row, c);
        const double m = std::max(std::abs(a), std::abs(n));
        if (m >= 1e-3 * magnitude && m > 0) {
          check.entry_error = std::max(check.entry_error, std::abs(a - n) / m);
        }
      }
    }
  }
  return check;
}

struct Blocks {
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> ids;
};

// Adds the energy's residuals over `positions` (kept alive by the caller) to a fresh problem.
std::unique_ptr<Blocks> AddBlocks(const Mesh& reference, Positions* positions,
                                  const ParameterValues& given = {}) {
  auto blocks = std::make_unique<Blocks>();
  EnergyContext context;
  context.reference = &reference;
  context.positions = positions->data();
  MakeBlock(given)->AddResiduals(context, &blocks->problem);
  blocks->problem.GetResidualBlocks(&blocks->ids);
  return blocks;
}

std::vector<double*> ParametersOf(const ceres::Problem& problem, ceres::ResidualBlockId id) {
  std::vector<double*> parameters;
  problem.GetParameterBlocksForResidualBlock(id, &parameters);
  return parameters;
}

// The case of A.1.2 a residual block evaluates in, recomputed from its parameters.
CurvaturePoint PointOf(const Mesh& reference, const Positions& positions, int vertex) {
  const CurvatureStencil stencil = BuildCurvatureStencil(reference, vertex, {vertex});
  std::vector<const double*> pointers;
  for (int g : stencil.vertices) pointers.push_back(positions.data() + 3 * g);
  CurvatureTensorValue value;
  EvaluateCurvatureTensor(stencil, pointers.data(), false, &value);
  return SelectPrincipalCurvatures(value.tensor, value.normal).point;
}

TEST(EnergyCurvature, DescriptorDeclaresParameters) {
  const EnergyBlockDescriptor& descriptor = Curvature();
  EXPECT_EQ(descriptor.id, "energy.curvature");
  EXPECT_FALSE(descriptor.label.empty());
  EXPECT_NE(descriptor.description.find("3.12"), std::string::npos);
  EXPECT_NE(descriptor.description.find("3.13"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 4u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(std::get<double>(descriptor.parameters[0].default_value), 1.0);
  EXPECT_EQ(*descriptor.parameters[0].minimum, 0.0);
  EXPECT_EQ(descriptor.parameters[1].name, "scale");
  EXPECT_EQ(std::get<double>(descriptor.parameters[1].default_value), 0.0);
  EXPECT_EQ(*descriptor.parameters[1].minimum, 0.0);
  EXPECT_EQ(descriptor.parameters[2].name, "umbilic_derivative");
  EXPECT_EQ(std::get<std::string>(descriptor.parameters[2].default_value), "tangent_average");
  EXPECT_EQ(descriptor.parameters[3].name, "cylindric_derivative");
  EXPECT_EQ(std::get<std::string>(descriptor.parameters[3].default_value), "trace");
  for (const ParameterSpec& spec : descriptor.parameters) EXPECT_FALSE(spec.tooltip.empty());
  EXPECT_THROW(ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", -1.0}}), Error);
  EXPECT_THROW(ResolveParameters(descriptor.id, descriptor.parameters, {{"scale", -0.5}}), Error);
  EXPECT_THROW(MakeBlock({{"umbilic_derivative", std::string("median")}}), Error);
  EXPECT_NO_THROW(MakeBlock({{"umbilic_derivative", std::string("mean_curvature")}}));
  EXPECT_THROW(MakeBlock({{"cylindric_derivative", std::string("exact")}}), Error);
  EXPECT_NO_THROW(MakeBlock({{"cylindric_derivative", std::string("rotated_vector")}}));
}

TEST(EnergyCurvature, ZeroAtTheIdentity) {
  const Mesh torus = Perturbed(MakeTorus(1.0, 0.4, 24, 12), 0.1, 1);
  const Mesh cylinder = MakeCylinder(1.0, 1.0, 6, 24);
  const Mesh sphere = MakeIcosphere(0.5, 3);
  for (const Mesh* mesh : {&torus, &cylinder, &sphere}) {
    for (double scale : {0.0, 2.5}) {
      const Evaluation e = Evaluate(*mesh, mesh->positions(), {{"scale", scale}});
      EXPECT_EQ(e.blocks, mesh->num_vertices());
      EXPECT_EQ(e.energy, 0.0) << "scale " << scale;
    }
  }
}

TEST(EnergyCurvature, MatchesEquation312) {
  const Mesh reference = Perturbed(MakeTorus(1.0, 0.4, 24, 12), 0.05, 2);
  const Positions deformed = reference.positions() +
                             RandomDisplacement(reference.num_vertices(), 0.03, 3);
  const double expected = Equation312(reference, deformed);
  const double weight = 0.3;
  const Evaluation e = Evaluate(reference, deformed, {{"weight", weight}});
  std::printf("torus: E_pc = %.6e (eq. 3.12 recomputed: %.6e)\n", e.energy / weight, expected);
  EXPECT_GT(expected, 0);
  EXPECT_NEAR(e.energy, weight * expected, 1e-12 * weight * expected);
  // Per-vertex weights multiply each vertex's term: all 2 doubles the energy.
  const Eigen::VectorXd twos = Eigen::VectorXd::Constant(reference.num_vertices(), 2.0);
  EXPECT_NEAR(Evaluate(reference, deformed, {{"weight", weight}}, nullptr, &twos).energy,
              2 * weight * expected, 1e-12 * weight * expected);
  EXPECT_EQ(Evaluate(reference, deformed, {{"weight", 0.0}}).blocks, 0) << "zero weight adds nothing";
}

TEST(EnergyCurvature, GivenTargetsReplaceTheReferenceCurvatures) {
  const Mesh sphere = MakeIcosphere(0.5, 3);
  const PrincipalCurvatureField rest = EstimatePrincipalCurvatures(sphere);
  Eigen::VectorXd targets(2 * sphere.num_vertices());
  const double d1 = 0.5, d2 = -0.25;
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    targets[2 * v] = rest.kappa1[v] + d1;
    targets[2 * v + 1] = rest.kappa2[v] + d2;
  }
  // At the identity every residual is sqrt(A_v) (-d1, -d2): E = A_M (d1^2 + d2^2).
  const double expected = SurfaceArea(sphere) * (d1 * d1 + d2 * d2);
  const Evaluation e = Evaluate(sphere, sphere.positions(), {}, &targets);
  EXPECT_NEAR(e.energy, expected, 1e-12 * expected);
  const Eigen::VectorXd wrong(sphere.num_vertices());
  EXPECT_THROW(Evaluate(sphere, sphere.positions(), {}, &wrong), Error);
}

TEST(EnergyCurvature, InvariantUnderRigidMotionAndUniformScaling) {
  const Mesh reference = Perturbed(MakeTorus(1.0, 0.4, 24, 12), 0.05, 4);
  const Positions deformed = reference.positions() +
                             RandomDisplacement(reference.num_vertices(), 0.03, 5);
  for (double scale : {0.0, 2.0}) {
    const ParameterValues given{{"scale", scale}};
    const double energy = Evaluate(reference, deformed, given).energy;
    ASSERT_GT(energy, 0);
    // Rigid motion of the deformed mesh.
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    const Eigen::RowVector3d translation(3, -1, 2);
    const Positions moved = (deformed * rotation.transpose()).rowwise() + translation;
    const double rigid = Evaluate(reference, moved, given).energy;
    // Uniform scaling of both meshes: A_v ~ s^2 and (kappa' - kappa)^2 ~ s^-2.
    double scaled_energy[2];
    int k = 0;
    for (double s : {1e-3, 1e3}) {
      Mesh scaled = reference;
      scaled.SetPositions(reference.positions() * s);
      scaled_energy[k++] = Evaluate(scaled, deformed * s, given).energy;
    }
    std::printf("scale %.1f: E %.10e, rigidly moved %.10e, scaled 1e-3 %.10e, 1e3 %.10e\n", scale,
                energy, rigid, scaled_energy[0], scaled_energy[1]);
    EXPECT_NEAR(rigid, energy, 1e-9 * energy);
    EXPECT_NEAR(scaled_energy[0], energy, 1e-9 * energy);
    EXPECT_NEAR(scaled_energy[1], energy, 1e-9 * energy);
  }
}

TEST(EnergyCurvature, BoundaryAndIsolatedVerticesStayFinite) {
  Mesh grid = MakePlaneGrid(1.0, 1.0, 5, 5);
  Positions p = grid.positions();
  Positions with_isolated(p.rows() + 1, 3);
  with_isolated << p, Eigen::RowVector3d(4, 4, 4);
  const Mesh mesh = Mesh::FromArrays(with_isolated, grid.faces());
  Positions deformed = with_isolated + RandomDisplacement(mesh.num_vertices(), 0.05, 6);
  for (double scale : {0.0, 1.5}) {
    const Evaluation e = Evaluate(mesh, deformed, {{"scale", scale}}, nullptr, nullptr, true);
    EXPECT_EQ(e.blocks, mesh.num_vertices() - 1) << "the isolated vertex has no area, no term";
    EXPECT_TRUE(e.finite);
    EXPECT_GT(e.energy, 0);
    EXPECT_TRUE(std::isfinite(e.energy));
    // A flat reference deformed into itself: zero, and the flat (umbilic) case has finite
    // derivatives.
    const Evaluation flat = Evaluate(mesh, with_isolated, {{"scale", scale}}, nullptr, nullptr, true);
    EXPECT_TRUE(flat.finite);
    EXPECT_EQ(flat.energy, 0);
  }
}

TEST(EnergyCurvature, RejectsIncompleteContext) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  Positions positions = grid.positions();
  ceres::Problem problem;
  auto block = MakeBlock();
  EXPECT_THROW(block->AddResiduals(EnergyContext{nullptr, positions.data()}, &problem), Error);
  EXPECT_THROW(block->AddResiduals(EnergyContext{&grid, nullptr}, &problem), Error);
  EXPECT_THROW(block->AddResiduals(EnergyContext{&grid, positions.data()}, nullptr), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

TEST(EnergyCurvature, ResidualsDependOnTheOneRingOnly) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  Positions positions = sphere.positions();
  auto blocks = AddBlocks(sphere, &positions);
  ASSERT_EQ(static_cast<int>(blocks->ids.size()), sphere.num_vertices());
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    const std::vector<double*> parameters = ParametersOf(blocks->problem, blocks->ids[v]);
    std::set<double*> unique(parameters.begin(), parameters.end());
    EXPECT_EQ(unique.size(), parameters.size()) << "no repeated parameter block";
    std::set<double*> ring{positions.data() + 3 * v};
    for (const auto w : sphere.om().vv_range(sphere.om().vertex_handle(v))) {
      ring.insert(positions.data() + 3 * w.idx());
    }
    EXPECT_EQ(unique, ring) << v;
  }
}

// Case 1 of A.1.2 on a randomly perturbed torus deformed randomly: every block, every vertex.
TEST(EnergyCurvature, JacobianMatchesFiniteDifferencesAtGenericPoints) {
  const Mesh reference = Perturbed(MakeTorus(1.0, 0.4, 18, 10), 0.1, 7);
  for (double scale : {0.0, 2.0}) {
    Positions deformed = reference.positions() +
                         RandomDisplacement(reference.num_vertices(), 0.2 * AverageEdgeLength(reference), 8);
    auto blocks = AddBlocks(reference, &deformed, {{"weight", 0.7}, {"scale", scale}});
    double worst_row = 0, worst_entry = 0, worst_checker = 0;
    int generic = 0, other = 0;
    for (size_t i = 0; i < blocks->ids.size(); ++i) {
      const ceres::CostFunction* cost = blocks->problem.GetCostFunctionForResidualBlock(blocks->ids[i]);
      const Check check = ProbeBlock(cost, ParametersOf(blocks->problem, blocks->ids[i]));
      ASSERT_TRUE(check.evaluated);
      worst_row = std::max({worst_row, check.row_error[0], check.row_error[1]});
      worst_entry = std::max(worst_entry, check.entry_error);
      worst_checker = std::max(worst_checker, check.checker_error);
      if (scale == 0) {
        (PointOf(reference, deformed, static_cast<int>(i)) == CurvaturePoint::kGeneric ? generic
                                                                                       : other)++;
      }
    }
    std::printf("generic points, scale %.0f, %zu blocks (case 1 at scale 0: %d of them): worst "
                "normwise row error %.2e, worst significant-entry error %.2e, GradientChecker "
                "max per-entry %.2e\n",
                scale, blocks->ids.size(), generic, worst_row, worst_entry, worst_checker);
    EXPECT_LE(worst_row, 1e-6);
    EXPECT_LE(worst_entry, 1e-6);
    if (scale == 0) EXPECT_EQ(other, 0) << "a random deformation has no degenerate tensors";
  }
}

// Case 3 of A.1.2: the 12 valence-5 vertices of an icosphere are exact discrete umbilics (the
// tensor is 5-fold symmetric), evaluated at the identity.
TEST(EnergyCurvature, JacobianAtUmbilicPoints) {
  const Mesh sphere = MakeIcosphere(0.5, 3);
  Positions positions = sphere.positions();
  std::vector<int> umbilics;
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    if (sphere.om().valence(sphere.om().vertex_handle(v)) == 5) umbilics.push_back(v);
  }
  ASSERT_EQ(umbilics.size(), 12u);
  for (int v : umbilics) ASSERT_EQ(PointOf(sphere, positions, v), CurvaturePoint::kUmbilic) << v;
  for (const char* mode : {"tangent_average", "mean_curvature"}) {
    auto blocks = AddBlocks(sphere, &positions, {{"umbilic_derivative", std::string(mode)}});
    double worst = 0;
    for (int v : umbilics) {
      const Check check = ProbeBlock(blocks->problem.GetCostFunctionForResidualBlock(blocks->ids[v]),
                                     ParametersOf(blocks->problem, blocks->ids[v]));
      worst = std::max({worst, check.row_error[0], check.row_error[1]});
    }
    std::printf("umbilic points (icosphere valence 5), %s: worst normwise row error %.2e\n", mode,
                worst);
    if (std::string(mode) == "tangent_average") {
      // Symmetric differences across the umbilic measure the average of the two one-sided
      // derivatives, which is this mode's value (measured: 1.9e-7).
      EXPECT_LE(worst, 1e-6);
    } else {
      // dH of eq. (A.6) also carries half the normal eigenvalue's derivative, which A.5
      // assumes to be zero (measured: 1.4e-2 at 642 vertices).
      EXPECT_LE(worst, 3e-2);
      EXPECT_GT(worst, 1e-4) << "the printed approximation differs from the average";
    }
  }
}

// Case 2 of A.1.2: interior vertices of a cylinder, where the tensor is exactly c a a^T (only the
// axial edges have a dihedral angle), evaluated at the identity.
TEST(EnergyCurvature, JacobianAtCylindricPoints) {
  const Mesh cylinder = MakeCylinder(1.0, 1.2, 12, 48);
  for (const char* mode : {"trace", "rotated_vector"}) {
    Positions positions = cylinder.positions();
    auto blocks = AddBlocks(cylinder, &positions, {{"cylindric_derivative", std::string(mode)}});
    double worst_kappa1 = 0, worst_kappa2 = 0;
    int checked = 0;
    for (int v = 0; v < cylinder.num_vertices(); ++v) {
      if (cylinder.om().is_boundary(cylinder.om().vertex_handle(v))) continue;
      ASSERT_EQ(PointOf(cylinder, positions, v), CurvaturePoint::kCylindric) << v;
      const Check check = ProbeBlock(blocks->problem.GetCostFunctionForResidualBlock(blocks->ids[v]),
                                     ParametersOf(blocks->problem, blocks->ids[v]));
      worst_kappa1 = std::max(worst_kappa1, check.row_error[0]);
      worst_kappa2 = std::max(worst_kappa2, check.row_error[1]);
      ++checked;
    }
    std::printf("cylindric points (%s), %d interior vertices: worst normwise error d kappa1 %.2e "
                "(A.4), d kappa2 %.2e\n",
                mode, checked, worst_kappa1, worst_kappa2);
    EXPECT_GT(checked, 400);
    // The non-vanishing curvature's eigenvalue is simple: A.4 is exact.
    EXPECT_LE(worst_kappa1, 1e-6);
    if (std::string(mode) == "trace") {
      // The trace (A.5) adds the normal eigenvalue's derivative (measured: 4.3e-3 relative to
      // the gradient's norm at 48 segments).
      EXPECT_LE(worst_kappa2, 1e-2);
    } else {
      // The Rayleigh quotient's own derivative; differences across the double eigenvalue see
      // its split (measured: 1.4e-4).
      EXPECT_LE(worst_kappa2, 1e-3);
    }
  }
}

// The derivatives drive a solver: Levenberg-Marquardt on the curvature energy alone recovers a
// noisy torus's curvatures (one vertex fixed against drift).
TEST(EnergyCurvature, LevenbergMarquardtRestoresCurvatures) {
  const Mesh reference = MakeTorus(1.0, 0.4, 24, 12);
  Positions deformed = reference.positions() +
                       RandomDisplacement(reference.num_vertices(), 0.05 * AverageEdgeLength(reference), 9);
  const double initial = Evaluate(reference, deformed).energy;
  auto blocks = AddBlocks(reference, &deformed);
  blocks->problem.SetParameterBlockConstant(deformed.data());
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.num_threads = 2;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &blocks->problem, &summary);
  const double final_energy = Evaluate(reference, deformed).energy;
  std::printf("LM on E_pc: %.4e -> %.4e in %d iterations (%s), %.2f s\n", initial, final_energy,
              static_cast<int>(summary.iterations.size()), summary.message.c_str(),
              summary.total_time_in_seconds);
  EXPECT_TRUE(deformed.allFinite());
  EXPECT_LT(final_energy, 1e-8 * initial);
}

// Interval targets [lower, upper] (a clamp used as a bound, 3.6): per vertex and curvature,
// below, inside or above its interval at the deformed positions, with margins of 0.2 / length
// so that the probes stay away from the ends where the residual's derivative jumps.
struct IntervalTargets {
  Eigen::VectorXd lower, upper;
  int below = 0, inside = 0, above = 0;  // counts over both curvatures
};

IntervalTargets IntervalsAround(const Mesh& reference, const Positions& deformed) {
  Mesh moved = reference;
  moved.SetPositions(deformed);
  const PrincipalCurvatureField now = EstimatePrincipalCurvatures(moved);
  const int n = reference.num_vertices();
  IntervalTargets t;
  t.lower.resize(2 * n);
  t.upper.resize(2 * n);
  for (int v = 0; v < n; ++v) {
    const double kappa[2] = {now.kappa1[v], now.kappa2[v]};
    for (int j = 0; j < 2; ++j) {
      const int k = 2 * v + j;
      switch ((v + j) % 3) {
        case 0:  // kappa below the interval: residual kappa - lower
          t.lower[k] = kappa[j] + 0.2;
          t.upper[k] = kappa[j] + 0.7;
          ++t.below;
          break;
        case 1:  // inside: zero residual, zero derivative
          t.lower[k] = kappa[j] - 0.2;
          t.upper[k] = kappa[j] + 0.2;
          ++t.inside;
          break;
        default:  // above: residual kappa - upper
          t.lower[k] = kappa[j] - 0.9;
          t.upper[k] = kappa[j] - 0.2;
          ++t.above;
      }
    }
  }
  return t;
}

std::unique_ptr<Blocks> AddIntervalBlocks(const Mesh& reference, Positions* positions, const IntervalTargets& t,
                                          const ParameterValues& given = {}) {
  auto blocks = std::make_unique<Blocks>();
  EnergyContext context;
  context.reference = &reference;
  context.positions = positions->data();
  context.selection.targets_per_element = &t.lower;
  context.selection.upper_targets_per_element = &t.upper;
  MakeBlock(given)->AddResiduals(context, &blocks->problem);
  blocks->problem.GetResidualBlocks(&blocks->ids);
  return blocks;
}

TEST(EnergyCurvature, IntervalTargetsCostTheDistanceToTheInterval) {
  const Mesh reference = Perturbed(MakeTorus(1.0, 0.4, 18, 10), 0.05, 11);
  Positions deformed = reference.positions() + RandomDisplacement(reference.num_vertices(), 0.03, 12);
  const IntervalTargets t = IntervalsAround(reference, deformed);
  const Eigen::VectorXd areas = BarycentricVertexAreas(reference);
  // Below or above by 0.2 each: E = sum over those of A_v 0.2^2.
  double expected = 0;
  for (int v = 0; v < reference.num_vertices(); ++v) {
    for (int j = 0; j < 2; ++j) expected += (v + j) % 3 == 1 ? 0.0 : areas[v] * 0.04;
  }
  auto blocks = AddIntervalBlocks(reference, &deformed, t, {{"weight", 0.5}});
  double cost = 0;
  std::vector<double> residuals;
  ASSERT_TRUE(blocks->problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, nullptr));
  std::printf("interval targets: E = %.10e, expected %.10e (%d below, %d inside, %d above)\n", 2 * cost / 0.5,
              expected, t.below, t.inside, t.above);
  EXPECT_NEAR(2 * cost, 0.5 * expected, 1e-9 * expected);
  for (int v = 0; v < reference.num_vertices(); ++v) {
    for (int j = 0; j < 2; ++j) {
      const double r = residuals[2 * v + j] / std::sqrt(0.5 * areas[v]);
      const double want = (v + j) % 3 == 0 ? -0.2 : (v + j) % 3 == 1 ? 0.0 : 0.2;
      EXPECT_NEAR(r, want, 1e-9) << v << " " << j;
    }
  }
  // Zero-width intervals are the point targets, to the last bit.
  const Eigen::VectorXd points = t.lower;
  const Evaluation with_points = Evaluate(reference, deformed, {}, &points);
  Positions same = deformed;
  IntervalTargets zero_width = t;
  zero_width.upper = t.lower;
  auto zero = AddIntervalBlocks(reference, &same, zero_width);
  double zero_cost = 0;
  ASSERT_TRUE(zero->problem.Evaluate(ceres::Problem::EvaluateOptions(), &zero_cost, nullptr, nullptr, nullptr));
  EXPECT_EQ(2 * zero_cost, with_points.energy);
  // Bad input: one line naming the vertex; a wrong size.
  IntervalTargets crossed = t;
  crossed.upper[7] = crossed.lower[7] - 1.0;
  try {
    AddIntervalBlocks(reference, &same, crossed);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3: upper target of kappa2"), std::string::npos) << e.what();
  }
  IntervalTargets short_upper = t;
  short_upper.upper.conservativeResize(t.upper.size() - 2);
  EXPECT_THROW(AddIntervalBlocks(reference, &same, short_upper), Error);
}

// The interval residual's Jacobian against central differences (GradientChecker), below, inside
// (zero) and above the interval, at generic points of a randomly deformed torus.
TEST(EnergyCurvature, IntervalJacobianMatchesFiniteDifferences) {
  const Mesh reference = Perturbed(MakeTorus(1.0, 0.4, 18, 10), 0.1, 7);
  Positions deformed = reference.positions() +
                       RandomDisplacement(reference.num_vertices(), 0.2 * AverageEdgeLength(reference), 8);
  const IntervalTargets t = IntervalsAround(reference, deformed);
  auto blocks = AddIntervalBlocks(reference, &deformed, t, {{"weight", 0.7}});
  ASSERT_EQ(static_cast<int>(blocks->ids.size()), reference.num_vertices());
  double worst[3] = {0, 0, 0};   // normwise row error: below, inside, above
  double inside_norm = 0;        // the largest analytic or numeric gradient inside
  for (size_t i = 0; i < blocks->ids.size(); ++i) {
    const ceres::CostFunction* cost = blocks->problem.GetCostFunctionForResidualBlock(blocks->ids[i]);
    const std::vector<double*> parameters = ParametersOf(blocks->problem, blocks->ids[i]);
    const Check check = ProbeBlock(cost, parameters);
    ASSERT_TRUE(check.evaluated);
    for (int j = 0; j < 2; ++j) {
      const int where = static_cast<int>((i + j) % 3);
      worst[where] = std::max(worst[where], check.row_error[j]);
    }
    // Inside, both Jacobians are zero: the check above sees 0 / 0; measure the numbers.
    std::vector<const double*> p(parameters.begin(), parameters.end());
    ceres::GradientChecker::ProbeResults results;
    ceres::NumericDiffOptions options;
    options.ridders_relative_initial_step_size = 1e-6;
    const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
    ceres::GradientChecker checker(cost, no_manifolds, options);
    checker.Probe(p.data(), 1e-6, &results);
    for (int j = 0; j < 2; ++j) {
      if ((i + j) % 3 != 1) continue;
      for (size_t k = 0; k < results.jacobians.size(); ++k) {
        inside_norm = std::max({inside_norm, results.jacobians[k].row(j).norm(),
                                results.numeric_jacobians[k].row(j).norm()});
      }
    }
  }
  std::printf("interval targets, %zu blocks: worst normwise row error below %.2e, inside %.2e, above %.2e; "
              "largest gradient inside %.2e\n",
              blocks->ids.size(), worst[0], worst[1], worst[2], inside_norm);
  EXPECT_LE(worst[0], 1e-6);
  EXPECT_LE(worst[2], 1e-6);
  EXPECT_EQ(worst[1], 0.0);
  EXPECT_EQ(inside_norm, 0.0);
}

}  // namespace
}  // namespace formwork
