// SPDX-License-Identifier: MIT
// TriangulateImage: the image rectangle and the user curves as a CGAL constrained Delaunay
// triangulation (with a constraint hierarchy, so every curve keeps its chain of vertices through
// crossings and refinement), refined by Delaunay refinement whose size bound grows with the
// distance from the curves. All of CGAL stays in this translation unit.
#include "formwork/image_mesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <unordered_set>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace {

// Growth of the size bound per pixel of distance from the nearest curve. 0.5 keeps the
// transition gentle (the edge length at most doubles over a distance of twice the curve edge)
// and well inside what Delaunay refinement grades to anyway at a 20 degree angle bound.
constexpr double kGrading = 0.5;
// Refusing inputs that would take minutes and gigabytes: beyond this many (estimated) vertices
// the caller almost surely mistyped a size.
constexpr double kMaxEstimatedVertices = 2.0e7;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;

struct VertexInfo {
  // Distance to the nearest curve (capped), computed on first use by the size criterion;
  // negative until then. Cached because faces are tested many times, vertices created once.
  double curve_distance = -1.0;
  int index = -1;
};

using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb0 = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb1 = CGAL::Constrained_triangulation_face_base_2<K, Fb0>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K, Fb1>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact predicates with approximate intersection points: the right tag for Epick; crossing
// curves get a new vertex at the (rounded) crossing point.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Cdtp = CGAL::Constrained_triangulation_plus_2<Cdt>;
using VertexHandle = Cdtp::Vertex_handle;
using FaceHandle = Cdtp::Face_handle;

std::string FormatPoint(const Eigen::Vector2d& p) { return fmt::format("({:g}, {:g})", p.x(), p.y()); }

// Distance from a point to the nearest curve segment, capped at `limit`, through a uniform grid
// of buckets: each segment is listed in every bucket within `limit` of it, so a query reads one
// bucket. Building and querying are linear in the curve length over the bucket size.
class CurveDistance {
 public:
  CurveDistance(const std::vector<std::array<Eigen::Vector2d, 2>>& segments, double width,
                double height, double limit)
      : segments_(segments), limit_(limit) {
    if (segments_.empty() || !(limit_ > 0.0)) return;
    // Buckets of about the query radius, but never more than about a million of them.
    cell_ = std::max(limit_, std::sqrt(width * height / 1.0e6));
    nx_ = std::max(1, static_cast<int>(std::ceil(width / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(height / cell_)));
    std::vector<int> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
    std::vector<int> last(count.size(), -1);
    ForEachCell([&](int cell, int segment) {
      if (last[cell] == segment) return;
      last[cell] = segment;
      ++count[cell + 1];
    });
    for (size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    start_ = count;
    entries_.resize(static_cast<size_t>(count.back()));
    std::fill(last.begin(), last.end(), -1);
    ForEachCell([&](int cell, int segment) {
      if (last[cell] == segment) return;
      last[cell] = segment;
      entries_[static_cast<size_t>(count[cell]++)] = segment;
    });
  }

  double operator()(double x, double y) const {
    if (entries_.empty()) return limit_;
    const int cx = std::clamp(static_cast<int>(x / cell_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(y / cell_), 0, ny_ - 1);
    const int cell = cy * nx_ + cx;
    double best = limit_ * limit_;
    const Eigen::Vector2d p(x, y);
    for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
      const auto& s = segments_[static_cast<size_t>(entries_[static_cast<size_t>(k)])];
      const Eigen::Vector2d d = s[1] - s[0];
      const double t = std::clamp((p - s[0]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s[0] + t * d - p).squaredNorm());
    }
    return std::sqrt(best);
  }

 private:
  // Calls visit(cell, segment) for every bucket within limit_ of every segment (with repeats),
  // walking each segment in pieces no longer than a bucket so long diagonal segments do not
  // fill their whole bounding box.
  template <typename Visit>
  void ForEachCell(Visit&& visit) const {
    for (size_t s = 0; s < segments_.size(); ++s) {
      const Eigen::Vector2d& a = segments_[s][0];
      const Eigen::Vector2d& b = segments_[s][1];
      const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / cell_)));
      for (int i = 0; i < pieces; ++i) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / pieces);
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i + 1) / pieces);
        const int x0 = std::clamp(static_cast<int>((std::min(p.x(), q.x()) - limit_) / cell_), 0, nx_ - 1);
        const int x1 = std::clamp(static_cast<int>((std::max(p.x(), q.x()) + limit_) / cell_), 0, nx_ - 1);
        const int y0 = std::clamp(static_cast<int>((std::min(p.y(), q.y()) - limit_) / cell_), 0, ny_ - 1);
        const int y1 = std::clamp(static_cast<int>((std::max(p.y(), q.y()) + limit_) / cell_), 0, ny_ - 1);
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) visit(y * nx_ + x, static_cast<int>(s));
        }
      }
    }
  }

  std::vector<std::array<Eigen::Vector2d, 2>> segments_;
  double limit_ = 0.0;
  double cell_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<int> start_;
  std::vector<int> entries_;
};

