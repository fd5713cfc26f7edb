// SPDX-License-Identifier: MIT
// End-to-end deformations with the build tree's energy plugins: constraints are met, hard
// constraints hold exactly, the energy decreases, nothing is NaN, progress can cancel.
#include "formwork/deformation.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"
#include "formwork/plugin_loader.h"
#include "formwork/selection.h"
#include "build_tree_plugins.h"

namespace formwork {
namespace {

const PluginRegistry& Plugins() { return testing::BuildTreePlugins(); }

// Thesis Fig. 3.3: a curve on a sphere shortened, the rest following.
DeformationSetup EquatorSetup(double factor, SolverOptions::Minimizer minimizer) {
  DeformationSetup setup;
  setup.weights.conformal = 1.0;
  setup.weights.areal = 1e-5;
  setup.weights.position = 0.001;
  DeformationConstraint length;
  length.type = "length";
  length.label = "equator";
  length.factor = factor;
  setup.constraints.push_back(length);
  setup.solver.minimizer = minimizer;
  setup.solver.max_iterations = 100;
  return setup;
}

void ExpectEquatorShortened(SolverOptions::Minimizer minimizer, const char* name) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  DeformationSetup setup = EquatorSetup(0.75, minimizer);
  setup.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const DeformationResult result = Deform(sphere, setup, Plugins());
  const ConstraintOutcome& c = result.constraints.at(0);
  std::cout << name << ": " << result.summary.termination << " after " << result.summary.iterations
            << " iterations, " << result.summary.seconds << " s; length target " << c.target
            << " initial " << c.initial << " achieved " << c.achieved << " relative error "
            << c.relative_error << "\n";
  EXPECT_TRUE(result.positions.allFinite());
  EXPECT_LT(result.summary.final_cost, result.summary.initial_cost);
  EXPECT_NEAR(c.initial, 2 * M_PI, 0.05);
  EXPECT_NEAR(c.target, 0.75 * c.initial, 1e-12);
  EXPECT_LT(c.relative_error, 0.02);
  EXPECT_TRUE(result.summary.converged) << result.summary.termination;
}

TEST(Deformation, ShortensEquatorWithGaussNewton) {
  ExpectEquatorShortened(SolverOptions::Minimizer::kGaussNewton, "gauss_newton");
}

TEST(Deformation, ShortensEquatorWithLevenbergMarquardt) {
  ExpectEquatorShortened(SolverOptions::Minimizer::kLevenbergMarquardt, "levenberg_marquardt");
}

TEST(Deformation, HardPositionsHoldExactly) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 12, 12);
  DeformationSetup setup;
  setup.fixed = SelectVerticesInBox(grid, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.01, 2, 1));
  DeformationConstraint handle;
  handle.type = "position";
  handle.label = "handle";
  handle.vertices = SelectVerticesInBox(grid, Eigen::Vector3d(0.99, -1, -1), Eigen::Vector3d(2, 2, 1));
  handle.translate = Eigen::Vector3d(0, 0, 0.3);
  setup.constraints.push_back(handle);
  const DeformationResult result = Deform(grid, setup, Plugins());
  const Positions rest = grid.positions();
  for (int v : setup.fixed) EXPECT_EQ(result.positions.row(v), rest.row(v));
  for (int v : handle.vertices) {
    EXPECT_EQ(result.positions.row(v), rest.row(v) + handle.translate.transpose());
  }
  EXPECT_EQ(result.constraints.at(0).relative_error, 0.0);
  // The free vertices in between follow smoothly: strictly between the two heights.
  const int middle = SelectVerticesInBox(grid, Eigen::Vector3d(0.49, 0.49, -1), Eigen::Vector3d(0.51, 0.51, 1)).at(0);
  EXPECT_GT(result.positions(middle, 2), 0.0);
  EXPECT_LT(result.positions(middle, 2), 0.3);
  std::cout << "middle vertex height " << result.positions(middle, 2) << ", " << result.summary.iterations
            << " iterations (" << result.summary.termination << ")\n";
}

