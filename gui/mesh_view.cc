// SPDX-License-Identifier: MIT
// Scene setup of the 3D view. The look follows common mesh viewers: a dark-to-light vertical
// gradient so both bright and dark shading read against it, a warm clay surface colour that
// shows curvature well under white light, a three-point light kit that follows the camera
// (a single headlight flattens concave regions), and a bluish back face colour so the inside
// of open surfaces is recognisable.
#include "mesh_view.h"

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLightKit.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>

#include "mesh_to_vtk.h"
#include "trackball_style.h"

namespace formwork_gui {
namespace {

constexpr double kBackgroundBottom[3] = {0.09, 0.10, 0.13};
constexpr double kBackgroundTop[3] = {0.38, 0.42, 0.52};
constexpr double kSurfaceColor[3] = {0.89, 0.74, 0.55};
constexpr double kBackFaceColor[3] = {0.42, 0.50, 0.64};

}  // namespace

MeshView::MeshView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  setMinimumSize(64, 48);

  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(kBackgroundBottom[0], kBackgroundBottom[1], kBackgroundBottom[2]);
  renderer_->SetBackground2(kBackgroundTop[0], kBackgroundTop[1], kBackgroundTop[2]);
  // No FXAA: under Xvfb/llvmpipe it turned grabbed frames black. QVTKOpenGLNativeWidget's
  // render window already multisamples (4 samples), which smooths silhouettes well enough.

  vtkNew<vtkLightKit> light_kit;
  light_kit->AddLightsToRenderer(renderer_);

  mapper_->ScalarVisibilityOff();
  actor_->SetMapper(mapper_);
  vtkProperty* property = actor_->GetProperty();
  property->SetColor(kSurfaceColor[0], kSurfaceColor[1], kSurfaceColor[2]);
  property->SetInterpolationToPhong();
  property->SetAmbient(0.08);
  property->SetDiffuse(0.85);
  property->SetSpecular(0.30);
  property->SetSpecularPower(40.0);
  property->SetSpecularColor(1.0, 1.0, 1.0);
  vtkNew<vtkProperty> back_property;
  back_property->DeepCopy(property);
  back_property->SetColor(kBackFaceColor[0], kBackFaceColor[1], kBackFaceColor[2]);
  back_property->SetSpecular(0.10);
  actor_->SetBackfaceProperty(back_property);
  actor_->VisibilityOff();
  renderer_->AddActor(actor_);

  renderWindow()->AddRenderer(renderer_);
  vtkNew<TrackballStyle> style;
  style->SetDefaultRenderer(renderer_);
  interactor()->SetInteractorStyle(style);
}

void MeshView::SetMesh(const formwork::Mesh& mesh) {
  mapper_->SetInputData(MeshToPolyData(mesh));
  actor_->VisibilityOn();
  has_mesh_ = true;
  ResetView();
}

void MeshView::ResetView() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(0.0, 0.0, 1.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  // ResetCamera keeps the direction and moves the camera back until the bounding sphere of the
  // visible props fits the view angle; it also resets the clipping range.
  renderer_->ResetCamera();
  Redraw();
}

void MeshView::Redraw() {
  // Render() goes through QVTKOpenGLNativeWidget's adapter (a no-op until the GL context
  // exists); update() makes sure Qt repaints the widget with the new frame.
  renderWindow()->Render();
  update();
}

}  // namespace formwork_gui
