// SPDX-License-Identifier: MIT
// energy.triangle_metric (per-triangle targets, thesis Figs. 3.5 and 3.18), loaded from the
// build tree's plugin folder: Jacobians against finite differences, the 60-degree targets of
// Fig. 3.18 on a grid of right triangles, area-only targets, zero energy at the current
// metric, scale invariance, per-vertex weights, and rejection of bad targets.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>

#include "constraint_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

constexpr const char* kId = "energy.triangle_metric";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

EnergySelection FaceTargets(const std::vector<int>* faces, const Eigen::VectorXd& targets) {
  EnergySelection selection;
  selection.faces = faces;
  selection.targets_per_element = &targets;
  return selection;
}

// Angles (at the face's vertices in order) and area of every face, computed here by acos.
Eigen::VectorXd CurrentMetric(const Mesh& mesh, const Positions& p) {
  const FaceIndices f = mesh.faces();
  Eigen::VectorXd metric(4 * f.rows());
  for (int i = 0; i < f.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p.row(f(i, k)), b = p.row(f(i, (k + 1) % 3)), c = p.row(f(i, (k + 2) % 3));
      metric[4 * i + k] = std::acos(std::clamp((b - a).normalized().dot((c - a).normalized()), -1.0, 1.0));
    }
    metric[4 * i + 3] = 0.5 * (p.row(f(i, 1)) - p.row(f(i, 0))).cross(p.row(f(i, 2)) - p.row(f(i, 0))).norm();
  }
  return metric;
}

TEST(EnergyTriangleMetric, DescriptorDeclaresWeights) {
  const EnergyBlockDescriptor& descriptor = Descriptor(kId);
  EXPECT_EQ(descriptor.id, kId);
  EXPECT_NE(descriptor.description.find("3.18"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 3u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(descriptor.parameters[1].name, "angle_weight");
  EXPECT_EQ(descriptor.parameters[2].name, "area_weight");
  for (const ParameterSpec& spec : descriptor.parameters) EXPECT_EQ(std::get<double>(spec.default_value), 1.0);
}

TEST(EnergyTriangleMetric, AnalyticJacobianMatchesFiniteDifferences) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 61);
  // Targets: the metric of another random deformation, so every residual is non-zero.
  Eigen::VectorXd targets =
      CurrentMetric(sphere, sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 62));
  const auto block = MakeBlock(kId, {{"weight", 0.9}, {"angle_weight", 2.0}, {"area_weight", 0.5}});
  double worst = CheckGradients(*block, sphere, deformed, FaceTargets(nullptr, targets));
  // Angles only on some faces, areas only on others, with per-vertex weights.
  for (int f = 0; f < sphere.num_faces(); f += 3) targets.segment<3>(4 * f).setConstant(kNaN);
  for (int f = 1; f < sphere.num_faces(); f += 3) targets[4 * f + 3] = kNaN;
  const Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(sphere.num_vertices(), 0.5, 1.5);
  worst = std::max(worst, CheckGradients(*block, sphere, deformed, FaceTargets(nullptr, targets), &weights));
  std::cout << "energy.triangle_metric worst Jacobian relative error: " << worst << "\n";
  EXPECT_LE(worst, 1e-6);
}

TEST(EnergyTriangleMetric, SixtyDegreeTargetsOnRightTriangles) {
  // Fig. 3.18: every angle 60 degrees, areas preserved. The grid's triangles are right isosceles
  // (45, 45, 90), so each face contributes 2 (pi/12)^2 + (pi/6)^2 = pi^2 / 24 and the area
  // weights sum to 1: E = k pi^2 / 24 whatever the face's vertex order.
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Eigen::VectorXd current = CurrentMetric(grid, grid.positions());
  Eigen::VectorXd targets = current;
  for (int f = 0; f < grid.num_faces(); ++f) targets.segment<3>(4 * f).setConstant(M_PI / 3);
  const double k = 0.7;
  const double energy = Evaluate(*MakeBlock(kId, {{"weight", k}}), grid, grid.positions(), FaceTargets(nullptr, targets)).energy;
  std::cout << std::setprecision(12) << "right triangles, 60-degree targets: E = " << energy << " (expected "
            << k * M_PI * M_PI / 24 << ")\n";
  EXPECT_NEAR(energy, k * M_PI * M_PI / 24, 1e-12);
  // Angles off: only the area term, which is zero at the current areas.
  EXPECT_LT(Evaluate(*MakeBlock(kId, {{"angle_weight", 0.0}}), grid, grid.positions(), FaceTargets(nullptr, targets)).energy,
            1e-28);
  // An equilateral triangle with 60-degree targets and its own area: zero.
  Positions p(3, 3);
  p << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  const Mesh equilateral = Mesh::FromArrays(p, f);
  Eigen::VectorXd one(4);
  one << M_PI / 3, M_PI / 3, M_PI / 3, std::sqrt(3.0) / 4;
  EXPECT_LT(Evaluate(*MakeBlock(kId), equilateral, p, FaceTargets(nullptr, one)).energy, 1e-28);
}

