// SPDX-License-Identifier: MIT
#include "tools/handle_tool.h"

#include <cmath>
#include <utility>

#include <QEvent>
#include <QMouseEvent>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "mesh_view.h"
#include "tools/view_picking.h"

namespace formwork_gui {
namespace {

// A press within this many pixels of a handle vertex grabs the handle.
constexpr double kGrabRadius = 12.0;

}  // namespace

HandleTool::HandleTool(MeshView& view, QObject* parent) : QObject(parent), view_(view) {
  view_.installEventFilter(this);
}

// Qt drops the filter by itself when either object goes, so the destructor need not (and
// must not: the view may already be gone when the window deletes its children).
HandleTool::~HandleTool() = default;

void HandleTool::SetActive(bool active) {
  active_ = active;
  press_.reset();
}

void HandleTool::SetHandle(std::vector<int> vertices, const formwork::Positions& shown) {
  vertices_ = std::move(vertices);
  handle_points_.resize(vertices_.size(), 3);
  centroid_.setZero();
  for (size_t i = 0; i < vertices_.size(); ++i) {
    handle_points_.row(i) = shown.row(vertices_[i]);
    centroid_ += shown.row(vertices_[i]).transpose();
  }
  if (!vertices_.empty()) centroid_ /= static_cast<double>(vertices_.size());
}

Eigen::Vector3d HandleTool::WorldDelta(QPointF from, QPointF to) const {
  vtkRenderer* renderer = view_.renderer();
  // The depth of the centroid, then both widget points unprojected at that depth.
  renderer->SetWorldPoint(centroid_.x(), centroid_.y(), centroid_.z(), 1.0);
  renderer->WorldToDisplay();
  const double depth = renderer->GetDisplayPoint()[2];
  const double ratio = view_.devicePixelRatioF();
  const int height = view_.renderWindow()->GetSize()[1];
  const auto unproject = [&](QPointF p) {
    renderer->SetDisplayPoint(p.x() * ratio, height - 1 - p.y() * ratio, depth);
    renderer->DisplayToWorld();
    const double* w = renderer->GetWorldPoint();
    return Eigen::Vector3d(w[0] / w[3], w[1] / w[3], w[2] / w[3]);
  };
  return unproject(to) - unproject(from);
}

bool HandleTool::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_ || vertices_.empty()) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      const ProjectedVertices projected = ProjectToWidget(view_, handle_points_);
      bool near = false;
      for (Eigen::Index i = 0; i < projected.xy.rows(); ++i) {
        near = near || std::hypot(projected.xy(i, 0) - mouse->localPos().x(),
                                  projected.xy(i, 1) - mouse->localPos().y()) <= kGrabRadius;
      }
      if (!near) return true;  // the left button belongs to the tool; a miss does nothing
      press_ = mouse->localPos();
      Q_EMIT DragStarted();
      return true;
    }
    case QEvent::MouseMove: {
      if (!press_) return false;
      Q_EMIT Dragged(WorldDelta(*press_, static_cast<QMouseEvent*>(event)->localPos()));
      return true;
    }
    case QEvent::MouseButtonRelease: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (!press_ || mouse->button() != Qt::LeftButton) return false;
      const Eigen::Vector3d translation = WorldDelta(*press_, mouse->localPos());
      press_.reset();
      Q_EMIT DragFinished(translation);
      return true;
    }
    default:
      return false;
  }
}

}  // namespace formwork_gui
