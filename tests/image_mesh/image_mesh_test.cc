// SPDX-License-Identifier: MIT
// TriangulateImage on the inputs image deformation uses: an empty photo, a grid of crossing
// lines, twenty crossing curves at the sizes of a 1000x700 photo, polygons and pins. Checks the
// contract (orientation, area, border, chains, interiors, pins) and measures density, angles and
// time (printed, times not asserted).
#include "formwork/image_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace formwork {
namespace {

using Eigen::Vector2d;

constexpr double kDeg = M_PI / 180.0;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Vector2d P2(const Positions& p, int v) { return Vector2d(p(v, 0), p(v, 1)); }

double DistanceToSegment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

std::vector<std::pair<Vector2d, Vector2d>> Segments(const std::vector<ImageCurve>& curves) {
  std::vector<std::pair<Vector2d, Vector2d>> s;
  for (const ImageCurve& c : curves) {
    const size_t n = c.points.size();
    for (size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) s.push_back({c.points[i], c.points[(i + 1) % n]});
  }
  return s;
}

double DistanceToCurves(const Vector2d& p, const std::vector<std::pair<Vector2d, Vector2d>>& segments) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : segments) d = std::min(d, DistanceToSegment(p, s.first, s.second));
  return d;
}

// Crossings of input segments (curves and border) at angles below `max_angle`: the places where
// refinement cannot reach the angle bound.
std::vector<Vector2d> SharpFeatures(int width, int height, const std::vector<ImageCurve>& curves,
                                    double max_angle) {
  auto segments = Segments(curves);
  const Vector2d c[4] = {{0, 0}, {double(width), 0}, {double(width), double(height)}, {0, double(height)}};
  for (int i = 0; i < 4; ++i) segments.push_back({c[i], c[(i + 1) % 4]});
  std::vector<Vector2d> features;
  for (size_t i = 0; i < segments.size(); ++i) {
    for (size_t j = i + 1; j < segments.size(); ++j) {
      const Vector2d a = segments[i].first, b = segments[i].second;
      const Vector2d p = segments[j].first, q = segments[j].second;
      const double den = Cross(b - a, q - p);
      if (std::abs(den) < 1e-12) continue;
      const double t = Cross(p - a, q - p) / den, u = Cross(p - a, b - a) / den;
      if (t < -1e-9 || t > 1 + 1e-9 || u < -1e-9 || u > 1 + 1e-9) continue;
      double angle = std::acos(std::min(1.0, std::abs((b - a).normalized().dot((q - p).normalized()))));
      if (angle < max_angle) features.push_back(a + t * (b - a));
    }
  }
  // Consecutive segments of one polyline meeting at a sharp corner.
  for (const ImageCurve& curve : curves) {
    const size_t n = curve.points.size();
    for (size_t i = 0; i < n; ++i) {
      if (!curve.closed && (i == 0 || i + 1 == n)) continue;
      const Vector2d a = curve.points[(i + n - 1) % n], o = curve.points[i], b = curve.points[(i + 1) % n];
      const double angle = std::acos(std::clamp((a - o).normalized().dot((b - o).normalized()), -1.0, 1.0));
      if (angle < max_angle) features.push_back(o);
    }
  }
  return features;
}

struct Analysis {
  int vertices = 0;
  int faces = 0;
  double min_signed_area = 0;
  double total_area = 0;
  double max_edge = 0;
  std::vector<double> min_angles;       // per face, degrees
  std::vector<double> min_angles_away;  // faces away from sharp input features
  std::set<std::pair<int, int>> edges;
  std::map<std::pair<int, int>, int> edge_faces;
};

