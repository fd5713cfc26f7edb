// SPDX-License-Identifier: MIT
// Dragging a handle (a set of vertices) with the mouse: a press on or near a handle vertex and
// a drag move the handle in the plane through its centroid parallel to the screen, so the
// handle follows the cursor. The tool only reports the translation; the constraint list turns
// it into the position constraint's `translate` and re-solves.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QObject>
#include <QPointF>

#include "formwork/mesh.h"

class QEvent;

namespace formwork_gui {

class MeshView;

class HandleTool : public QObject {
  Q_OBJECT

 public:
  explicit HandleTool(MeshView& view, QObject* parent = nullptr);
  ~HandleTool() override;

  void SetActive(bool active);
  bool active() const { return active_; }
  /// The handle's vertices and where they are shown now (`#V x 3` of the shown mesh).
  void SetHandle(std::vector<int> vertices, const formwork::Positions& shown);

  /// The world translation that moves a point at the handle's centroid from under widget
  /// point `from` to under `to`, in the plane through the centroid parallel to the screen.
  Eigen::Vector3d WorldDelta(QPointF from, QPointF to) const;

 Q_SIGNALS:
  void DragStarted();
  /// The translation since the press.
  void Dragged(const Eigen::Vector3d& translation);
  void DragFinished(const Eigen::Vector3d& translation);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  MeshView& view_;
  std::vector<int> vertices_;
  formwork::Positions handle_points_;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  bool active_ = false;
  std::optional<QPointF> press_;
};

}  // namespace formwork_gui
