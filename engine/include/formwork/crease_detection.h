// SPDX-License-Identifier: MIT
// Sharp features of paneling (thesis 4.4, Fig. 4.18): curves of the curve network along which
// the design is meant to have a crease. Across a crease the panels need not share a normal, so
// the kink threshold and the kink energy do not apply there (divergence still does). Creases are
// layout edges, listed in the design or found where the reference surface F folds by more than
// a threshold angle.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "formwork/curve_network.h"
#include "formwork/mesh.h"
#include "formwork/paneling_design.h"
#include "formwork/reference_surface.h"

namespace formwork {

/// A layout edge as its two layout vertex indices, the smaller first.
using LayoutEdge = std::array<int, 2>;

/// The dihedral angle of F across an interior layout edge (one shared by two faces).
struct LayoutEdgeDihedral {
  LayoutEdge edge{-1, -1};
  int faces[2] = {-1, -1};  ///< the two layout faces, ascending
  double angle = 0.0;       ///< radians in [0, pi]
};

/// Measures F's dihedral angle across every interior layout edge: at the edge's interior
/// curve-network samples (its midpoint's closest point on F when there are none), the angle
/// between F's face normals a short way into either face (a tenth of the way to the face's
/// centroid, so the measurement sees the facets beside the edge, not the vertex normals that
/// smooth over it); the median over the samples, so one odd facet does not decide. Edges in
/// ascending order. `reference` must be the mesh `surface` was built from.
std::vector<LayoutEdgeDihedral> LayoutDihedralAngles(const Mesh& reference, const ReferenceSurface& surface,
                                                     const PolygonLayout& layout, const CurveNetwork& network);

/// The crease edges of a design: those it lists, and with creases.detect_angle > 0 every
/// interior layout edge whose dihedral angle (LayoutDihedralAngles) exceeds it. Ascending,
/// no duplicates.
std::vector<LayoutEdge> DesignCreaseEdges(const PanelingDesign& design, const ReferenceSurface& surface,
                                          const CurveNetwork& network);

/// Kink angles (radians) of pairs of panels meeting at curve-network samples.
struct KinkStatistics {
  int pairs = 0;                    ///< panel pairs counted (a sample with k panels has k(k-1)/2)
  double min = 0.0, max = 0.0, mean = 0.0;  ///< 0 when there are none
};
/// The statistics of `kinks` (radians).
KinkStatistics MakeKinkStatistics(const std::vector<double>& kinks);

/// Per curve-network sample, which of its segments lie on the same side of the creases through
/// it, and F's normal on each segment's side there.
class CreaseSides {
 public:
  CreaseSides() = default;
  /// `creases` as DesignCreaseEdges returns them (every one a layout edge).
  CreaseSides(const Mesh& reference, const ReferenceSurface& surface, const PolygonLayout& layout,
              const CurveNetwork& network, std::vector<LayoutEdge> creases);

  const std::vector<LayoutEdge>& edges() const { return edges_; }
  /// F's normals interpolate vertex normals, which average over a crease, so they tilt up to
  /// half the crease angle within one facet of it. Replaces n'_l of every sample off the
  /// creases on a segment that touches one by the normal of F's facet at c'_l (oriented like
  /// n'_l), which sees one side only. `network` must be the one the sides were built for.
  void SharpenNormals(const Mesh& reference, const ReferenceSurface& surface, CurveNetwork* network) const;
  /// True if sample `l` lies on a crease (inside a crease edge or at one of its ends).
  bool OnCrease(int l) const { return !side_.empty() && !side_[l].empty(); }
  /// True if the segments at positions `a` and `b` of network.sample_segments[l] are separated
  /// by a crease at sample l: around a layout vertex, segments are on one side when a path of
  /// non-crease edges through the vertex joins them.
  bool Across(int l, size_t a, size_t b) const { return OnCrease(l) && side_[l][a] != side_[l][b]; }
  /// F's unit normal at crease sample `l` on the side of the segment at position `a` of
  /// network.sample_segments[l], oriented like network.normals.row(l).
  Eigen::Vector3d SideNormal(int l, size_t a) const { return side_normals_[l][a]; }

 private:
  std::vector<LayoutEdge> edges_;
  std::vector<std::vector<int>> side_;                   // per sample: side label per segment
  std::vector<std::vector<Eigen::Vector3d>> side_normals_;
};

}  // namespace formwork
