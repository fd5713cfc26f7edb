// SPDX-License-Identifier: MIT
// The echo listens to the document's signals and to the actions' own signals (triggered,
// activated: user actions only), not to the methods they call, so a map shown because a file
// opened or a script's call does not echo a second line.
#include "python_console_action_echo.h"

#include <memory>
#include <vector>

#include <QAction>
#include <QComboBox>
#include <QMenu>

#include "main_window.h"
#include "paint_dock.h"
#include "paint_tool.h"
#include "python_console_echo.h"
#include "tools/tool_docks.h"
#include "workbench_document.h"

namespace formwork_gui {

void InstallActionEcho(MainWindow& window) {
  WorkbenchDocument* document = window.document();

  QAction* toggle = window.menu(MainWindow::MenuId::kView)->addAction(QObject::tr("Echo GUI actions in console"));
  toggle->setObjectName(QStringLiteral("echo_actions_action"));
  toggle->setCheckable(true);
  toggle->setChecked(EchoEnabled());
  toggle->setStatusTip(QObject::tr("Write the Python line of each action into the console's history"));
  QObject::connect(toggle, &QAction::toggled, toggle, [](bool on) { SetEchoEnabled(on); });

  // Reset emits documentReset then pathChanged; only a pathChanged of its own is a save.
  auto resetting = std::make_shared<bool>(false);
  QObject::connect(document, &WorkbenchDocument::documentReset, toggle, [document, resetting] {
    *resetting = true;
    const QString path = document->session_path().isEmpty() ? QString::fromStdString(document->session().source)
                                                            : document->session_path();
    EchoCommand(QString("formwork.gui.open(%1)").arg(PythonString(path)));
  });
  QObject::connect(document, &WorkbenchDocument::pathChanged, toggle, [resetting](const QString& path) {
    if (*resetting) {
      *resetting = false;
      return;
    }
    EchoCommand(QString("formwork.gui.save(%1)").arg(PythonString(path)));
  });
  QObject::connect(window.undo_action(), &QAction::triggered, toggle, [] { EchoCommand("formwork.gui.undo()"); });
  QObject::connect(window.redo_action(), &QAction::triggered, toggle, [] { EchoCommand("formwork.gui.redo()"); });
  QComboBox* maps = window.map_chooser();
  QObject::connect(maps, QOverload<int>::of(&QComboBox::activated), toggle, [maps](int index) {
    EchoCommand(QString("formwork.gui.show_map(%1)").arg(PythonString(maps->itemData(index).toString())));
  });
  if (ToolDocks* docks = window.tool_docks()) {
    PaintTool* paint = &docks->paint().tool();
    QObject::connect(paint, &PaintTool::StrokeFinished, toggle, [paint](const std::vector<int>& vertices) {
      if (vertices.empty()) return;
      EchoCommand(SetFieldValuesLine(kAdaptiveWeightsField, paint->values(), vertices));
    });
  }
}

}  // namespace formwork_gui
