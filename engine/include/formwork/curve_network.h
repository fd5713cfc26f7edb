// SPDX-License-Identifier: MIT
// The curve network of paneling (thesis 4.2.1, 4.3.1): the panel boundary curves of the layout,
// sampled (about 9 samples per segment, corners included) and projected onto the reference
// surface F. Each sample moves only along F's normal at its initial position,
// c_l = c'_l + d_l n'_l, so the network is the rest samples, their normals and the d_l.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/paneling_design.h"
#include "formwork/reference_surface.h"

namespace formwork {

struct CurveNetwork {
  Eigen::MatrixX3d rest;     ///< L x 3: c'_l, on F
  Eigen::MatrixX3d normals;  ///< L x 3: n'_l, unit normals of F at c'_l
  /// Per sample, the segments (layout faces) whose boundary contains it, ascending: two along a
  /// curve, three or more at a corner, one on the design's border.
  std::vector<std::vector<int>> sample_segments;
  /// Per segment, its boundary as a loop of sample indices in the face's vertex order, corners
  /// included.
  std::vector<std::vector<int>> segment_loops;
  /// The polyline edges of the network (consecutive samples along a layout edge), for the
  /// fairness energy (4.5).
  std::vector<std::array<int, 2>> edges;
  /// Per segment, the area of its boundary polygon (m^2, by the vector area of the loop).
  std::vector<double> segment_areas;
  /// Per layout vertex, its sample (the corner).
  std::vector<int> corner_samples;

  int num_samples() const { return static_cast<int>(rest.rows()); }
  int num_segments() const { return static_cast<int>(segment_loops.size()); }
  /// c_l for displacements `d` (L entries).
  Eigen::MatrixX3d Positions(const Eigen::VectorXd& d) const;
};

/// Samples the layout: every layout vertex is a corner sample, every layout edge gets
/// `samples_per_edge` interior samples at equal spacing along the chord; all are moved to their
/// closest points on F. Throws formwork::Error naming the layout file and face or vertex for a
/// layout vertex farther from F than 1% of the layout's bounding-box diagonal, a face that
/// repeats a vertex, or a face of zero area; "layout.obj: edge 3-7 is used by 3 faces" for
/// non-manifold layouts.
CurveNetwork BuildCurveNetwork(const ReferenceSurface& reference, const PolygonLayout& layout, int samples_per_edge);

}  // namespace formwork