TEST(Deformation, CancelsFromTheCallbackWithAFinitePoint) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  DeformationSetup setup = EquatorSetup(0.5, SolverOptions::Minimizer::kGaussNewton);
  setup.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  int calls = 0;
  setup.solver.callback = [&calls](const IterationReport&) { return ++calls < 3; };
  const DeformationResult result = Deform(sphere, setup, Plugins());
  EXPECT_EQ(result.summary.termination, "cancelled");
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(result.positions.allFinite());
}

TEST(Deformation, ReinitializesThePreservationEnergies) {
  // Section 3.4: re-solving with the result as the new reference lets a large edit proceed in
  // rounds; each round must keep the constraint met and the positions finite.
  const Mesh sphere = MakeIcosphere(1.0, 3);
  DeformationSetup setup = EquatorSetup(0.6, SolverOptions::Minimizer::kGaussNewton);
  setup.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  setup.reinitializations = 2;
  const DeformationResult result = Deform(sphere, setup, Plugins());
  EXPECT_EQ(result.solves, 3);
  EXPECT_TRUE(result.positions.allFinite());
  EXPECT_LT(result.constraints.at(0).relative_error, 0.02);
  // The target stays the one measured on the original mesh, not on a re-initialized one.
  EXPECT_NEAR(result.constraints.at(0).target, 0.6 * result.constraints.at(0).initial, 1e-12);
  std::cout << "re-initialized twice: length error " << result.constraints.at(0).relative_error << "\n";
}

TEST(Deformation, AdaptiveWeightsKeepAWeightedRegionStiffer) {
  // 3.5: per-vertex weights on the preservation energies; a heavily weighted half deforms less.
  const Mesh grid = MakePlaneGrid(2.0, 1.0, 20, 10);
  DeformationSetup setup;
  setup.fixed = SelectVerticesInBox(grid, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.01, 2, 1));
  DeformationConstraint handle;
  handle.type = "position";
  handle.label = "handle";
  handle.vertices = SelectVerticesInBox(grid, Eigen::Vector3d(1.99, -1, -1), Eigen::Vector3d(3, 2, 1));
  handle.translate = Eigen::Vector3d(0.5, 0, 0);  // stretch along x
  setup.constraints.push_back(handle);
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(grid.num_vertices());
  const Positions rest = grid.positions();
  for (int v = 0; v < grid.num_vertices(); ++v) {
    if (rest(v, 0) < 1.0) weights[v] = 100.0;  // the left half is precious
  }
  setup.weights.vertex_weights = weights;
  const DeformationResult result = Deform(grid, setup, Plugins());
  ASSERT_TRUE(result.positions.allFinite());
  // Stretch of each half: how far its right edge moved relative to its left edge along x.
  auto x_at = [&](double x0) {
    const int v = SelectVerticesInBox(grid, Eigen::Vector3d(x0 - 0.01, 0.49, -1), Eigen::Vector3d(x0 + 0.01, 0.51, 1)).at(0);
    return result.positions(v, 0);
  };
  const double left = x_at(1.0) - x_at(0.0), right = x_at(2.0) - x_at(1.0);
  std::cout << "stretched lengths: weighted half " << left << ", unweighted half " << right << "\n";
  EXPECT_LT(left - 1.0, 0.5 * (right - 1.0));
}

TEST(Deformation, RefusesConflictingHardConstraints) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  DeformationSetup setup;
  setup.fixed = {0, 1, 2};
  DeformationConstraint handle;
  handle.type = "position";
  handle.label = "constraints[0] (position)";
  handle.vertices = {2, 3};
  handle.translate = Eigen::Vector3d(0, 0, 1);
  setup.constraints.push_back(handle);
  try {
    Deform(grid, setup, Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "constraints[0] (position): conflicting hard constraints: vertex 2 "
                                     "is also held by fixed at another position");
  }
  // Holding a fixed vertex where it is (no translation) is no conflict.
  setup.constraints[0].translate.setZero();
  EXPECT_NO_THROW(Deform(grid, setup, Plugins()));
  // A soft position on a fixed vertex is allowed, but the report says it does nothing there.
  setup.constraints[0].soft = true;
  setup.constraints[0].translate = Eigen::Vector3d(0, 0, 1);
  const DeformationResult result = Deform(grid, setup, Plugins());
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_EQ(result.warnings[0], "constraints[0] (position): 1 of its 2 vertices are held by hard "
                                "constraints; the soft position has no effect there");
  EXPECT_EQ(result.ToJson()["warnings"].size(), 1u);
}