Analysis Analyze(const ImageMesh& m, const std::vector<Vector2d>& sharp, double sharp_radius) {
  Analysis a;
  const Positions p = m.mesh.positions();
  const FaceIndices f = m.mesh.faces();
  a.vertices = static_cast<int>(p.rows());
  a.faces = static_cast<int>(f.rows());
  a.min_signed_area = std::numeric_limits<double>::infinity();
  for (int v = 0; v < p.rows(); ++v) EXPECT_EQ(p(v, 2), 0.0);
  for (int i = 0; i < f.rows(); ++i) {
    const Vector2d x[3] = {P2(p, f(i, 0)), P2(p, f(i, 1)), P2(p, f(i, 2))};
    const double area = 0.5 * Cross(x[1] - x[0], x[2] - x[0]);
    a.min_signed_area = std::min(a.min_signed_area, area);
    a.total_area += area;
    double min_angle = 180;
    bool near_sharp = false;
    for (int k = 0; k < 3; ++k) {
      const Vector2d u = x[(k + 1) % 3] - x[k], w = x[(k + 2) % 3] - x[k];
      min_angle = std::min(min_angle, std::atan2(std::abs(Cross(u, w)), u.dot(w)) / kDeg);
      a.max_edge = std::max(a.max_edge, u.norm());
      const int s = f(i, k), t = f(i, (k + 1) % 3);
      a.edges.insert({std::min(s, t), std::max(s, t)});
      ++a.edge_faces[{std::min(s, t), std::max(s, t)}];
      for (const Vector2d& c : sharp) near_sharp = near_sharp || (x[k] - c).norm() < sharp_radius;
    }
    a.min_angles.push_back(min_angle);
    if (!near_sharp) a.min_angles_away.push_back(min_angle);
  }
  return a;
}

double FractionAtLeast(const std::vector<double>& values, double bound) {
  if (values.empty()) return 1.0;
  return double(std::count_if(values.begin(), values.end(), [&](double v) { return v >= bound; })) /
         values.size();
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))];
}

void PrintAngles(const char* label, const std::vector<double>& angles, double min_angle) {
  std::printf("  %s angles: n=%zu min %.2f, p1 %.2f, p5 %.2f, median %.2f; >= %.0f-1 deg: %.2f%%, "
              "< 10 deg: %.3f%%\n",
              label, angles.size(), Percentile(angles, 0), Percentile(angles, 0.01),
              Percentile(angles, 0.05), Percentile(angles, 0.5), min_angle,
              100 * FractionAtLeast(angles, min_angle - 1), 100 * (1 - FractionAtLeast(angles, 10)));
}

// The contract every result meets: positive faces, area w*h, boundary exactly the rectangle
// (boundary edges lie on it and add up to its perimeter), edges within the bound.
void ExpectValidDomain(const ImageMesh& m, const Analysis& a, int width, int height,
                       const ImageMeshOptions& options) {
  EXPECT_GT(a.min_signed_area, 0.0);
  EXPECT_NEAR(a.total_area, double(width) * height, 1e-9 * width * height);
  const Positions p = m.mesh.positions();
  double perimeter = 0;
  for (const auto& [edge, count] : a.edge_faces) {
    ASSERT_LE(count, 2);
    if (count == 2) continue;
    const Vector2d s = P2(p, edge.first), t = P2(p, edge.second);
    const bool on_border = (s.x() == 0 && t.x() == 0) || (s.y() == 0 && t.y() == 0) ||
                           (s.x() == width && t.x() == width) || (s.y() == height && t.y() == height);
    EXPECT_TRUE(on_border) << s.transpose() << " - " << t.transpose();
    perimeter += (t - s).norm();
  }
  EXPECT_NEAR(perimeter, 2.0 * (width + height), 1e-9 * (width + height));
  EXPECT_LE(a.max_edge, options.max_edge_px * (1 + 1e-9));
  EXPECT_EQ(m.mesh.num_vertices() - m.mesh.num_edges() + m.mesh.num_faces(), 1);  // a disc
}

