// SPDX-License-Identifier: MIT
// Plane sections: exact polygon perimeters on a cylinder and a torus, planes through vertices,
// open sections of a grid ending on its boundary, the loop nearest to the given point, errors.
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/selection.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

// Every point lies on the plane and on an edge of its face (coordinates >= 0, sum 1, one 0).
void ExpectOnPlaneAndEdges(const Mesh& mesh, const SurfacePath& path, const Eigen::Vector3d& point,
                           const Eigen::Vector3d& normal) {
  ASSERT_FALSE(path.points.empty());
  for (size_t i = 0; i < path.points.size(); ++i) {
    const MeshPoint& p = path.points[i];
    ASSERT_GE(p.face, 0);
    ASSERT_LT(p.face, mesh.num_faces());
    EXPECT_GE(p.barycentric.minCoeff(), 0.0) << i;
    EXPECT_EQ(p.barycentric.minCoeff(), 0.0) << i;
    EXPECT_NEAR(p.barycentric.sum(), 1.0, 1e-15) << i;
    EXPECT_LT(std::abs((p.Position(mesh) - point).dot(normal.normalized())), 1e-12) << i;
  }
}

double ShoelaceXY(const Mesh& mesh, const SurfacePath& path) {
  double twice = 0;
  const size_t n = path.points.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = path.points[i].Position(mesh);
    const Eigen::Vector3d b = path.points[(i + 1) % n].Position(mesh);
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return twice / 2;
}

TEST(PlaneSection, CylinderBetweenRingsIsTheInscribedPolygon) {
  // Rings at z = 0, 0.5, 1, 1.5, 2. The plane z = 0.7 crosses the 32 vertical edges (points on
  // the circle) and the 32 diagonals (points on the chords between them), so the loop has 64
  // points and exactly the perimeter of the regular 32-gon, slightly less than 2 pi r.
  const int n = 32;
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 4, n);
  const Eigen::Vector3d point(0, 0, 0.7), normal(0, 0, 1);
  const SurfacePath loop = PlaneSection(cylinder, point, normal);
  EXPECT_TRUE(loop.closed);
  EXPECT_EQ(loop.points.size(), 64u);
  ExpectOnPlaneAndEdges(cylinder, loop, point, normal);
  const double perimeter = 2 * n * std::sin(M_PI / n);
  std::printf("cylinder r=1, 32 segments, z=0.7: length %.15f, polygon %.15f, 2 pi r %.15f\n",
              loop.Length(cylinder), perimeter, 2 * M_PI);
  EXPECT_NEAR(loop.Length(cylinder), perimeter, 1e-12);
  EXPECT_LT(loop.Length(cylinder), 2 * M_PI);
  EXPECT_GT(loop.Length(cylinder), 0.99 * 2 * M_PI);
  // Oriented along (plane normal) x (surface normal): counter-clockwise seen from +z, with the
  // area of the 32-gon.
  EXPECT_NEAR(ShoelaceXY(cylinder, loop), n / 2.0 * std::sin(2 * M_PI / n), 1e-12);
  // The opposite normal reverses it.
  EXPECT_NEAR(ShoelaceXY(cylinder, PlaneSection(cylinder, point, -normal)),
              -n / 2.0 * std::sin(2 * M_PI / n), 1e-12);
}

TEST(PlaneSection, CylinderThroughARingFollowsItsVertices) {
  const int n = 20;
  const Mesh cylinder = MakeCylinder(1.5, 2.0, 4, n);
  const Eigen::Vector3d point(0.3, -0.2, 1.0), normal(0, 0, -2);  // z = 1 is ring 2 exactly
  const SurfacePath loop = PlaneSection(cylinder, point, normal);
  EXPECT_TRUE(loop.closed);
  ASSERT_EQ(loop.points.size(), static_cast<size_t>(n));
  std::set<int> ring;
  for (const MeshPoint& p : loop.points) ring.insert(testing::VertexOf(cylinder, p));
  std::set<int> expected;
  for (int j = 0; j < n; ++j) expected.insert(2 * n + j);
  EXPECT_EQ(ring, expected);
  EXPECT_TRUE(testing::RunsAlongEdges(cylinder, loop));
  ExpectOnPlaneAndEdges(cylinder, loop, point, normal);
  EXPECT_NEAR(loop.Length(cylinder), 2 * n * 1.5 * std::sin(M_PI / n), 1e-12);
}

