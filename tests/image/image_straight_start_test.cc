// SPDX-License-Identifier: MIT
// The straight-line start of image deformation (image_straight_start.h): its face residuals are
// the conformal and areal energies to second order (checked against the energy plugins by
// finite differences), its normal equations minimize its energy (finite-difference gradient
// zero at the solution), it straightens chains and holds hard pins, it never returns a start
// that folds a face, and DeformImage from it reaches the same minimum as from the rest shape.
// Also the planar deformation's own contracts: no minimizer returns a folded triangle, and the
// image file's solver entry.
#include "formwork/image_straight_start.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formwork/deformation.h"
#include "formwork/energy_problem.h"
#include "formwork/error.h"
#include "formwork/image_deformation.h"
#include "formwork/image_mesh.h"
#include "build_tree_plugins.h"
#include "image_test_support.h"

namespace formwork {
namespace {

const PluginRegistry& Plugins() { return testing::BuildTreePlugins(); }

std::unique_ptr<EnergyBlock> Block(const std::string& id, double weight) {
  return testing::MakeBuildTreeEnergyBlock(id, {{"weight", weight}});
}

// A 200 x 150 photo's triangulation with one arc (bulging 12 px) as a curve.
ImageMesh ArcMesh(double bulge = 12.0) {
  std::vector<Eigen::Vector2d> arc;
  for (int i = 0; i <= 8; ++i) {
    const double x = 30 + 140.0 * i / 8, t = (x - 100) / 70;
    arc.emplace_back(x, 75 - bulge * (1 - t * t));
  }
  ImageMeshOptions options;
  options.max_edge_px = 14;
  return TriangulateImage(200, 150, {{arc, false}}, {}, options);
}

DeformationSetup PlanarSetup(double conformal, double areal, double position) {
  DeformationSetup setup;
  setup.planar = true;
  setup.weights.conformal = conformal;
  setup.weights.areal = areal;
  setup.weights.position = position;
  return setup;
}

std::vector<Eigen::Vector2d> ChainPoints(const Positions& p, const std::vector<int>& chain) {
  std::vector<Eigen::Vector2d> points;
  for (int v : chain) points.emplace_back(p(v, 0), p(v, 1));
  return points;
}

double MinAreaRatio(const Mesh& mesh, const Positions& p) {
  const Positions rest = mesh.positions();
  const FaceIndices faces = mesh.faces();  // a copy per call: taken once, not per face
  double worst = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    auto area = [&](const Positions& q) {
      const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
      return (q(b, 0) - q(a, 0)) * (q(c, 1) - q(a, 1)) - (q(c, 0) - q(a, 0)) * (q(b, 1) - q(a, 1));
    };
    worst = std::min(worst, area(p) / area(rest));
  }
  return worst;
}

// E(rest + eps u) - E(rest) of the real conformal (incircle form) and areal energies against the
// model's energy at eps u: they agree to O(eps^3), so the ratio goes to 1 linearly in eps.
TEST(StraightLineModel, FaceResidualsAreTheConformalAndArealEnergiesToSecondOrder) {
  const ImageMesh image = ArcMesh();
  const Mesh& mesh = image.mesh;
  const int n = mesh.num_vertices();
  const DeformationSetup setup = PlanarSetup(1.0, 0.3, 0.0);
  const StraightLineModel model(mesh, setup, {});
  ASSERT_EQ(model.num_unknowns(), 2 * n);
  // A smooth displacement field plus noise, a few pixels in size.
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd u(2 * n);
  for (int v = 0; v < n; ++v) {
    const double x = mesh.positions()(v, 0), y = mesh.positions()(v, 1);
    u[2 * v] = 3 * std::sin(x / 40) * std::cos(y / 30) + 0.5 * noise(random);
    u[2 * v + 1] = 2 * std::cos(x / 25 + y / 50) + 0.5 * noise(random);
  }
  const Positions rest = mesh.positions();
  Positions x = rest;  // the problem keeps x.data(): only ever copy into x, never move
  EnergyProblem problem(mesh, x.data(), nullptr, 1);
  problem.Add("conformal", Block("energy.conformal", 1.0), {});
  problem.Add("areal", Block("energy.areal", 0.3), {});
  auto true_energy = [&](double eps) {
    x = rest;
    for (int v = 0; v < n; ++v) {
      x(v, 0) += eps * u[2 * v];
      x(v, 1) += eps * u[2 * v + 1];
    }
    double total = 0;
    for (const auto& [name, energy] : problem.TermEnergies(1)) total += energy;
    return total;
  };
  const double at_rest = true_energy(0.0);
  double previous_error = 0;
  for (double eps : {1e-1, 1e-2, 1e-3}) {
    const double change = true_energy(eps) - at_rest;
    const double predicted = model.Energy(eps * u);
    const double error = std::abs(change / predicted - 1);
    std::printf("eps %g: energy change %.6e, model %.6e, relative difference %.3e\n", eps, change, predicted, error);
    if (eps < 1e-1) EXPECT_LT(error, 0.3 * previous_error);  // shrinks like eps
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-2);
}

// The solution of the normal equations is a stationary point of Energy (central differences;
// exact up to rounding for a quadratic), with chains, a soft pin and a hard pin in the model.
TEST(StraightLineModel, NormalEquationsMinimizeTheEnergy) {
  const ImageMesh image = ArcMesh();
  const Mesh& mesh = image.mesh;
  DeformationSetup setup = PlanarSetup(1.0, 0.1, 0.001);
  DeformationConstraint hard;
  hard.type = "position";
  hard.vertices = {image.curve_vertices[0].front()};
  hard.translate = Eigen::Vector3d(2, -1, 0);
  DeformationConstraint soft = hard;
  soft.vertices = {image.curve_vertices[0].back()};
  soft.soft = true;
  soft.weight = 0.5;
  setup.constraints = {hard, soft};
  const StraightLineModel model(mesh, setup, {{image.curve_vertices[0], 5.0}});
  EXPECT_EQ(model.num_unknowns(), 2 * (mesh.num_vertices() - 1) + 2);
  const std::optional<Eigen::VectorXd> z = model.Minimize(1);
  ASSERT_TRUE(z.has_value());
  auto gradient_norm = [&](const Eigen::VectorXd& at) {
    double sum = 0;
    const double h = 1e-3;
    for (int i = 0; i < model.num_unknowns(); ++i) {
      Eigen::VectorXd plus = at, minus = at;
      plus[i] += h;
      minus[i] -= h;
      const double g = (model.Energy(plus) - model.Energy(minus)) / (2 * h);
      sum += g * g;
    }
    return std::sqrt(sum);
  };
  const double at_zero = gradient_norm(Eigen::VectorXd::Zero(model.num_unknowns()));
  const double at_solution = gradient_norm(*z);
  std::printf("|grad E| at z = 0: %.3e, at the solution: %.3e; E %.6e -> %.6e\n", at_zero, at_solution,
              model.Energy(Eigen::VectorXd::Zero(model.num_unknowns())), model.Energy(*z));
  EXPECT_GT(at_zero, 0);
  EXPECT_LT(at_solution, 1e-6 * at_zero);
  EXPECT_LT(model.Energy(*z), model.Energy(Eigen::VectorXd::Zero(model.num_unknowns())));
  // The hard vertex sits at its target.
  const Positions positions = model.PositionsAt(*z);
  const int pinned = hard.vertices[0];
  EXPECT_EQ(positions(pinned, 0), mesh.positions()(pinned, 0) + 2);
  EXPECT_EQ(positions(pinned, 1), mesh.positions()(pinned, 1) - 1);
}

TEST(StraightLineStart, PutsTheChainOnAStraightLineWithoutFolding) {
  const ImageMesh image = ArcMesh();
  const std::vector<int>& chain = image.curve_vertices[0];
  const std::optional<Positions> start =
      StraightLineStart(image.mesh, PlanarSetup(1.0, 0.1, 0.001), {{chain, 5.0}});
  ASSERT_TRUE(start.has_value());
  const auto [rms_before, max_before] = LineDeviation(ChainPoints(image.mesh.positions(), chain));
  const auto [rms_after, max_after] = LineDeviation(ChainPoints(*start, chain));
  const double ratio = MinAreaRatio(image.mesh, *start);
  std::printf("chain of %zu vertices: rms %.3f -> %.4f px, max %.3f -> %.4f px; smallest area ratio %.3f\n",
              chain.size(), rms_before, rms_after, max_before, max_after, ratio);
  EXPECT_GT(rms_before, 3.0);
  EXPECT_LT(rms_after, 0.05);
  EXPECT_LT(max_after, 0.1);
  EXPECT_GE(ratio, 0.2);
  EXPECT_TRUE((start->col(2).array() == image.mesh.positions().col(2).array()).all());
}

// The model's unknowns differ in scale by many orders of magnitude: a line's angle and offset
// carry its whole kink weight (which grows as 1 / h^3 with the curve edge h), a rigid motion of
// the photo is held only by k_pos. On fine meshes with weak positions that soft mode fell below
// the rounding of the stiff entries and the unscaled normal equations were not positive
// definite to CHOLMOD, so no start was returned (the fisheye case at 34k vertices: 17 steps
// instead of 2). Scaled, the start exists and is as straight as on the coarse mesh.
TEST(StraightLineStart, IsFoundOnAFineMeshWithWeakPositions) {
  std::vector<Eigen::Vector2d> arc;
  for (int i = 0; i <= 8; ++i) {
    const double x = 30 + 140.0 * i / 8, t = (x - 100) / 70;
    arc.emplace_back(x, 75 - 12.0 * (1 - t * t));
  }
  ImageMeshOptions options;
  options.max_edge_px = 8;
  options.curve_edge_px = 1.5;
  const ImageMesh image = TriangulateImage(200, 150, {{arc, false}}, {}, options);
  const std::vector<int>& chain = image.curve_vertices[0];
  const std::optional<Positions> start =
      StraightLineStart(image.mesh, PlanarSetup(1.0, 0.1, 1e-9), {{chain, 5.0}});
  ASSERT_TRUE(start.has_value()) << image.mesh.num_vertices() << " vertices";
  const auto [rms_after, max_after] = LineDeviation(ChainPoints(*start, chain));
  const double ratio = MinAreaRatio(image.mesh, *start);
  std::printf("%d vertices, chain of %zu: rms %.4f px, max %.4f px; smallest area ratio %.3f\n",
              image.mesh.num_vertices(), chain.size(), rms_after, max_after, ratio);
  EXPECT_LT(rms_after, 0.05);
  EXPECT_LT(max_after, 0.1);
  EXPECT_GE(ratio, 0.2);
}

// Straightening the arc drags its apex down through a vertex held just below it: the model's
// own minimizer folds faces, and the start either backs off to a valid fraction of it or is
// refused, never returned folded.
TEST(StraightLineStart, NeverReturnsAFoldedStart) {
  const ImageMesh image = ArcMesh(30.0);
  const Mesh& mesh = image.mesh;
  const std::vector<int>& chain = image.curve_vertices[0];
  // The vertex nearest to (100, 55), 10 px below the apex at (100, 45) and 20 px above the chord.
  int below = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if ((mesh.positions().row(v).head<2>() - Eigen::RowVector2d(100, 55)).norm() <
        (mesh.positions().row(below).head<2>() - Eigen::RowVector2d(100, 55)).norm()) {
      below = v;
    }
  }
  DeformationSetup setup = PlanarSetup(1.0, 0.1, 0.001);
  setup.fixed = {below};
  const StraightLineModel model(mesh, setup, {{chain, 5.0}});
  const std::optional<Eigen::VectorXd> z = model.Minimize(1);
  ASSERT_TRUE(z.has_value());
  const double full = MinAreaRatio(mesh, model.PositionsAt(*z));
  const std::optional<Positions> start = StraightLineStart(mesh, setup, {{chain, 5.0}});
  std::printf("held vertex %d at (%.1f, %.1f): smallest area ratio of the full step %.3f; start %s",
              below, mesh.positions()(below, 0), mesh.positions()(below, 1), full, start ? "returned" : "refused\n");
  if (start) std::printf(", smallest area ratio %.3f\n", MinAreaRatio(mesh, *start));
  EXPECT_LT(full, 0.2);  // the case does fold
  if (start) EXPECT_GE(MinAreaRatio(mesh, *start), 0.2);
}

