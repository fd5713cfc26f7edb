// SPDX-License-Identifier: MIT
// Curves and selections drawn over the mesh in the 3D view: surface paths as thick lines,
// control points and selected vertices as dots. Everything is lifted off the surface along the
// vertex normals by a small fraction of the mesh's size, so it is not hidden by the surface it
// lies on.
#pragma once

#include <array>
#include <vector>

#include <QPointer>
#include <vtkNew.h>

#include "formwork/mesh.h"
#include "formwork/surface_path.h"

class vtkActor;
class vtkPolyData;

namespace formwork_gui {

class MeshView;

class CurveOverlay {
 public:
  /// Adds its actors to the view's renderer (removed again by the destructor, if the view is
  /// still there: a window deletes its children in order, the view possibly first).
  CurveOverlay(MeshView& view, std::array<double, 3> line_colour, std::array<double, 3> point_colour);
  ~CurveOverlay();
  CurveOverlay(const CurveOverlay&) = delete;
  CurveOverlay& operator=(const CurveOverlay&) = delete;

  /// Shows `paths` (on `mesh` at its current positions) and dots at `points` (vertex indices);
  /// replaces what was shown. Does not render.
  void Show(const formwork::Mesh& mesh, const std::vector<formwork::SurfacePath>& paths,
            const std::vector<int>& points);
  void Clear();
  /// How many polyline cells and dots are shown (for tests).
  int num_lines() const;
  int num_points() const;

 private:
  MeshView& view_;
  QPointer<MeshView> alive_;
  vtkNew<vtkPolyData> lines_;
  vtkNew<vtkPolyData> dots_;
  vtkNew<vtkActor> line_actor_;
  vtkNew<vtkActor> dot_actor_;
};

}  // namespace formwork_gui
