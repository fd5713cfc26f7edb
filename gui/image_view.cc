// SPDX-License-Identifier: MIT
#include "image_view.h"

#include <algorithm>
#include <cstring>

#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkUnsignedCharArray.h>

#include "image_result.h"
#include "mesh_to_vtk.h"
#include "tools/view_picking.h"
#include "trackball_style.h"

namespace formwork_gui {
namespace {

// A photo is flat: the left button pans like the middle one, so no drag ever rotates it out of
// the image plane; right drag and the wheel zoom (parallel scale), as in the 3D view.
class PanZoomStyle : public TrackballStyle {
 public:
  static PanZoomStyle* New();
  vtkTypeMacro(PanZoomStyle, TrackballStyle);
  void OnLeftButtonDown() override { OnMiddleButtonDown(); }
  void OnLeftButtonUp() override { OnMiddleButtonUp(); }
};
vtkStandardNewMacro(PanZoomStyle);

// Overlays sit between the photo (z = 0) and the camera (at negative z), so they are never
// hidden by it; the salience map lies between the two.
constexpr double kOverlayZ = -0.5;
constexpr double kSalienceZ = -0.25;

struct Rgb {
  unsigned char r, g, b;
};
Rgb ColourOf(const std::string& type) {
  if (type == "pin") return {230, 40, 40};
  if (type == "straight") return {40, 200, 255};
  if (type == "length") return {255, 210, 0};
  if (type == "area") return {80, 230, 80};
  return {255, 255, 255};
}

// Builds points and line/vertex cells for curves and pins.
class OverlayBuilder {
 public:
  OverlayBuilder() {
    colours_->SetNumberOfComponents(3);
    colours_->SetName("colours");
  }
  vtkIdType Point(const Eigen::Vector2d& p) { return points_->InsertNextPoint(p.x(), p.y(), kOverlayZ); }
  void Curve(const std::vector<Eigen::Vector2d>& points, bool closed, Rgb colour) {
    if (points.empty()) return;
    std::vector<vtkIdType> ids;
    for (const Eigen::Vector2d& p : points) ids.push_back(Point(p));
    for (vtkIdType id : ids) Vertex(id, colour);
    if (ids.size() < 2) return;
    if (closed && ids.size() > 2) ids.push_back(ids.front());
    lines_->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    line_colours_.push_back(colour);
  }
  void Vertex(vtkIdType id, Rgb colour) {
    verts_->InsertNextCell(1, &id);
    vert_colours_.push_back(colour);
  }
  vtkSmartPointer<vtkPolyData> Build() {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points_);
    data->SetVerts(verts_);
    data->SetLines(lines_);
    // VTK orders cell data verts first, then lines.
    for (const Rgb& c : vert_colours_) colours_->InsertNextTuple3(c.r, c.g, c.b);
    for (const Rgb& c : line_colours_) colours_->InsertNextTuple3(c.r, c.g, c.b);
    data->GetCellData()->SetScalars(colours_);
    return data;
  }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> verts_;
  vtkNew<vtkCellArray> lines_;
  vtkNew<vtkUnsignedCharArray> colours_;
  std::vector<Rgb> vert_colours_, line_colours_;
};

std::vector<Eigen::Vector2d> PointList(const nlohmann::json& list) {
  std::vector<Eigen::Vector2d> points;
  if (!list.is_array()) return points;
  for (const nlohmann::json& p : list) {
    if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) {
      points.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
  }
  return points;
}

void SetupOverlayActor(vtkActor* actor, double width) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetLineWidth(width);
  actor->GetProperty()->SetPointSize(9);
  actor->GetProperty()->SetRenderPointsAsSpheres(true);
  actor->GetProperty()->SetLighting(false);
  actor->PickableOff();
}

// The overlay of `setup`'s constraints, each point passed through `place`.
template <typename Place>
vtkSmartPointer<vtkPolyData> ConstraintOverlay(const nlohmann::json& setup, int selected, bool targets, Place place) {
  OverlayBuilder builder;
  const nlohmann::json empty = nlohmann::json::array();
  const nlohmann::json& list = setup.is_object() && setup.contains("constraints") ? setup["constraints"] : empty;
  for (size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& c = list[k];
    if (!c.is_object() || !c.contains("type") || !c["type"].is_string()) continue;
    const std::string type = c["type"].get<std::string>();
    Rgb colour = ColourOf(type);
    if (static_cast<int>(k) == selected) colour = {255, 0, 255};
    if (type == "pin") {
      const std::vector<Eigen::Vector2d> points = place(PointList(c.value("points", nlohmann::json())));
      const std::vector<Eigen::Vector2d> to = targets ? PointList(c.value("to", nlohmann::json()))
                                                      : std::vector<Eigen::Vector2d>();
      for (size_t j = 0; j < points.size(); ++j) {
        if (j < to.size()) {
          builder.Curve({points[j], to[j]}, false, colour);
        } else {
          builder.Vertex(builder.Point(points[j]), colour);
        }
      }
    } else if (c.contains("polyline")) {
      builder.Curve(place(PointList(c["polyline"])), false, colour);
    } else if (c.contains("polygon")) {
      builder.Curve(place(PointList(c["polygon"])), true, colour);
    }
  }
  return builder.Build();
}

}  // namespace