TEST(StraightLineStart, NothingToStraightenOrNoConformalWeightGivesNoStart) {
  const ImageMesh image = ArcMesh();
  EXPECT_FALSE(StraightLineStart(image.mesh, PlanarSetup(1.0, 0.1, 0.001), {}).has_value());
  EXPECT_FALSE(StraightLineStart(image.mesh, PlanarSetup(0.0, 0.1, 0.001), {{image.curve_vertices[0], 5.0}}));
  EXPECT_THROW(StraightLineStart(image.mesh, PlanarSetup(1.0, 0.1, 0.001), {{{0, 1}, 5.0}}), Error);
  EXPECT_THROW(StraightLineStart(image.mesh, PlanarSetup(1.0, 0.1, 0.001), {{{0, 1, 1 << 30}, 5.0}}), Error);
}

// From the start or from the rest shape, the solve minimizes the same energies: the same final
// energy (to the solver's function tolerance) and equally straight lines, in fewer iterations;
// also with stiff lines (weight 1000), whose model would be singular without the weight cap.
class StraightLineStartWeights : public ::testing::TestWithParam<double> {};

TEST_P(StraightLineStartWeights, DeformImageReachesTheSameMinimumInFewerIterations) {
  const int width = 320, height = 240;
  const Image photo = testing::SmoothImage(width, height, 3);
  nlohmann::json constraints = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) {  // three horizontal and three vertical arcs, bulging 8 px
    nlohmann::json horizontal = nlohmann::json::array(), vertical = nlohmann::json::array();
    for (int i = 0; i <= 10; ++i) {
      const double t = i / 10.0, bend = 8 * (1 - (2 * t - 1) * (2 * t - 1));
      horizontal.push_back({20 + 280 * t, 60 + 60 * k - bend * (k - 1)});
      vertical.push_back({80 + 80 * k - bend * (k - 1), 20 + 200 * t});
    }
    constraints.push_back({{"type", "straight"}, {"polyline", horizontal}, {"weight", GetParam()}});
    constraints.push_back({{"type", "straight"}, {"polyline", vertical}, {"weight", GetParam()}});
  }
  // The outer arcs bend away from the centre, the middle ones are straight already (k = 1).
  const nlohmann::json document = {{"mesh", {{"max_edge_px", 16}}}, {"constraints", constraints}};
  ImageDeformationSetup setup = ParseImageDeformationSetup(document, width, height, "test");
  const ImageDeformationResult with_start = DeformImage(photo, setup, Plugins());
  setup.straight_line_start = false;
  const ImageDeformationResult from_rest = DeformImage(photo, setup, Plugins());
  EXPECT_TRUE(with_start.used_straight_line_start);
  EXPECT_FALSE(from_rest.used_straight_line_start);
  auto worst = [](const ImageDeformationResult& r) {
    double rms = 0, max = 0;
    for (const ImageConstraintOutcome& c : r.constraints) {
      rms = std::max(rms, c.rms_deviation_px);
      max = std::max(max, c.max_deviation_px);
    }
    return std::make_pair(rms, max);
  };
  const auto [rms_start, max_start] = worst(with_start);
  const auto [rms_rest, max_rest] = worst(from_rest);
  const double e_start = with_start.deformation.summary.final_cost, e_rest = from_rest.deformation.summary.final_cost;
  std::printf("weight %g\nfrom the start: %d iterations, final energy %.9f, worst rms %.4f max %.4f px\n"
              "from the rest:  %d iterations, final energy %.9f, worst rms %.4f max %.4f px\n",
              GetParam(), with_start.deformation.summary.iterations, e_start, rms_start, max_start,
              from_rest.deformation.summary.iterations, e_rest, rms_rest, max_rest);
  EXPECT_TRUE(with_start.deformation.summary.converged);
  EXPECT_TRUE(from_rest.deformation.summary.converged);
  EXPECT_LT(with_start.deformation.summary.iterations, from_rest.deformation.summary.iterations);
  // Both stop where one more step would gain less than eps_F = 1e-5 of F.
  EXPECT_NEAR(e_start, e_rest, 1e-4 * e_rest);
  EXPECT_LE(rms_start, 1.1 * rms_rest + 1e-3);
  EXPECT_LE(max_start, 1.1 * max_rest + 1e-3);
}

