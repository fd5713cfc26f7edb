// SPDX-License-Identifier: MIT
// Selecting a patch of vertices on the 3D view, with a brush (the vertices a weight-painting
// dab would reach, paint_brush.h, while dragging) or a lasso (the front-facing vertices inside
// the screen polygon drawn while dragging). Ctrl removes from the selection instead of adding.
// The selection becomes an area constraint's patch, the fixed set or a handle.
#pragma once

#include <memory>
#include <vector>

#include <QObject>
#include <QPointF>

#include "formwork/mesh.h"

class QEvent;

namespace formwork_gui {

class CurveOverlay;
class MeshView;

class SelectionTool : public QObject {
  Q_OBJECT

 public:
  enum class Mode { kBrush, kLasso };

  explicit SelectionTool(MeshView& view, QObject* parent = nullptr);
  ~SelectionTool() override;

  void SetMesh(const formwork::Mesh& mesh);
  /// The view now shows the same mesh at `positions` (a solve result): picks and the overlay
  /// follow, the curve or selection is kept.
  void SetShownPositions(const formwork::Positions& positions);
  void SetActive(bool active);
  bool active() const { return active_; }
  void SetMode(Mode mode) { mode_ = mode; }
  Mode mode() const { return mode_; }
  void set_radius(double pixels) { radius_ = pixels; }
  double radius() const { return radius_; }

  /// Sorted vertex indices.
  const std::vector<int>& selected() const { return selected_; }
  void SetSelected(std::vector<int> vertices);
  void Clear() { SetSelected({}); }
  /// Faces whose three vertices are all selected (an area constraint's patch).
  std::vector<int> SelectedFaces() const;

  /// What a brush dab or a finished lasso does, for scripts and tests.
  void BrushAt(QPointF position, bool remove);
  void Lasso(const std::vector<QPointF>& polygon, bool remove);

 Q_SIGNALS:
  void SelectionChanged();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Merge(const std::vector<int>& vertices, bool remove);
  void UpdateOverlay();

  MeshView& view_;
  formwork::Mesh mesh_;
  std::unique_ptr<CurveOverlay> overlay_;
  std::vector<int> selected_;
  Mode mode_ = Mode::kBrush;
  double radius_ = 25.0;
  bool active_ = false;
  bool dragging_ = false;
  bool removing_ = false;
  std::vector<QPointF> lasso_;
};

}  // namespace formwork_gui