// Each curve's chain lies on its polyline, in order (input point k at curve_point_positions[k],
// the vertices between two input points on the segment between them, advancing along it), and
// consecutive vertices share a mesh edge.
void ExpectChainsFollowCurves(const ImageMesh& m, const Analysis& a,
                              const std::vector<ImageCurve>& curves) {
  const Positions p = m.mesh.positions();
  ASSERT_EQ(m.curve_vertices.size(), curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::vector<Vector2d>& in = curves[c].points;
    const std::vector<int>& chain = m.curve_vertices[c];
    const std::vector<int>& at = m.curve_point_positions[c];
    ASSERT_EQ(at.size(), in.size());
    ASSERT_EQ(at[0], 0);
    for (size_t k = 0; k < in.size(); ++k) {
      EXPECT_EQ(P2(p, chain[at[k]]), in[k]) << "curve " << c << " point " << k;
      if (k > 0) EXPECT_LT(at[k - 1], at[k]);
    }
    if (!curves[c].closed) EXPECT_EQ(at.back() + 1, static_cast<int>(chain.size()));
    if (curves[c].closed) EXPECT_NE(chain.front(), chain.back());
    const size_t segments = curves[c].closed ? in.size() : in.size() - 1;
    for (size_t k = 0; k < segments; ++k) {
      const Vector2d s = in[k], t = in[(k + 1) % in.size()];
      const int first = at[k];
      const int last = k + 1 < in.size() ? at[k + 1] : static_cast<int>(chain.size());
      double previous = 0;
      for (int i = first; i <= last; ++i) {
        const int v = chain[i % chain.size()];
        const Vector2d x = P2(p, v);
        EXPECT_LT(DistanceToSegment(x, s, t), 1e-9) << "curve " << c << " vertex " << i;
        const double along = (x - s).dot(t - s) / (t - s).squaredNorm();
        if (i > first) EXPECT_GT(along, previous) << "curve " << c << " vertex " << i;
        previous = along;
        if (i < last) {
          const int w = chain[(i + 1) % chain.size()];
          EXPECT_TRUE(a.edges.count({std::min(v, w), std::max(v, w)})) << "curve " << c << " link " << i;
        }
      }
    }
  }
}

TEST(ImageMesh, EmptyImageDensityAnglesAndDomain) {
  for (double max_edge : {8.0, 10.0, 12.0}) {
    ImageMeshOptions options;
    options.max_edge_px = max_edge;
    const ImageMesh m = TriangulateImage(1000, 700, {}, {}, options);
    const Analysis a = Analyze(m, {}, 0);
    const double per_area = a.vertices * max_edge * max_edge / (1000.0 * 700.0);
    std::printf("1000x700, max_edge %.0f: %d vertices (%.2f per max_edge^2), %d faces, "
                "max edge %.2f, %.3f s\n",
                max_edge, a.vertices, per_area, a.faces, a.max_edge, m.seconds);
    PrintAngles("all", a.min_angles, options.min_angle_deg);
    ExpectValidDomain(m, a, 1000, 700, options);
    EXPECT_GT(per_area, 1.0);
    EXPECT_LT(per_area, 3.5);
    EXPECT_GE(FractionAtLeast(a.min_angles, options.min_angle_deg - 1), 0.95);
    EXPECT_GE(Percentile(a.min_angles, 0), options.min_angle_deg - 1);
  }
}

// A 10 x 10 grid of lines, crossing at integer points.
std::vector<ImageCurve> Grid(int width, int height) {
  std::vector<ImageCurve> curves;
  for (int i = 0; i < 10; ++i) {
    const double y = 35 + 70 * i * (height - 70) / (70.0 * 9);
    curves.push_back({{Vector2d(20, std::round(y)), Vector2d(width - 20, std::round(y))}, false});
  }
  for (int i = 0; i < 10; ++i) {
    const double x = 50 + i * (width - 100) / 9.0;
    curves.push_back({{Vector2d(std::round(x), 10), Vector2d(std::round(x), height - 10)}, false});
  }
  return curves;
}

