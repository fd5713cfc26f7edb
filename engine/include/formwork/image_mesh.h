// SPDX-License-Identifier: MIT
// Triangulating the domain of a photo for image deformation (thesis 3.5): a constrained
// Delaunay triangulation of the image rectangle whose constraint edges are the image border and
// every user curve, refined to a maximum edge length and a minimum angle, finer near curves.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// Density of the triangulation, in pixels and degrees.
struct ImageMeshOptions {
  /// Upper bound on edge lengths far from curves (> 0).
  double max_edge_px = 12.0;
  /// Edge length along and near user curves; 0 means max_edge_px / 2. Sizes grade smoothly
  /// from this to max_edge_px away from the curves: a triangle whose vertices are at least d
  /// pixels from every curve has edges of at most min(max_edge_px, curve_edge_px + d / 2).
  /// (0, max_edge_px]. Both are upper bounds: Delaunay refinement leaves edges of about 0.6 to
  /// 0.7 times the bound on average (about 2.5 vertices per max_edge_px^2 of image area).
  double curve_edge_px = 0.0;
  /// Lower bound on triangle angles that refinement aims for, in (0, 30]. Delaunay refinement
  /// guarantees termination up to about 20.7 degrees (above it, refinement is stopped at ten
  /// times the expected vertex count should it not terminate); near sharp angles between input
  /// curves (and between curves and the border) smaller angles remain.
  double min_angle_deg = 20.0;
};

/// A user curve in pixel coordinates (origin at the top-left corner of the image, x right,
/// y down). Closed curves (polygons) join the last point to the first.
struct ImageCurve {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
};

/// The triangulated image. `mesh` has z = 0 and vertices in pixel coordinates; every face
/// (a, b, c) has positive signed area (b - a) x (c - a) in (x, y), i.e. its normal is +z.
struct ImageMesh {
  Mesh mesh;
  /// Per input curve, in input order: the mesh vertices along it in order, from its first to
  /// its last point, including the vertices refinement and curve crossings inserted, and pins
  /// lying on the curve. Consecutive vertices share a mesh edge. Closed curves do not repeat the
  /// first vertex at the end. Input points are vertices at exactly their coordinates; crossing
  /// and refinement vertices lie on the polyline up to rounding (about 1e-13 px). Only
  /// near-degenerate input changes this, by at most the tolerance: see TriangulateImage.
  std::vector<std::vector<int>> curve_vertices;
  /// Per input curve: for each input point of the curve, its index in curve_vertices.
  std::vector<std::vector<int>> curve_point_positions;
  /// Per closed input curve (empty for open ones): the faces inside it (those whose centroid is
  /// inside the polygon), in increasing order. Their area is the polygon's area.
  std::vector<std::vector<int>> curve_interior_faces;
  /// Per input point (pins), in input order: its mesh vertex, at exactly the pin's coordinates
  /// (pins at the same place, or within the tolerance, share one vertex; a pin on a curve, or
  /// within the tolerance of it, is also in its chain).
  std::vector<int> point_vertices;
  /// Seconds spent triangulating and refining (after validation, before building `mesh`).
  double seconds = 0.0;
};

/// The tolerance of TriangulateImage, in pixels: 1e-6 times the image diagonal (about 1.2e-3 px
/// for 1000x700). Far above rounding error (1e-13 px) and far below anything visible.
double ImageMeshTolerance(int width, int height);

/// Triangulates [0, width] x [0, height] with the curves and points inserted exactly.
/// Throws formwork::Error with a one-line message naming the element ("curves[2]", "points[0]")
/// for: a point outside the image or not finite, a curve with fewer than 2 distinct points (3
/// for closed ones), a zero-length segment (a closed curve must not repeat its first point at
/// the end), a self-intersecting (or self-touching) closed curve, width or height < 1, invalid
/// options, or sizes that would make more than about 2e7 vertices. Everything is checked before
/// anything is built. Open curves may cross themselves, each other and closed ones; curves may
/// overlap each other or the border collinearly, and pins may lie on curves.
///
/// Near-degenerate input is resolved at tol = ImageMeshTolerance(width, height) before
/// triangulating: points (curve points, pins, crossings) closer than tol to each other become one
/// vertex, at the coordinates of the first in the order corners, curves (in order), pins,
/// crossings; points within tol of the border are moved onto it; a point within tol of a curve
/// segment (a pin or curve end at a computed point of another curve) becomes a vertex of that
/// curve's chain; parts of curves closer than tol to each other along their length become one
/// chain of shared edges. Input points therefore keep exactly their coordinates unless another
/// input point or the border is within tol of them, and chains lie on their polylines up to tol.
/// A segment shorter than tol contributes one vertex to its chain (curve_point_positions of its
/// two points are then equal). Also throws, naming the curves, when a closed curve is narrower
/// than tol somewhere, and when curves run so close to each other (or to the border, or to
/// themselves) over such a length that refinement would need more than about ten times the
/// expected vertex count: "curves[0] and curves[2]: run within 0.005 px of each other along 617
/// px, which would take about 4.8e+05 vertices (the limit is 2.44e+05); ...". That estimate is
/// made before refinement; refinement itself stops at the same vertex cap whatever happens, and
/// throws naming the curves nearest the densest part of the mesh (with min_angle_deg above
/// about 20.7, where refinement may legitimately not terminate, it stops silently instead, as
/// documented for min_angle_deg). So every input finishes in bounded time.
ImageMesh TriangulateImage(int width, int height, const std::vector<ImageCurve>& curves,
                           const std::vector<Eigen::Vector2d>& points, const ImageMeshOptions& options);

}  // namespace formwork
