// SPDX-License-Identifier: MIT
// TriangulateImage refuses bad input with one-line messages naming the element, before building
// anything, and survives the awkward but valid inputs (overlapping curves, pins on curves).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/image_mesh.h"

namespace formwork {
namespace {

using Eigen::Vector2d;

ImageCurve Open(std::vector<Vector2d> points) { return ImageCurve{std::move(points), false}; }
ImageCurve Closed(std::vector<Vector2d> points) { return ImageCurve{std::move(points), true}; }

// The message TriangulateImage throws, or "" if it does not throw.
std::string ErrorOf(int width, int height, const std::vector<ImageCurve>& curves,
                    const std::vector<Vector2d>& points = {},
                    const ImageMeshOptions& options = ImageMeshOptions()) {
  try {
    TriangulateImage(width, height, curves, points, options);
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    std::printf("  error: %s\n", message.c_str());
    return message;
  }
  return "";
}

TEST(ImageMeshErrors, PointOutsideTheImage) {
  EXPECT_EQ(ErrorOf(868, 600, {}, {Vector2d(900, 20)}),
            "points[0]: (900, 20) is outside the 868x600 image");
  EXPECT_EQ(ErrorOf(868, 600, {}, {Vector2d(1, 1), Vector2d(-0.5, 3)}),
            "points[1]: (-0.5, 3) is outside the 868x600 image");
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(10, 60)})}),
            "curves[0]: point 1 (10, 60) is outside the 100x50 image");
}

TEST(ImageMeshErrors, NotFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf(100, 50, {}, {Vector2d(nan, 3)}), "points[0]: (nan, 3) is not finite");
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(2, 2)}),
                              Open({Vector2d(1, 1), Vector2d(4, 2), Vector2d(5, inf)})}),
            "curves[1]: point 2 (5, inf) is not finite");
}

TEST(ImageMeshErrors, TooFewDistinctPoints) {
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1)})}),
            "curves[0]: has 1 distinct point; an open curve needs at least 2");
  EXPECT_EQ(ErrorOf(100, 50, {Open({})}),
            "curves[0]: has 0 distinct points; an open curve needs at least 2");
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(1, 1)})}),
            "curves[0]: has 1 distinct point; an open curve needs at least 2");
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(3, 1)}),
                              Closed({Vector2d(1, 1), Vector2d(5, 5)})}),
            "curves[1]: has 2 distinct points; a closed curve needs at least 3");
}

TEST(ImageMeshErrors, ZeroLengthSegment) {
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(5, 5), Vector2d(5, 5), Vector2d(9, 1)})}),
            "curves[0]: segment 1 (points 1 and 2) has zero length at (5, 5)");
  EXPECT_EQ(ErrorOf(100, 50, {Closed({Vector2d(1, 1), Vector2d(9, 1), Vector2d(9, 9), Vector2d(1, 1)})}),
            "curves[0]: segment 3 (points 3 and 0) has zero length at (1, 1); a closed curve must "
            "not repeat its first point");
}

TEST(ImageMeshErrors, SelfIntersectingPolygon) {
  // A bow tie: segments 0 and 2 cross.
  EXPECT_EQ(ErrorOf(100, 50, {Open({Vector2d(1, 1), Vector2d(2, 2)}),
                              Open({Vector2d(3, 1), Vector2d(2, 2)}),
                              Closed({Vector2d(10, 10), Vector2d(20, 20), Vector2d(20, 10),
                                      Vector2d(10, 20)})}),
            "curves[2]: self-intersecting polygon (segments 0 and 2 intersect)");
  // Three collinear points: the polygon folds back on itself.
  EXPECT_EQ(ErrorOf(100, 50, {Closed({Vector2d(10, 10), Vector2d(20, 10), Vector2d(30, 10)})}),
            "curves[0]: self-intersecting polygon (segments 0 and 2 intersect)");
  // Touching itself at a vertex.
  EXPECT_EQ(ErrorOf(100, 50, {Closed({Vector2d(10, 10), Vector2d(20, 10), Vector2d(20, 20),
                                      Vector2d(15, 10), Vector2d(10, 20)})}),
            "curves[0]: self-intersecting polygon (segments 0 and 3 intersect)");
}