TEST(ImageMesh, GridOfCrossingLines) {
  const int width = 1000, height = 700;
  const std::vector<ImageCurve> curves = Grid(width, height);
  ImageMeshOptions options;
  options.max_edge_px = 10;
  const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
  const Analysis a = Analyze(m, {}, 0);
  std::printf("grid 10x10 lines on 1000x700, max_edge 10, curve_edge 5: %d vertices, %d faces, "
              "%.3f s\n", a.vertices, a.faces, m.seconds);
  PrintAngles("all", a.min_angles, options.min_angle_deg);
  ExpectValidDomain(m, a, width, height, options);
  ExpectChainsFollowCurves(m, a, curves);
  EXPECT_GE(FractionAtLeast(a.min_angles, options.min_angle_deg - 1), 0.95);
  // Every crossing is one vertex, in the chains of both lines, at the exact crossing point.
  const Positions p = m.mesh.positions();
  double worst = 0;
  for (int h = 0; h < 10; ++h) {
    for (int v = 10; v < 20; ++v) {
      const Vector2d crossing(curves[v].points[0].x(), curves[h].points[0].y());
      int found = -1;
      double error = std::numeric_limits<double>::infinity();
      for (int x : m.curve_vertices[h]) {
        if ((P2(p, x) - crossing).norm() < error) {
          error = (P2(p, x) - crossing).norm();
          found = x;
        }
      }
      worst = std::max(worst, error);
      // The crossing point is computed in floating point; it may be off by a rounding error.
      ASSERT_LT(error, 1e-9) << "line " << h << " misses the crossing with line " << v;
      const auto& other = m.curve_vertices[v];
      EXPECT_NE(std::find(other.begin(), other.end(), found), other.end());
    }
  }
  std::printf("  largest distance of a crossing vertex from the exact crossing: %.3g px\n", worst);
}

// Twenty crossing curves as a user would draw them on a photo: straight lines at various angles
// and a few wavy polylines.
std::vector<ImageCurve> TwentyCurves(int width, int height, std::mt19937& random) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ImageCurve> curves;
  for (int i = 0; i < 16; ++i) {
    ImageCurve c;
    c.points = {Vector2d(20 + (width - 40) * u(random), 20 + (height - 40) * u(random)),
                Vector2d(20 + (width - 40) * u(random), 20 + (height - 40) * u(random))};
    curves.push_back(c);
  }
  for (int i = 0; i < 4; ++i) {
    ImageCurve c;
    for (int k = 0; k <= 40; ++k) {
      const double x = 30 + k * (width - 60) / 40.0;
      c.points.push_back(Vector2d(x, height * (0.2 + 0.2 * i) + 40 * std::sin(x / 60.0 + i)));
    }
    curves.push_back(c);
  }
  return curves;
}

TEST(ImageMesh, TwentyCrossingCurvesSizesAndTime) {
  const int width = 1000, height = 700;
  std::mt19937 random(7);
  const std::vector<ImageCurve> curves = TwentyCurves(width, height, random);
  const std::vector<Vector2d> sharp = SharpFeatures(width, height, curves, 50 * kDeg);
  for (double max_edge : {8.0, 10.0, 12.0}) {
    ImageMeshOptions options;
    options.max_edge_px = max_edge;
    const auto start = std::chrono::steady_clock::now();
    const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Analysis a = Analyze(m, sharp, 2 * max_edge);
    std::printf("20 curves on 1000x700, max_edge %.0f, curve_edge %.0f: %d vertices, %d faces; "
                "CGAL %.3f s, with the Mesh %.3f s\n",
                max_edge, max_edge / 2, a.vertices, a.faces, m.seconds, total);
    PrintAngles("all", a.min_angles, options.min_angle_deg);
    PrintAngles("away from sharp crossings", a.min_angles_away, options.min_angle_deg);
    ExpectValidDomain(m, a, width, height, options);
    ExpectChainsFollowCurves(m, a, curves);
    EXPECT_GE(a.vertices, 10000);
    EXPECT_LE(a.vertices, 50000);
    EXPECT_GE(FractionAtLeast(a.min_angles_away, options.min_angle_deg - 1), 0.95);
  }
}