INSTANTIATE_TEST_SUITE_P(DefaultAndStiff, StraightLineStartWeights, ::testing::Values(5.0, 1000.0));

// The image file's solver entry takes the deformation's keys plus straight_line_start; an
// unknown key is refused in one line that lists both.
TEST(ImageSolverEntry, StraightLineStartIsReadAndListedInTheUnknownKeyError) {
  nlohmann::json document = {{"constraints", nlohmann::json::array()},
                             {"solver", {{"straight_line_start", false}, {"max_iterations", 7}}}};
  const ImageDeformationSetup setup = ParseImageDeformationSetup(document, 64, 48, "photo.json");
  EXPECT_FALSE(setup.straight_line_start);
  EXPECT_EQ(setup.deformation.solver.max_iterations, 7);
  document["solver"] = {{"straight_start", true}};
  try {
    ParseImageDeformationSetup(document, 64, 48, "photo.json");
    ADD_FAILURE() << "an unknown solver key was accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    std::printf("%s\n", message.c_str());
    EXPECT_NE(message.find("photo.json"), std::string::npos) << message;
    EXPECT_NE(message.find("unknown key 'straight_start'"), std::string::npos) << message;
    EXPECT_NE(message.find("straight_line_start"), std::string::npos) << message;
    EXPECT_NE(message.find("max_iterations"), std::string::npos) << message;
  }
}

