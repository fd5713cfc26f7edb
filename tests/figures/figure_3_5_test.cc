// SPDX-License-Identifier: MIT
// Thesis Fig. 3.5: local against global area constraints. The area of a patch is scaled by 2.5
// while the length of a curve across it is held. One global area constraint (3.15) leaves the
// patch free to grow where the curve does not hold it; per-triangle area targets (the local
// form of 3.8, energy.triangle_metric) ask every triangle along the curve to grow 2.5 times
// too, which it cannot while its edge on the curve keeps its length and its angles are
// preserved (k_conf = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

constexpr int kCells = 30;  // 31 x 31 vertices on the unit square

// The unit square, bent into a shallow dome of height 0.01: on an exactly flat sheet the normal
// direction is a symmetric saddle (up and down are equal), so a patch that must grow could only
// push its surroundings aside within the plane.
Mesh ShallowDome() {
  Mesh mesh = MakePlaneGrid(1.0, 1.0, kCells, kCells);
  Positions p = mesh.positions();
  for (int v = 0; v < p.rows(); ++v) p(v, 2) = 0.01 * std::sin(M_PI * p(v, 0)) * std::sin(M_PI * p(v, 1));
  mesh.SetPositions(p);
  return mesh;
}

int GridVertex(int i, int j) { return i * (kCells + 1) + j; }

struct Case {
  Mesh mesh = ShallowDome();
  std::vector<int> patch = SelectFacesInSphere(mesh, Eigen::Vector3d(0.5, 0.5, 0), 0.25);
  DeformationSetup setup;
};

// The border fixed, the curve from (0.3, 0.5) to (0.7, 0.5) held at its length. Constraint
// weights k = 10 for every constraint, as in both variants.
Case BaseCase() {
  Case c;
  const double e = 1e-3;
  for (const auto& [point, normal] : {std::pair{Eigen::Vector3d(e, 0, 0), Eigen::Vector3d(1, 0, 0)},
                                      std::pair{Eigen::Vector3d(1 - e, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                                      std::pair{Eigen::Vector3d(0, e, 0), Eigen::Vector3d(0, 1, 0)},
                                      std::pair{Eigen::Vector3d(0, 1 - e, 0), Eigen::Vector3d(0, -1, 0)}}) {
    for (int v : SelectVerticesBelowPlane(c.mesh, point, normal)) c.setup.fixed.push_back(v);
  }
  std::sort(c.setup.fixed.begin(), c.setup.fixed.end());
  c.setup.fixed.erase(std::unique(c.setup.fixed.begin(), c.setup.fixed.end()), c.setup.fixed.end());
  DeformationConstraint curve;
  curve.type = "length";
  curve.label = "curve";
  curve.path = ShortestSurfacePath(c.mesh, {GridVertex(9, 15), GridVertex(21, 15)}, false);
  curve.factor = 1.0;
  curve.weight = 10.0;
  c.setup.constraints.push_back(curve);
  c.setup.solver.max_iterations = 30;
  return c;
}

TEST(Figure3_5, GlobalAreaConstraintMeetsBoth) {
  Case c = BaseCase();
  DeformationConstraint area;
  area.type = "area";
  area.label = "patch";
  area.faces = c.patch;
  area.factor = 2.5;
  area.weight = 10.0;
  c.setup.constraints.push_back(area);
  const DeformationResult result = Deform(c.mesh, c.setup, Plugins());
  figures::Print("global area", result);
  const double ratio = figures::PatchArea(figures::Deformed(c.mesh, result), c.patch) / figures::PatchArea(c.mesh, c.patch);
  std::cout << "  patch area ratio " << ratio << " (target 2.5), " << c.patch.size() << " faces\n";
  ASSERT_TRUE(result.positions.allFinite());
  EXPECT_LT(result.constraints.at(0).relative_error, 0.02);  // the curve's length
  EXPECT_LT(result.constraints.at(1).relative_error, 0.02);  // the patch's area
  EXPECT_NEAR(ratio, 2.5, 0.02 * 2.5);
}

TEST(Figure3_5, LocalAreaTargetsCannotMeetBoth) {
  Case c = BaseCase();
  DeformationConstraint local;
  local.type = "triangle_metric";
  local.label = "patch (per triangle)";
  local.faces = c.patch;
  // energy.triangle_metric: per face alpha-hat x 3 (NaN: no angle targets) and A-hat.
  const Eigen::VectorXd areas = FaceAreas(c.mesh);
  const double kNoTarget = std::numeric_limits<double>::quiet_NaN();
  local.element_targets.resize(4 * static_cast<Eigen::Index>(c.patch.size()));
  for (size_t k = 0; k < c.patch.size(); ++k) {
    local.element_targets.segment<3>(4 * k).setConstant(kNoTarget);
    local.element_targets[4 * k + 3] = 2.5 * areas[c.patch[k]];
  }
  local.weight = 10.0;
  c.setup.constraints.push_back(local);
  const DeformationResult result = Deform(c.mesh, c.setup, Plugins());
  figures::Print("local areas", result);
  const Mesh deformed = figures::Deformed(c.mesh, result);
  const double ratio = figures::PatchArea(deformed, c.patch) / figures::PatchArea(c.mesh, c.patch);
  // How far the triangles along the curve got: the ones the held curve constrains.
  const Eigen::VectorXd after = FaceAreas(deformed);
  double worst = std::numeric_limits<double>::infinity();
  for (int f : c.patch) worst = std::min(worst, after[f] / areas[f]);
  const double length_error = result.constraints.at(0).relative_error;
  std::cout << "  patch area ratio " << ratio << " (target 2.5, relative error " << figures::RelativeError(ratio, 2.5)
            << "), smallest triangle ratio " << worst << ", curve length relative error " << length_error << "\n";
  ASSERT_TRUE(result.positions.allFinite());
  // The same weights as the global case, and the two cannot both be met: the area falls short.
  EXPECT_GT(figures::RelativeError(ratio, 2.5), 0.05);
  EXPECT_LT(ratio, 2.5);
  EXPECT_GT(ratio, 1.5);  // regression bound: measured 2.25
  EXPECT_LT(length_error, 0.02);
}

}  // namespace
}  // namespace formwork
