// SPDX-License-Identifier: MIT
// Changing what the 3D view shows without MeshView::SetMesh, which also resets the camera:
// a solve's iterates and results replace the geometry while the user keeps looking where they
// were looking.
#pragma once

#include "formwork/mesh.h"

class vtkPolyData;

namespace formwork_gui {

class MeshView;

/// Replaces the geometry of the view's mesh actor with `mesh` (same connectivity as shown, new
/// positions and normals), keeping the camera, and renders. Arrays added to the previous
/// vtkPolyData (colour maps) are not carried over: their owners re-add them.
void ShowPositions(MeshView& view, const formwork::Mesh& mesh);

/// The vtkPolyData the view's mesh actor renders (nullptr before a mesh is shown).
vtkPolyData* ShownPolyData(MeshView& view);

/// Renders the view now and lets Qt repaint it.
void RenderView(MeshView& view);

}  // namespace formwork_gui
