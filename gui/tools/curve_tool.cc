// SPDX-License-Identifier: MIT
#include "tools/curve_tool.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <QEvent>
#include <QKeyEvent>
#include <QMouseEvent>

#include "constraint_overlay.h"
#include "formwork/error.h"
#include "formwork/selection.h"
#include "mesh_view.h"
#include "tools/view_picking.h"
#include "tools/view_update.h"

namespace formwork_gui {
namespace {

// A press and release closer than this (pixels) is a click, not a drag.
constexpr double kClickSlop = 4.0;

double DistanceToSegment(QPointF p, QPointF a, QPointF b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0 ? ((p.x() - a.x()) * dx + (p.y() - a.y()) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x() - (a.x() + t * dx), p.y() - (a.y() + t * dy));
}

}  // namespace

CurveTool::CurveTool(MeshView& view, QObject* parent)
    : QObject(parent), view_(view),
      overlay_(std::make_unique<CurveOverlay>(view, std::array<double, 3>{1.0, 0.85, 0.1},
                                              std::array<double, 3>{1.0, 0.3, 0.1})) {
  view_.installEventFilter(this);
}

// Qt drops the filter by itself when either object goes, so the destructor need not (and
// must not: the view may already be gone when the window deletes its children).
CurveTool::~CurveTool() = default;

void CurveTool::SetMesh(const formwork::Mesh& mesh) {
  mesh_ = mesh;
  Abandon();
}

void CurveTool::SetShownPositions(const formwork::Positions& positions) {
  if (positions.rows() != mesh_.num_vertices()) return;
  mesh_.SetPositions(positions);
  UpdateOverlay();
}

void CurveTool::SetActive(bool active) {
  active_ = active;
  dragging_.reset();
  press_.reset();
}

void CurveTool::Begin(std::vector<int> controls, int edited_index, bool closed) {
  controls_ = std::move(controls);
  edited_index_ = edited_index;
  closed_ = closed;
  UpdateOverlay();
}

void CurveTool::Finish() {
  if (controls_.size() >= 2) Q_EMIT CurveFinished(controls_, closed_, edited_index_);
  Abandon();
}

void CurveTool::Abandon() {
  controls_.clear();
  edited_index_ = -1;
  closed_ = false;
  dragging_.reset();
  press_.reset();
  UpdateOverlay();
}

bool CurveTool::AppendAt(QPointF position) {
  const std::optional<int> vertex = PickVertex(view_, mesh_, position);
  if (!vertex || (!controls_.empty() && controls_.back() == *vertex)) return false;
  controls_.push_back(*vertex);
  UpdateOverlay();
  return true;
}

bool CurveTool::InsertAt(QPointF position) {
  const std::optional<int> vertex = PickVertex(view_, mesh_, position);
  if (!vertex) return false;
  if (controls_.size() < 2) return AppendAt(position);
  // Into the span whose chord between its two control points passes closest on screen.
  const ProjectedVertices projected = ProjectToWidget(view_, mesh_.positions());
  const auto at = [&](int v) { return QPointF(projected.xy(v, 0), projected.xy(v, 1)); };
  size_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < controls_.size(); ++i) {
    const double d = DistanceToSegment(position, at(controls_[i]), at(controls_[i + 1]));
    if (d < best_distance) {
      best_distance = d;
      best = i;
    }
  }
  controls_.insert(controls_.begin() + best + 1, *vertex);
  UpdateOverlay();
  return true;
}

bool CurveTool::RemoveNear(QPointF position) {
  const std::optional<int> index = ControlNear(position);
  if (!index) return false;
  controls_.erase(controls_.begin() + *index);
  UpdateOverlay();
  return true;
}

std::optional<int> CurveTool::ControlNear(QPointF position, double tolerance) const {
  if (controls_.empty()) return std::nullopt;
  formwork::Positions points(controls_.size(), 3);
  for (size_t i = 0; i < controls_.size(); ++i) points.row(i) = mesh_.point(controls_[i]).transpose();
  const ProjectedVertices projected = ProjectToWidget(view_, points);
  std::optional<int> best;
  double best_distance = tolerance;
  for (size_t i = 0; i < controls_.size(); ++i) {
    const double d = std::hypot(projected.xy(i, 0) - position.x(), projected.xy(i, 1) - position.y());
    if (d <= best_distance) {
      best_distance = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool CurveTool::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      press_ = mouse->localPos();
      press_modifiers_ = mouse->modifiers();
      if (press_modifiers_ == Qt::NoModifier) dragging_ = ControlNear(mouse->localPos());
      return true;
    }
    case QEvent::MouseMove: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (!press_) return false;
      if (dragging_) {
        const std::optional<int> vertex = PickVertex(view_, mesh_, mouse->localPos());
        if (vertex && controls_[*dragging_] != *vertex) {
          controls_[*dragging_] = *vertex;
          UpdateOverlay();
        }
      }
      return true;
    }
    case QEvent::MouseButtonRelease: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || !press_) return false;
      const QPointF delta = mouse->localPos() - *press_;
      const bool click = std::hypot(delta.x(), delta.y()) <= kClickSlop;
      if (dragging_ && !click) {
        // The drag already moved the point.
      } else if (click && (press_modifiers_ & Qt::ControlModifier)) {
        RemoveNear(*press_);
      } else if (click && (press_modifiers_ & Qt::ShiftModifier)) {
        InsertAt(*press_);
      } else if (click && !dragging_) {
        AppendAt(*press_);
      }
      dragging_.reset();
      press_.reset();
      return true;
    }
    case QEvent::MouseButtonDblClick:
      return static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton;
    case QEvent::KeyPress: {
      auto* key = static_cast<QKeyEvent*>(event);
      if (key->key() == Qt::Key_Return || key->key() == Qt::Key_Enter) {
        Finish();
        return true;
      }
      if (key->key() == Qt::Key_Escape) {
        Abandon();
        return true;
      }
      if (key->key() == Qt::Key_Backspace && !controls_.empty()) {
        controls_.pop_back();
        UpdateOverlay();
        return true;
      }
      return false;
    }
    default:
      return false;
  }
}

void CurveTool::UpdateOverlay() {
  std::vector<formwork::SurfacePath> paths;
  if (controls_.size() >= 2) {
    try {
      paths.push_back(formwork::ShortestSurfacePath(mesh_, controls_, closed_));
    } catch (const formwork::Error&) {
      // Control points on different components have no path; the dots still show them.
    }
  }
  overlay_->Show(mesh_, paths, controls_);
  if (view_.has_mesh()) RenderView(view_);
  Q_EMIT CurveChanged();
}

}  // namespace formwork_gui