TEST(EnergyTriangleMetric, AreaTargets) {
  // Areas only, target twice each face's area: per face (sqrt(1/2) - sqrt(2))^2 = 1/2, so E = k/2
  // over all faces; over a patch, E = k/2 * (patch area / mesh area).
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Eigen::VectorXd targets = CurrentMetric(grid, grid.positions());
  for (int f = 0; f < grid.num_faces(); ++f) {
    targets.segment<3>(4 * f).setConstant(kNaN);
    targets[4 * f + 3] *= 2;
  }
  const double k = 1.3;
  const auto block = MakeBlock(kId, {{"weight", k}});
  const double energy = Evaluate(*block, grid, grid.positions(), FaceTargets(nullptr, targets)).energy;
  std::cout << "area targets x2: E = " << energy << " (expected " << k / 2 << ")\n";
  EXPECT_NEAR(energy, k / 2, 1e-12);
  const std::vector<int> patch = {0, 1, 2, 3, 4, 5};  // 6 of 48 equal faces
  Eigen::VectorXd patch_targets(24);
  for (int i = 0; i < 6; ++i) patch_targets.segment<4>(4 * i) = targets.segment<4>(4 * patch[i]);
  EXPECT_NEAR(Evaluate(*block, grid, grid.positions(), FaceTargets(&patch, patch_targets)).energy, k / 2 * 6 / 48, 1e-12);
  // Stretching x by 2 reaches the targets.
  Positions stretched = grid.positions();
  stretched.col(0) *= 2;
  EXPECT_LT(Evaluate(*block, grid, stretched, FaceTargets(nullptr, targets)).energy, 1e-26);
}

TEST(EnergyTriangleMetric, ZeroAtTheCurrentMetric) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 63);
  const Eigen::VectorXd current = CurrentMetric(sphere, deformed);
  const double energy = Evaluate(*MakeBlock(kId), sphere, deformed, FaceTargets(nullptr, current)).energy;
  std::cout << "targets = deformed metric: E = " << energy << "\n";
  EXPECT_LT(energy, 1e-24);
  EXPECT_GT(Evaluate(*MakeBlock(kId), sphere, sphere.positions(), FaceTargets(nullptr, current)).energy, 1e-4);
}

TEST(EnergyTriangleMetric, ScaleInvariant) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.03, 64);
  const Eigen::VectorXd targets =
      CurrentMetric(sphere, sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 65));
  const auto block = MakeBlock(kId);
  const double base = Evaluate(*block, sphere, sphere.positions() + displacement, FaceTargets(nullptr, targets)).energy;
  EXPECT_GT(base, 1e-4);
  for (double s : {1e-3, 1e3}) {
    Eigen::VectorXd scaled_targets = targets;
    for (int f = 0; f < sphere.num_faces(); ++f) scaled_targets[4 * f + 3] *= s * s;  // angles stay
    const Mesh scaled = Scaled(sphere, s);
    const double energy =
        Evaluate(*block, scaled, scaled.positions() + s * displacement, FaceTargets(nullptr, scaled_targets)).energy;
    std::cout << "scale " << s << ": E = " << energy << " (unscaled " << base << ")\n";
    EXPECT_NEAR(energy, base, 1e-9 * base);
  }
}

TEST(EnergyTriangleMetric, VertexWeightsUseTheFaceMean) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Eigen::VectorXd targets = CurrentMetric(grid, grid.positions());
  for (int f = 0; f < grid.num_faces(); ++f) targets[4 * f + 3] *= 2;
  const auto block = MakeBlock(kId, {{"angle_weight", 0.0}});
  const Eigen::VectorXd four = Eigen::VectorXd::Constant(grid.num_vertices(), 4.0);
  EXPECT_NEAR(Evaluate(*block, grid, grid.positions(), FaceTargets(nullptr, targets), &four).energy, 4 * 0.5, 1e-12);
}

TEST(EnergyTriangleMetric, HasNoSingleMeasuredValue) {
  // Its targets are per element; there is no one quantity for a factor or a report.
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  Positions p = grid.positions();
  const Eigen::VectorXd targets = CurrentMetric(grid, p);
  EXPECT_FALSE(MakeBlock(kId)->Measure(Context(grid, p, FaceTargets(nullptr, targets))).has_value());
}

TEST(EnergyTriangleMetric, DegenerateAndBadInput) {
  const Mesh grid = MakePlaneGrid(2.0, 3.0, 4, 6);
  const Eigen::VectorXd good = CurrentMetric(grid, grid.positions());
  const auto block = MakeBlock(kId);
  Positions collapsed = grid.positions();
  const FaceIndices f = grid.faces();
  collapsed.row(f(0, 2)) = 0.5 * (collapsed.row(f(0, 0)) + collapsed.row(f(0, 1)));
  EXPECT_FALSE(Evaluate(*block, grid, collapsed, FaceTargets(nullptr, good)).ok);
  Positions deformed = grid.positions();
  ceres::Problem problem;
  auto throws = [&](const EnergySelection& selection, const std::string& fragment) {
    try {
      block->AddResiduals(Context(grid, deformed, selection), &problem);
      ADD_FAILURE() << "accepted, expected an error with '" << fragment << "'";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    }
  };
  EnergySelection none;
  throws(none, "targets_per_element");
  throws(FaceTargets(nullptr, good.head(20)), "4 per face");
  Eigen::VectorXd bad_sum = good;
  bad_sum[0] += 0.1;
  throws(FaceTargets(nullptr, bad_sum), "sum to pi");
  Eigen::VectorXd partial = good;
  partial[1] = kNaN;
  throws(FaceTargets(nullptr, partial), "all three");
  Eigen::VectorXd negative = good;
  negative[3] = -1;
  throws(FaceTargets(nullptr, negative), "target area");
  const std::vector<int> twice = {0, 0};
  throws(FaceTargets(&twice, good.head(8)), "twice");
  const std::vector<int> outside = {48};
  throws(FaceTargets(&outside, good.head(4)), "outside");
  const std::vector<int> empty;
  throws(FaceTargets(&empty, Eigen::VectorXd()), "no faces");
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
}

}  // namespace
}  // namespace formwork