TEST(ImageMesh, FinerNearCurvesGradingSmoothly) {
  const int width = 1000, height = 700;
  std::mt19937 random(3);
  const std::vector<ImageCurve> curves = TwentyCurves(width, height, random);
  const auto segments = Segments(curves);
  for (double curve_edge : {2.0, 5.0}) {
    ImageMeshOptions options;
    options.max_edge_px = 12;
    options.curve_edge_px = curve_edge;
    const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
    const Analysis a = Analyze(m, {}, 0);
    const Positions p = m.mesh.positions();
    // Mean edge length by distance of the edge midpoint from the curves, in bins of 2 px.
    std::vector<double> sum(40, 0.0), count(40, 0.0);
    double on_sum = 0, on_count = 0, far_sum = 0, far_count = 0;
    const double grading_distance = (options.max_edge_px - curve_edge) / 0.5;
    for (const auto& [s, t] : a.edges) {
      const Vector2d x = P2(p, s), y = P2(p, t);
      const double length = (y - x).norm();
      const double d = DistanceToCurves(0.5 * (x + y), segments);
      if (DistanceToCurves(x, segments) < 1e-9 && DistanceToCurves(y, segments) < 1e-9) {
        on_sum += length;
        on_count += 1;
      } else if (d > grading_distance + 2 * options.max_edge_px) {
        far_sum += length;
        far_count += 1;
      }
      const int bin = std::min(39, static_cast<int>(d / 2));
      sum[bin] += length;
      count[bin] += 1;
    }
    std::printf("20 curves, max_edge 12, curve_edge %.0f: %d vertices, %.3f s; mean edge on curves "
                "%.2f (%d), far (> %.0f px) %.2f (%d)\n  by distance:",
                curve_edge, a.vertices, m.seconds, on_sum / on_count, int(on_count),
                grading_distance + 2 * options.max_edge_px, far_sum / far_count, int(far_count));
    double previous = 0;
    int decreases = 0;
    for (int b = 0; b < 20; ++b) {
      const double mean = sum[b] / count[b];
      std::printf(" %d:%.2f", 2 * b, mean);
      if (b > 0 && mean < previous - 0.05 * options.max_edge_px) ++decreases;
      previous = mean;
    }
    std::printf("\n");
    ExpectValidDomain(m, a, width, height, options);
    EXPECT_LE(on_sum / on_count, curve_edge);
    EXPECT_LT(on_sum / on_count, 0.75 * far_sum / far_count);
    EXPECT_GT(far_sum / far_count, 0.5 * options.max_edge_px);
    // Grading: the mean edge length grows with distance, without drops of 5% of max_edge.
    EXPECT_EQ(decreases, 0);
  }
}

double PolygonArea(const std::vector<Vector2d>& poly) {
  double twice = 0;
  for (size_t i = 0; i < poly.size(); ++i) twice += Cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * twice;
}

bool InsidePolygon(const Vector2d& q, const std::vector<Vector2d>& poly) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vector2d& a = poly[i];
    const Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

