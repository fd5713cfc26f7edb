// SPDX-License-Identifier: MIT
// Thesis Fig. 3.11: the rim of a vase shortened to half its length with the bottom fixed, in an
// isometric (k_conf = k_areal = 1) and a conformal (k_conf = 1, k_areal = 0*) setting. The
// isometric vase keeps its areas and so its height, pulling the rim in; the conformal vase
// shrinks its upper part uniformly and loses height.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

constexpr int kRings = 125;
constexpr int kSegments = 64;  // 126 x 64 = 8064 vertices

// Belly at z = 0.5, neck at z = 1.5, flaring rim at z = 2.
Mesh Vase() {
  return MakeSurfaceOfRevolution([](double z) { return 0.6 + 0.3 * std::sin(M_PI * z); }, 0.0, 2.0, kRings, kSegments);
}

struct Outcome {
  DeformationResult result;
  Mesh deformed;
};

Outcome HalveTheRim(const Mesh& vase, double k_areal) {
  DeformationSetup setup;
  setup.weights.conformal = 1.0;
  setup.weights.areal = k_areal;
  setup.fixed = SelectVerticesBelowPlane(vase, Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d::UnitZ());
  std::vector<int> rim;
  for (int j = 0; j < kSegments; ++j) rim.push_back(kRings * kSegments + j);  // the last ring
  DeformationConstraint length;
  length.type = "length";
  length.label = "rim";
  length.path = ShortestSurfacePath(vase, rim, true);
  length.factor = 0.5;
  // k = 10 leaves the isometric rim 1.6% long after 15 steps (the metric energies resist);
  // k = 30 brings it to 0.6%.
  length.weight = 30.0;
  setup.constraints.push_back(length);
  setup.solver.max_iterations = 15;
  Outcome outcome;
  outcome.result = Deform(vase, setup, Plugins());
  outcome.deformed = figures::Deformed(vase, outcome.result);
  return outcome;
}

TEST(Figure3_11, VaseRimHalvedIsometricAndConformal) {
  const Mesh vase = Vase();
  const Outcome isometric = HalveTheRim(vase, 1.0);
  const Outcome conformal = HalveTheRim(vase, 1e-5);
  const double height = ComputeBoundingBox(vase).diagonal().z();
  const double area = SurfaceArea(vase);
  for (const auto& [name, o] : {std::pair<const char*, const Outcome*>{"isometric (1, 1)", &isometric},
                                {"conformal (1, 0*)", &conformal}}) {
    figures::Print(name, o->result);
    std::cout << "  height " << height << " -> " << ComputeBoundingBox(o->deformed).diagonal().z() << ", area "
              << area << " -> " << SurfaceArea(o->deformed) << "\n";
    ASSERT_TRUE(o->result.positions.allFinite());
    EXPECT_LT(o->result.constraints.at(0).relative_error, 0.01);
  }
  double largest_difference = 0;
  for (int v = 0; v < vase.num_vertices(); ++v) {
    largest_difference = std::max(largest_difference, (isometric.result.positions.row(v) - conformal.result.positions.row(v)).norm());
  }
  std::cout << "largest distance between the two results " << largest_difference << " (vase height " << height << ")\n";
  // Isometric: area and height kept (within 2% and 1%).
  EXPECT_NEAR(SurfaceArea(isometric.deformed) / area, 1.0, 0.02);
  EXPECT_NEAR(ComputeBoundingBox(isometric.deformed).diagonal().z() / height, 1.0, 0.01);
  // Conformal: the upper part shrinks; measured height 1.68 of 2 and area 7.31 of 9.0.
  EXPECT_LT(ComputeBoundingBox(conformal.deformed).diagonal().z() / height, 0.9);
  EXPECT_LT(SurfaceArea(conformal.deformed) / area, 0.9);
  // Different editing semantics: the two shapes differ by a good part of the vase's size.
  EXPECT_GT(largest_difference, 0.1 * height);
}

}  // namespace
}  // namespace formwork
