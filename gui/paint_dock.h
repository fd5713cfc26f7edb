// SPDX-License-Identifier: MIT
// The weight-painting dock: the brush's radius, strength, falloff and mode, and the Paint
// toggle that gives the left mouse button to the brush (paint_tool.h).
#pragma once

#include <QDockWidget>

#include "formwork/mesh.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QUndoStack;

namespace formwork_gui {

class MeshView;
class PaintTool;

class PaintDock : public QDockWidget {
  Q_OBJECT

 public:
  /// Paints on `view`; strokes go to `undo` (both outlive the dock; `undo` may be nullptr).
  PaintDock(MeshView& view, QUndoStack* undo, QWidget* parent = nullptr);

  PaintTool& tool() { return *tool_; }
  /// Checkable: on, the left button paints.
  QAction* paint_action() const { return paint_action_; }
  QDoubleSpinBox& radius() { return *radius_; }
  QDoubleSpinBox& strength() { return *strength_; }
  QComboBox& falloff() { return *falloff_; }
  QComboBox& mode() { return *mode_; }

  /// Turns painting off (another tool took the mouse).
  void Deactivate();

 Q_SIGNALS:
  void ToolActivated();

 private:
  void ApplySettings();
  void UpdateRangeLabel();

  PaintTool* tool_ = nullptr;
  QAction* paint_action_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* strength_ = nullptr;
  QComboBox* falloff_ = nullptr;
  QComboBox* mode_ = nullptr;
  QLabel* range_ = nullptr;
};

}  // namespace formwork_gui
