// SPDX-License-Identifier: MIT
// TriangulateImage on near-degenerate input: curve ends and pins at computed points of other
// curves (within rounding error of a segment), curves within 1e-6 px of each other along their
// length, very short segments, ends on the border, and many random mixtures of them. Each must
// finish (refinement is capped, and the vertex count is checked against the cap rather than the
// time), and either triangulate with the contract up to ImageMeshTolerance or refuse with a
// one-line message naming the curves. Times are printed, not asserted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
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

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Vector2d P2(const Positions& p, int v) { return Vector2d(p(v, 0), p(v, 1)); }

double DistanceToSegment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d d = b - a;
  if (d.squaredNorm() == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

// An upper bound on the vertex count of any result (the refinement cap plus the input), from
// the sizes: what "finishes in bounded time" means here.
double VertexBound(int width, int height, const std::vector<ImageCurve>& curves,
                   const std::vector<Vector2d>& pins, const ImageMeshOptions& options) {
  const double curve_edge = options.curve_edge_px > 0 ? options.curve_edge_px : options.max_edge_px / 2;
  double length = 0;
  size_t points = pins.size() + 4;
  for (const ImageCurve& c : curves) {
    const size_t n = c.points.size();
    points += n;
    for (size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) length += (c.points[(i + 1) % n] - c.points[i]).norm();
  }
  // Crossings add points too; every pair of segments crosses at most once.
  const double crossings = 0.5 * points * points;
  return 10.0 * (2.4 * width * height / (options.max_edge_px * options.max_edge_px) +
                 8.0 * length / curve_edge + 4.0 * (points + crossings)) + 100000 + points + crossings;
}

// The contract up to the tolerance: a disc of positive faces covering the image, chains of mesh
// edges along the polylines, input points and pins where they were given (within tol), and
// interiors of closed curves with the polygon's area.
void ExpectContract(const ImageMesh& m, int width, int height, const std::vector<ImageCurve>& curves,
                    const std::vector<Vector2d>& pins) {
  const double tol = ImageMeshTolerance(width, height);
  const Positions p = m.mesh.positions();
  const FaceIndices f = m.mesh.faces();
  std::set<std::pair<int, int>> edges;
  double area = 0, smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.rows(); ++i) {
    const double a = 0.5 * Cross(P2(p, f(i, 1)) - P2(p, f(i, 0)), P2(p, f(i, 2)) - P2(p, f(i, 0)));
    area += a;
    smallest = std::min(smallest, a);
    for (int k = 0; k < 3; ++k) {
      const int s = f(i, k), t = f(i, (k + 1) % 3);
      edges.insert({std::min(s, t), std::max(s, t)});
    }
  }
  EXPECT_GT(smallest, 0.0);
  EXPECT_NEAR(area, double(width) * height, 1e-9 * width * height);
  EXPECT_EQ(m.mesh.num_vertices() - m.mesh.num_edges() + m.mesh.num_faces(), 1);
  ASSERT_EQ(m.curve_vertices.size(), curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::vector<Vector2d>& in = curves[c].points;
    const std::vector<int>& chain = m.curve_vertices[c];
    const std::vector<int>& at = m.curve_point_positions[c];
    ASSERT_EQ(at.size(), in.size());
    ASSERT_FALSE(chain.empty());
    for (size_t k = 0; k < in.size(); ++k) {
      ASSERT_GE(at[k], 0);
      ASSERT_LT(at[k], static_cast<int>(chain.size()));
      EXPECT_LE((P2(p, chain[at[k]]) - in[k]).norm(), 2 * tol) << "curve " << c << " point " << k;
      if (k > 0) EXPECT_LE(at[k - 1], at[k]);
    }
    const size_t segments = curves[c].closed ? in.size() : in.size() - 1;
    for (size_t k = 0; k < segments; ++k) {
      const int first = at[k];
      const int last = k + 1 < in.size() ? at[k + 1] : static_cast<int>(chain.size());
      for (int i = first; i <= last; ++i) {
        const int v = chain[i % chain.size()];
        // Snapping moves a chain by tol at a time; a few snaps in a row stay well within 4 tol.
        EXPECT_LE(DistanceToSegment(P2(p, v), in[k], in[(k + 1) % in.size()]), 4 * tol)
            << "curve " << c << " vertex " << i;
        if (i < last && chain.size() > 1) {
          const int w = chain[(i + 1) % chain.size()];
          EXPECT_TRUE(edges.count({std::min(v, w), std::max(v, w)})) << "curve " << c << " link " << i;
        }
      }
    }
    if (curves[c].closed && !m.curve_interior_faces[c].empty()) {
      double inside = 0, polygon = 0;
      for (int i : m.curve_interior_faces[c]) {
        inside += 0.5 * Cross(P2(p, f(i, 1)) - P2(p, f(i, 0)), P2(p, f(i, 2)) - P2(p, f(i, 0)));
      }
      for (size_t i = 0; i < in.size(); ++i) polygon += 0.5 * Cross(in[i], in[(i + 1) % in.size()]);
      double perimeter = 0;
      for (size_t i = 0; i < in.size(); ++i) perimeter += (in[(i + 1) % in.size()] - in[i]).norm();
      EXPECT_NEAR(inside, std::abs(polygon), 4 * tol * perimeter + 1e-9 * std::abs(polygon)) << "curve " << c;
    }
  }
  ASSERT_EQ(m.point_vertices.size(), pins.size());
  for (size_t i = 0; i < pins.size(); ++i) EXPECT_LE((P2(p, m.point_vertices[i]) - pins[i]).norm(), 2 * tol) << i;
}

