// SPDX-License-Identifier: MIT
// Drawing a curve on the surface: clicks on the 3D view add control vertices (the vertex of
// the picked triangle nearest to the click), consecutive ones joined by shortest paths along
// the edges, shown while drawing. Editing: drag a control point to move it, Shift+click to
// insert a control vertex into the nearest span, Ctrl+click on a control point to delete it,
// Backspace deletes the last. Enter finishes the curve, Escape abandons it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <QObject>
#include <QPointF>

#include "formwork/mesh.h"

class QEvent;

namespace formwork_gui {

class CurveOverlay;
class MeshView;

class CurveTool : public QObject {
  Q_OBJECT

 public:
  explicit CurveTool(MeshView& view, QObject* parent = nullptr);
  ~CurveTool() override;

  /// The mesh the view shows. Drops the curve being drawn.
  void SetMesh(const formwork::Mesh& mesh);
  /// The view now shows the same mesh at `positions` (a solve result): picks and the overlay
  /// follow, the curve or selection is kept.
  void SetShownPositions(const formwork::Positions& positions);
  /// While active, left clicks edit the curve (Alt+left still rotates the camera).
  void SetActive(bool active);
  bool active() const { return active_; }

  /// Starts drawing a new curve (empty) or editing `controls` of an existing one: Finish then
  /// reports the edited controls with `edited_index`.
  void Begin(std::vector<int> controls = {}, int edited_index = -1, bool closed = false);
  const std::vector<int>& controls() const { return controls_; }
  int edited_index() const { return edited_index_; }

  /// Emits CurveFinished with the controls (if there are at least two) and starts afresh.
  void Finish();
  /// Drops the curve being drawn.
  void Abandon();

  /// The editing operations the mouse and keys trigger, for scripts and tests: each returns
  /// whether the curve changed.
  bool AppendAt(QPointF position);
  bool InsertAt(QPointF position);
  bool RemoveNear(QPointF position);
  /// The index of the control point drawn within `tolerance` pixels of `position`, if any.
  std::optional<int> ControlNear(QPointF position, double tolerance = 8.0) const;

 Q_SIGNALS:
  /// `edited_index` < 0 for a new curve.
  void CurveFinished(const std::vector<int>& controls, bool closed, int edited_index);
  void CurveChanged();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void UpdateOverlay();

  MeshView& view_;
  formwork::Mesh mesh_;
  std::unique_ptr<CurveOverlay> overlay_;
  std::vector<int> controls_;
  bool closed_ = false;
  int edited_index_ = -1;
  bool active_ = false;
  // Mouse state: the control point being dragged, or the press position of a click.
  std::optional<int> dragging_;
  std::optional<QPointF> press_;
  Qt::KeyboardModifiers press_modifiers_;
};

}  // namespace formwork_gui
