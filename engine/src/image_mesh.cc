// SPDX-License-Identifier: MIT
// TriangulateImage: the image rectangle and the user curves resolved into a planar arrangement
// at a small tolerance (class Arrangement: snapped points, pieces meeting only at endpoints),
// then a CGAL constrained Delaunay triangulation of its pieces (with a constraint hierarchy, so
// each piece keeps its chain of vertices through refinement), refined by Delaunay refinement
// whose size bound grows with the distance from the curves, with a vertex cap. All of CGAL
// stays in this translation unit.
#include "formwork/image_mesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <unordered_map>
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
// The angle bound up to which Delaunay refinement provably terminates (Shewchuk; CGAL's Mesh_2).
constexpr double kGuaranteedAngleDeg = 20.7;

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
// Exact predicates with approximate intersection points: the right tag for Epick. The
// constraints come from Arrangement and never cross, so no intersection point is constructed.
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
                               bool counter_clockwise, int num_faces, double tolerance,
                               const std::string& where) {
  std::unordered_set<uint64_t> boundary;
  const size_t n = chain.size();
  for (size_t i = 0; i < n; ++i) {
    // Sides closer than the tolerance were merged: the polygon then has no interior there.
    if (!boundary.insert(EdgeKey(chain[i]->info().index, chain[(i + 1) % n]->info().index)).second ||
        n < 3) {
      throw Error(where, fmt::format("the polygon is narrower than {:.3g} px somewhere (its sides "
                                     "merge there); widen it or remove it", tolerance));
    }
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

// ---------------------------------------------------------------------------------------------
// The planar arrangement of the input, built before CGAL sees anything.
//
// Why: CGAL's constrained triangulation with Epick and Exact_predicates_tag decides everything
// exactly but rounds the points it constructs (crossings of constraints, refinement midpoints).
// A vertex that lies within rounding error of a constrained edge without being exactly on it is
// then a "near T-junction": the triangle between them is flat to 1e-14 px, the mesher keeps
// splitting the constraint towards the vertex (each split point rounded again) and never
// resolves it, or point location walks in a cycle; with more such places it crashed in edge
// refinement. This is what made RandomCurvesStress hang: its last pin is the midpoint of
// curves[5] computed in floating point, 1e-14 px off the segment (seeds 3 and 4 hang with that
// segment and pin alone), and even a pin exactly on a segment becomes such a vertex once another
// curve crosses the segment, because the constraint is then split at the rounded crossing point
// and the pin is no longer exactly on either piece (seed 2: curves[5], curves[9] and the pin).
//
// So the arrangement is computed here, once, with a tolerance tol far above rounding error
// (1e-6 of the image diagonal): points within tol of each other become one point, a point within
// tol of a piece splits the piece there, and pieces that cross are split at their crossing
// (decided with exact orientation predicates, the point computed once). Repeated until nothing
// changes, this leaves points at least tol apart, no point within tol of a piece it does not end
// at, and pieces that meet only at shared endpoints: CGAL never constructs an intersection, and
// the smallest input feature is tol, far above rounding. Overlapping pieces become one piece.
class Arrangement {
 public:
  Arrangement(double width, double height, double tol) : width_(width), height_(height), tol_(tol) {}

  // A point of the arrangement for p (moved onto the image border if within tol of it), the
  // existing one if a point within tol exists. Earlier points win, so input points are added
  // before computed ones.
  int AddPoint(Eigen::Vector2d p) {
    p.x() = std::clamp(p.x(), 0.0, width_);
    p.y() = std::clamp(p.y(), 0.0, height_);
    if (p.x() <= tol_) p.x() = 0.0;
    if (p.y() <= tol_) p.y() = 0.0;
    if (p.x() >= width_ - tol_) p.x() = width_;
    if (p.y() >= height_ - tol_) p.y() = height_;
    const int64_t cx = static_cast<int64_t>(std::floor(p.x() / tol_));
    const int64_t cy = static_cast<int64_t>(std::floor(p.y() / tol_));
    for (int64_t dy = -1; dy <= 1; ++dy) {
      for (int64_t dx = -1; dx <= 1; ++dx) {
        auto it = buckets_.find(CellKey(cx + dx, cy + dy));
        if (it == buckets_.end()) continue;
        for (int id : it->second) {
          if ((points_[static_cast<size_t>(id)] - p).norm() <= tol_) return id;
        }
      }
    }
    points_.push_back(p);
    const int id = static_cast<int>(points_.size()) - 1;
    buckets_[CellKey(cx, cy)].push_back(id);
    return id;
  }

  // An input segment from point a to point b (ids); returns its index. owner is the curve (-1
  // for the border).
  int AddSegment(int a, int b, int owner) {
    // A segment shorter than tol is a single point.
    chains_.push_back(a == b ? std::vector<int>{a} : std::vector<int>{a, b});
    owners_.push_back(owner);
    return static_cast<int>(chains_.size()) - 1;
  }

  // Splits until the invariants above hold. Throws if that does not settle (it settles in two or
  // three rounds on every input seen; the bound only rules out a hang).
  void Resolve() {
    for (int round = 0; round < 64; ++round) {
      BuildPieces();
      if (SnapPointsOntoPieces()) continue;
      BuildPieces();
      if (!SplitCrossings()) {
        BuildPieces();
        return;
      }
    }
    throw Error("curves", "internal error: the arrangement of the curves did not settle");
  }

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  // Per input segment: its points in order along it, without repeats.
  const std::vector<std::vector<int>>& chains() const { return chains_; }
  int owner(int segment) const { return owners_[static_cast<size_t>(segment)]; }
  // Distinct pieces (u, v), u < v, each the whole of one or more links of chains.
  const std::vector<std::array<int, 2>>& pieces() const { return pieces_; }
  // The piece of link i (chain[i], chain[i + 1]) of segment s.
  int piece_of(int s, int i) const { return piece_of_[static_cast<size_t>(s)][static_cast<size_t>(i)]; }
  // Curves (owners >= 0) using each piece.
  const std::vector<std::vector<int>>& piece_owners() const { return piece_owners_; }

 private:
  static uint64_t CellKey(int64_t x, int64_t y) {
    return (static_cast<uint64_t>(x) << 32) ^ static_cast<uint64_t>(y & 0xffffffff);
  }
  const Eigen::Vector2d& P(int id) const { return points_[static_cast<size_t>(id)]; }
  static double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  }
  static CGAL::Orientation Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  const Eigen::Vector2d& c) {
    return CGAL::orientation(Point(a.x(), a.y()), Point(b.x(), b.y()), Point(c.x(), c.y()));
  }
  // Parameter of the projection of p on the piece, in [0, 1], and the distance to it.
  std::pair<double, double> Project(int piece, const Eigen::Vector2d& p) const {
    const Eigen::Vector2d& a = P(pieces_[static_cast<size_t>(piece)][0]);
    const Eigen::Vector2d d = P(pieces_[static_cast<size_t>(piece)][1]) - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return {t, (a + t * d - p).norm()};
  }

  void BuildPieces() {
    pieces_.clear();
    piece_owners_.clear();
    piece_of_.assign(chains_.size(), {});
    std::unordered_map<uint64_t, int> index;
    for (size_t s = 0; s < chains_.size(); ++s) {
      const std::vector<int>& chain = chains_[s];
      for (size_t i = 0; i + 1 < chain.size(); ++i) {
        const int u = std::min(chain[i], chain[i + 1]), v = std::max(chain[i], chain[i + 1]);
        const uint64_t key = (static_cast<uint64_t>(u) << 32) | static_cast<uint32_t>(v);
        auto [it, added] = index.emplace(key, static_cast<int>(pieces_.size()));
        if (added) {
          pieces_.push_back({u, v});
          piece_owners_.emplace_back();
        }
        piece_of_[s].push_back(it->second);
        std::vector<int>& owners = piece_owners_[static_cast<size_t>(it->second)];
        if (owners_[s] >= 0 && std::find(owners.begin(), owners.end(), owners_[s]) == owners.end()) {
          owners.push_back(owners_[s]);
        }
      }
    }
    BuildGrid();
  }

  // Buckets of pieces: each piece is listed in every cell within tol of it (walking long pieces
  // in steps of a cell), so a point reads one cell and crossing pieces share a cell.
  void BuildGrid() {
    cell_ = std::max({64.0 * tol_, std::sqrt(width_ * height_ / std::max<size_t>(1, pieces_.size())),
                      std::max(width_, height_) / 2048.0});
    nx_ = static_cast<int>(std::ceil(width_ / cell_)) + 1;
    ny_ = static_cast<int>(std::ceil(height_ / cell_)) + 1;
    grid_.assign(static_cast<size_t>(nx_) * ny_, {});
    for (size_t k = 0; k < pieces_.size(); ++k) {
      const Eigen::Vector2d& a = P(pieces_[k][0]);
      const Eigen::Vector2d& b = P(pieces_[k][1]);
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / cell_)));
      for (int i = 0; i < steps; ++i) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
        const Eigen::Vector2d q = i + 1 == steps ? b : a + (b - a) * (static_cast<double>(i + 1) / steps);
        const int x0 = Cell(std::min(p.x(), q.x()) - tol_, nx_), x1 = Cell(std::max(p.x(), q.x()) + tol_, nx_);
        const int y0 = Cell(std::min(p.y(), q.y()) - tol_, ny_), y1 = Cell(std::max(p.y(), q.y()) + tol_, ny_);
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) {
            std::vector<int>& cell = grid_[static_cast<size_t>(y) * nx_ + x];
            if (!cell.empty() && cell.back() == static_cast<int>(k)) continue;
            cell.push_back(static_cast<int>(k));
          }
        }
      }
    }
  }
  int Cell(double v, int n) const { return std::clamp(static_cast<int>(std::floor(v / cell_)), 0, n - 1); }

  // Applies splits (piece, point) to every chain using the piece, in order along it.
  void ApplySplits(std::vector<std::vector<int>>& splits) {
    for (size_t k = 0; k < splits.size(); ++k) {
      std::vector<int>& at = splits[k];
      if (at.empty()) continue;
      const Eigen::Vector2d& a = P(pieces_[k][0]);
      const Eigen::Vector2d d = P(pieces_[k][1]) - a;
      std::sort(at.begin(), at.end());
      at.erase(std::unique(at.begin(), at.end()), at.end());
      std::sort(at.begin(), at.end(), [&](int i, int j) { return (P(i) - a).dot(d) < (P(j) - a).dot(d); });
    }
    for (size_t s = 0; s < chains_.size(); ++s) {
      const std::vector<int>& chain = chains_[s];
      std::vector<int> out;
      out.reserve(chain.size());
      for (size_t i = 0; i < chain.size(); ++i) {
        out.push_back(chain[i]);
        if (i + 1 == chain.size()) break;
        const std::vector<int>& at = splits[static_cast<size_t>(piece_of_[s][i])];
        if (at.empty()) continue;
        const bool forward = chain[i] < chain[i + 1];
        for (size_t j = 0; j < at.size(); ++j) {
          const int id = forward ? at[j] : at[at.size() - 1 - j];
          // A chain never visits a point twice (a nearly straight segment is near a point at
          // one place only); the guard keeps the loop finite whatever happens.
          if (std::find(chain.begin(), chain.end(), id) != chain.end()) continue;
          if (std::find(out.begin(), out.end(), id) != out.end()) continue;
          out.push_back(id);
        }
      }
      chains_[s] = std::move(out);
    }
  }

  // Every point within tol of a piece it does not end at splits the piece there.
  bool SnapPointsOntoPieces() {
    std::vector<std::vector<int>> splits(pieces_.size());
    bool any = false;
    for (size_t id = 0; id < points_.size(); ++id) {
      const Eigen::Vector2d& p = points_[id];
      const std::vector<int>& cell = grid_[static_cast<size_t>(Cell(p.y(), ny_)) * nx_ + Cell(p.x(), nx_)];
      for (int k : cell) {
        const auto& piece = pieces_[static_cast<size_t>(k)];
        if (piece[0] == static_cast<int>(id) || piece[1] == static_cast<int>(id)) continue;
        if (Project(k, p).second > tol_) continue;
        splits[static_cast<size_t>(k)].push_back(static_cast<int>(id));
        any = true;
      }
    }
    if (any) ApplySplits(splits);
    return any;
  }

  // Pieces that cross (each strictly separates the other's endpoints) split at the crossing.
  bool SplitCrossings() {
    std::vector<std::vector<int>> splits(pieces_.size());
    std::unordered_set<uint64_t> tested;
    bool any = false;
    for (const std::vector<int>& cell : grid_) {
      for (size_t i = 0; i < cell.size(); ++i) {
        for (size_t j = i + 1; j < cell.size(); ++j) {
          const int k = std::min(cell[i], cell[j]), l = std::max(cell[i], cell[j]);
          const auto& s = pieces_[static_cast<size_t>(k)];
          const auto& t = pieces_[static_cast<size_t>(l)];
          if (s[0] == t[0] || s[0] == t[1] || s[1] == t[0] || s[1] == t[1]) continue;
          if (!tested.insert((static_cast<uint64_t>(k) << 32) | static_cast<uint32_t>(l)).second) continue;
          const Eigen::Vector2d &a = P(s[0]), &b = P(s[1]), &c = P(t[0]), &d = P(t[1]);
          const CGAL::Orientation oc = Orient(a, b, c), od = Orient(a, b, d);
          if (oc == CGAL::COLLINEAR || od == CGAL::COLLINEAR || oc == od) continue;
          const CGAL::Orientation oa = Orient(c, d, a), ob = Orient(c, d, b);
          if (oa == CGAL::COLLINEAR || ob == CGAL::COLLINEAR || oa == ob) continue;
          // Computed along the longer piece, clamped to it: a point on it up to rounding.
          const bool s_longer = (b - a).squaredNorm() >= (d - c).squaredNorm();
          const Eigen::Vector2d &p0 = s_longer ? a : c, &p1 = s_longer ? b : d;
          const Eigen::Vector2d &q0 = s_longer ? c : a, &q1 = s_longer ? d : b;
          const double den = Cross(p1 - p0, q1 - q0);
          const double u = den == 0.0 ? 0.5 : std::clamp(Cross(q0 - p0, q1 - q0) / den, 0.0, 1.0);
          const int id = AddPoint(p0 + u * (p1 - p0));
          if (id != s[0] && id != s[1]) splits[static_cast<size_t>(k)].push_back(id);
          if (id != t[0] && id != t[1]) splits[static_cast<size_t>(l)].push_back(id);
          any = true;
        }
      }
    }
    if (any) ApplySplits(splits);
    return any;
  }

  double width_, height_, tol_;
  std::vector<Eigen::Vector2d> points_;
  std::unordered_map<uint64_t, std::vector<int>> buckets_;
  std::vector<std::vector<int>> chains_;
  std::vector<int> owners_;
  std::vector<std::array<int, 2>> pieces_;
  std::vector<std::vector<int>> piece_owners_;
  std::vector<std::vector<int>> piece_of_;
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> grid_;
};

