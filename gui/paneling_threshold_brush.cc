// SPDX-License-Identifier: MIT
#include "paneling_threshold_brush.h"

#include <algorithm>
#include <cmath>

#include <QEvent>
#include <QMouseEvent>

#include "mesh_view.h"
#include "paneling_thresholds.h"
#include "tools/view_picking.h"

namespace formwork_gui {

void ApplyThresholdDab(const ProjectedVertices& projected, const std::vector<int>& vertices, QPointF centre,
                       const ThresholdBrushSettings& settings, Eigen::VectorXd& values) {
  for (int v : vertices) {
    const double dx = projected.xy(v, 0) - centre.x(), dy = projected.xy(v, 1) - centre.y();
    const double t = std::min(1.0, std::sqrt(dx * dx + dy * dy) / settings.radius);
    const double weight = t < 1.0 ? BrushFalloffAt(settings.falloff, t) : 0.0;
    double& value = values[v];
    switch (settings.mode) {
      case ThresholdBrushMode::kRaise: value += settings.amount * weight; break;
      case ThresholdBrushMode::kLower: value -= settings.amount * weight; break;
      case ThresholdBrushMode::kSet: value += (settings.amount - value) * std::min(1.0, weight); break;
    }
    value = std::max(value, kMinimumKinkThresholdDeg);
  }
}

ThresholdBrush::ThresholdBrush(MeshView& view, WorkbenchDocument& document, QObject* parent)
    : QObject(parent), view_(view), document_(document) {
  view_.installEventFilter(this);
}

void ThresholdBrush::SetActive(bool active) {
  if (!active && stroking_) FinishStroke();
  active_ = active;
}

Eigen::VectorXd ThresholdBrush::CurrentValues() const {
  const FieldValue field = document_.field(kKinkThresholdField);
  const int n = document_.mesh().num_vertices();
  if (field && field->domain == "vertex" && field->values.size() == n) return field->values;
  return Eigen::VectorXd::Constant(n, unpainted_);
}

bool ThresholdBrush::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_ || !document_.has_mesh()) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      stroking_ = true;
      before_ = document_.field(kKinkThresholdField);
      values_ = CurrentValues();
      touched_.assign(values_.size(), 0);
      Dab(mouse->localPos());
      return true;
    }
    case QEvent::MouseMove:
      if (!stroking_) return false;
      Dab(static_cast<QMouseEvent*>(event)->localPos());
      return true;
    case QEvent::MouseButtonRelease:
      if (!stroking_ || static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton) return false;
      FinishStroke();
      return true;
    case QEvent::MouseButtonDblClick:
      return static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton;
    default:
      return false;
  }
}

void ThresholdBrush::Dab(QPointF position) {
  const formwork::Mesh& mesh = document_.mesh();
  const std::optional<int> seed = PickVertex(view_, mesh, position);
  if (!seed) return;
  const ProjectedVertices projected = ProjectToWidget(view_, mesh.positions());
  const std::vector<int> reached = VerticesUnderBrush(mesh, projected, *seed, position, settings_.radius);
  if (reached.empty()) return;
  ApplyThresholdDab(projected, reached, position, settings_, values_);
  for (int v : reached) touched_[v] = 1;
  formwork::SessionField field;
  field.values = values_;
  document_.PreviewField(kKinkThresholdField, field);
}

void ThresholdBrush::FinishStroke() {
  stroking_ = false;
  std::vector<int> changed;
  const Eigen::VectorXd old = before_ && before_->values.size() == values_.size()
                                  ? before_->values
                                  : Eigen::VectorXd::Constant(values_.size(), unpainted_);
  for (Eigen::Index v = 0; v < values_.size(); ++v) {
    if (touched_[v] && values_[v] != old[v]) changed.push_back(static_cast<int>(v));
  }
  if (changed.empty()) {
    document_.PreviewField(kKinkThresholdField, before_);  // nothing painted: no edit
    return;
  }
  formwork::SessionField after;
  after.values = values_;
  document_.Push(new SetFieldCommand(&document_, kKinkThresholdField, before_, after,
                                     tr("Paint kink thresholds (%1 vertices)").arg(changed.size())));
  Q_EMIT StrokeFinished(changed);
}

}  // namespace formwork_gui