TEST(ImageMeshErrors, ImageSizeAndOptions) {
  EXPECT_EQ(ErrorOf(0, 50, {}), "image: width and height must be at least 1, got 0x50");
  ImageMeshOptions options;
  options.max_edge_px = 0;
  EXPECT_EQ(ErrorOf(100, 50, {}, {}, options), "options.max_edge_px: must be a finite number > 0, got 0");
  options.max_edge_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorOf(100, 50, {}, {}, options), "options.max_edge_px: must be a finite number > 0, got nan");
  options = ImageMeshOptions();
  options.curve_edge_px = 13;
  EXPECT_EQ(ErrorOf(100, 50, {}, {}, options),
            "options.curve_edge_px: must be in [0, max_edge_px = 12] (0: max_edge_px / 2), got 13");
  options = ImageMeshOptions();
  options.min_angle_deg = 35;
  EXPECT_EQ(ErrorOf(100, 50, {}, {}, options), "options.min_angle_deg: must be in (0, 30] degrees, got 35");
  options.min_angle_deg = 0;
  EXPECT_EQ(ErrorOf(100, 50, {}, {}, options), "options.min_angle_deg: must be in (0, 30] degrees, got 0");
  options = ImageMeshOptions();
  options.max_edge_px = 0.01;
  EXPECT_EQ(ErrorOf(1000, 700, {}, {}, options),
            "options.max_edge_px: max_edge_px 0.01 and curve_edge_px 0.005 on the 1000x700 image "
            "would make about 1.68e+10 vertices, more than the limit of 2e+07");
}

// Awkward but valid input must triangulate, with every curve still a chain of mesh edges.
void ExpectChainsAreEdges(const ImageMesh& m, const std::vector<ImageCurve>& curves) {
  const FaceIndices f = m.mesh.faces();
  std::set<std::pair<int, int>> edges;
  for (int i = 0; i < f.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int a = f(i, k), b = f(i, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::vector<int>& chain = m.curve_vertices[c];
    const size_t n = chain.size() - (curves[c].closed ? 0 : 1);
    for (size_t i = 0; i < n; ++i) {
      const int a = chain[i], b = chain[(i + 1) % chain.size()];
      EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << "curve " << c << " link " << i;
    }
    EXPECT_EQ(m.curve_point_positions[c].size(), curves[c].points.size());
  }
}

TEST(ImageMeshErrors, OverlappingCurvesPinsOnCurvesAndBorderCurvesWork) {
  const std::vector<ImageCurve> curves = {
      Open({Vector2d(10, 20), Vector2d(60, 20)}),
      Open({Vector2d(30, 20), Vector2d(90, 20)}),               // overlaps curve 0 collinearly
      Open({Vector2d(0, 0), Vector2d(50, 0)}),                  // along the border
      Open({Vector2d(40, 5), Vector2d(40, 45), Vector2d(40, 10)}),  // folds back on itself
      Open({Vector2d(5, 5), Vector2d(25, 40), Vector2d(25, 5), Vector2d(5, 40)}),  // self-crossing
      Closed({Vector2d(50, 10), Vector2d(80, 10), Vector2d(80, 40), Vector2d(50, 40)}),
      Closed({Vector2d(50, 10), Vector2d(80, 10), Vector2d(80, 40), Vector2d(50, 40)}),  // twice
  };
  const std::vector<Vector2d> pins = {Vector2d(45, 20), Vector2d(60, 20), Vector2d(100, 25),
                                      Vector2d(0, 0), Vector2d(65, 10), Vector2d(45, 20)};
  ImageMeshOptions options;
  options.max_edge_px = 6;
  const ImageMesh m = TriangulateImage(100, 50, curves, pins, options);
  std::printf("  awkward input: %d vertices, %d faces\n", m.mesh.num_vertices(), m.mesh.num_faces());
  ExpectChainsAreEdges(m, curves);
  const Positions p = m.mesh.positions();
  for (size_t i = 0; i < pins.size(); ++i) {
    EXPECT_EQ(p(m.point_vertices[i], 0), pins[i].x());
    EXPECT_EQ(p(m.point_vertices[i], 1), pins[i].y());
  }
  EXPECT_EQ(m.point_vertices[0], m.point_vertices[5]);
  // The pin on curve 0 is in its chain.
  const std::vector<int>& chain = m.curve_vertices[0];
  EXPECT_NE(std::find(chain.begin(), chain.end(), m.point_vertices[0]), chain.end());
  EXPECT_EQ(m.curve_interior_faces[5], m.curve_interior_faces[6]);
  EXPECT_FALSE(m.curve_interior_faces[5].empty());
}

}  // namespace
}  // namespace formwork
