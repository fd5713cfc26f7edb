// SPDX-License-Identifier: MIT
// Changing what the 3D view shows without MeshView::SetMesh, which also resets the camera:
// a solve's iterates and results replace the geometry while the user keeps looking where they
// were looking.
#pragma once

#include "formwork/mesh.h"

class vtkPolyData;

namespace formwork_gui {

class MeshView;

/// Moves the view's mesh to the positions of `mesh` (same connectivity as shown; new positions
/// and normals, MeshView::UpdatePositions), keeping the camera, the maps' arrays and the
/// photo's texture coordinates, and renders. The view keeps rendering its own vtkPolyData, so
/// the main window's maps (MeshView::ShowScalars) and the tools draw on the same geometry.
void ShowPositions(MeshView& view, const formwork::Mesh& mesh);

/// The vtkPolyData the view's mesh actor renders (nullptr before a mesh is shown).
vtkPolyData* ShownPolyData(MeshView& view);

/// Renders the view now and lets Qt repaint it.
void RenderView(MeshView& view);

}  // namespace formwork_gui
