// SPDX-License-Identifier: MIT
// energy.length (thesis eq. 3.16), loaded from the build tree's plugin folder: Jacobian against
// finite differences on random meshes and paths, lengths of known paths on a plane grid, zero
// energy at the current length, scale invariance, and rejection of degenerate input.
#include <gtest/gtest.h>

#include <cmath>

#include "constraint_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

constexpr const char* kId = "energy.length";

EnergySelection PathSelection(const SurfacePath& path, double target) {
  EnergySelection selection;
  selection.path = &path;
  selection.target = target;
  return selection;
}

TEST(EnergyLength, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Descriptor(kId);
  EXPECT_EQ(descriptor.id, kId);
  EXPECT_NE(descriptor.description.find("3.16"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(std::get<double>(descriptor.parameters[0].default_value), 1.0);
  EXPECT_THROW(MakeBlock(kId, {{"weight", -1.0}}), Error);
}

TEST(EnergyLength, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 3);
  const auto block = MakeBlock(kId, {{"weight", 0.7}});
  double worst = 0;
  for (bool closed : {false, true}) {
    // Interior points of random faces: each point depends on three vertices, and consecutive
    // points may share vertices (the deduplicated parameter blocks must accumulate columns).
    const SurfacePath random = RandomFacePath(sphere, 25, closed, closed ? 11 : 12);
    worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(random, 1.3)));
  }
  // Points at vertices and on an edge (zero barycentric weights drop vertices).
  SurfacePath mixed = PathThroughVertices(sphere, {0, 12, 13, 14}, false);
  MeshPoint on_edge = mixed.points[1];
  on_edge.barycentric = Eigen::Vector3d(0.3, 0.7, 0);
  mixed.points.insert(mixed.points.begin() + 1, on_edge);
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(mixed, 0.2)));
  std::cout << "energy.length worst Jacobian relative error: " << worst << "\n";
  EXPECT_LE(worst, 1e-6);
}

TEST(EnergyLength, VertexBlocksAreDeduplicated) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Positions deformed = grid.positions();
  // Two points in the same face: one residual over exactly that face's three vertices.
  SurfacePath path;
  MeshPoint a = OnPlane(grid, 0.1, 0.05), b = a;
  b.barycentric = Eigen::Vector3d(0.2, 0.3, 0.5);
  path.points = {a, b};
  ceres::Problem problem;
  EnergySelection selection = PathSelection(path, 1.0);
  ASSERT_EQ(MakeBlock(kId)->AddResiduals(Context(grid, deformed, selection), &problem), 1);
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::vector<double*> blocks;
  problem.GetParameterBlocksForResidualBlock(ids[0], &blocks);
  EXPECT_EQ(blocks.size(), 3u);
  EXPECT_EQ(problem.NumParameterBlocks(), 3);
}

TEST(EnergyLength, KnownLengthsOnAPlaneGrid) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Positions rest = grid.positions();
  // Along the x axis through vertices (0,0) ... (2,0): length 2.
  std::vector<int> row;
  for (int i = 0; i <= 4; ++i) row.push_back(NearestVertex(grid, Eigen::Vector3d(0.5 * i, 0, 0)));
  const SurfacePath straight = PathThroughVertices(grid, row, false);
  const double k = 0.5;
  const auto block = MakeBlock(kId, {{"weight", k}});
  // E = k ((l' - lhat) / l)^2 with l' = l = 2 and lhat = 1.5: k / 16.
  const Evaluation e1 = Evaluate(*block, grid, rest, PathSelection(straight, 1.5));
  std::cout << "straight path: E = " << e1.energy << " (expected " << k / 16 << ")\n";
  EXPECT_NEAR(e1.energy, k / 16, 1e-14);
  // A closed regular 48-gon of radius 0.7 around (1, 1.5) through face interiors and edges:
  // perimeter 2 n r sin(pi / n).
  SurfacePath polygon;
  polygon.closed = true;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    polygon.points.push_back(OnPlane(grid, 1 + 0.7 * std::cos(t), 1.5 + 0.7 * std::sin(t)));
  }
  const double perimeter = 2 * n * 0.7 * std::sin(M_PI / n);
  EXPECT_NEAR(PathLength(grid, rest, polygon), perimeter, 1e-12);
  // Target 2 l: E = k ((l - 2l)/l)^2 = k.
  const Evaluation e2 = Evaluate(*block, grid, rest, PathSelection(polygon, 2 * perimeter));
  std::cout << "48-gon perimeter " << perimeter << " (circle " << 2 * M_PI * 0.7
            << "): E at target 2l = " << e2.energy << " (expected " << k << ")\n";
  EXPECT_NEAR(e2.energy, k, 1e-12);
  // Stretch the plane by 1.5 in x and y: l' = 1.5 l, target l: E = k * 0.25.
  Positions stretched = rest;
  stretched.leftCols<2>() *= 1.5;
  const Evaluation e3 = Evaluate(*block, grid, stretched, PathSelection(polygon, perimeter));
  std::cout << "stretched 48-gon: E = " << e3.energy << " (expected " << 0.25 * k << ")\n";
  EXPECT_NEAR(e3.energy, 0.25 * k, 1e-12);
  ASSERT_EQ(e3.residuals.size(), 1u);
  EXPECT_NEAR(e3.residuals[0], std::sqrt(k) * 0.5, 1e-12) << "the residual is signed (l' - lhat)";
}

