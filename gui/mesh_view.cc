// SPDX-License-Identifier: MIT
// Scene setup of the 3D view. The look follows common mesh viewers: a dark-to-light vertical
// gradient so both bright and dark shading read against it, a warm clay surface colour that
// shows curvature well under white light, a three-point light kit that follows the camera
// (a single headlight flattens concave regions), and a bluish back face colour so the inside
// of open surfaces is recognisable. Scalar maps and reflection lines replace the clay colour
// by a white base, so the map's colours (or the stripes) are not tinted.
#include "mesh_view.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLightKit.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkTextProperty.h>

#include "formwork/error.h"
#include "mesh_to_vtk.h"
#include "trackball_style.h"

namespace formwork_gui {
namespace {

constexpr double kBackgroundBottom[3] = {0.09, 0.10, 0.13};
constexpr double kBackgroundTop[3] = {0.38, 0.42, 0.52};
constexpr double kSurfaceColor[3] = {0.89, 0.74, 0.55};
constexpr double kBackFaceColor[3] = {0.42, 0.50, 0.64};
constexpr double kEdgeColor[3] = {0.10, 0.10, 0.12};
constexpr char kMapArrayName[] = "formwork_map";
// Texels per stripe pair of the reflection texture: half dark, half light, interpolated
// linearly so the stripe edges are anti-aliased.
constexpr int kStripeTexels = 32;

}  // namespace

vtkSmartPointer<vtkFloatArray> PhotoTextureCoordinates(const formwork::Positions& rest, int width, int height) {
  auto coordinates = vtkSmartPointer<vtkFloatArray>::New();
  coordinates->SetName("photo");
  coordinates->SetNumberOfComponents(2);
  coordinates->SetNumberOfTuples(rest.rows());
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    coordinates->SetTuple2(v, rest(v, 0) / width, rest(v, 1) / height);
  }
  return coordinates;
}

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
  property->SetAmbient(0.08);
  property->SetDiffuse(0.85);
  property->SetSpecular(0.30);
  property->SetSpecularPower(40.0);
  property->SetSpecularColor(1.0, 1.0, 1.0);
  property->SetEdgeColor(kEdgeColor[0], kEdgeColor[1], kEdgeColor[2]);
  property->SetLineWidth(1.0);
  vtkNew<vtkProperty> back_property;
  back_property->DeepCopy(property);
  back_property->SetColor(kBackFaceColor[0], kBackFaceColor[1], kBackFaceColor[2]);
  back_property->SetSpecular(0.10);
  actor_->SetBackfaceProperty(back_property);
  actor_->VisibilityOff();
  renderer_->AddActor(actor_);

  // The stripe texture: one row, repeated along s.
  vtkNew<vtkImageData> stripes;
  stripes->SetDimensions(kStripeTexels, 1, 1);
  stripes->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  for (int i = 0; i < kStripeTexels; ++i) {
    const unsigned char level = i < kStripeTexels / 2 ? 20 : 245;
    auto* texel = static_cast<unsigned char*>(stripes->GetScalarPointer(i, 0, 0));
    texel[0] = texel[1] = texel[2] = level;
  }
  stripe_texture_->SetInputData(stripes);
  stripe_texture_->RepeatOn();
  stripe_texture_->InterpolateOn();
  stripe_texture_->SetColorModeToDirectScalars();
  photo_texture_->InterpolateOn();
  photo_texture_->RepeatOff();
  photo_texture_->EdgeClampOn();

  scalar_bar_->SetOrientationToVertical();
  scalar_bar_->SetNumberOfLabels(5);
  scalar_bar_->SetLabelFormat("%.3g");
  scalar_bar_->SetPosition(0.88, 0.12);
  scalar_bar_->SetPosition2(0.10, 0.76);
  scalar_bar_->SetMaximumWidthInPixels(90);
  scalar_bar_->UnconstrainedFontSizeOn();
  scalar_bar_->GetTitleTextProperty()->SetFontSize(14);
  scalar_bar_->GetLabelTextProperty()->SetFontSize(12);
  scalar_bar_->GetTitleTextProperty()->ShadowOff();
  scalar_bar_->GetLabelTextProperty()->ShadowOff();
  scalar_bar_->VisibilityOff();
  renderer_->AddViewProp(scalar_bar_);

  // Before every render: the reflection coordinates follow the camera.
  renderer_->AddObserver(vtkCommand::StartEvent, this, &MeshView::UpdateReflectionCoordinates);

  renderWindow()->AddRenderer(renderer_);
  vtkNew<TrackballStyle> style;
  style->SetDefaultRenderer(renderer_);
  interactor()->SetInteractorStyle(style);
  UpdateSurfaceLook();
}

void MeshView::SetMesh(const formwork::Mesh& mesh, bool reset_camera) {
  poly_data_ = MeshToPolyData(mesh);
  photo_coordinates_ = vtkSmartPointer<vtkFloatArray>();
  vertex_normals_ = poly_data_->GetPointData()->GetNormals();
  mapper_->SetInputData(poly_data_);
  actor_->VisibilityOn();
  has_mesh_ = true;
  HideScalars();
  reflection_geometry_time_ = 0;
  if (reset_camera) {
    ResetView();
  } else {
    Redraw();
  }
}

