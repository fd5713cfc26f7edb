// SPDX-License-Identifier: MIT
#include "tools/tool_docks.h"

#include <optional>

#include <QAction>
#include <QMainWindow>
#include <QToolBar>

#include "constraint_dock.h"
#include "paint_dock.h"
#include "paint_tool.h"

namespace formwork_gui {

ToolDocks::ToolDocks(QMainWindow& window, MeshView& view, QUndoStack* undo, const formwork::PluginRegistry& registry)
    : QObject(&window) {
  constraints_ = new ConstraintDock(view, registry, &window);
  paint_ = new PaintDock(view, undo, &window);
  window.addDockWidget(Qt::RightDockWidgetArea, constraints_);
  window.addDockWidget(Qt::RightDockWidgetArea, paint_);
  // Every solve deforms with the weights painted at the time it starts.
  constraints_->SetWeightsProvider([this] { return std::optional<Eigen::VectorXd>(paint_->tool().values()); });
  // One tool has the left button at a time.
  connect(constraints_, &ConstraintDock::ToolActivated, paint_, &PaintDock::Deactivate);
  connect(paint_, &PaintDock::ToolActivated, constraints_, &ConstraintDock::DeactivateTools);
  // The brush projects the geometry on screen, which is the result after a solve.
  connect(constraints_, &ConstraintDock::ResultShown, this,
          [this](const formwork::Positions& positions) { paint_->tool().SetShownPositions(positions); });

  QToolBar* bar = window.addToolBar(QObject::tr("Tools"));
  bar->setObjectName(QStringLiteral("tools_tool_bar"));
  for (QAction* action : {constraints_->camera_action(), constraints_->curve_action(),
                          constraints_->brush_select_action(), constraints_->lasso_select_action(),
                          constraints_->handle_action(), paint_->paint_action()}) {
    bar->addAction(action);
  }
}

void ToolDocks::SetMesh(const formwork::Mesh& mesh) {
  constraints_->SetInput(mesh);
  paint_->tool().SetMesh(mesh);
}

void ToolDocks::StoreIn(formwork::Session& session) const {
  constraints_->StoreIn(session);
  paint_->tool().StoreIn(session);
}

void ToolDocks::LoadFrom(const formwork::Session& session, const std::string& where) {
  paint_->tool().LoadFrom(session, where);
}

}  // namespace formwork_gui
