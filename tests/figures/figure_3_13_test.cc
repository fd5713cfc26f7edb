// SPDX-License-Identifier: MIT
// Thesis Fig. 3.13: the fandisk model (6475 vertices) with the length, the normal curvature and
// the area of a marked curve and patch each scaled by two, the bottom fixed, isometric
// preservation with a small curvature term (the weights of resources/constraints/fandisk_bend.json).
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <string>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/derivative_check.h"
#include "formwork/mesh_io.h"
#include "formwork/parameter.h"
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

// A constraint of `type` on the marked curve asking twice its current value, weight 10.
DeformationConstraint DoubledOnTheMarkedCurve(const Mesh& mesh, const std::string& type, const std::string& label) {
  DeformationConstraint constraint;
  constraint.type = type;
  constraint.label = label;
  constraint.path = MarkedCurve(mesh);
  constraint.factor = 2.0;
  constraint.weight = 10.0;
  return constraint;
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
  setup.constraints.push_back(DoubledOnTheMarkedCurve(mesh, "length", "curve length"));
  Check("fandisk length x2", mesh, setup, 0.01);  // measured 0.2%
}

TEST(Figure3_13, FandiskNormalCurvatureDoubled) {
  const Mesh& mesh = Fandisk();
  DeformationSetup setup = BaseSetup(mesh, 12);
  setup.constraints.push_back(DoubledOnTheMarkedCurve(mesh, "normal_curvature", "curve normal curvature"));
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

// The bend of resources/constraints/fandisk_bend.json (issue 3's benchmark) takes 1/4 or 1/2 of
// each Gauss-Newton step. At the solve's iterates the curvature energy and the normal curvature
// constraint match central differences (below; the curvature energy with h = 1e-8 edge, since
// near its umbilics larger steps measure the residuals' bending: 75 blocks above 1e-6 at h =
// 1e-6, 12 at 1e-7). This check found the one wrong derivative: at the straight creases
// (rank-one tensors, cylindric points) the vanishing curvature's derivative by the trace (A.5,
// the default cylindric_derivative) is off by the normal eigenvalue's derivative, relative error
// 0.49 to 0.63 in 4 blocks; "rotated_vector" (A.4 on the rotated basis vector) is the value's
// own derivative. It is not the default yet: it changes curvature processing on the fandisk (the
// one-sided clamp's worst kappa2 -15.0, where its test measured -9.2) and leaves this bend as
// slow (F 2.0708 after 30 steps against 2.0696). Along the steps themselves (steps 2 to 8 and 20
// to 23 measured) the directional derivatives of every term matched differences to 4e-9 ..
// 3.7e-6 relative; at the undeformed mesh the curvature energy's only to 0.1, at its exactly
// flat and cylindric vertices, where principal curvatures are not differentiable. What shortens
// the steps is the second order of the constraint: its linear model says every full step meets
// it (residual energy 3e-4 at step 1, 1e-5 at step 23), the full step gives 6906 (from 4549) at
// step 1 and 0.044 (from 0.0041) at step 23. The constraint asks every one of the 288 segments
// of a section that crosses the model's creases for one common curvature, twice the mean: a
// large change of the normals that a linear model follows only part way.
TEST(Figure3_13, BendJacobiansMatchDifferencesAtTheIterates) {
  const Mesh& mesh = Fandisk();
  DeformationSetup setup = BaseSetup(mesh, 3);
  setup.constraints.push_back(DoubledOnTheMarkedCurve(mesh, "normal_curvature", "curve normal curvature"));
  const DeformationResult result = Deform(mesh, setup, Plugins());
  figures::Print("fandisk bend, 3 steps", result);
  ASSERT_TRUE(result.positions.allFinite());
  ASSERT_EQ(result.summary.iterations, 3);

  auto check = [&](const std::string& id, const ParameterValues& values, const EnergySelection& selection,
                   double step) {
    const EnergyBlockDescriptor& descriptor = Plugins().GetEnergyBlock(id);
    const std::unique_ptr<EnergyBlock> block =
        descriptor.create(ResolveParameters(id, descriptor.parameters, values));
    DerivativeCheckOptions options;  // relative error <= 1e-6
    options.step = step;             // in mean edge lengths
    DerivativeCheckReport report = BeginDerivativeCheck(id, mesh, options);
    CheckDerivativesAt(*block, mesh, result.positions, selection, options, &report);
    std::cout << "  " << report.Summary() << "\n";
    return report;
  };
  const DerivativeCheckReport exact =
      check("energy.curvature", {{"cylindric_derivative", std::string("rotated_vector")}}, EnergySelection(), 1e-8);
  EXPECT_TRUE(exact.passed()) << exact.Summary();
  // A.5 fails exactly at a few crease vertices.
  const DerivativeCheckReport trace = check("energy.curvature", {}, EnergySelection(), 1e-8);
  EXPECT_GE(trace.num_failed, 1);
  EXPECT_LE(trace.num_failed, 10);
  EXPECT_GT(trace.max_relative_error, 0.1);
  EnergySelection along;
  along.path = &setup.constraints[0].path;
  along.target = result.constraints.at(0).target;
  const DerivativeCheckReport constraint = check("energy.normal_curvature", {}, along, 1e-6);
  EXPECT_TRUE(constraint.passed()) << constraint.Summary();
}

}  // namespace
}  // namespace formwork