void MeshView::UpdatePositions(const formwork::Mesh& mesh) {
  if (!poly_data_ || poly_data_->GetNumberOfPoints() != mesh.num_vertices()) {
    SetMesh(mesh, /*reset_camera=*/false);
    return;
  }
  const vtkSmartPointer<vtkPolyData> fresh = MeshToPolyData(mesh);
  poly_data_->SetPoints(fresh->GetPoints());
  vertex_normals_ = fresh->GetPointData()->GetNormals();
  UpdateSurfaceLook();
  poly_data_->Modified();
  Redraw();
}

void MeshView::SetPhotoTexture(const formwork::Image& photo, const formwork::Positions& rest) {
  if (!poly_data_ || rest.rows() != poly_data_->GetNumberOfPoints() || photo.width <= 0 || photo.height <= 0) {
    throw formwork::Error("photo texture", "the rest positions or the photo do not fit the mesh on screen");
  }
  vtkNew<vtkImageData> pixels;
  pixels->SetDimensions(photo.width, photo.height, 1);
  pixels->AllocateScalars(VTK_UNSIGNED_CHAR, photo.channels);
  std::memcpy(pixels->GetScalarPointer(), photo.pixels.data(), photo.pixels.size());
  photo_texture_->SetInputData(pixels);
  photo_texture_->Modified();
  photo_coordinates_ = PhotoTextureCoordinates(rest, photo.width, photo.height);
  UpdateSurfaceLook();
  Redraw();
}

void MeshView::ResetView() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  if (has_photo_texture()) {
    // A photo's pixel coordinates run y down: seen from -z with y down it is upright.
    camera->SetPosition(0.0, 0.0, -1.0);
    camera->SetViewUp(0.0, -1.0, 0.0);
  } else {
    camera->SetPosition(0.0, 0.0, 1.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
  }
  // ResetCamera keeps the direction and moves the camera back until the bounding sphere of the
  // visible props fits the view angle; it also resets the clipping range.
  renderer_->ResetCamera();
  Redraw();
}

void MeshView::SetShading(Shading shading) {
  shading_ = shading;
  UpdateSurfaceLook();
  Redraw();
}

void MeshView::SetWireframe(bool on) {
  wireframe_ = on;
  UpdateSurfaceLook();
  Redraw();
}

void MeshView::SetReflectionLines(bool on) {
  reflection_lines_ = on;
  reflection_camera_time_ = 0;
  UpdateSurfaceLook();
  Redraw();
}

void MeshView::SetReflectionStripes(int stripes) {
  reflection_stripes_ = std::clamp(stripes, 1, 200);
  reflection_camera_time_ = 0;
  Redraw();
}

void MeshView::ShowScalars(const Eigen::VectorXd& values, MapDomain domain, ColorScale scale,
                           MapRange range, const QString& title) {
  if (!poly_data_) throw formwork::Error("map " + title.toStdString(), "no mesh is shown");
  const vtkIdType expected =
      domain == MapDomain::kVertex ? poly_data_->GetNumberOfPoints() : poly_data_->GetNumberOfCells();
  if (values.size() != expected) {
    throw formwork::Error("map " + title.toStdString(),
                          "has " + std::to_string(values.size()) + " values for " +
                              std::to_string(expected) +
                              (domain == MapDomain::kVertex ? " vertices" : " faces"));
  }
  vtkNew<vtkDoubleArray> array;
  array->SetName(kMapArrayName);
  array->SetNumberOfTuples(values.size());
  std::copy(values.data(), values.data() + values.size(), array->GetPointer(0));
  poly_data_->GetPointData()->RemoveArray(kMapArrayName);
  poly_data_->GetCellData()->RemoveArray(kMapArrayName);
  if (domain == MapDomain::kVertex) {
    poly_data_->GetPointData()->SetScalars(array);
    mapper_->SetScalarModeToUsePointData();
  } else {
    poly_data_->GetCellData()->SetScalars(array);
    mapper_->SetScalarModeToUseCellData();
  }
  scale_ = scale;
  showing_scalars_ = true;
  scalar_bar_->SetTitle(title.toStdString().c_str());
  SetScalarRange(range);
}

void MeshView::SetScalarRange(MapRange range) {
  if (!showing_scalars_) return;
  lookup_table_ = MakeLookupTable(scale_, range);
  mapper_->SetLookupTable(lookup_table_);
  mapper_->UseLookupTableScalarRangeOn();
  scalar_bar_->SetLookupTable(lookup_table_);
  UpdateSurfaceLook();
  Redraw();
}

void MeshView::HideScalars() {
  showing_scalars_ = false;
  lookup_table_ = nullptr;
  if (poly_data_) {
    poly_data_->GetPointData()->RemoveArray(kMapArrayName);
    poly_data_->GetCellData()->RemoveArray(kMapArrayName);
  }
  UpdateSurfaceLook();
}