// Refuses, before refinement, pieces so close over such a length that the mesh between them
// would exceed the vertex cap: refinement puts about 4 vertices per unit of length over gap
// width (measured: two segments 0.005 px apart along 600 px reached a cap of 244k), so the cost
// of a pair is about 4 times the integral of dl / gap along them, where the gap is below the
// curve edge. Sampled, it is an estimate; the cap in refinement stays the hard bound. Pairs at
// more than about 11 degrees cost little whatever their distance and are skipped.
void CheckNearOverlaps(const Arrangement& arrangement, double width, double height,
                       double curve_edge, double tol, double vertex_budget) {
  const std::vector<Eigen::Vector2d>& p = arrangement.points();
  const auto& pieces = arrangement.pieces();
  if (pieces.size() < 2) return;
  const double cell = std::max({curve_edge, std::sqrt(width * height / static_cast<double>(pieces.size())),
                                std::max(width, height) / 1024.0});
  const int nx = static_cast<int>(std::ceil(width / cell)) + 1;
  const int ny = static_cast<int>(std::ceil(height / cell)) + 1;
  auto clamp_cell = [&](double v, int n) { return std::clamp(static_cast<int>(std::floor(v / cell)), 0, n - 1); };
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
  for (size_t k = 0; k < pieces.size(); ++k) {
    const Eigen::Vector2d& a = p[static_cast<size_t>(pieces[k][0])];
    const Eigen::Vector2d& b = p[static_cast<size_t>(pieces[k][1])];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / cell)));
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector2d s = a + (b - a) * (static_cast<double>(i) / steps);
      const Eigen::Vector2d t = a + (b - a) * (static_cast<double>(i + 1) / steps);
      for (int y = clamp_cell(std::min(s.y(), t.y()) - curve_edge, ny); y <= clamp_cell(std::max(s.y(), t.y()) + curve_edge, ny); ++y) {
        for (int x = clamp_cell(std::min(s.x(), t.x()) - curve_edge, nx); x <= clamp_cell(std::max(s.x(), t.x()) + curve_edge, nx); ++x) {
          std::vector<int>& bucket = grid[static_cast<size_t>(y) * nx + x];
          if (bucket.empty() || bucket.back() != static_cast<int>(k)) bucket.push_back(static_cast<int>(k));
        }
      }
    }
  }
  auto distance = [](const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - q).norm();
  };
  struct Cost {
    double vertices = 0, gap = std::numeric_limits<double>::infinity(), length = 0;
  };
  // Cost of piece k along piece l, sampled at the midpoints of 64 parts of k.
  auto cost_along = [&](int k, int l) {
    const Eigen::Vector2d& a = p[static_cast<size_t>(pieces[static_cast<size_t>(k)][0])];
    const Eigen::Vector2d& b = p[static_cast<size_t>(pieces[static_cast<size_t>(k)][1])];
    const Eigen::Vector2d& c = p[static_cast<size_t>(pieces[static_cast<size_t>(l)][0])];
    const Eigen::Vector2d& d = p[static_cast<size_t>(pieces[static_cast<size_t>(l)][1])];
    constexpr int kSamples = 64;
    const double part = (b - a).norm() / kSamples;
    Cost cost;
    for (int i = 0; i < kSamples; ++i) {
      const double gap = distance(a + (b - a) * ((i + 0.5) / kSamples), c, d);
      if (gap >= curve_edge) continue;
      cost.vertices += 4.0 * part / std::max(gap, tol);
      cost.gap = std::min(cost.gap, gap);
      cost.length += part;
    }
    return cost;
  };
  // Summed per pair of curves (-1: the border), so that a near overlap cut into pieces by
  // crossing curves counts as a whole.
  std::unordered_set<uint64_t> tested;
  std::map<std::pair<int, int>, Cost> totals;
  for (const std::vector<int>& bucket : grid) {
    for (size_t i = 0; i < bucket.size(); ++i) {
      for (size_t j = i + 1; j < bucket.size(); ++j) {
        const int k = std::min(bucket[i], bucket[j]), l = std::max(bucket[i], bucket[j]);
        if (!tested.insert((static_cast<uint64_t>(k) << 32) | static_cast<uint32_t>(l)).second) continue;
        const Eigen::Vector2d u = p[pieces[k][1]] - p[pieces[k][0]];
        const Eigen::Vector2d v = p[pieces[l][1]] - p[pieces[l][0]];
        if (std::abs(u.x() * v.y() - u.y() * v.x()) > 0.2 * u.norm() * v.norm()) continue;
        Cost cost = cost_along(k, l);
        const Cost other = cost_along(l, k);
        if (other.vertices > cost.vertices) cost = other;
        if (cost.vertices == 0.0) continue;
        const std::vector<int>& a = arrangement.piece_owners()[static_cast<size_t>(k)];
        const std::vector<int>& b = arrangement.piece_owners()[static_cast<size_t>(l)];
        const int ca = a.empty() ? -1 : a.front(), cb = b.empty() ? -1 : b.front();
        Cost& total = totals[{std::min(ca, cb), std::max(ca, cb)}];
        total.vertices += cost.vertices;
        total.gap = std::min(total.gap, cost.gap);
        total.length += cost.length;
      }
    }
  }
  Cost worst;
  std::pair<int, int> pair(-1, -1);
  for (const auto& [curves, cost] : totals) {
    if (cost.vertices > worst.vertices) {
      worst = cost;
      pair = curves;
    }
  }
  if (worst.vertices <= vertex_budget || pair.second < 0) return;
  std::string where, what;
  if (pair.first < 0) {
    where = fmt::format("curves[{}]", pair.second);
    what = "runs within {:.3g} px of the image border";
  } else if (pair.first == pair.second) {
    where = fmt::format("curves[{}]", pair.first);
    what = "runs within {:.3g} px of itself";
  } else {
    where = fmt::format("curves[{}] and curves[{}]", pair.first, pair.second);
    what = "run within {:.3g} px of each other";
  }
  throw Error(where, fmt::format(fmt::runtime(what), worst.gap) +
                         fmt::format(" along {:.3g} px, which would take about {:.2g} vertices "
                                     "(the limit is {:.3g}); move them apart, or closer than {:.2g} "
                                     "px to merge them",
                                     worst.length, worst.vertices, vertex_budget, tol));
}

