// SPDX-License-Identifier: MIT
// Between the 3D view's pixels and the mesh's vertices: picking the vertex under the cursor and
// projecting vertices to the widget, which every constraint and painting tool needs. Widget
// coordinates are what Qt's mouse events carry: logical pixels, origin at the top left.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QPointF>

#include "formwork/mesh.h"

class vtkRenderer;

namespace formwork_gui {

class MeshView;

/// `#V x 2` widget coordinates of projected vertices, and `#V` depths (VTK's normalized
/// display depth, 0 at the near plane, 1 at the far plane).
struct ProjectedVertices {
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> xy;
  Eigen::VectorXd depth;
};

/// The vertices of `positions` as the view's current camera shows them: the camera's
/// composite projection (one matrix product per vertex, so a brush can project 40k vertices
/// on every mouse move), then the viewport, then Qt's flipped y axis.
ProjectedVertices ProjectToWidget(MeshView& view, const formwork::Positions& positions);

/// The surface point under widget pixel `position`: the face the ray through it hits first
/// (vtkCellPicker against the view's mesh actor only, so overlays never catch the pick), and
/// the hit in world coordinates. Nothing if the ray misses the mesh.
struct SurfaceHit {
  int face = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};
std::optional<SurfaceHit> PickSurface(MeshView& view, QPointF position);

/// The vertex nearest to the hit among the three corners of the picked face of `mesh` (the
/// mesh the view shows: same faces in the same order, positions as displayed). Nothing if the
/// ray misses the mesh.
std::optional<int> PickVertex(MeshView& view, const formwork::Mesh& mesh, QPointF position);

/// Vertices whose projection lies strictly inside the closed widget polygon `polygon` (even-odd
/// rule) and whose normal faces the camera (so a lasso does not also take the far side of the
/// mesh). `normals` is `#V x 3`; sorted ascending.
std::vector<int> VerticesInPolygon(const ProjectedVertices& projected, const formwork::Positions& positions,
                                   const formwork::Positions& normals, const Eigen::Vector3d& camera_position,
                                   const std::vector<QPointF>& polygon);

}  // namespace formwork_gui
