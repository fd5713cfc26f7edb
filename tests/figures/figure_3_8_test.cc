// SPDX-License-Identifier: MIT
// Thesis Fig. 3.8 (cf. Fig. 2 of Botsch et al. 2006): a handle translated on a bumpy plane. The
// non-linear metric energies rotate the surface detail with the bending surface although the
// handle is only translated: a bump's top normal turns with the base surface around it, instead
// of staying vertical as under a linear (translation-only) deformation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/Eigenvalues>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

constexpr double kBumpHeight = 0.08;
constexpr double kBumpWidth = 0.06;  // Gaussian sigma
const std::vector<Eigen::Vector2d> kBumps = {{0.5, 0.5}, {1.0, 0.5}, {1.5, 0.5}};

// [0, 2] x [0, 1], 60 x 30 cells (1891 vertices), three Gaussian bumps along the middle.
Mesh BumpyPlane() {
  Mesh mesh = MakePlaneGrid(2.0, 1.0, 60, 30);
  Positions p = mesh.positions();
  for (int v = 0; v < p.rows(); ++v) {
    for (const Eigen::Vector2d& c : kBumps) {
      p(v, 2) += kBumpHeight * std::exp(-(p.row(v).head<2>().transpose() - c).squaredNorm() / (2 * kBumpWidth * kBumpWidth));
    }
  }
  mesh.SetPositions(p);
  return mesh;
}

double AngleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

struct BumpFrame {
  Eigen::Vector3d top_normal;   // vertex normal at the bump's top
  Eigen::Vector3d base_normal;  // normal of the plane fitted to a ring around the bump
};

// The ring: vertices between 4 and 5 sigma from the bump's centre in the undeformed plane,
// where the bump has decayed to below 3e-4 of its height.
BumpFrame Frame(const Mesh& undeformed, const Mesh& mesh, const Eigen::Vector2d& centre) {
  const Positions rest = undeformed.positions();
  const Positions p = mesh.positions();
  const auto normals = VertexNormals(mesh);
  int top = 0;
  std::vector<int> ring;
  for (int v = 0; v < rest.rows(); ++v) {
    const double d = (rest.row(v).head<2>().transpose() - centre).norm();
    if (d < (rest.row(top).head<2>().transpose() - centre).norm()) top = v;
    if (d > 4 * kBumpWidth && d < 5 * kBumpWidth) ring.push_back(v);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
  for (int v : ring) {
    mean += p.row(v).transpose() / ring.size();
    normal_sum += normals.row(v).transpose();
  }
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int v : ring) covariance += (p.row(v).transpose() - mean) * (p.row(v).transpose() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d base = eigen.eigenvectors().col(0);  // smallest eigenvalue: the plane's normal
  if (base.dot(normal_sum) < 0) base = -base;
  return {normals.row(top).transpose(), base};
}

TEST(Figure3_8, TranslatedHandleRotatesTheBumps) {
  const Mesh plane = BumpyPlane();
  DeformationSetup setup;
  setup.weights.conformal = 1.0;  // isometric preservation
  setup.weights.areal = 1.0;
  setup.fixed = SelectVerticesBelowPlane(plane, Eigen::Vector3d(0.08, 0, 0), Eigen::Vector3d::UnitX());
  DeformationConstraint handle;
  handle.type = "position";
  handle.label = "handle";
  handle.vertices = SelectVerticesInBox(plane, Eigen::Vector3d(1.92, -1, -1), Eigen::Vector3d(3, 2, 1));
  handle.translate = Eigen::Vector3d(0, 0, 0.6);  // a pure translation, 30% of the length
  setup.constraints.push_back(handle);
  setup.solver.max_iterations = 30;
  const DeformationResult result = Deform(plane, setup, Plugins());
  figures::Print("bumpy plane", result);
  ASSERT_TRUE(result.positions.allFinite());
  const Mesh deformed = figures::Deformed(plane, result);
  EXPECT_EQ(result.constraints.at(0).relative_error, 0.0);  // hard: exactly there
  double largest_base_rotation = 0;
  for (const Eigen::Vector2d& centre : kBumps) {
    const BumpFrame before = Frame(plane, plane, centre);
    const BumpFrame after = Frame(plane, deformed, centre);
    const double base_rotation = AngleDegrees(before.base_normal, after.base_normal);
    const double top_rotation = AngleDegrees(before.top_normal, after.top_normal);
    const double tilt_before = AngleDegrees(before.top_normal, before.base_normal);
    const double tilt_after = AngleDegrees(after.top_normal, after.base_normal);
    std::cout << "  bump at x = " << centre.x() << ": base surface turned " << base_rotation
              << " deg, top normal turned " << top_rotation << " deg; top against base " << tilt_before
              << " -> " << tilt_after << " deg\n";
    largest_base_rotation = std::max(largest_base_rotation, base_rotation);
    // The detail turns with the surface: its normal stays within 2 degrees of the base
    // normal, and turns by the base's rotation within 15% of it.
    EXPECT_LT(tilt_after, 2.0);
    EXPECT_NEAR(top_rotation, base_rotation, 0.15 * base_rotation + 0.5);
  }
  EXPECT_GT(largest_base_rotation, 15.0);  // the surface did bend substantially
}

}  // namespace
}  // namespace formwork
