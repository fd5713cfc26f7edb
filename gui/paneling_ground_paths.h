// SPDX-License-Identifier: MIT
// Drawing the ground paths people walk along (thesis 4.4, Fig. 4.14) on a paneling design:
// while the tool is on, a left click on the reference surface adds a point below the hit on
// the ground plane (z = the ground height), Enter or Finish ends the path, Escape drops the one
// being drawn. The paths are drawn as lines in the view and stored in the session's view
// state, from where the visibility thresholds are computed (paneling_thresholds.h).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <QObject>
#include <QPointF>
#include <QPointer>
#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include "formwork/visibility.h"
#include "mesh_view.h"

class QEvent;

namespace formwork_gui {


class GroundPathTool : public QObject {
  Q_OBJECT

 public:
  explicit GroundPathTool(MeshView& view, QObject* parent = nullptr);
  ~GroundPathTool() override;

  void SetActive(bool active);
  bool active() const { return active_; }
  void set_ground_height(double z) { ground_height_ = z; }
  double ground_height() const { return ground_height_; }
  void set_eye_height(double h) { eye_height_ = h; }

  /// Adds the point under widget pixel `position` to the path being drawn; false if the click
  /// misses the surface.
  bool AddPointAt(QPointF position);
  /// Ends the path being drawn (kept if it has at least 2 points). Returns whether one was kept.
  bool FinishPath();
  void SetPaths(std::vector<formwork::GroundPath> paths);
  /// The finished paths.
  const std::vector<formwork::GroundPath>& paths() const { return paths_; }
  const std::vector<Eigen::Vector3d>& drawing() const { return drawing_; }

  vtkActor* actor() const { return actor_; }

 Q_SIGNALS:
  /// The finished paths changed (a path was finished or the paths were replaced).
  void PathsChanged();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Redraw();

  MeshView& view_;
  QPointer<MeshView> alive_;
  bool active_ = false;
  double ground_height_ = 0.0;
  double eye_height_ = 1.7;
  std::vector<formwork::GroundPath> paths_;
  std::vector<Eigen::Vector3d> drawing_;
  vtkNew<vtkPolyData> lines_;
  vtkNew<vtkActor> actor_;
};

}  // namespace formwork_gui