TEST(ImageMesh, ClosedCurvesInteriorFaces) {
  const int width = 600, height = 400;
  // A star (counter-clockwise in x, y), the same star reversed, a triangle touching the border,
  // and an open line crossing all of them.
  std::vector<Vector2d> star;
  for (int k = 0; k < 14; ++k) {
    const double r = k % 2 ? 40 : 100, t = k * M_PI / 7;
    star.push_back(Vector2d(200 + r * std::cos(t), 200 + r * std::sin(t)));
  }
  std::vector<Vector2d> reversed(star.rbegin(), star.rend());
  for (Vector2d& q : reversed) q.x() += 250;
  const std::vector<ImageCurve> curves = {
      {star, true},
      {reversed, true},
      {{Vector2d(0, 0), Vector2d(80, 0), Vector2d(0, 60)}, true},
      {{Vector2d(10, 190), Vector2d(590, 230)}, false}};
  ImageMeshOptions options;
  options.max_edge_px = 10;
  options.curve_edge_px = 3;
  const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
  const Analysis a = Analyze(m, SharpFeatures(width, height, curves, 50 * kDeg), 20);
  PrintAngles("all", a.min_angles, options.min_angle_deg);
  PrintAngles("away from sharp corners", a.min_angles_away, options.min_angle_deg);
  ExpectValidDomain(m, a, width, height, options);
  ExpectChainsFollowCurves(m, a, curves);
  EXPECT_TRUE(m.curve_interior_faces[3].empty());
  const Positions p = m.mesh.positions();
  const FaceIndices f = m.mesh.faces();
  for (int c = 0; c < 3; ++c) {
    const std::vector<Vector2d>& poly = curves[c].points;
    std::vector<int> by_centroid;
    double area = 0;
    for (int i = 0; i < f.rows(); ++i) {
      const Vector2d x = P2(p, f(i, 0)), y = P2(p, f(i, 1)), z = P2(p, f(i, 2));
      if (InsidePolygon((x + y + z) / 3.0, poly)) by_centroid.push_back(i);
    }
    for (int i : m.curve_interior_faces[c]) {
      const Vector2d x = P2(p, f(i, 0)), y = P2(p, f(i, 1)), z = P2(p, f(i, 2));
      area += 0.5 * Cross(y - x, z - x);
    }
    std::printf("closed curve %d: %zu interior faces, area %.9f, polygon %.9f\n", c,
                m.curve_interior_faces[c].size(), area, std::abs(PolygonArea(poly)));
    EXPECT_NEAR(area, std::abs(PolygonArea(poly)), 1e-6 * std::abs(PolygonArea(poly)));
    EXPECT_EQ(m.curve_interior_faces[c], by_centroid);
  }
}

TEST(ImageMesh, PinsAreVerticesAtTheirCoordinates) {
  const int width = 800, height = 500;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> x(0, width), y(0, height);
  std::vector<Vector2d> pins;
  for (int i = 0; i < 200; ++i) pins.push_back(Vector2d(x(random), y(random)));
  pins.push_back(Vector2d(0, 0));
  pins.push_back(Vector2d(width, 250.5));
  pins.push_back(Vector2d(400, 100));  // on the curve below
  const std::vector<ImageCurve> curves = {{{Vector2d(100, 100), Vector2d(700, 100)}, false}};
  ImageMeshOptions options;
  options.max_edge_px = 12;
  const ImageMesh m = TriangulateImage(width, height, curves, pins, options);
  const Analysis a = Analyze(m, {}, 0);
  std::printf("200 random pins on 800x500: %d vertices, %.3f s\n", a.vertices, m.seconds);
  ExpectValidDomain(m, a, width, height, options);
  ExpectChainsFollowCurves(m, a, curves);
  const Positions p = m.mesh.positions();
  ASSERT_EQ(m.point_vertices.size(), pins.size());
  for (size_t i = 0; i < pins.size(); ++i) EXPECT_EQ(P2(p, m.point_vertices[i]), pins[i]) << i;
  const auto& chain = m.curve_vertices[0];
  EXPECT_NE(std::find(chain.begin(), chain.end(), m.point_vertices.back()), chain.end());
}

TEST(ImageMesh, ThirtyDegreesTerminates) {
  const int width = 1000, height = 700;
  std::mt19937 random(5);
  const std::vector<ImageCurve> curves = TwentyCurves(width, height, random);
  const std::vector<Vector2d> sharp = SharpFeatures(width, height, curves, 70 * kDeg);
  ImageMeshOptions options;
  options.max_edge_px = 10;
  options.min_angle_deg = 30;
  const ImageMesh m = TriangulateImage(width, height, curves, {}, options);
  const Analysis a = Analyze(m, sharp, 20);
  std::printf("20 curves, 30 degrees: %d vertices, %.3f s\n", a.vertices, m.seconds);
  PrintAngles("all", a.min_angles, options.min_angle_deg);
  PrintAngles("away from sharp crossings", a.min_angles_away, options.min_angle_deg);
  ExpectValidDomain(m, a, width, height, options);
  EXPECT_GE(FractionAtLeast(a.min_angles_away, options.min_angle_deg - 1), 0.95);
}