TEST(PlaneSection, TiltedPlaneOnCylinder) {
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 8, 40);
  const Eigen::Vector3d point(0, 0, 1), normal(0.3, 0.1, 1);
  const SurfacePath loop = PlaneSection(cylinder, point, normal);
  EXPECT_TRUE(loop.closed);
  ExpectOnPlaneAndEdges(cylinder, loop, point, normal);
  // An ellipse with semi-axes 1 and |n| / n_z in the plane, inscribed: a bit shorter.
  const double a = 1.0, b = normal.norm() / normal.z();
  const double ellipse = M_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));  // Ramanujan
  EXPECT_LT(loop.Length(cylinder), ellipse);
  EXPECT_GT(loop.Length(cylinder), 0.99 * ellipse);
}

TEST(PlaneSection, TorusNearestLoop) {
  // z = 0 cuts the torus in its outer (v = 0, radius R + r) and inner (v = pi, radius R - r)
  // vertex rings; z = r sin(pi) ~ 1e-17 counts as on the plane. Both loops are regular 24-gons.
  const double R = 2.0, r = 0.5;
  const int n = 24;
  const Mesh torus = MakeTorus(R, r, n, 12);
  const Eigen::Vector3d normal(0, 0, 1);
  struct Case {
    Eigen::Vector3d point;
    double radius;
  };
  // `point` is on the plane; the loop nearest to it is chosen.
  for (const Case& c : {Case{{1.4, 0, 0}, R - r}, Case{{0, -1.0, 0}, R - r},
                        Case{{0.1, 0.2, 0}, R - r}, Case{{2.7, 0, 0}, R + r},
                        Case{{-1.5, -1.6, 0}, R + r}, Case{{0, 2.1, 0}, R + r}}) {
    const SurfacePath loop = PlaneSection(torus, c.point, normal);
    EXPECT_TRUE(loop.closed);
    EXPECT_EQ(loop.points.size(), static_cast<size_t>(n));
    ExpectOnPlaneAndEdges(torus, loop, c.point, normal);
    for (const MeshPoint& p : loop.points) {
      EXPECT_NEAR(p.Position(torus).head<2>().norm(), c.radius, 1e-12);
    }
    EXPECT_NEAR(loop.Length(torus), 2 * n * c.radius * std::sin(M_PI / n), 1e-12);
  }
}

TEST(PlaneSection, TorusBetweenVertices) {
  // An odd number of tube segments puts no vertex at v = pi: the inner loop crosses edges.
  const Mesh torus = MakeTorus(2.0, 0.5, 30, 7);
  const Eigen::Vector3d normal(0, 0, 1);
  const SurfacePath inner = PlaneSection(torus, {1.5, 0, 0}, normal);
  const SurfacePath outer = PlaneSection(torus, {2.5, 0, 0}, normal);
  ExpectOnPlaneAndEdges(torus, inner, {1.5, 0, 0}, normal);
  ExpectOnPlaneAndEdges(torus, outer, {2.5, 0, 0}, normal);
  EXPECT_TRUE(inner.closed && outer.closed);
  for (const MeshPoint& p : inner.points) EXPECT_LT(p.Position(torus).head<2>().norm(), 1.6);
  for (const MeshPoint& p : outer.points) {
    EXPECT_NEAR(p.Position(torus).head<2>().norm(), 2.5, 1e-12);
  }
}

TEST(PlaneSection, GridThroughAColumnOfVertices) {
  // x = 0.5 is the vertex column i = 5 of a 10 x 10 grid: an open line through its 11 vertices.
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 10, 10);
  const SurfacePath line = PlaneSection(grid, {0.5, 0.5, 0}, {1, 0, 0});
  EXPECT_FALSE(line.closed);
  ASSERT_EQ(line.points.size(), 11u);
  std::set<int> column;
  for (const MeshPoint& p : line.points) column.insert(testing::VertexOf(grid, p));
  EXPECT_EQ(column, (std::set<int>{55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65}));
  EXPECT_TRUE(testing::RunsAlongEdges(grid, line));
  EXPECT_NEAR(line.Length(grid), 1.0, 1e-15);
}

