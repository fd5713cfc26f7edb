// SPDX-License-Identifier: MIT
// energy.area (thesis eq. 3.15), loaded from the build tree's plugin folder: Jacobian against
// finite differences on random meshes and patches, areas of known patches on a plane grid, zero
// energy at the current area, scale invariance, and rejection of degenerate input.
#include <gtest/gtest.h>

#include <cmath>

#include "constraint_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

constexpr const char* kId = "energy.area";

EnergySelection PatchSelection(const std::vector<int>& faces, double target) {
  EnergySelection selection;
  selection.faces = &faces;
  selection.target = target;
  return selection;
}

// Area of the patch computed here, independently of the plugin and of geometry.cc.
double PatchArea(const Mesh& mesh, const Positions& p, const std::vector<int>& patch) {
  const FaceIndices f = mesh.faces();
  double area = 0;
  for (int i : patch) {
    const Eigen::Vector3d a = p.row(f(i, 0)), b = p.row(f(i, 1)), c = p.row(f(i, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// Faces of the plane grid whose centroid lies in [0, x] x [0, y].
std::vector<int> GridFacesIn(const Mesh& grid, double x, double y) {
  const FaceIndices f = grid.faces();
  const Positions p = grid.positions();
  std::vector<int> patch;
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::Vector3d c = (p.row(f(i, 0)) + p.row(f(i, 1)) + p.row(f(i, 2))) / 3;
    if (c.x() < x && c.y() < y) patch.push_back(i);
  }
  return patch;
}

TEST(EnergyArea, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Descriptor(kId);
  EXPECT_EQ(descriptor.id, kId);
  EXPECT_NE(descriptor.description.find("3.15"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(std::get<double>(descriptor.parameters[0].default_value), 1.0);
}

TEST(EnergyArea, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 21);
  std::vector<int> every_third, all;
  for (int f = 0; f < sphere.num_faces(); ++f) {
    if (f % 3 == 0) every_third.push_back(f);
    all.push_back(f);
  }
  const auto block = MakeBlock(kId, {{"weight", 0.3}});
  const double worst = std::max(CheckGradients(*block, sphere, deformed, PatchSelection(every_third, 0.5)),
                                CheckGradients(*block, sphere, deformed, PatchSelection(all, 4.0)));
  // A non-planar, non-uniform mesh: the bumpy surface of revolution.
  const Mesh vase = MakeSurfaceOfRevolution([](double z) { return 0.4 + 0.1 * std::sin(6 * z); }, 0, 1, 8, 12);
  std::vector<int> band;
  for (int f = 20; f < 90; ++f) band.push_back(f);
  const double worst_vase = CheckGradients(
      *block, vase, vase.positions() + RandomDisplacement(vase.num_vertices(), 0.03, 22), PatchSelection(band, 0.7));
  std::cout << "energy.area worst Jacobian relative error: sphere " << worst << ", vase " << worst_vase << "\n";
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(worst_vase, 1e-6);
}

TEST(EnergyArea, KnownAreasOnAPlaneGrid) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Positions rest = grid.positions();
  const std::vector<int> patch = GridFacesIn(grid, 1.0, 1.5);  // 2 x 3 cells of 0.25
  ASSERT_EQ(patch.size(), 12u);
  EXPECT_NEAR(PatchArea(grid, rest, patch), 1.5, 1e-14);
  const double k = 0.5;
  const auto block = MakeBlock(kId, {{"weight", k}});
  // Target 2.5 A (Fig. 3.5): E = k ((A - 2.5 A) / A)^2 = 2.25 k.
  const Evaluation e1 = Evaluate(*block, grid, rest, PatchSelection(patch, 2.5 * 1.5));
  std::cout << "grid patch area 1.5, target 3.75: E = " << e1.energy << " (expected " << 2.25 * k << ")\n";
  EXPECT_NEAR(e1.energy, 2.25 * k, 1e-13);
  // Stretching x by 2.5 reaches the target: E = 0; the residual is signed.
  Positions stretched = rest;
  stretched.col(0) *= 2.5;
  const Evaluation e2 = Evaluate(*block, grid, stretched, PatchSelection(patch, 3.75));
  std::cout << "stretched by 2.5: E = " << e2.energy << "\n";
  EXPECT_LT(e2.energy, 1e-28);
  const Evaluation e3 = Evaluate(*block, grid, stretched, PatchSelection(patch, 1.5));
  ASSERT_EQ(e3.residuals.size(), 1u);
  EXPECT_NEAR(e3.residuals[0], std::sqrt(k) * (3.75 - 1.5) / 1.5, 1e-13);
  // Lifting the patch out of the plane, rigidly, changes nothing.
  Positions lifted = rest;
  lifted.col(2).array() += 0.7;
  EXPECT_NEAR(Evaluate(*block, grid, lifted, PatchSelection(patch, 3.75)).energy, 2.25 * k, 1e-13);
}

TEST(EnergyArea, ZeroAtTheCurrentArea) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 23);
  std::vector<int> patch;
  for (int f = 0; f < 200; ++f) patch.push_back(f);
  const double current = PatchArea(sphere, deformed, patch);
  const auto block = MakeBlock(kId);
  const Evaluation e = Evaluate(*block, sphere, deformed, PatchSelection(patch, current));
  std::cout << "deformed patch area " << current << ": E = " << e.energy << "\n";
  EXPECT_LT(e.energy, 1e-28);
  const double rest = PatchArea(sphere, sphere.positions(), patch);
  EXPECT_NEAR(Evaluate(*block, sphere, deformed, PatchSelection(patch, 1.1 * current)).energy,
              std::pow(0.1 * current / rest, 2), 1e-14);
}

TEST(EnergyArea, MeasuresTheCurrentArea) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 25);
  std::vector<int> patch;
  for (int f = 0; f < sphere.num_faces(); f += 2) patch.push_back(f);
  EnergyContext context = Context(sphere, deformed, PatchSelection(patch, 0.0));  // no target needed
  const std::optional<double> area = MakeBlock(kId)->Measure(context);
  ASSERT_TRUE(area.has_value());
  std::cout << "Measure: " << *area << " (computed here " << PatchArea(sphere, deformed, patch) << ")\n";
  EXPECT_NEAR(*area, PatchArea(sphere, deformed, patch), 1e-12);
}