TEST(Deformation, NamesAMissingEnergyBlock) {
  const PluginRegistry empty;
  DeformationSetup setup;
  try {
    Deform(MakeIcosphere(1.0, 1), setup, empty);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs the energy block 'energy.conformal'"), std::string::npos)
        << e.what();
  }
}

TEST(Deformation, ReportHasTheIssuesKeys) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  DeformationSetup setup = EquatorSetup(0.9, SolverOptions::Minimizer::kGaussNewton);
  setup.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const nlohmann::json report = Deform(sphere, setup, Plugins()).ToJson();
  for (const char* key : {"converged", "iterations", "seconds", "minimizer", "constraints", "iterations_report"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  const nlohmann::json& c = report["constraints"][0];
  for (const char* key : {"type", "target", "initial", "achieved", "relative_error"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  EXPECT_EQ(report["minimizer"], "gauss_newton");
  EXPECT_TRUE(report["iterations_report"][1]["block_energies"].contains("energy.conformal"));
}

}  // namespace
}  // namespace formwork

namespace formwork {
namespace {

// The generic constraints-file entry {"type": "energy", "id": ...} with a built-in block is the
// same deformation as the block's own entry.
TEST(Deformation, GenericEnergyEntryEqualsTheBuiltInEntry) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  DeformationSetup own = EquatorSetup(0.8, SolverOptions::Minimizer::kGaussNewton);
  own.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  own.constraints[0].weight = 2.0;
  DeformationSetup generic = own;
  generic.constraints[0].type = "energy";
  generic.constraints[0].energy_id = "energy.length";
  generic.constraints[0].parameters = {{"weight", 2.0}};
  const DeformationResult a = Deform(sphere, own, Plugins());
  const DeformationResult b = Deform(sphere, generic, Plugins());
  EXPECT_EQ(a.positions, b.positions);
  ASSERT_EQ(b.constraints.size(), 1u);
  EXPECT_EQ(b.constraints[0].type, "energy");
  EXPECT_DOUBLE_EQ(b.constraints[0].achieved, a.constraints[0].achieved);
  // Without target or factor the block is a plain term (here soft positions of two vertices
  // pulled nowhere: the undeformed mesh stays a minimum), with nothing to report.
  DeformationSetup term;
  DeformationConstraint position;
  position.type = "energy";
  position.label = "constraints[0] (energy energy.position)";
  position.energy_id = "energy.position";
  position.vertices = {0, 1};
  term.constraints.push_back(position);
  const DeformationResult c = Deform(sphere, term, Plugins());
  EXPECT_TRUE(c.constraints.empty());
  EXPECT_LT((c.positions - sphere.positions()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Deformation, GenericEnergyEntryNamesAMissingBlockAndABadParameter) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  DeformationSetup setup;
  DeformationConstraint c;
  c.type = "energy";
  c.label = "constraints[0] (energy energy.nope)";
  c.energy_id = "energy.nope";
  setup.constraints.push_back(c);
  try {
    Deform(sphere, setup, Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("constraints[0] (energy energy.nope): needs the energy block 'energy.nope'"),
              std::string::npos) << e.what();
  }
  setup.constraints[0].energy_id = "energy.areal";
  setup.constraints[0].parameters = {{"wieght", 1.0}};
  try {
    Deform(sphere, setup, Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("energy.areal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wieght"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formwork

namespace formwork {
namespace {

// A plane grid held on its left edge with its right edge lifted by `lift`: bending it takes
// Gauss-Newton a good number of steps from the flat grid.
DeformationSetup LiftedGridSetup(const Mesh& grid, double lift) {
  DeformationSetup setup;
  setup.fixed = SelectVerticesInBox(grid, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.01, 2, 1));
  DeformationConstraint handle;
  handle.type = "position";
  handle.label = "handle";
  handle.vertices = SelectVerticesInBox(grid, Eigen::Vector3d(0.99, -1, -1), Eigen::Vector3d(2, 2, 1));
  handle.translate = Eigen::Vector3d(0, 0, lift);
  setup.constraints.push_back(handle);
  DeformationConstraint length;
  length.type = "area";
  length.label = "patch";
  for (int f = 0; f < grid.num_faces(); ++f) length.faces.push_back(f);
  length.factor = 0.9;
  setup.constraints.push_back(length);
  setup.solver.max_iterations = 200;
  return setup;
}

// The live re-solves of the GUI start from the last result: from a converged result, the same
// setup must stop at once (the first step changes F by less than eps_F) at the same shape.
TEST(Deformation, StartingFromAConvergedResultStaysThere) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 12, 12);
  DeformationSetup setup = LiftedGridSetup(grid, 0.6);
  const DeformationResult first = Deform(grid, setup, Plugins());
  ASSERT_TRUE(first.summary.converged) << first.summary.termination;
  ASSERT_GT(first.summary.iterations, 3);
  setup.initial_positions = first.positions;
  const DeformationResult again = Deform(grid, setup, Plugins());
  std::cout << "from the reference: " << first.summary.iterations << " iterations; from the result: "
            << again.summary.iterations << " (" << again.summary.termination << "), largest move "
            << (again.positions - first.positions).cwiseAbs().maxCoeff() << "\n";
  EXPECT_TRUE(again.summary.converged) << again.summary.termination;
  EXPECT_LE(again.summary.iterations, 1);
  // The start is the result, so the initial cost is the first solve's final cost.
  EXPECT_NEAR(again.summary.initial_cost, first.summary.final_cost, 1e-12 * first.summary.final_cost);
  EXPECT_LE(again.summary.final_cost, first.summary.final_cost);
  EXPECT_LT((again.positions - first.positions).cwiseAbs().maxCoeff(), 1e-3);
  // Targets stay relative to the reference, not to the start.
  ASSERT_EQ(again.constraints.size(), first.constraints.size());
  for (size_t i = 0; i < first.constraints.size(); ++i) {
    EXPECT_EQ(again.constraints[i].initial, first.constraints[i].initial) << first.constraints[i].label;
    EXPECT_EQ(again.constraints[i].target, first.constraints[i].target) << first.constraints[i].label;
    EXPECT_NEAR(again.constraints[i].achieved, first.constraints[i].achieved, 1e-4) << first.constraints[i].label;
  }
}

// A handle drag: from the result at lift 0.6, lift 0.65 is reached in fewer iterations than
// from the reference, to the same target and energy.
TEST(Deformation, StartingFromANearbyResultReachesTheNewTarget) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 12, 12);
  const DeformationResult previous = Deform(grid, LiftedGridSetup(grid, 0.6), Plugins());
  DeformationSetup setup = LiftedGridSetup(grid, 0.65);
  const DeformationResult cold = Deform(grid, setup, Plugins());
  setup.initial_positions = previous.positions;
  const DeformationResult warm = Deform(grid, setup, Plugins());
  std::cout << "lift 0.6 -> 0.65: " << cold.summary.iterations << " iterations from the reference, "
            << warm.summary.iterations << " from the 0.6 result\n";
  EXPECT_TRUE(warm.summary.converged) << warm.summary.termination;
  EXPECT_LT(warm.summary.iterations, cold.summary.iterations);
  ASSERT_EQ(warm.constraints.size(), 2u);
  // The handle sits exactly at its new target (hard vertices are placed before the solve).
  EXPECT_EQ(warm.constraints[1].relative_error, 0.0);
  EXPECT_EQ(warm.constraints[0].target, cold.constraints[0].target);
  EXPECT_NEAR(warm.constraints[0].achieved, cold.constraints[0].achieved, 1e-3 * cold.constraints[0].target);
  EXPECT_NEAR(warm.summary.final_cost, cold.summary.final_cost, 1e-3 * cold.summary.final_cost);
}

TEST(Deformation, RefusesBadInitialPositionsInOneLine) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  DeformationSetup setup;
  setup.initial_positions = Positions::Zero(3, 3);
  try {
    Deform(sphere, setup, Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "deform: initial_positions: 3 positions for 42 vertices");
  }
  Positions bad = sphere.positions();
  bad(5, 1) = std::nan("");
  setup.initial_positions = bad;
  try {
    Deform(sphere, setup, Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "deform: initial_positions: vertex 5 is not finite");
  }
}

// Energy per face: the per-face values of the solve's terms add up to the report's energies.
TEST(Deformation, FaceEnergiesSumToTheReportedEnergies) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  DeformationSetup setup = EquatorSetup(0.75, SolverOptions::Minimizer::kGaussNewton);
  setup.constraints[0].path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const DeformationResult result = Deform(sphere, setup, Plugins());
  const FaceEnergies energies = DeformationFaceEnergies(sphere, setup, result.positions, Plugins());
  ASSERT_EQ(energies.values.rows(), sphere.num_faces());
  ASSERT_EQ(energies.values.cols(), static_cast<Eigen::Index>(energies.terms.size()));
  EXPECT_TRUE(energies.values.allFinite());
  EXPECT_GE(energies.values.minCoeff(), 0.0);
  const double total = energies.Total().sum();
  std::cout << "sum of per-face energies " << total << ", report's final cost " << result.summary.final_cost << "\n";
  EXPECT_NEAR(total, result.summary.final_cost, 1e-9 * result.summary.final_cost);
  const auto& reported = result.summary.iterations_report.back().block_energies;
  ASSERT_EQ(reported.size(), energies.terms.size());
  for (size_t t = 0; t < reported.size(); ++t) {
    EXPECT_EQ(energies.terms[t], reported[t].first);
    EXPECT_NEAR(energies.values.col(static_cast<Eigen::Index>(t)).sum(), reported[t].second,
                1e-9 * std::max(1.0, reported[t].second))
        << reported[t].first;
  }
  // The length constraint's energy sits on faces along the equator only.
  const auto length_column = std::find(energies.terms.begin(), energies.terms.end(), "equator") - energies.terms.begin();
  ASSERT_LT(length_column, static_cast<std::ptrdiff_t>(energies.terms.size()));
  const FaceIndices faces = sphere.faces();
  const Positions rest = sphere.positions();
  for (int f = 0; f < sphere.num_faces(); ++f) {
    if (energies.values(f, length_column) == 0.0) continue;
    double lowest = 1.0;
    for (int k = 0; k < 3; ++k) lowest = std::min(lowest, std::abs(rest(faces(f, k), 2)));
    EXPECT_LT(lowest, 0.25) << "face " << f << " is far from the equator";
  }
}

// On the undeformed mesh the incircle conformal energy is 2 k A_f / A_M on each face
// (energy.conformal's description), so its face values follow the face areas exactly.
TEST(Deformation, FaceEnergiesOfTheRestShapeFollowTheFaceAreas) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  DeformationSetup setup;
  setup.weights.areal = 0.0;
  const FaceEnergies energies = DeformationFaceEnergies(sphere, setup, sphere.positions(), Plugins());
  ASSERT_EQ(energies.terms, std::vector<std::string>{"energy.conformal"});
  const Eigen::VectorXd areas = FaceAreas(sphere);
  const double total_area = areas.sum();
  for (int f = 0; f < sphere.num_faces(); ++f) {
    EXPECT_NEAR(energies.values(f, 0), 2.0 * areas[f] / total_area, 1e-12) << "face " << f;
  }
  try {
    DeformationFaceEnergies(sphere, setup, Positions::Zero(2, 3), Plugins());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "deform: face energies: 2 positions for 162 vertices");
  }
}

}  // namespace
}  // namespace formwork