TEST(EnergyLength, ZeroAtTheCurrentLength) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 5);
  const SurfacePath path = RandomFacePath(sphere, 30, true, 6);
  const double current = PathLength(sphere, deformed, path);
  const Evaluation e = Evaluate(*MakeBlock(kId), sphere, deformed, PathSelection(path, current));
  std::cout << "deformed length " << current << ": E = " << e.energy << "\n";
  EXPECT_LT(e.energy, 1e-28);
  // And not zero elsewhere: 1% off gives (0.01 l'/l)^2.
  const double rest_length = PathLength(sphere, sphere.positions(), path);
  const Evaluation off = Evaluate(*MakeBlock(kId), sphere, deformed, PathSelection(path, 1.01 * current));
  EXPECT_NEAR(off.energy, std::pow(0.01 * current / rest_length, 2), 1e-15);
}

TEST(EnergyLength, MeasuresTheCurrentLength) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.05, 10);
  const SurfacePath path = RandomFacePath(sphere, 20, true, 13);
  EnergyContext context = Context(sphere, deformed, PathSelection(path, 0.0));  // no target needed
  const std::optional<double> length = MakeBlock(kId)->Measure(context);
  ASSERT_TRUE(length.has_value());
  std::cout << "Measure: " << *length << " (computed here " << PathLength(sphere, deformed, path) << ")\n";
  EXPECT_NEAR(*length, PathLength(sphere, deformed, path), 1e-12);
  context.selection.path = nullptr;
  EXPECT_THROW(MakeBlock(kId)->Measure(context), Error);
}

TEST(EnergyLength, ScaleInvariant) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.05, 8);
  const SurfacePath path = RandomFacePath(sphere, 20, false, 9);
  const auto block = MakeBlock(kId, {{"weight", 2.0}});
  const double target = 0.8 * PathLength(sphere, sphere.positions(), path);
  const double base = Evaluate(*block, sphere, sphere.positions() + displacement, PathSelection(path, target)).energy;
  EXPECT_GT(base, 1e-4);
  for (double s : {1e-3, 1e3}) {
    const Mesh scaled = Scaled(sphere, s);
    const double energy =
        Evaluate(*block, scaled, scaled.positions() + s * displacement, PathSelection(path, s * target)).energy;
    std::cout << "scale " << s << ": E = " << energy << " (unscaled " << base << ")\n";
    EXPECT_NEAR(energy, base, 1e-10 * base);
  }
}

TEST(EnergyLength, CollapsedSegmentRejectsTheStep) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const int a = NearestVertex(grid, Eigen::Vector3d(0, 0, 0)), b = NearestVertex(grid, Eigen::Vector3d(0.5, 0, 0));
  const SurfacePath path = PathThroughVertices(grid, {a, b}, false);
  Positions collapsed = grid.positions();
  collapsed.row(b) = collapsed.row(a);
  EXPECT_FALSE(Evaluate(*MakeBlock(kId), grid, collapsed, PathSelection(path, 1.0)).ok);
}

TEST(EnergyLength, RepeatedPointIsSkipped) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const int a = NearestVertex(grid, Eigen::Vector3d(0, 0, 0)), b = NearestVertex(grid, Eigen::Vector3d(0.5, 0, 0)),
            c = NearestVertex(grid, Eigen::Vector3d(1, 0, 0));
  // b twice, as where two shortest paths join.
  const SurfacePath path = PathThroughVertices(grid, {a, b, b, c}, false);
  const Evaluation e = Evaluate(*MakeBlock(kId), grid, grid.positions(), PathSelection(path, 2.0));
  EXPECT_TRUE(e.ok);
  EXPECT_NEAR(e.energy, 1.0, 1e-14);  // ((1 - 2) / 1)^2
}

TEST(EnergyLength, BadInputThrows) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Positions deformed = grid.positions();
  const auto block = MakeBlock(kId);
  ceres::Problem problem;
  const SurfacePath good = PathThroughVertices(grid, {0, 1}, false);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, EnergySelection{}), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(good, 0.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(good, -1.0)), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(good, NAN)), &problem), Error);
  SurfacePath one = good;
  one.points.resize(1);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(one, 1.0)), &problem), Error);
  SurfacePath bad_face = good;
  bad_face.points[0].face = grid.num_faces();
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(bad_face, 1.0)), &problem), Error);
  SurfacePath bad_weights = good;
  bad_weights.points[0].barycentric = Eigen::Vector3d(0.5, 0.6, 0);
  try {
    block->AddResiduals(Context(grid, deformed, PathSelection(bad_weights, 1.0)), &problem);
    ADD_FAILURE() << "accepted weights summing to 1.1";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("path point 0"), std::string::npos) << error.what();
  }
  const SurfacePath same = PathThroughVertices(grid, {0, 0}, false);
  EXPECT_THROW(block->AddResiduals(Context(grid, deformed, PathSelection(same, 1.0)), &problem), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
  EXPECT_EQ(MakeBlock(kId, {{"weight", 0.0}})->AddResiduals(Context(grid, deformed, PathSelection(good, 1.0)), &problem), 0);
}

}  // namespace
}  // namespace formwork
