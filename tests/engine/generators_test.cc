// SPDX-License-Identifier: MIT
// The analytic fixtures: sizes, exact radii, orientation, and argument checking.
#include "formwork/generators.h"

#include <cmath>

#include <gtest/gtest.h>

#include "formwork/geometry.h"
#include "test_files.h"

namespace formwork {
namespace {

// Signed volume by the divergence theorem: positive iff faces are oriented outward.
double SignedVolume(const Mesh& mesh) {
  const Positions p = mesh.positions();
  const FaceIndices f = mesh.faces();
  double volume = 0;
  for (int i = 0; i < f.rows(); ++i) {
    volume += Eigen::Vector3d(p.row(f(i, 0))).dot(Eigen::Vector3d(p.row(f(i, 1))).cross(Eigen::Vector3d(p.row(f(i, 2))))) / 6.0;
  }
  return volume;
}

TEST(Generators, IcosphereSizeRadiusAndOrientation) {
  const Mesh sphere = MakeIcosphere(0.5, 3);
  EXPECT_EQ(sphere.num_vertices(), 10 * 64 + 2);
  EXPECT_EQ(sphere.num_faces(), 20 * 64);
  const Positions p = sphere.positions();
  for (int v = 0; v < p.rows(); ++v) EXPECT_NEAR(p.row(v).norm(), 0.5, 1e-14);
  EXPECT_NEAR(SignedVolume(sphere), 4.0 / 3.0 * M_PI * 0.125, 0.01);
}

TEST(Generators, UvSphereIsClosedAndOutward) {
  const Mesh sphere = MakeUvSphere(1.0, 16, 32);
  EXPECT_EQ(sphere.num_vertices(), 15 * 32 + 2);
  EXPECT_GT(SignedVolume(sphere), 0.95 * 4.0 / 3.0 * M_PI);
}

TEST(Generators, TorusAreaAndOrientation) {
  const Mesh torus = MakeTorus(3.0, 1.0, 96, 48);
  // An inscribed polygonal torus: second-order errors of about (2 pi / 48)^2 / 12 relative.
  EXPECT_NEAR(SurfaceArea(torus) / (4 * M_PI * M_PI * 3.0), 1.0, 2e-3);
  EXPECT_NEAR(SignedVolume(torus) / (2 * M_PI * M_PI * 3.0), 1.0, 5e-3);
  EXPECT_LT(SurfaceArea(torus), 4 * M_PI * M_PI * 3.0);
}

TEST(Generators, SurfaceOfRevolutionFollowsProfileAndFacesOutward) {
  auto vase = [](double z) { return 1.0 + 0.3 * std::sin(2 * z); };
  const Mesh mesh = MakeSurfaceOfRevolution(vase, 0.0, 3.0, 30, 40);
  const Positions p = mesh.positions();
  for (int v = 0; v < p.rows(); ++v) {
    EXPECT_NEAR(std::hypot(p(v, 0), p(v, 1)), vase(p(v, 2)), 1e-12);
  }
  const auto normals = VertexNormals(mesh);
  for (int v = 0; v < p.rows(); ++v) {
    EXPECT_GT(normals(v, 0) * p(v, 0) + normals(v, 1) * p(v, 1), 0.0);
  }
}

TEST(Generators, CylinderAreaAndPlaneGridArea) {
  EXPECT_NEAR(SurfaceArea(MakeCylinder(1.0, 2.0, 4, 256)), 2 * M_PI * 2.0, 1e-3);
  const Mesh grid = MakePlaneGrid(3.0, 2.0, 6, 4);
  EXPECT_EQ(grid.num_vertices(), 35);
  EXPECT_EQ(grid.num_faces(), 48);
  EXPECT_NEAR(SurfaceArea(grid), 6.0, 1e-12);
  const auto normals = FaceNormals(grid);
  for (int f = 0; f < normals.rows(); ++f) EXPECT_NEAR(normals(f, 2), 1.0, 1e-15);
}

TEST(Generators, RefuseBadArguments) {
  EXPECT_FORMWORK_ERROR(MakeIcosphere(-1.0, 2), "radius must be positive");
  EXPECT_FORMWORK_ERROR(MakeTorus(1.0, 2.0, 8, 8), "minor radius < major radius");
  EXPECT_FORMWORK_ERROR(MakePlaneGrid(1, 1, 0, 3), "at least one cell");
  EXPECT_FORMWORK_ERROR(MakeSurfaceOfRevolution([](double z) { return z; }, -1, 1, 4, 8),
                        "profile radius must be positive");
}

}  // namespace
}  // namespace formwork