ImageView::ImageView(QWidget* parent) : MeshView(parent) {
  vtkNew<PanZoomStyle> style;
  style->SetDefaultRenderer(renderer());
  interactor()->SetInteractorStyle(style);

  SetupOverlayActor(overlay_actor_, 3.0);
  SetupOverlayActor(pending_actor_, 2.0);
  renderer()->AddActor(overlay_actor_);
  renderer()->AddActor(pending_actor_);
  overlay_actor_->VisibilityOff();
  pending_actor_->VisibilityOff();

  vtkNew<vtkPolyDataMapper> salience_mapper;
  salience_actor_->SetMapper(salience_mapper);
  salience_actor_->GetProperty()->SetOpacity(0.45);
  salience_actor_->GetProperty()->SetLighting(false);
  salience_actor_->PickableOff();
  salience_actor_->VisibilityOff();
  renderer()->AddActor(salience_actor_);

  vtkNew<vtkPolyDataMapper> after_mapper;
  after_actor_->SetMapper(after_mapper);
  after_actor_->SetTexture(photo_texture());
  after_actor_->GetProperty()->SetAmbient(1.0);
  after_actor_->GetProperty()->SetDiffuse(0.0);
  after_actor_->GetProperty()->SetSpecular(0.0);
  after_actor_->VisibilityOff();
  after_renderer_->AddActor(after_actor_);
  SetupOverlayActor(after_overlay_actor_, 3.0);
  after_overlay_actor_->VisibilityOff();
  after_renderer_->AddActor(after_overlay_actor_);
  after_renderer_->SetActiveCamera(renderer()->GetActiveCamera());
  after_renderer_->SetBackground(renderer()->GetBackground());
  after_renderer_->SetBackground2(renderer()->GetBackground2());
  after_renderer_->SetGradientBackground(renderer()->GetGradientBackground());
}

void ImageView::SetPhoto(const formwork::Image& photo, const formwork::Mesh& rest) {
  photo_width_ = photo.width;
  photo_height_ = photo.height;
  SetMesh(rest, /*reset_camera=*/false);
  rest_mesh_ = rest;
  setup_ = nlohmann::json::object();

  // The photo's own colours on its triangulation, as the main view shows it too.
  SetPhotoTexture(photo, rest.positions());
  rest_ = poly_data();

  overlay_actor_->VisibilityOff();
  pending_actor_->VisibilityOff();
  salience_actor_->VisibilityOff();
  SetDeformed(std::nullopt);
  FitCamera();
}

std::optional<Eigen::Vector2d> ImageView::ImagePoint(QPointF position) {
  if (!has_photo()) return std::nullopt;
  const std::optional<SurfaceHit> hit = PickSurface(*this, position);
  if (!hit) return std::nullopt;
  return Eigen::Vector2d(std::clamp(hit->point.x(), 0.0, double(photo_width_)),
                         std::clamp(hit->point.y(), 0.0, double(photo_height_)));
}

void ImageView::SetConstraints(const nlohmann::json& setup, int selected) {
  setup_ = setup;
  selected_ = selected;
  const bool any = setup.is_object() && setup.contains("constraints") && setup["constraints"].is_array() &&
                   !setup["constraints"].empty();
  overlay_actor_->GetMapper()->SetInputDataObject(
      ConstraintOverlay(setup, selected, true, [](std::vector<Eigen::Vector2d> p) { return p; }));
  overlay_actor_->SetVisibility(any ? 1 : 0);
  UpdateAfterOverlay();
  Redraw();
}

void ImageView::UpdateAfterOverlay() {
  const bool any = setup_.is_object() && setup_.contains("constraints") && setup_["constraints"].is_array() &&
                   !setup_["constraints"].empty();
  if (!deformed_ || !any) {
    after_overlay_actor_->VisibilityOff();
    return;
  }
  // Where the deformation took each drawn point: the shown mesh's result is a piecewise linear
  // map, evaluated like the deformed texture is.
  auto place = [this](const std::vector<Eigen::Vector2d>& points) {
    if (points.empty()) return points;
    formwork::Positions p(static_cast<Eigen::Index>(points.size()), 3);
    for (size_t i = 0; i < points.size(); ++i) p.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), 0.0;
    const formwork::Positions mapped = MapThroughDeformation(p, after_rest_mesh_.positions(), *deformed_, after_rest_mesh_.faces());
    std::vector<Eigen::Vector2d> out;
    for (Eigen::Index i = 0; i < mapped.rows(); ++i) out.emplace_back(mapped(i, 0), mapped(i, 1));
    return out;
  };
  after_overlay_actor_->GetMapper()->SetInputDataObject(ConstraintOverlay(setup_, selected_, false, place));
  after_overlay_actor_->VisibilityOn();
}

