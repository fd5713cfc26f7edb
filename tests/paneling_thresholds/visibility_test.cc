// SPDX-License-Identifier: MIT
// Visibility from viewpoints (formwork/visibility.h) on an analytic case: a ground plane with a
// wall across it. Points behind the wall are hidden from an eye in front of it, every point in
// front is seen, and the nearest distance is the exact eye-to-point distance.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "formwork/adaptive_thresholds.h"
#include "formwork/error.h"
#include "formwork/visibility.h"

namespace formwork {
namespace {

// The plane z = 0 over [0, 10]^2 (10 x 10 quads, split) and a wall x = 5, y in [-1, 11],
// z in [0, 3], as one mesh: the wall is part of the design surface.
Mesh PlaneWithWall() {
  const int n = 10;
  Positions positions((n + 1) * (n + 1) + 4, 3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) positions.row(j * (n + 1) + i) << i, j, 0;
  }
  const int w = (n + 1) * (n + 1);
  positions.row(w + 0) << 5, -1, 0;
  positions.row(w + 1) << 5, 11, 0;
  positions.row(w + 2) << 5, 11, 3;
  positions.row(w + 3) << 5, -1, 3;
  FaceIndices faces(2 * n * n + 2, 3);
  int f = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      faces.row(f++) << a, a + 1, a + n + 2;
      faces.row(f++) << a, a + n + 2, a + n + 1;
    }
  }
  faces.row(f++) << w, w + 1, w + 2;
  faces.row(f++) << w, w + 2, w + 3;
  return Mesh::FromArrays(positions, faces, "plane with wall");
}

// Points on the plane at x = 0.25, 0.75, ..., 9.75 (off the wall), y = 2.5, 5, 7.5.
Eigen::MatrixX3d PlanePoints() {
  Eigen::MatrixX3d points(60, 3);
  int k = 0;
  for (double y : {2.5, 5.0, 7.5}) {
    for (int i = 0; i < 20; ++i) points.row(k++) << 0.25 + 0.5 * i, y, 0.0;
  }
  return points;
}

TEST(Visibility, WallHidesThePointsBehindIt) {
  const Mesh mesh = PlaneWithWall();
  const Eigen::MatrixX3d points = PlanePoints();
  const Eigen::Vector3d eye(2.0, 5.0, 1.7);
  const PointVisibility v = ComputeVisibility(mesh, points, {eye}, 2);
  int seen = 0, hidden = 0;
  for (Eigen::Index k = 0; k < points.rows(); ++k) {
    const Eigen::Vector3d p = points.row(k).transpose();
    if (p.x() < 5) {
      // In front of the wall: seen, from exactly the eye's distance.
      EXPECT_EQ(v.visibility[k], 1.0) << "point " << k;
      EXPECT_NEAR(v.nearest[k], (eye - p).norm(), 1e-12) << "point " << k;
      ++seen;
    } else {
      // Behind it: the line of sight crosses x = 5 below the eye height, under the wall top.
      EXPECT_EQ(v.visibility[k], 0.0) << "point " << k;
      EXPECT_TRUE(std::isinf(v.nearest[k])) << "point " << k;
      ++hidden;
    }
  }
  std::printf("eye (2, 5, 1.7): %d points seen, %d hidden behind the wall\n", seen, hidden);
  EXPECT_EQ(seen, 30);
  EXPECT_EQ(hidden, 30);
}

