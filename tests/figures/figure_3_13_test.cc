// SPDX-License-Identifier: MIT
// Thesis Fig. 3.13: the fandisk model (6475 vertices) with the length, the normal curvature and
// the area of a marked curve and patch each scaled by two, the bottom fixed, isometric
// preservation with a small curvature term (the weights of resources/constraints/fandisk_bend.json).
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/mesh_io.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

const Mesh& Fandisk() {
  static const Mesh mesh = ReadMesh(std::string(FORMWORK_TEST_MESH_DIR) + "/fandisk.off");
  return mesh;
}

DeformationSetup BaseSetup(const Mesh& mesh, int max_iterations) {
  DeformationSetup setup;
  setup.weights.conformal = 1.0;
  setup.weights.areal = 1.0;
  setup.weights.curvature = 1e-3;
  setup.fixed = SelectVerticesBelowPlane(mesh, Eigen::Vector3d(0, 0, -0.4), Eigen::Vector3d::UnitZ());
  setup.solver.max_iterations = max_iterations;
  return setup;
}

// The marked curve: the section z = 0.1, a loop of 288 points around the model.
SurfacePath MarkedCurve(const Mesh& mesh) {
  return PlaneSection(mesh, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::UnitZ());
}

void Check(const std::string& name, const Mesh& mesh, const DeformationSetup& setup, double tolerance) {
  const DeformationResult result = Deform(mesh, setup, Plugins());
  figures::Print(name, result);
  const Mesh deformed = figures::Deformed(mesh, result);
  const BoundingBox before = ComputeBoundingBox(mesh), after = ComputeBoundingBox(deformed);
  std::cout << "  bounding box diagonal " << before.diagonal().transpose() << " -> " << after.diagonal().transpose()
            << ", area " << SurfaceArea(mesh) << " -> " << SurfaceArea(deformed) << "\n";
  ASSERT_TRUE(result.positions.allFinite());
  const ConstraintOutcome& c = result.constraints.at(0);
  EXPECT_NEAR(c.target, 2 * c.initial, 1e-12 * c.target);
  EXPECT_LT(c.relative_error, tolerance);
  for (int v : setup.fixed) EXPECT_EQ(result.positions.row(v), mesh.positions().row(v));
}

TEST(Figure3_13, FandiskCurveLengthDoubled) {
  const Mesh& mesh = Fandisk();
  DeformationSetup setup = BaseSetup(mesh, 12);
  DeformationConstraint length;
  length.type = "length";
  length.label = "curve length";
  length.path = MarkedCurve(mesh);
  length.factor = 2.0;
  length.weight = 10.0;
  setup.constraints.push_back(length);
  Check("fandisk length x2", mesh, setup, 0.01);  // measured 0.2%
}

TEST(Figure3_13, FandiskNormalCurvatureDoubled) {
  const Mesh& mesh = Fandisk();
  DeformationSetup setup = BaseSetup(mesh, 12);
  DeformationConstraint bend;
  bend.type = "normal_curvature";
  bend.label = "curve normal curvature";
  bend.path = MarkedCurve(mesh);
  bend.factor = 2.0;
  bend.weight = 10.0;
  setup.constraints.push_back(bend);
  Check("fandisk normal curvature x2", mesh, setup, 0.02);  // measured 0.5%
}

TEST(Figure3_13, FandiskPatchAreaDoubled) {
  const Mesh& mesh = Fandisk();
  DeformationSetup setup = BaseSetup(mesh, 15);
  DeformationConstraint area;
  area.type = "area";
  area.label = "patch area";
  area.faces = SelectFacesInSphere(mesh, Eigen::Vector3d(0, 0, 0.5), 0.2);  // 620 faces on the top
  area.factor = 2.0;
  area.weight = 10.0;
  setup.constraints.push_back(area);
  Check("fandisk area x2", mesh, setup, 0.01);  // measured 0.1%
}

}  // namespace
}  // namespace formwork