void ImageView::SetPending(const std::vector<Eigen::Vector2d>& points, bool closed) {
  OverlayBuilder builder;
  builder.Curve(points, closed, {255, 255, 255});
  pending_actor_->GetMapper()->SetInputDataObject(builder.Build());
  pending_actor_->SetVisibility(points.empty() ? 0 : 1);
  Redraw();
}

void ImageView::SetSalience(const std::optional<Eigen::VectorXd>& values) {
  if (!values || !rest_ || values->size() != rest_->GetNumberOfPoints()) {
    salience_actor_->VisibilityOff();
    Redraw();
    return;
  }
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(rest_->GetNumberOfPoints());
  for (vtkIdType i = 0; i < rest_->GetNumberOfPoints(); ++i) {
    double p[3];
    rest_->GetPoint(i, p);
    points->SetPoint(i, p[0], p[1], kSalienceZ);
  }
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfTuples(values->size());
  for (Eigen::Index i = 0; i < values->size(); ++i) scalars->SetValue(i, static_cast<float>((*values)[i]));
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(rest_->GetPolys());
  data->GetPointData()->SetScalars(scalars);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(salience_actor_->GetMapper());
  mapper->SetInputData(data);
  // Unpainted (1) is transparent-looking blue, the strongest painted weight red.
  vtkNew<vtkLookupTable> table;
  table->SetHueRange(0.667, 0.0);
  table->Build();
  mapper->SetLookupTable(table);
  mapper->SetScalarRange(1.0, std::max(2.0, values->maxCoeff()));
  mapper->ScalarVisibilityOn();
  salience_actor_->VisibilityOn();
  Redraw();
}

void ImageView::SetDeformed(const std::optional<formwork::Positions>& positions) {
  if (!positions || !rest_ || positions->rows() != rest_mesh_.num_vertices()) {
    deformed_.reset();
    after_actor_->VisibilityOff();
    UpdateAfterOverlay();
    Redraw();
    return;
  }
  SetDeformedMesh(rest_mesh_, *positions);
}

void ImageView::SetDeformedMesh(const formwork::Mesh& rest, const formwork::Positions& deformed) {
  if (!has_photo() || deformed.rows() != rest.num_vertices()) {
    SetDeformed(std::nullopt);
    return;
  }
  after_rest_mesh_ = rest;
  deformed_ = deformed;
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(deformed.rows());
  for (Eigen::Index i = 0; i < deformed.rows(); ++i) points->SetPoint(i, deformed(i, 0), deformed(i, 1), 0.0);
  // Each vertex shows the photo where it was before the deformation.
  const vtkSmartPointer<vtkFloatArray> coordinates = PhotoTextureCoordinates(rest.positions(), photo_width_, photo_height_);
  vtkSmartPointer<vtkPolyData> data = MeshToPolyData(rest);
  data->SetPoints(points);
  data->GetPointData()->SetNormals(nullptr);
  data->GetPointData()->SetTCoords(coordinates);
  vtkPolyDataMapper::SafeDownCast(after_actor_->GetMapper())->SetInputData(data);
  after_actor_->VisibilityOn();
  UpdateAfterOverlay();
  Redraw();
}

void ImageView::SetCompare(bool on) {
  compare_ = on;
  vtkRenderWindow* window = renderWindow();
  if (on) {
    renderer()->SetViewport(0.0, 0.0, 0.5, 1.0);
    after_renderer_->SetViewport(0.5, 0.0, 1.0, 1.0);
    if (!window->HasRenderer(after_renderer_)) window->AddRenderer(after_renderer_);
  } else {
    renderer()->SetViewport(0.0, 0.0, 1.0, 1.0);
    if (window->HasRenderer(after_renderer_)) window->RemoveRenderer(after_renderer_);
  }
  FitCamera();
}

void ImageView::FitCamera() {
  if (!has_photo()) return;
  vtkCamera* camera = renderer()->GetActiveCamera();
  const double cx = photo_width_ / 2.0, cy = photo_height_ / 2.0;
  const double distance = 2.0 * std::max(photo_width_, photo_height_) + 10.0;
  // Looking along +z with y down on screen: x runs to the right, as in the photo.
  camera->SetFocalPoint(cx, cy, 0.0);
  camera->SetPosition(cx, cy, -distance);
  camera->SetViewUp(0.0, -1.0, 0.0);
  camera->ParallelProjectionOn();
  const double* viewport = renderer()->GetViewport();
  const double w = std::max(1.0, width() * (viewport[2] - viewport[0]));
  const double h = std::max(1.0, height() * (viewport[3] - viewport[1]));
  camera->SetParallelScale(1.04 * std::max(cy, cx * h / w));
  camera->SetClippingRange(1.0, 2.0 * distance);
  Redraw();
}

void ImageView::resizeEvent(QResizeEvent* event) {
  MeshView::resizeEvent(event);
  FitCamera();
}

}  // namespace formwork_gui
