// SPDX-License-Identifier: MIT
// The 3D view of formwork-gui: a QVTKOpenGLNativeWidget that shows one mesh as a smooth-shaded
// surface on a gradient background, with trackball camera interaction.
#pragma once

#include <QSize>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>

#include "formwork/mesh.h"

namespace formwork_gui {

class MeshView : public QVTKOpenGLNativeWidget {
  Q_OBJECT

 public:
  explicit MeshView(QWidget* parent = nullptr);

  /// Shows `mesh` (replacing the previous one) and resets the camera to fit it.
  /// The view keeps its own VTK copy of the geometry; `mesh` may go away afterwards.
  void SetMesh(const formwork::Mesh& mesh);
  bool has_mesh() const { return has_mesh_; }

  /// Looks at the mesh from the front (down -z, y up) from a distance at which its bounding
  /// sphere fills the view.
  void ResetView();

  /// The renderer holding the mesh actor, for props added on top (overlays) and for tests.
  vtkRenderer* renderer() const { return renderer_; }
  /// The mesh actor: its property sets the surface look.
  vtkActor* actor() const { return actor_; }

  /// The preferred size of the view; the main window sizes itself around it.
  void set_preferred_size(const QSize& size) { preferred_size_ = size; updateGeometry(); }
  QSize sizeHint() const override { return preferred_size_; }

 private:
  void Redraw();

  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
  bool has_mesh_ = false;
  QSize preferred_size_{1024, 768};
};

}  // namespace formwork_gui