// Many random segments (some very short, some ending on the border), random polygons and pins:
// nothing may crash, every seed finishes (refinement is capped; the vertex count is checked
// against a bound, never the time), and the contract holds.
// What made this hang before the input was resolved into an exact arrangement: the last pin, the
// midpoint of curves[5] computed in floating point. It lies within 1e-14 px of the segment but
// (for seeds 3 and 4) not exactly on it, so CGAL inserted it beside the constraint, in a triangle
// flat to rounding error, and refinement split the constraint towards it forever (seed 4 also
// crashed). For seed 2 the pin is exactly on the segment, but curves[9] crosses the segment, CGAL
// split the constraint at the rounded crossing point and the pin was off the new piece by 1e-14
// px: the same near T-junction. Now such a pin splits the segment before CGAL sees it.
TEST(ImageMesh, RandomCurvesStress) {
  const int width = 640, height = 480;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> x(0, width), y(0, height), unit(0, 1);
    std::vector<ImageCurve> curves;
    for (int i = 0; i < 60; ++i) {
      Vector2d a(x(random), y(random)), b(x(random), y(random));
      if (i % 10 == 1) b = Vector2d(0, y(random));                 // ends on the border
      if (i % 10 == 2) b = a + Vector2d(1e-3, 0);                   // very short
      // Near T-junctions and near overlaps are in image_mesh_degenerate_test.cc.
      a = a.cwiseMax(Vector2d(0, 0)).cwiseMin(Vector2d(width, height));
      b = b.cwiseMax(Vector2d(0, 0)).cwiseMin(Vector2d(width, height));
      curves.push_back({{a, b}, false});
    }
    for (int i = 0; i < 4; ++i) {
      ImageCurve polygon;
      polygon.closed = true;
      const Vector2d c(80 + 480 * unit(random), 80 + 320 * unit(random));
      for (int k = 0; k < 9; ++k) {
        const double r = 30 + 40 * unit(random), t = 2 * M_PI * k / 9;
        polygon.points.push_back(c + r * Vector2d(std::cos(t), std::sin(t)));
      }
      curves.push_back(polygon);
    }
    std::vector<Vector2d> pins;
    for (int i = 0; i < 30; ++i) pins.push_back(Vector2d(x(random), y(random)));
    pins.push_back(curves[5].points[0] * 0.5 + curves[5].points[1] * 0.5);
    ImageMeshOptions options;
    options.max_edge_px = 10;
    const ImageMesh m = TriangulateImage(width, height, curves, pins, options);
    const Analysis a = Analyze(m, {}, 0);
    std::printf("stress seed %u: %d vertices, %.3f s\n", seed, a.vertices, m.seconds);
    // The refinement cap (ten times the expected count plus 1e5) is far above a normal result.
    EXPECT_LT(a.vertices, 100000);
    ExpectValidDomain(m, a, width, height, options);
    ExpectChainsFollowCurves(m, a, curves);
    const Positions p = m.mesh.positions();
    for (size_t i = 0; i < pins.size(); ++i) EXPECT_EQ(P2(p, m.point_vertices[i]), pins[i]);
    for (size_t c = 60; c < curves.size(); ++c) {
      double area = 0;
      const FaceIndices f = m.mesh.faces();
      for (int i : m.curve_interior_faces[c]) {
        area += 0.5 * Cross(P2(p, f(i, 1)) - P2(p, f(i, 0)), P2(p, f(i, 2)) - P2(p, f(i, 0)));
      }
      EXPECT_NEAR(area, std::abs(PolygonArea(curves[c].points)), 1e-6 * area);
    }
  }
}

TEST(ImageMesh, TinyImage) {
  const ImageMesh m = TriangulateImage(1, 1, {}, {}, ImageMeshOptions());
  EXPECT_EQ(m.mesh.num_vertices(), 4);
  EXPECT_EQ(m.mesh.num_faces(), 2);
}

}  // namespace
}  // namespace formwork
