// SPDX-License-Identifier: MIT
// formwork.gui on a real main window (gui/python_console_host.h): the console dock starts with
// the window's first show, and scripts read the document's mesh, replace it as one undoable
// edit, take a copy of the session and save a screenshot of the view. Part of
// gui_python_console_test (one embedded interpreter per process).
#include <QDockWidget>
#include <QFileInfo>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "main_window.h"
#include "python_console.h"
#include "python_console_module.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

// The Python text of a path, for lines run in the console.
QString PythonString(const QString& text) { return "r'" + text + "'"; }

class FormworkGuiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    window_ = std::make_unique<MainWindow>(nullptr, /*use_settings=*/false);
    window_->ShowMesh(formwork::MakeIcosphere(1.0, 2), dir_.filePath("sphere.off"));
    window_->ResizeViewTo(QSize(240, 180), /*fixed=*/true);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    // The window adds the dock itself, closed: the console starts when it is first shown.
    dock_ = window_->findChild<QDockWidget*>("python_console_dock");
    ASSERT_NE(dock_, nullptr);
    EXPECT_FALSE(dock_->isVisible());
    EXPECT_EQ(dock_->findChild<PythonConsole*>(), nullptr);
    dock_->show();
    QTest::qWait(20);
    console_ = dock_->findChild<PythonConsole*>();
    ASSERT_NE(console_, nullptr);
  }
  QString Run(const QString& line) {
    const int before = console_->Transcript().size();
    console_->RunLine(line);
    return console_->Transcript().mid(before);
  }

  QTemporaryDir dir_;
  std::unique_ptr<MainWindow> window_;
  QDockWidget* dock_ = nullptr;
  PythonConsole* console_ = nullptr;
};

TEST_F(FormworkGuiTest, ScriptsReadTheOpenMesh) {
  const formwork::Mesh& shown = window_->document()->mesh();
  const QString out = Run("m = formwork.gui.mesh(); print(m.num_vertices, m.num_faces, formwork.gui.has_mesh())");
  EXPECT_TRUE(out.endsWith(QString("%1 %2 True\n").arg(shown.num_vertices()).arg(shown.num_faces())))
      << out.toStdString();
  EXPECT_TRUE(Run("print(formwork.gui.source_file())").endsWith(dir_.filePath("sphere.off") + "\n"));
  EXPECT_TRUE(Run("print(formwork.gui.session_file())").endsWith("None\n"));
}

TEST_F(FormworkGuiTest, SetMeshIsOneUndoableEdit) {
  const formwork::Positions before = window_->document()->mesh().positions();
  Run("m = formwork.gui.mesh()");
  const QString out = Run("m.vertices = m.vertices * 2.0; formwork.gui.set_mesh(m)");
  EXPECT_FALSE(out.contains("Traceback")) << out.toStdString();
  const formwork::Positions after = window_->document()->mesh().positions();
  ASSERT_EQ(after.rows(), before.rows());
  EXPECT_EQ(after, before * 2.0);
  EXPECT_TRUE(window_->document()->is_modified());
  window_->document()->undo_stack()->undo();
  EXPECT_EQ(window_->document()->mesh().positions(), before);
  // The session copy carries the result while it is there.
  window_->document()->undo_stack()->redo();
  const QString session = Run("s = formwork.gui.session(); print(s.kind, s.result is not None)");
  EXPECT_TRUE(session.endsWith("mesh True\n")) << session.toStdString();
}

TEST_F(FormworkGuiTest, RefusesAMeshOfOtherConnectivityWithTheEngineError) {
  const formwork::Positions before = window_->document()->mesh().positions();
  const QString out = Run("formwork.gui.set_mesh(formwork.icosphere(1.0, 1))");
  EXPECT_TRUE(out.contains("formwork.gui.set_mesh: the mesh must keep the open document's vertices and faces"))
      << out.toStdString();
  EXPECT_EQ(window_->document()->mesh().positions(), before);
  EXPECT_FALSE(window_->document()->is_modified());
  const QString wrong_type = Run("formwork.gui.set_mesh('not a mesh')");
  EXPECT_TRUE(wrong_type.contains("TypeError: formwork.gui.set_mesh: expected a formwork.Mesh, got str"))
      << wrong_type.toStdString();
  // The console goes on.
  EXPECT_TRUE(Run("print(1 + 1)").endsWith("2\n"));
}

TEST_F(FormworkGuiTest, ScreenshotWritesThePngOfTheView) {
  const QString path = dir_.filePath("view.png");
  const QString out = Run("formwork.gui.refresh(); formwork.gui.screenshot(" + PythonString(path) + ")");
  EXPECT_FALSE(out.contains("Traceback")) << out.toStdString();
  const QImage image(path);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(240, 180));
  EXPECT_NE(image.pixel(120, 90), image.pixel(0, 0));  // the sphere against the background
  const QString bad = Run("formwork.gui.screenshot('/nonexistent_formwork_dir/x.png')");
  EXPECT_TRUE(bad.contains("formwork.Error") || bad.contains("Error: /nonexistent_formwork_dir/x.png"))
      << bad.toStdString();
}

TEST_F(FormworkGuiTest, AfterTheWindowIsGoneScriptsGetAnError) {
  window_.reset();
  EXPECT_EQ(CurrentScriptHost(), nullptr);
  PythonConsole console(ScriptingInterpreter());
  const int before = console.Transcript().size();
  console.RunLine("formwork.gui.mesh()");
  const QString out = console.Transcript().mid(before);
  EXPECT_TRUE(out.contains("formwork.gui.mesh: no document window is attached to the console")) << out.toStdString();
}

}  // namespace
}  // namespace formwork_gui