// A soft pin pulls one interior vertex 60 px (four edge lengths) across its neighbours and past
// the vertices held beyond 30 px, with metric energies too weak to resist: the unconstrained
// minimum is a folded mesh with the vertex at its target. Both minimizers must stop short of any fold, Gauss-Newton through
// SolverOptions::point_is_admissible and Levenberg-Marquardt through the guard residuals.
TEST(PlanarDeformation, NoMinimizerReturnsAFoldedTriangle) {
  const ImageMesh image = ArcMesh();
  const Mesh& mesh = image.mesh;
  const Positions rest = mesh.positions();
  int pulled = -1;  // the vertex nearest the centre
  double nearest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = std::hypot(rest(v, 0) - 100, rest(v, 1) - 110);
    if (d < nearest) nearest = d, pulled = v;
  }
  const Eigen::Vector3d translate(60, 0, 0);
  Positions at_target = rest;
  at_target.row(pulled) += translate.transpose();
  ASSERT_LT(MinAreaRatio(mesh, at_target), 0) << "the target must fold the mesh, or the test shows nothing";
  for (const auto minimizer : {SolverOptions::Minimizer::kGaussNewton, SolverOptions::Minimizer::kLevenbergMarquardt}) {
    DeformationSetup setup = PlanarSetup(1e-4, 1e-4, 0.0);
    DeformationConstraint pin;
    pin.type = "position";
    pin.label = "pin";
    pin.vertices = {pulled};
    pin.translate = translate;
    pin.soft = true;
    pin.weight = 1e4;
    setup.constraints.push_back(pin);
    DeformationConstraint held;  // everything farther than 30 px stays: the pull must fold
    held.type = "position";
    held.label = "held";
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (std::hypot(rest(v, 0) - rest(pulled, 0), rest(v, 1) - rest(pulled, 1)) > 30) held.vertices.push_back(v);
    }
    setup.constraints.push_back(held);
    setup.solver.minimizer = minimizer;
    setup.solver.max_iterations = 40;
    const DeformationResult result = Deform(mesh, setup, Plugins());
    const double moved = result.positions(pulled, 0) - rest(pulled, 0);
    const double ratio = MinAreaRatio(mesh, result.positions);
    std::printf("%s: %s after %d iterations, vertex moved %.3f of 60 px, smallest area ratio %.3g\n",
                result.summary.minimizer.c_str(), result.summary.termination.c_str(), result.summary.iterations,
                moved, ratio);
    ASSERT_TRUE(result.positions.allFinite());
    EXPECT_GT(ratio, 0);
    EXPECT_GT(moved, 1.0);   // it did move towards the target
    EXPECT_LT(moved, 59.0);  // and stopped before the fold
  }
}

}  // namespace
}  // namespace formwork