void MeshView::UpdateSurfaceLook() {
  vtkProperty* property = actor_->GetProperty();
  if (shading_ == Shading::kFlat) {
    property->SetInterpolationToFlat();
  } else {
    property->SetInterpolationToPhong();
  }
  actor_->GetBackfaceProperty()->SetInterpolation(property->GetInterpolation());
  // VTK's OpenGL mapper shades with point normals whenever the data has them, whatever the
  // interpolation; flat shading therefore takes them away (it then derives each fragment's
  // normal from the triangle), and smooth shading puts them back.
  if (poly_data_) {
    poly_data_->GetPointData()->SetNormals(shading_ == Shading::kFlat ? nullptr
                                                                      : vertex_normals_.Get());
  }
  property->SetEdgeVisibility(wireframe_ ? 1 : 0);
  const bool map_visible = showing_scalars_ && !reflection_lines_;
  const bool photo_visible = has_photo_texture() && !map_visible && !reflection_lines_;
  mapper_->SetScalarVisibility(map_visible ? 1 : 0);
  // The photo is lit by nothing: its pixels are the colours (the back too, since a y-down
  // photo may face away from the camera). Otherwise the lit clay of the constructor.
  vtkProperty* back = actor_->GetBackfaceProperty();
  property->SetAmbient(photo_visible ? 1.0 : 0.08);
  property->SetDiffuse(photo_visible ? 0.0 : 0.85);
  back->SetAmbient(property->GetAmbient());
  back->SetDiffuse(property->GetDiffuse());
  if (photo_visible) {
    if (poly_data_) poly_data_->GetPointData()->SetTCoords(photo_coordinates_);
    property->SetColor(1.0, 1.0, 1.0);
    property->SetSpecular(0.0);
  } else if (map_visible || reflection_lines_) {
    property->SetColor(1.0, 1.0, 1.0);
    // Less specular light on a map, so highlights do not read as high values.
    property->SetSpecular(reflection_lines_ ? 0.30 : 0.12);
  } else {
    property->SetColor(kSurfaceColor[0], kSurfaceColor[1], kSurfaceColor[2]);
    property->SetSpecular(0.30);
  }
  if (photo_visible) {
    back->SetColor(1.0, 1.0, 1.0);
    back->SetSpecular(0.0);
  } else {
    back->SetColor(kBackFaceColor[0], kBackFaceColor[1], kBackFaceColor[2]);
    back->SetSpecular(0.10);
  }
  actor_->SetTexture(reflection_lines_ ? stripe_texture_.GetPointer()
                                      : photo_visible ? photo_texture_.GetPointer() : nullptr);
  scalar_bar_->SetVisibility(map_visible ? 1 : 0);
}

void MeshView::UpdateReflectionCoordinates() {
  if (!reflection_lines_ || !poly_data_) return;
  vtkCamera* camera = renderer_->GetActiveCamera();
  if (camera->GetMTime() == reflection_camera_time_ &&
      poly_data_->GetPoints()->GetMTime() == reflection_geometry_time_ &&
      poly_data_->GetPointData()->GetTCoords() != nullptr &&
      poly_data_->GetPointData()->GetTCoords() != photo_coordinates_.Get()) {
    return;
  }
  reflection_camera_time_ = camera->GetMTime();
  reflection_geometry_time_ = poly_data_->GetPoints()->GetMTime();

  double eye_array[3], up_array[3];
  camera->GetPosition(eye_array);
  camera->GetViewUp(up_array);
  const Eigen::Vector3d eye(eye_array);
  Eigen::Vector3d direction(camera->GetDirectionOfProjection());
  Eigen::Vector3d up(up_array);
  up = (up - up.dot(direction) * direction).normalized();
  const bool parallel = camera->GetParallelProjection() != 0;

  vtkDataArray* normals = vertex_normals_;
  const vtkIdType count = poly_data_->GetNumberOfPoints();
  vtkNew<vtkFloatArray> coordinates;
  coordinates->SetName("reflection_lines");
  coordinates->SetNumberOfComponents(2);
  coordinates->SetNumberOfTuples(count);
  for (vtkIdType i = 0; i < count; ++i) {
    double point[3], normal[3];
    poly_data_->GetPoint(i, point);
    normals->GetTuple(i, normal);
    const Eigen::Vector3d n(normal);
    Eigen::Vector3d to_eye = parallel ? Eigen::Vector3d(-direction) : Eigen::Vector3d(eye - Eigen::Vector3d(point));
    const double length = to_eye.norm();
    if (length > 0) to_eye /= length;
    const Eigen::Vector3d reflected = 2.0 * n.dot(to_eye) * n - to_eye;
    const double angle = std::acos(std::clamp(reflected.dot(up), -1.0, 1.0));
    coordinates->SetTuple2(i, reflection_stripes_ * angle / M_PI, 0.5);
  }
  poly_data_->GetPointData()->SetTCoords(coordinates);
}

void MeshView::Redraw() {
  // Render() goes through QVTKOpenGLNativeWidget's adapter (a no-op until the GL context
  // exists); update() makes sure Qt repaints the widget with the new frame.
  renderWindow()->Render();
  update();
}

}  // namespace formwork_gui