// Names the curves responsible for refinement that ran into its vertex cap: the densest part of
// the mesh is where input features are closest, and the two curves closest to each other there
// are the ones to move apart or join.
[[noreturn]] void ThrowRefinementCap(const Cdtp& cdt, const Arrangement& arrangement,
                                     size_t vertex_cap, double width, double height) {
  const double cell = std::max(1.0, std::sqrt(width * height / 4096.0));
  const int nx = static_cast<int>(std::ceil(width / cell)) + 1;
  const int ny = static_cast<int>(std::ceil(height / cell)) + 1;
  std::vector<int> count(static_cast<size_t>(nx) * ny, 0);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const int x = std::clamp(static_cast<int>(v->point().x() / cell), 0, nx - 1);
    const int y = std::clamp(static_cast<int>(v->point().y() / cell), 0, ny - 1);
    ++count[static_cast<size_t>(y) * nx + x];
  }
  const size_t densest = static_cast<size_t>(std::max_element(count.begin(), count.end()) - count.begin());
  const Eigen::Vector2d centre((static_cast<double>(densest % nx) + 0.5) * cell,
                               (static_cast<double>(densest / nx) + 0.5) * cell);
  const std::vector<Eigen::Vector2d>& p = arrangement.points();
  auto point_segment = [](const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - q).norm();
  };
  // Pieces near the densest cell, and the closest pair of them from different curves (pieces
  // meet only at endpoints, so their distance is that of an endpoint to the other piece).
  std::vector<int> near;
  for (size_t k = 0; k < arrangement.pieces().size(); ++k) {
    const auto& piece = arrangement.pieces()[k];
    if (point_segment(centre, p[static_cast<size_t>(piece[0])], p[static_cast<size_t>(piece[1])]) <= cell) {
      near.push_back(static_cast<int>(k));
    }
  }
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> curves(-1, -1);
  for (int k : near) {
    for (int l : near) {
      const auto& s = arrangement.pieces()[static_cast<size_t>(k)];
      const auto& t = arrangement.pieces()[static_cast<size_t>(l)];
      if (s[0] == t[0] || s[0] == t[1] || s[1] == t[0] || s[1] == t[1]) continue;
      for (int a : arrangement.piece_owners()[static_cast<size_t>(k)]) {
        for (int b : arrangement.piece_owners()[static_cast<size_t>(l)]) {
          if (a >= b) continue;
          const double d = std::min({point_segment(p[s[0]], p[t[0]], p[t[1]]),
                                     point_segment(p[s[1]], p[t[0]], p[t[1]]),
                                     point_segment(p[t[0]], p[s[0]], p[s[1]]),
                                     point_segment(p[t[1]], p[s[0]], p[s[1]])});
          if (d < best) {
            best = d;
            curves = {a, b};
          }
        }
      }
    }
  }
  const std::string problem = fmt::format(
      "refinement reached the cap of {} vertices, most of them near {}", vertex_cap,
      FormatPoint(centre));
  if (curves.first < 0) throw Error("curves", problem + ", where input features nearly touch");
  throw Error(fmt::format("curves[{}] and curves[{}]", curves.first, curves.second),
              fmt::format("{}, where these curves come within {:.3g} px of each other; move them "
                          "apart or make them meet",
                          problem, best));
}

}  // namespace