// The meshing criteria of CGAL's Delaunay_mesh_size_criteria_2 (angle bound B = sin^2 of the
// minimum angle, size bound on the longest edge), with a size bound that depends on the face:
// min(max_edge, curve_edge + kGrading * d), d the smallest distance of its vertices to a curve.
class GradedCriteria {
 public:
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<Cdtp>::Quality;

  GradedCriteria(double sine_squared_bound, double max_edge, double curve_edge,
                 const CurveDistance* distance)
      : b_(sine_squared_bound), max_edge_(max_edge), curve_edge_(curve_edge), distance_(distance) {}

  class Is_bad {
   public:
    explicit Is_bad(const GradedCriteria& c) : c_(c) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      if (q.sine() < c_.b_) return CGAL::Mesh_2::BAD;
      return CGAL::Mesh_2::NOT_BAD;
    }

    CGAL::Mesh_2::Face_badness operator()(const FaceHandle& fh, Quality& q) const {
      const Point& pa = fh->vertex(0)->point();
      const Point& pb = fh->vertex(1)->point();
      const Point& pc = fh->vertex(2)->point();
      const double a = CGAL::squared_distance(pb, pc);
      const double b = CGAL::squared_distance(pc, pa);
      const double c = CGAL::squared_distance(pa, pb);
      double longest = a, second = b;
      if (second > longest) std::swap(longest, second);
      if (c > longest) {
        second = longest;
        longest = c;
      } else if (c > second) {
        second = c;
      }
      const double size = c_.SizeBound(fh);
      q.second = longest / (size * size);
      if (q.size() > 1) {
        q.first = 1;  // do not compute the sine, as CGAL's criterion
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double twice_area = (pb.x() - pa.x()) * (pc.y() - pa.y()) -
                                (pb.y() - pa.y()) * (pc.x() - pa.x());
      q.first = twice_area * twice_area / (longest * second);  // sin^2 of the smallest angle
      return q.sine() < c_.b_ ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    const GradedCriteria& c_;
  };

  Is_bad is_bad_object() const { return Is_bad(*this); }

 private:
  double SizeBound(const FaceHandle& fh) const {
    if (distance_ == nullptr) return max_edge_;
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      VertexInfo& info = fh->vertex(i)->info();
      if (info.curve_distance < 0.0) {
        const Point& p = fh->vertex(i)->point();
        info.curve_distance = (*distance_)(p.x(), p.y());
      }
      d = std::min(d, info.curve_distance);
    }
    return std::min(max_edge_, curve_edge_ + kGrading * d);
  }

  double b_;
  double max_edge_;
  double curve_edge_;
  const CurveDistance* distance_;
};

bool InsideImage(const Eigen::Vector2d& p, int width, int height) {
  return p.x() >= 0.0 && p.x() <= width && p.y() >= 0.0 && p.y() <= height;
}