TEST(EnergyArea, ScaleInvariant) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.05, 24);
  std::vector<int> patch;
  for (int f = 50; f < 250; ++f) patch.push_back(f);  // of 320
  const double target = 1.7 * PatchArea(sphere, sphere.positions(), patch);
  const auto block = MakeBlock(kId, {{"weight", 3.0}});
  const double base = Evaluate(*block, sphere, sphere.positions() + displacement, PatchSelection(patch, target)).energy;
  EXPECT_GT(base, 1e-3);
  for (double s : {1e-3, 1e3}) {
    const Mesh scaled = Scaled(sphere, s);
    // Areas scale by s^2, so the target does too.
    const double energy =
        Evaluate(*block, scaled, scaled.positions() + s * displacement, PatchSelection(patch, s * s * target)).energy;
    std::cout << "scale " << s << ": E = " << energy << " (unscaled " << base << ")\n";
    EXPECT_NEAR(energy, base, 1e-10 * base);
  }
}

TEST(EnergyArea, CollapsedTriangleRejectsTheStep) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const std::vector<int> patch = GridFacesIn(grid, 1.0, 1.5);
  Positions collapsed = grid.positions();
  const FaceIndices f = grid.faces();
  collapsed.row(f(patch[0], 2)) = 0.5 * (collapsed.row(f(patch[0], 0)) + collapsed.row(f(patch[0], 1)));
  EXPECT_FALSE(Evaluate(*MakeBlock(kId), grid, collapsed, PatchSelection(patch, 1.0)).ok);
}

TEST(EnergyArea, BadInputThrows) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Positions deformed = grid.positions();
  const auto block = MakeBlock(kId);
  ceres::Problem problem;
  const std::vector<int> good = {0, 1}, empty, duplicate = {0, 1, 0}, outside = {0, 48}, negative = {-1};
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, EnergySelection{}), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(empty, 1.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(duplicate, 1.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(outside, 1.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(negative, 1.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(good, 0.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(good, INFINITY)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(EnergyContext{}, &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PatchSelection(good, 1.0)), nullptr), Error);
  // A face with zero area on the reference mesh.
  Positions p(3, 3);
  p << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  const Mesh flat = Mesh::FromArrays(p, f);
  Positions flat_deformed = flat.positions();
  const std::vector<int> only = {0};
  try {
    block->AddResiduals(Context(flat, flat_deformed, PatchSelection(only, 1.0)), &problem);
    ADD_FAILURE() << "accepted a zero-area face";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("zero area"), std::string::npos) << error.what();
  }
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

}  // namespace
}  // namespace formwork