// Triangulates, checks the bound on the vertex count and either the contract or a one-line
// error naming curves; returns the error message ("" on success).
std::string TriangulateAndCheck(const char* label, int width, int height, const std::vector<ImageCurve>& curves,
                const std::vector<Vector2d>& pins, const ImageMeshOptions& options,
                int* vertices = nullptr) {
  try {
    const ImageMesh m = TriangulateImage(width, height, curves, pins, options);
    std::printf("%s: %d vertices, %.3f s\n", label, m.mesh.num_vertices(), m.seconds);
    EXPECT_LE(m.mesh.num_vertices(), VertexBound(width, height, curves, pins, options)) << label;
    ExpectContract(m, width, height, curves, pins);
    if (vertices != nullptr) *vertices = m.mesh.num_vertices();
    return "";
  } catch (const Error& e) {
    const std::string message = e.what();
    std::printf("%s: error: %s\n", label, message.c_str());
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind("curves", 0), 0u) << message;
    return message;
  }
}

std::vector<ImageCurve> RandomSegments(int width, int height, int count, std::mt19937& random) {
  std::uniform_real_distribution<double> x(0, width), y(0, height);
  std::vector<ImageCurve> curves;
  for (int i = 0; i < count; ++i) curves.push_back({{Vector2d(x(random), y(random)), Vector2d(x(random), y(random))}, false});
  return curves;
}

// The case that made CGAL's point location walk forever: curves ending at the computed midpoint
// of another segment (within rounding error of it, on either side or exactly on it), among 60
// random segments.
TEST(ImageMeshDegenerate, CurveEndingAtAComputedMidpoint) {
  const int width = 640, height = 480;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 random(seed);
    std::vector<ImageCurve> curves = RandomSegments(width, height, 60, random);
    std::uniform_real_distribution<double> x(0, width), y(0, height);
    for (int i = 0; i < 10; ++i) {
      const ImageCurve& target = curves[static_cast<size_t>(5 * i)];
      const Vector2d mid = 0.5 * target.points[0] + 0.5 * target.points[1];
      curves.push_back({{Vector2d(x(random), y(random)), mid}, false});
    }
    ImageMeshOptions options;
    options.max_edge_px = 10;
    const std::string label = "midpoint ends, seed " + std::to_string(seed);
    EXPECT_EQ(TriangulateAndCheck(label.c_str(), width, height, curves, {}, options), "");
  }
}