double ImageMeshTolerance(int width, int height) { return 1e-6 * std::hypot(width, height); }

ImageMesh TriangulateImage(int width, int height, const std::vector<ImageCurve>& curves,
                           const std::vector<Eigen::Vector2d>& points,
                           const ImageMeshOptions& options) {
  const double curve_edge =
      options.curve_edge_px > 0.0 ? options.curve_edge_px : options.max_edge_px / 2.0;
  Validate(width, height, curves, points, options, curve_edge);
  const auto start = std::chrono::steady_clock::now();
  const double w = width, h = height;

  // The arrangement: corners, input points and pins first (so that they keep their coordinates
  // when something computed lands within tol of them), then the border and curve segments.
  const double tolerance = ImageMeshTolerance(width, height);
  Arrangement arrangement(w, h, tolerance);
  const int corners[4] = {arrangement.AddPoint({0, 0}), arrangement.AddPoint({w, 0}),
                          arrangement.AddPoint({w, h}), arrangement.AddPoint({0, h})};
  std::vector<std::vector<int>> curve_ids(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    for (const Eigen::Vector2d& q : curves[c].points) curve_ids[c].push_back(arrangement.AddPoint(q));
  }
  std::vector<int> pin_ids;
  pin_ids.reserve(points.size());
  for (const Eigen::Vector2d& q : points) pin_ids.push_back(arrangement.AddPoint(q));
  for (int i = 0; i < 4; ++i) arrangement.AddSegment(corners[i], corners[(i + 1) % 4], -1);
  std::vector<std::vector<int>> curve_segments(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const size_t n = curve_ids[c].size();
    for (size_t i = 0; i + 1 < n + (curves[c].closed ? 1 : 0); ++i) {
      curve_segments[c].push_back(
          arrangement.AddSegment(curve_ids[c][i], curve_ids[c][(i + 1) % n], static_cast<int>(c)));
    }
  }
  arrangement.Resolve();
  double curve_length = 0.0;
  for (size_t k = 0; k < arrangement.pieces().size(); ++k) {
    if (arrangement.piece_owners()[k].empty()) continue;
    const auto& piece = arrangement.pieces()[k];
    curve_length += (arrangement.points()[static_cast<size_t>(piece[1])] -
                     arrangement.points()[static_cast<size_t>(piece[0])]).norm();
  }
  const double expected = 2.4 * w * h / (options.max_edge_px * options.max_edge_px) +
                          8.0 * curve_length / curve_edge + 4.0 * arrangement.points().size();
  const size_t vertex_cap = static_cast<size_t>(10.0 * expected) + 100000;
  CheckNearOverlaps(arrangement, w, h, curve_edge, tolerance, static_cast<double>(vertex_cap));

  // CGAL gets the points, then the pieces between them as constraints: none crosses another or
  // passes through a point, so no intersection is ever constructed.
  Cdtp cdt;
  const std::vector<Eigen::Vector2d>& arrangement_points = arrangement.points();
  std::vector<VertexHandle> handles;
  handles.reserve(arrangement_points.size());
  VertexHandle hint;
  for (const Eigen::Vector2d& q : arrangement_points) {
    hint = hint == VertexHandle() ? cdt.insert(Point(q.x(), q.y()))
                                  : cdt.insert(Point(q.x(), q.y()), hint->face());
    handles.push_back(hint);
  }
  std::vector<Cdtp::Constraint_id> piece_ids;
  std::vector<std::array<Eigen::Vector2d, 2>> segments;
  piece_ids.reserve(arrangement.pieces().size());
  for (size_t k = 0; k < arrangement.pieces().size(); ++k) {
    const auto& piece = arrangement.pieces()[k];
    piece_ids.push_back(cdt.insert_constraint(handles[static_cast<size_t>(piece[0])],
                                              handles[static_cast<size_t>(piece[1])]));
    if (!arrangement.piece_owners()[k].empty()) {
      segments.push_back({arrangement_points[static_cast<size_t>(piece[0])],
                          arrangement_points[static_cast<size_t>(piece[1])]});
    }
  }

  const double grading_distance = (options.max_edge_px - curve_edge) / kGrading;
  const CurveDistance distance(segments, w, h, grading_distance);
  const double angle = options.min_angle_deg * M_PI / 180.0;
  const GradedCriteria criteria(std::sin(angle) * std::sin(angle), options.max_edge_px, curve_edge,
                                segments.empty() || grading_distance <= 0.0 ? nullptr : &distance);
  CGAL::Delaunay_mesher_2<Cdtp, GradedCriteria> mesher(cdt, criteria);
  mesher.init();
  // Refinement is bounded: at most vertex_cap vertices, and as many steps (a step that inserts
  // nothing only drops a face or an edge from a queue, so steps are also bounded). Up to the
  // guaranteed angle bound refinement terminates, and a cap means input features so close over
  // so long that the mesh would be enormous: refused, naming the curves. Above the bound the
  // mesh is kept as it is (valid, only some angles stay smaller), as documented.
  const size_t step_cap = 8 * vertex_cap;
  size_t steps = 0;
  while (!mesher.is_refinement_done() && cdt.number_of_vertices() < vertex_cap && steps < step_cap) {
    for (int k = 0; k < 1024 && !mesher.is_refinement_done(); ++k, ++steps) mesher.try_one_step_refine_mesh();
  }
  if (!mesher.is_refinement_done() && options.min_angle_deg <= kGuaranteedAngleDeg) {
    ThrowRefinementCap(cdt, arrangement, vertex_cap, w, h);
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

  // Each curve's chain: the refined vertices of the pieces of its segments, in order.
  std::vector<std::vector<VertexHandle>> piece_vertices(piece_ids.size());
  result.curve_vertices.resize(curves.size());
  result.curve_point_positions.resize(curves.size());
  result.curve_interior_faces.resize(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::string where = fmt::format("curves[{}]", c);
    std::vector<VertexHandle> chain;
    std::vector<int>& positions_in_chain = result.curve_point_positions[c];
    for (size_t i = 0; i < curve_segments[c].size(); ++i) {
      const int s = curve_segments[c][i];
      const std::vector<int>& links = arrangement.chains()[static_cast<size_t>(s)];
      if (chain.empty()) chain.push_back(handles[static_cast<size_t>(links.front())]);
      positions_in_chain.push_back(static_cast<int>(chain.size()) - 1);
      for (size_t l = 0; l + 1 < links.size(); ++l) {
        const size_t k = static_cast<size_t>(arrangement.piece_of(s, static_cast<int>(l)));
        if (piece_vertices[k].empty()) {
          piece_vertices[k].assign(cdt.vertices_in_constraint_begin(piece_ids[k]),
                                   cdt.vertices_in_constraint_end(piece_ids[k]));
        }
        const std::vector<VertexHandle>& run = piece_vertices[k];
        const bool forward = run.front() == handles[static_cast<size_t>(links[l])];
        for (size_t j = 1; j < run.size(); ++j) chain.push_back(forward ? run[j] : run[run.size() - 1 - j]);
      }
    }
    if (curves[c].closed) {
      // The last segment ends where the first began.
      if (chain.size() > 1) chain.pop_back();
    } else {
      positions_in_chain.push_back(static_cast<int>(chain.size()) - 1);
    }
    std::vector<int>& vertices = result.curve_vertices[c];
    vertices.reserve(chain.size());
    for (const VertexHandle& v : chain) vertices.push_back(v->info().index);
    if (curves[c].closed) {
      double twice_area = 0.0;
      const std::vector<Eigen::Vector2d>& p = curves[c].points;
      for (size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d& a = p[i];
        const Eigen::Vector2d& b = p[(i + 1) % p.size()];
        twice_area += a.x() * b.y() - a.y() * b.x();
      }
      result.curve_interior_faces[c] = InteriorFaces(cdt, chain, twice_area > 0.0, face, tolerance, where);
    }
  }
  result.point_vertices.reserve(pin_ids.size());
  for (int id : pin_ids) result.point_vertices.push_back(handles[static_cast<size_t>(id)]->info().index);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  result.mesh = Mesh::FromArrays(positions, faces, "image mesh");
  return result;
}

}  // namespace formwork
