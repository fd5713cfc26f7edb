// SPDX-License-Identifier: MIT
// Conversion of a formwork::Mesh into the vtkPolyData the viewer renders.
#pragma once

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "formwork/mesh.h"

namespace formwork_gui {

/// Builds a vtkPolyData with the mesh's `#V` points (double precision, in vertex order), its
/// `#F` triangles (same vertex order, so front faces stay front faces) and `#V` unit vertex
/// normals from formwork::VertexNormals (angle-weighted) as the point normals, which VTK's
/// mapper uses for smooth shading. Isolated vertices get a zero normal. The result shares no
/// memory with `mesh`.
vtkSmartPointer<vtkPolyData> MeshToPolyData(const formwork::Mesh& mesh);

}  // namespace formwork_gui