TEST(PlaneSection, OpenGridSectionEndsOnTheBoundary) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 10, 10);
  const Eigen::Vector3d point(0.43, 0.5, 0), normal(1, 0.5, 0);
  const SurfacePath line = PlaneSection(grid, point, normal);
  EXPECT_FALSE(line.closed);
  ExpectOnPlaneAndEdges(grid, line, point, normal);
  // The segment from (0.68, 0) to (0.18, 1).
  EXPECT_NEAR(line.Length(grid), std::sqrt(1.25), 1e-12);
  const TriMesh& om = grid.om();
  for (const MeshPoint* end : {&line.points.front(), &line.points.back()}) {
    const double y = end->Position(grid).y();
    EXPECT_TRUE(std::abs(y) < 1e-15 || std::abs(y - 1) < 1e-15) << y;
    // The edge it lies on (the two corners of non-zero weight) is a boundary edge.
    std::vector<TriMesh::VertexHandle> corners;
    int k = 0;
    for (const auto vh : om.fv_range(TriMesh::FaceHandle(end->face))) {
      if (end->barycentric[k++] != 0.0) corners.push_back(vh);
    }
    ASSERT_EQ(corners.size(), 2u);
    EXPECT_TRUE(om.is_boundary(om.edge_handle(om.find_halfedge(corners[0], corners[1]))));
  }
}

TEST(PlaneSection, IcosphereEquatorThroughVertices) {
  // Subdivision 3 has 32 vertices exactly on z = 0; the section passes through them.
  const Mesh sphere = MakeIcosphere(1.0, 3);
  const SurfacePath loop = PlaneSection(sphere, {0, 0, 0}, {0, 0, 1});
  EXPECT_TRUE(loop.closed);
  ExpectOnPlaneAndEdges(sphere, loop, {0, 0, 0}, {0, 0, 1});
  int at_vertices = 0;
  for (const MeshPoint& p : loop.points) at_vertices += testing::VertexOf(sphere, p) >= 0;
  EXPECT_EQ(at_vertices, 32);
  EXPECT_LT(loop.Length(sphere), 2 * M_PI);
  EXPECT_GT(loop.Length(sphere), 0.99 * 2 * M_PI);
}

TEST(PlaneSection, RandomPlanesThroughVerticesAreCleanClosedCurves) {
  // Planes through a vertex in random directions: the snapped-vertex case at every step. On a
  // closed mesh every section is closed, lies on the plane and has no zero-length segment.
  const Mesh torus = MakeTorus(2.0, 0.6, 20, 11);
  std::srand(7);
  auto uniform = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int trial = 0; trial < 200; ++trial) {
    const int v = std::rand() % torus.num_vertices();
    const Eigen::Vector3d point = torus.point(v), normal(uniform(), uniform(), uniform());
    const SurfacePath path = PlaneSection(torus, point, normal);
    ASSERT_TRUE(path.closed) << "trial " << trial;
    ASSERT_GE(path.points.size(), 3u);
    ExpectOnPlaneAndEdges(torus, path, point, normal);
    const size_t n = path.points.size();
    for (size_t i = 0; i < n; ++i) {
      ASSERT_GT((path.points[(i + 1) % n].Position(torus) - path.points[i].Position(torus)).norm(),
                1e-9)
          << "trial " << trial << " segment " << i;
    }
  }
}

TEST(PlaneSection, ScaleInvariant) {
  // The torus of TorusNearestLoop scaled by 1e-6 and 1e6: the same loops, scaled.
  for (const double scale : {1e-6, 1.0, 1e6}) {
    Mesh torus = MakeTorus(2.0, 0.5, 24, 12);
    torus.SetPositions(torus.positions() * scale);
    const SurfacePath inner = PlaneSection(torus, Eigen::Vector3d(1.4, 0, 0) * scale, {0, 0, 1});
    EXPECT_EQ(inner.points.size(), 24u) << scale;
    EXPECT_NEAR(inner.Length(torus) / scale, 2 * 24 * 1.5 * std::sin(M_PI / 24), 1e-9) << scale;
  }
}

TEST(PlaneSection, Errors) {
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 4, 16);
  const std::string where = "selector plane_section";
  EXPECT_SELECTOR_ERROR(PlaneSection(cylinder, {0, 0, 1}, {0, 0, 0}), where, "non-zero");
  EXPECT_SELECTOR_ERROR(PlaneSection(cylinder, {0, 0, 5}, {0, 0, 1}), where,
                        "the plane through [0, 0, 5] with normal [0, 0, 1] does not cut the mesh");
  // The grid lies in its plane: nothing is cut.
  EXPECT_SELECTOR_ERROR(PlaneSection(MakePlaneGrid(1, 1, 3, 3), {0, 0, 0}, {0, 0, 1}), where,
                        "does not cut");
  // A plane touching a UV sphere only at its pole is a point, not a curve.
  EXPECT_SELECTOR_ERROR(PlaneSection(MakeUvSphere(1.0, 8, 12), {0, 0, 1}, {0, 0, 1}), where,
                        "does not cut");
}

}  // namespace
}  // namespace formwork