// Throws if a closed curve's boundary touches or crosses itself. Segments are swept in order of
// their smallest x, so only pairs whose x ranges overlap are tested (exact predicates).
void CheckSimplePolygon(const std::vector<Eigen::Vector2d>& points, const std::string& where) {
  const int n = static_cast<int>(points.size());
  auto point = [&](int i) { return Point(points[static_cast<size_t>(i % n)].x(),
                                         points[static_cast<size_t>(i % n)].y()); };
  std::vector<Segment> segments;
  segments.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) segments.emplace_back(point(i), point(i + 1));
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  // Stable, so that the pair reported does not depend on the library's sort.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return segments[static_cast<size_t>(a)].bbox().xmin() < segments[static_cast<size_t>(b)].bbox().xmin();
  });
  auto fail = [&](int i, int j) {
    throw Error(where, fmt::format("self-intersecting polygon (segments {} and {} intersect)",
                                   std::min(i, j), std::max(i, j)));
  };
  for (size_t oi = 0; oi < order.size(); ++oi) {
    const int i = order[oi];
    const Segment& si = segments[static_cast<size_t>(i)];
    const double xmax = si.bbox().xmax();
    for (size_t oj = oi + 1; oj < order.size(); ++oj) {
      const int j = order[oj];
      const Segment& sj = segments[static_cast<size_t>(j)];
      if (sj.bbox().xmin() > xmax) break;
      const bool j_follows_i = (i + 1) % n == j;
      const bool i_follows_j = (j + 1) % n == i;
      if (j_follows_i || i_follows_j) {
        // Adjacent segments share one endpoint; they overlap if they fold back on each other.
        const Point shared = j_follows_i ? si.target() : sj.target();
        const Point a = j_follows_i ? si.source() : sj.source();
        const Point b = j_follows_i ? sj.target() : si.target();
        if (CGAL::orientation(a, shared, b) == CGAL::COLLINEAR &&
            (a - shared) * (b - shared) > 0.0) {
          fail(i, j);
        }
        // Two segments sharing an endpoint meet elsewhere only if they overlap like that.
        continue;
      }
      if (CGAL::do_intersect(si, sj)) fail(i, j);
    }
  }
}

void Validate(int width, int height, const std::vector<ImageCurve>& curves,
              const std::vector<Eigen::Vector2d>& points, const ImageMeshOptions& options,
              double curve_edge) {
  if (width < 1 || height < 1) {
    throw Error("image", fmt::format("width and height must be at least 1, got {}x{}", width, height));
  }
  if (!std::isfinite(options.max_edge_px) || options.max_edge_px <= 0.0) {
    throw Error("options.max_edge_px", fmt::format("must be a finite number > 0, got {:g}",
                                                   options.max_edge_px));
  }
  if (!std::isfinite(options.curve_edge_px) || options.curve_edge_px < 0.0 ||
      options.curve_edge_px > options.max_edge_px) {
    throw Error("options.curve_edge_px",
                fmt::format("must be in [0, max_edge_px = {:g}] (0: max_edge_px / 2), got {:g}",
                            options.max_edge_px, options.curve_edge_px));
  }
  if (!std::isfinite(options.min_angle_deg) || options.min_angle_deg <= 0.0 ||
      options.min_angle_deg > 30.0) {
    throw Error("options.min_angle_deg",
                fmt::format("must be in (0, 30] degrees, got {:g}", options.min_angle_deg));
  }
  const std::string image = fmt::format("the {}x{} image", width, height);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string where = fmt::format("points[{}]", i);
    if (!points[i].allFinite()) throw Error(where, FormatPoint(points[i]) + " is not finite");
    if (!InsideImage(points[i], width, height)) {
      throw Error(where, FormatPoint(points[i]) + " is outside " + image);
    }
  }
  double curve_length = 0.0;
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::string where = fmt::format("curves[{}]", c);
    const std::vector<Eigen::Vector2d>& p = curves[c].points;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!p[i].allFinite()) {
        throw Error(where, fmt::format("point {} {} is not finite", i, FormatPoint(p[i])));
      }
      if (!InsideImage(p[i], width, height)) {
        throw Error(where, fmt::format("point {} {} is outside {}", i, FormatPoint(p[i]), image));
      }
    }
    std::vector<std::pair<double, double>> sorted;
    sorted.reserve(p.size());
    for (const Eigen::Vector2d& q : p) sorted.emplace_back(q.x(), q.y());
    std::sort(sorted.begin(), sorted.end());
    const size_t distinct =
        static_cast<size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    const size_t needed = curves[c].closed ? 3 : 2;
    if (distinct < needed) {
      throw Error(where, fmt::format("has {} distinct point{}; {} curve needs at least {}", distinct,
                                     distinct == 1 ? "" : "s",
                                     curves[c].closed ? "a closed" : "an open", needed));
    }
    const size_t segments = curves[c].closed ? p.size() : p.size() - 1;
    for (size_t i = 0; i < segments; ++i) {
      const size_t j = (i + 1) % p.size();
      if (p[i] == p[j]) {
        throw Error(where, fmt::format("segment {} (points {} and {}) has zero length at {}{}", i, i,
                                       j, FormatPoint(p[i]),
                                       j == 0 ? "; a closed curve must not repeat its first point"
                                              : ""));
      }
      curve_length += (p[j] - p[i]).norm();
    }
    if (curves[c].closed) CheckSimplePolygon(p, where);
  }
  // Delaunay refinement leaves edges of about 0.7 times the bound, about 2.4 / size^2 vertices
  // per square pixel; along curves a band some curve edges wide is finer.
  const double estimate = 2.4 * width * height / (options.max_edge_px * options.max_edge_px) +
                          8.0 * curve_length / curve_edge;
  if (estimate > kMaxEstimatedVertices) {
    throw Error(estimate - 8.0 * curve_length / curve_edge > kMaxEstimatedVertices / 2
                    ? "options.max_edge_px"
                    : "options.curve_edge_px",
                fmt::format("max_edge_px {:g} and curve_edge_px {:g} on {} would make about {:.3g} "
                            "vertices, more than the limit of {:.3g}",
                            options.max_edge_px, curve_edge, image, estimate,
                            kMaxEstimatedVertices));
  }
}

uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

// Faces inside a closed curve: a flood fill from the faces on the interior side of its chain
// that never crosses a chain edge. The chain edges are mesh edges, so this is exactly the set of
// faces whose centroid lies inside the polygon.
std::vector<int> InteriorFaces(const Cdtp& cdt, const std::vector<VertexHandle>& chain,
                               bool counter_clockwise, int num_faces, const std::string& where) {
  std::unordered_set<uint64_t> boundary;
  const size_t n = chain.size();
  for (size_t i = 0; i < n; ++i) {
    boundary.insert(EdgeKey(chain[i]->info().index, chain[(i + 1) % n]->info().index));
  }
  std::vector<char> seen(static_cast<size_t>(num_faces), 0);
  std::vector<FaceHandle> queue;
  for (size_t i = 0; i < n; ++i) {
    VertexHandle a = chain[i];
    VertexHandle b = chain[(i + 1) % n];
    if (!counter_clockwise) std::swap(a, b);
    FaceHandle f;
    int k = 0;
    if (!cdt.is_edge(a, b, f, k)) {
      throw Error(where, "internal error: the curve's chain is not made of mesh edges");
    }
    // In face f, edge k runs from vertex(ccw(k)) to vertex(cw(k)) counter-clockwise, so f lies
    // to the left of that direction; the interior lies to the left of a -> b.
    if (f->vertex(Cdtp::ccw(k)) != a) f = f->neighbor(k);
    if (cdt.is_infinite(f)) continue;  // the chain runs along the image border
    char& s = seen[static_cast<size_t>(f->info())];
    if (!s) {
      s = 1;
      queue.push_back(f);
    }
  }
  std::vector<int> faces;
  while (!queue.empty()) {
    const FaceHandle f = queue.back();
    queue.pop_back();
    faces.push_back(f->info());
    for (int k = 0; k < 3; ++k) {
      const int u = f->vertex(Cdtp::ccw(k))->info().index;
      const int v = f->vertex(Cdtp::cw(k))->info().index;
      if (boundary.count(EdgeKey(u, v))) continue;
      const FaceHandle g = f->neighbor(k);
      if (cdt.is_infinite(g)) {
        throw Error(where, "internal error: the interior of the closed curve reaches the border");
      }
      char& s = seen[static_cast<size_t>(g->info())];
      if (!s) {
        s = 1;
        queue.push_back(g);
      }
    }
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace

ImageMesh TriangulateImage(int width, int height, const std::vector<ImageCurve>& curves,
                           const std::vector<Eigen::Vector2d>& points,
                           const ImageMeshOptions& options) {
  const double curve_edge =
      options.curve_edge_px > 0.0 ? options.curve_edge_px : options.max_edge_px / 2.0;
  Validate(width, height, curves, points, options, curve_edge);
  const auto start = std::chrono::steady_clock::now();

  Cdtp cdt;
  const double w = width, h = height;
  const std::array<Point, 4> corners = {Point(0, 0), Point(w, 0), Point(w, h), Point(0, h)};
  cdt.insert_constraint(corners.begin(), corners.end(), /*close=*/true);

  std::vector<Cdtp::Constraint_id> ids;
  std::vector<std::array<Eigen::Vector2d, 2>> segments;
  for (const ImageCurve& curve : curves) {
    std::vector<Point> p;
    p.reserve(curve.points.size());
    for (const Eigen::Vector2d& q : curve.points) p.emplace_back(q.x(), q.y());
    ids.push_back(cdt.insert_constraint(p.begin(), p.end(), curve.closed));
    const size_t n = curve.points.size();
    for (size_t i = 0; i + 1 < n + (curve.closed ? 1 : 0); ++i) {
      segments.push_back({curve.points[i], curve.points[(i + 1) % n]});
    }
  }
  // Pins after the curves: a pin on a curve splits the curve's constraint there, which the
  // constraint hierarchy records, so the pin also appears in that curve's chain.
  std::vector<VertexHandle> pins;
  pins.reserve(points.size());
  for (const Eigen::Vector2d& q : points) pins.push_back(cdt.insert(Point(q.x(), q.y())));

  const double grading_distance = (options.max_edge_px - curve_edge) / kGrading;
  const CurveDistance distance(segments, w, h, grading_distance);
  const double angle = options.min_angle_deg * M_PI / 180.0;
  const GradedCriteria criteria(std::sin(angle) * std::sin(angle), options.max_edge_px, curve_edge,
                                segments.empty() || grading_distance <= 0.0 ? nullptr : &distance);
  CGAL::Delaunay_mesher_2<Cdtp, GradedCriteria> mesher(cdt, criteria);
  mesher.init();
  // Above the guaranteed angle bound refinement may not terminate; stop it at ten times the
  // vertex count it should reach (the mesh is still valid, only some angles stay smaller).
  double curve_length = 0.0;
  for (const auto& s : segments) curve_length += (s[1] - s[0]).norm();
  const double expected = 2.4 * w * h / (options.max_edge_px * options.max_edge_px) +
                          8.0 * curve_length / curve_edge + 4.0 * points.size();
  const size_t vertex_cap = static_cast<size_t>(10.0 * expected) + 100000;
  while (!mesher.is_refinement_done() && cdt.number_of_vertices() < vertex_cap) {
    for (int k = 0; k < 1024 && !mesher.is_refinement_done(); ++k) mesher.try_one_step_refine_mesh();
  }

  ImageMesh result;
  Positions positions(static_cast<Eigen::Index>(cdt.number_of_vertices()), 3);
  int index = 0;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    v->info().index = index;
    positions.row(index) << v->point().x(), v->point().y(), 0.0;
    ++index;
  }
  FaceIndices faces(static_cast<Eigen::Index>(cdt.number_of_faces()), 3);
  int face = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    f->info() = face;
    // CGAL's faces are counter-clockwise in (x, y): positive signed area, as the contract asks.
    faces.row(face) << f->vertex(0)->info().index, f->vertex(1)->info().index,
        f->vertex(2)->info().index;
    ++face;
  }

  result.curve_vertices.resize(curves.size());
  result.curve_point_positions.resize(curves.size());
  result.curve_interior_faces.resize(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::string where = fmt::format("curves[{}]", c);
    std::vector<VertexHandle> chain(cdt.vertices_in_constraint_begin(ids[c]),
                                    cdt.vertices_in_constraint_end(ids[c]));
    // Closed curves come back with the first vertex repeated at the end.
    if (curves[c].closed && chain.size() > 1 && chain.front() == chain.back()) chain.pop_back();
    std::vector<int>& vertices = result.curve_vertices[c];
    vertices.reserve(chain.size());
    for (const VertexHandle& v : chain) vertices.push_back(v->info().index);
    // Input points were inserted exactly, so their vertices carry exactly their coordinates and
    // appear in input order along the chain.
    std::vector<int>& positions_in_chain = result.curve_point_positions[c];
    size_t next = 0;
    for (size_t i = 0; i < curves[c].points.size(); ++i) {
      const Point p(curves[c].points[i].x(), curves[c].points[i].y());
      while (next < chain.size() && chain[next]->point() != p) ++next;
      if (next == chain.size()) {
        throw Error(where, fmt::format("internal error: point {} is not on the curve's chain", i));
      }
      positions_in_chain.push_back(static_cast<int>(next));
    }
    if (curves[c].closed) {
      double twice_area = 0.0;
      const std::vector<Eigen::Vector2d>& p = curves[c].points;
      for (size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d& a = p[i];
        const Eigen::Vector2d& b = p[(i + 1) % p.size()];
        twice_area += a.x() * b.y() - a.y() * b.x();
      }
      result.curve_interior_faces[c] = InteriorFaces(cdt, chain, twice_area > 0.0, face, where);
    }
  }
  result.point_vertices.reserve(pins.size());
  for (const VertexHandle& v : pins) result.point_vertices.push_back(v->info().index);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  result.mesh = Mesh::FromArrays(positions, faces, "image mesh");
  return result;
}

}  // namespace formwork