// Pins at computed midpoints: a pin within rounding error of a segment is in the segment's chain
// (at exactly its coordinates), also when another curve crosses the segment between them.
TEST(ImageMeshDegenerate, PinsAtComputedMidpointsAreInTheChain) {
  const int width = 640, height = 480;
  const std::vector<ImageCurve> curves = {
      {{Vector2d(74.363726590293993, 138.17703355833365), Vector2d(316.34545149313806, 87.228977914511887)}, false},
      {{Vector2d(95.081459457024721, 57.352703688294163), Vector2d(326.09656318493944, 409.09489594780865)}, false},
      {{Vector2d(10.1, 470.3), Vector2d(630.7, 3.9)}, false}};
  std::vector<Vector2d> pins;
  for (const ImageCurve& c : curves) pins.push_back(0.5 * c.points[0] + 0.5 * c.points[1]);
  ImageMeshOptions options;
  options.max_edge_px = 10;
  const ImageMesh m = TriangulateImage(width, height, curves, pins, options);
  ExpectContract(m, width, height, curves, pins);
  const Positions p = m.mesh.positions();
  for (size_t i = 0; i < pins.size(); ++i) {
    EXPECT_EQ(P2(p, m.point_vertices[i]), pins[i]);
    const std::vector<int>& chain = m.curve_vertices[i];
    EXPECT_NE(std::find(chain.begin(), chain.end(), m.point_vertices[i]), chain.end()) << i;
  }
}

// Two segments within 1e-6 px of each other along their whole length (below the tolerance):
// they share one chain of edges instead of refining the 1e-6 px gap.
TEST(ImageMeshDegenerate, SegmentsWithinAMicroPixelShareTheirEdges) {
  const int width = 1000, height = 700;
  const std::vector<ImageCurve> curves = {
      {{Vector2d(100, 100), Vector2d(900, 500)}, false},
      {{Vector2d(100, 100 + 1e-6), Vector2d(900, 500 + 1e-6)}, false},
      {{Vector2d(200, 150.3), Vector2d(700, 400.3 - 1e-7)}, false},  // 0.3 px beside them
      {{Vector2d(500, 10), Vector2d(500, 690)}, false}};
  ImageMeshOptions options;
  options.max_edge_px = 12;
  int vertices = 0;
  EXPECT_EQ(TriangulateAndCheck("1e-6 px apart", width, height, curves, {}, options, &vertices), "");
  EXPECT_LT(vertices, 40000);
  const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
  EXPECT_EQ(m.curve_vertices[0], m.curve_vertices[1]);
}

// Nearly parallel pairs crossing at tiny angles, very short segments, ends on the border and on
// other segments, on top of random segments, polygons and pins: every seed finishes within the
// vertex bound with the contract, or refuses naming the curves.
TEST(ImageMeshDegenerate, RandomNearDegenerateMixtures) {
  const int width = 640, height = 480;
  int refused = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> x(0, width), y(0, height), unit(0, 1);
    std::vector<ImageCurve> curves = RandomSegments(width, height, 40, random);
    for (int i = 0; i < 40; ++i) {
      const ImageCurve& base = curves[static_cast<size_t>(i)];
      const Vector2d a = base.points[0], b = base.points[1];
      const Vector2d normal = Vector2d(-(b - a).y(), (b - a).x()).normalized();
      Vector2d s, t;
      switch (i % 8) {
        case 0: s = a + 1e-7 * normal; t = b + 1e-7 * normal; break;              // 1e-7 px beside
        case 1: s = a + 1e-5 * normal; t = b - 1e-5 * normal; break;              // tiny crossing angle
        case 2: s = a + 0.4 * (b - a); t = s + Vector2d(1e-4, 0); break;          // short, on it
        case 3: s = Vector2d(x(random), y(random)); t = s + Vector2d(2e-3, 1e-3); break;  // short
        case 4: s = Vector2d(0, y(random)); t = a + unit(random) * (b - a); break; // border to it
        case 5: s = Vector2d(x(random), 0); t = Vector2d(x(random), height); break;  // border to border
        case 6: s = a + 0.25 * (b - a); t = a + 0.75 * (b - a); break;            // overlaps it
        default: s = 0.5 * a + 0.5 * b; t = Vector2d(x(random), y(random)); break;  // midpoint
      }
      s = s.cwiseMax(Vector2d(0, 0)).cwiseMin(Vector2d(width, height));
      t = t.cwiseMax(Vector2d(0, 0)).cwiseMin(Vector2d(width, height));
      if (s != t) curves.push_back({{s, t}, false});
    }
    for (int i = 0; i < 4; ++i) {
      ImageCurve polygon;
      polygon.closed = true;
      const Vector2d c(80 + 480 * unit(random), 80 + 320 * unit(random));
      for (int k = 0; k < 9; ++k) {
        const double r = 30 + 40 * unit(random), angle = 2 * M_PI * k / 9;
        polygon.points.push_back(c + r * Vector2d(std::cos(angle), std::sin(angle)));
      }
      curves.push_back(polygon);
    }
    std::vector<Vector2d> pins;
    for (int i = 0; i < 20; ++i) pins.push_back(Vector2d(x(random), y(random)));
    for (int i = 0; i < 10; ++i) {
      const ImageCurve& c = curves[static_cast<size_t>(3 * i)];
      pins.push_back(c.points[0] + unit(random) * (c.points[1] - c.points[0]));  // on a curve
    }
    ImageMeshOptions options;
    options.max_edge_px = 10;
    const std::string label = "mixture seed " + std::to_string(seed);
    if (!TriangulateAndCheck(label.c_str(), width, height, curves, pins, options).empty()) ++refused;
  }
  std::printf("%d of 24 mixtures refused\n", refused);
}

