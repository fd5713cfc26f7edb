// SPDX-License-Identifier: MIT
#include "paneling_ground_paths.h"

#include <QEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "mesh_view.h"
#include "tools/view_picking.h"

namespace formwork_gui {

GroundPathTool::GroundPathTool(MeshView& view, QObject* parent) : QObject(parent), view_(view), alive_(&view) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(lines_);
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetColor(0.85, 0.1, 0.55);
  actor_->GetProperty()->SetLineWidth(3.0);
  actor_->GetProperty()->SetPointSize(8.0);
  actor_->GetProperty()->RenderPointsAsSpheresOn();
  actor_->GetProperty()->LightingOff();
  actor_->PickableOff();
  actor_->VisibilityOff();
  view_.renderer()->AddActor(actor_);
  view_.installEventFilter(this);
}

GroundPathTool::~GroundPathTool() {
  // The window may delete the view (its central widget) before this tool.
  if (!alive_.isNull()) view_.renderer()->RemoveActor(actor_);
}

void GroundPathTool::SetActive(bool active) {
  if (!active) FinishPath();
  active_ = active;
}

bool GroundPathTool::AddPointAt(QPointF position) {
  const std::optional<SurfaceHit> hit = PickSurface(view_, position);
  if (!hit) return false;
  drawing_.emplace_back(hit->point.x(), hit->point.y(), ground_height_);
  Redraw();
  return true;
}

bool GroundPathTool::FinishPath() {
  const bool keep = drawing_.size() >= 2;
  if (keep) {
    formwork::GroundPath path;
    path.points = drawing_;
    path.eye_height = eye_height_;
    paths_.push_back(std::move(path));
  }
  drawing_.clear();
  Redraw();
  if (keep) Q_EMIT PathsChanged();
  return keep;
}

void GroundPathTool::SetPaths(std::vector<formwork::GroundPath> paths) {
  paths_ = std::move(paths);
  drawing_.clear();
  Redraw();
  Q_EMIT PathsChanged();
}

bool GroundPathTool::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      AddPointAt(mouse->localPos());
      return true;
    }
    case QEvent::MouseButtonRelease:
    case QEvent::MouseButtonDblClick:
      return static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton;
    case QEvent::KeyPress: {
      const int key = static_cast<QKeyEvent*>(event)->key();
      if (key == Qt::Key_Return || key == Qt::Key_Enter) {
        FinishPath();
        return true;
      }
      if (key == Qt::Key_Escape) {
        drawing_.clear();
        Redraw();
        return true;
      }
      return false;
    }
    default:
      return false;
  }
}

void GroundPathTool::Redraw() {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkCellArray> vertices;
  auto add = [&](const std::vector<Eigen::Vector3d>& polyline) {
    vtkNew<vtkIdList> ids;
    for (const Eigen::Vector3d& p : polyline) {
      const vtkIdType id = points->InsertNextPoint(p.data());
      ids->InsertNextId(id);
      vertices->InsertNextCell(1, &id);
    }
    if (polyline.size() >= 2) lines->InsertNextCell(ids);
  };
  for (const formwork::GroundPath& path : paths_) add(path.points);
  add(drawing_);
  lines_->Initialize();
  lines_->SetPoints(points);
  lines_->SetLines(lines);
  lines_->SetVerts(vertices);
  lines_->Modified();
  // Nothing drawn: no prop at all, so the camera's fit of the visible props ignores it.
  actor_->SetVisibility(points->GetNumberOfPoints() > 0);
  view_.Redraw();
}

}  // namespace formwork_gui