TEST(Visibility, ShareAndNearestOverTwoViewpoints) {
  const Mesh mesh = PlaneWithWall();
  const Eigen::MatrixX3d points = PlanePoints();
  // One eye on each side of the wall, and a third high above the wall that sees everything.
  const std::vector<Eigen::Vector3d> eyes = {{2.0, 5.0, 1.7}, {8.0, 5.0, 1.7}, {5.0, 5.0, 40.0}};
  const PointVisibility v = ComputeVisibility(mesh, points, eyes, 2);
  for (Eigen::Index k = 0; k < points.rows(); ++k) {
    const Eigen::Vector3d p = points.row(k).transpose();
    const Eigen::Vector3d& own = p.x() < 5 ? eyes[0] : eyes[1];
    EXPECT_NEAR(v.visibility[k], 2.0 / 3.0, 1e-15) << "point " << k;
    EXPECT_NEAR(v.nearest[k], std::min((own - p).norm(), (eyes[2] - p).norm()), 1e-12) << "point " << k;
  }
  std::printf("point (0.25, 2.5, 0): visibility %.4f, nearest %.6f m\n", v.visibility[0], v.nearest[0]);
  // The same on one thread: the parallel queries change nothing.
  const PointVisibility serial = ComputeVisibility(mesh, points, eyes, 1);
  EXPECT_EQ(serial.visibility, v.visibility);
  EXPECT_EQ(serial.nearest, v.nearest);
}

TEST(Visibility, ViewpointsAlongAPath) {
  GroundPath path;
  path.points = {{0, 0, 0}, {10, 0, 0}, {10, 4, 0}};
  path.eye_height = 1.5;
  const std::vector<Eigen::Vector3d> eyes = SampleViewpoints({path}, 3.0);
  // Arc lengths 0, 3, 6, 9, 12 and the end at 14.
  ASSERT_EQ(eyes.size(), 6u);
  EXPECT_TRUE(eyes[0].isApprox(Eigen::Vector3d(0, 0, 1.5)));
  EXPECT_TRUE(eyes[3].isApprox(Eigen::Vector3d(9, 0, 1.5)));
  EXPECT_TRUE(eyes[4].isApprox(Eigen::Vector3d(10, 2, 1.5)));
  EXPECT_TRUE(eyes[5].isApprox(Eigen::Vector3d(10, 4, 1.5)));

  GroundPath short_path;
  short_path.points = {{0, 0, 0}};
  EXPECT_THROW(SampleViewpoints({short_path}, 1.0), Error);
  GroundPath no_eyes = path;
  no_eyes.eye_height = 0;
  EXPECT_THROW(SampleViewpoints({no_eyes}, 1.0), Error);
  EXPECT_THROW(SampleViewpoints({path}, 0.0), Error);
}

TEST(VisibilityThreshold, MonotoneBetweenMinAndMax) {
  const double lo = 1, hi = 6, near = 10, far = 50, full = 0.5;
  const double inf = std::numeric_limits<double>::infinity();
  // The ends: unseen and far are loose, seen often from near is tight.
  EXPECT_DOUBLE_EQ(VisibilityThreshold(0.0, inf, lo, hi, near, far, full), hi);
  EXPECT_DOUBLE_EQ(VisibilityThreshold(1.0, 60.0, lo, hi, near, far, full), hi);
  EXPECT_DOUBLE_EQ(VisibilityThreshold(1.0, 5.0, lo, hi, near, far, full), lo);
  EXPECT_DOUBLE_EQ(VisibilityThreshold(0.5, 10.0, lo, hi, near, far, full), lo);
  // Halfway in distance at full visibility: halfway between.
  EXPECT_DOUBLE_EQ(VisibilityThreshold(0.8, 30.0, lo, hi, near, far, full), 3.5);
  // A quarter of the viewpoints (half of full visibility), near: halfway.
  EXPECT_DOUBLE_EQ(VisibilityThreshold(0.25, 0.0, lo, hi, near, far, full), 3.5);
  double previous = -1;
  for (int k = 0; k <= 20; ++k) {  // non-increasing in visibility
    const double t = VisibilityThreshold(k / 20.0, 20.0, lo, hi, near, far, full);
    if (k > 0) EXPECT_LE(t, previous);
    EXPECT_GE(t, lo);
    EXPECT_LE(t, hi);
    previous = t;
  }
  previous = -1;
  for (int k = 0; k <= 20; ++k) {  // non-decreasing in distance
    const double t = VisibilityThreshold(0.3, 3.0 * k, lo, hi, near, far, full);
    if (k > 0) EXPECT_GE(t, previous);
    previous = t;
  }
}

}  // namespace
}  // namespace formwork