// Curves 0.005 px apart (above the tolerance) along 600 px would need a million vertices in the
// gap: refused before refinement, naming both curves.
TEST(ImageMeshDegenerate, LongNearOverlapIsRefusedNamingTheCurves) {
  const int width = 1000, height = 700;
  const std::vector<ImageCurve> curves = {
      {{Vector2d(50, 300), Vector2d(950, 320)}, false},
      {{Vector2d(200, 100), Vector2d(210, 600)}, false},
      {{Vector2d(100, 301.111111 + 0.005), Vector2d(700, 314.444444 + 0.005)}, false}};
  ImageMeshOptions options;
  options.max_edge_px = 12;
  const std::string message = TriangulateAndCheck("0.005 px apart", width, height, curves, {}, options);
  EXPECT_EQ(message.rfind("curves[0] and curves[2]: run within 0.005 px of each other along ", 0), 0u) << message;
}

// Points within the tolerance of each other become one vertex (the first keeps its
// coordinates), and a curve end within the tolerance of the border is moved onto it.
TEST(ImageMeshDegenerate, PointsWithinTheToleranceMerge) {
  const int width = 200, height = 100;
  const double tol = ImageMeshTolerance(width, height);
  const std::vector<ImageCurve> curves = {{{Vector2d(0.1 * tol, 40), Vector2d(150, 60)}, false},
                                          {{Vector2d(150 + 0.3 * tol, 60), Vector2d(20, 90)}, false}};
  const std::vector<Vector2d> pins = {Vector2d(50, 50), Vector2d(50, 50 + 0.5 * tol)};
  ImageMeshOptions options;
  options.max_edge_px = 8;
  const ImageMesh m = TriangulateImage(width, height, curves, pins, options);
  ExpectContract(m, width, height, curves, pins);
  const Positions p = m.mesh.positions();
  EXPECT_EQ(m.point_vertices[0], m.point_vertices[1]);
  EXPECT_EQ(P2(p, m.point_vertices[0]), pins[0]);
  EXPECT_EQ(m.curve_vertices[0].back(), m.curve_vertices[1].front());
  EXPECT_EQ(P2(p, m.curve_vertices[0].front()), Vector2d(0, 40));
}

// A polygon whose apex is within the tolerance of its base has no interior there: refused.
TEST(ImageMeshDegenerate, PolygonNarrowerThanTheToleranceIsRefused) {
  const std::vector<ImageCurve> curves = {
      {{Vector2d(10, 10), Vector2d(50, 10)}, false},
      {{Vector2d(10, 20), Vector2d(100, 20), Vector2d(55, 20 + 1e-5)}, true}};
  const std::string message = TriangulateAndCheck("thin polygon", 200, 100, curves, {}, ImageMeshOptions());
  EXPECT_EQ(message.rfind("curves[1]: the polygon is narrower than", 0), 0u) << message;
}

}  // namespace
}  // namespace formwork
