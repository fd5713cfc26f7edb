// SPDX-License-Identifier: MIT
// GUI actions echo the formwork.gui line that does the same (gui/python_console_action_echo.h):
// open, a map chosen, a brush stroke, undo, redo and save on a real main window each leave a
// line in the console's history; running those lines in the console on a fresh document gives
// the same document (field values bit for bit, map, session file). View > Echo GUI actions
// turns it off. Part of gui_python_console_test (one embedded interpreter per process).
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "main_window.h"
#include "mesh_view.h"
#include "paint_dock.h"
#include "paint_tool.h"
#include "python_console.h"
#include "python_console_echo.h"
#include "tools/tool_docks.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

class ActionEchoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.isValid());
    sphere_path_ = dir_.filePath("sphere.off");
    other_path_ = dir_.filePath("other.off");
    formwork::WriteMesh(formwork::MakeIcosphere(1.0, 3), sphere_path_.toStdString());
    formwork::WriteMesh(formwork::MakeIcosphere(1.0, 1), other_path_.toStdString());
    window_ = std::make_unique<MainWindow>(nullptr, /*use_settings=*/false);
    window_->ResizeViewTo(QSize(320, 240), /*fixed=*/true);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    auto* dock = window_->findChild<QDockWidget*>("python_console_dock");
    ASSERT_NE(dock, nullptr);
    dock->show();
    QTest::qWait(20);
    console_ = dock->findChild<PythonConsole*>();
    ASSERT_NE(console_, nullptr);
  }

  // The history entries added since `from`.
  QStringList HistorySince(int from) const { return console_->history().mid(from); }

  QTemporaryDir dir_;
  QString sphere_path_, other_path_;
  std::unique_ptr<MainWindow> window_;
  PythonConsole* console_ = nullptr;
};

void SendMove(QWidget* widget, QPoint position) {
  QMouseEvent move(QEvent::MouseMove, position, widget->mapToGlobal(position), Qt::NoButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(widget, &move);
}

TEST_F(ActionEchoTest, EchoedLinesRedoTheActions) {
  WorkbenchDocument* document = window_->document();
  const int start = console_->history().size();

  // File > Open (what the menu, recent files and the command line call).
  ASSERT_TRUE(window_->OpenFile(sphere_path_));
  ASSERT_EQ(HistorySince(start), QStringList{QString("formwork.gui.open(%1)").arg(PythonString(sphere_path_))});

  // The user picks "mean" in the map chooser.
  QComboBox* maps = window_->map_chooser();
  const int mean = maps->findData(QStringLiteral("mean"));
  ASSERT_GE(mean, 0);
  maps->setCurrentIndex(mean);
  Q_EMIT maps->activated(mean);
  ASSERT_EQ(window_->current_map(), "mean");
  EXPECT_EQ(HistorySince(start).last(), "formwork.gui.show_map(\"mean\")");

  // A brush stroke across the middle of the view.
  PaintDock& paint = window_->tool_docks()->paint();
  paint.show();
  paint.paint_action()->trigger();
  MeshView* view = window_->view();
  const QPoint centre(view->width() / 2, view->height() / 2);
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, centre);
  SendMove(view, centre + QPoint(15, 5));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(30, 10));
  const QString stroke = HistorySince(start).last();
  ASSERT_TRUE(stroke.startsWith("formwork.gui.set_field_values(\"adaptive_weights\", {")) << stroke.toStdString();
  const FieldValue painted = document->field("adaptive_weights");
  ASSERT_TRUE(painted.has_value());
  EXPECT_GT((painted->values.array() != 1.0).count(), 0);

  // Edit > Undo, then Edit > Redo, then File > Save As.
  window_->undo_action()->trigger();
  EXPECT_EQ(HistorySince(start).last(), "formwork.gui.undo()");
  window_->redo_action()->trigger();
  EXPECT_EQ(HistorySince(start).last(), "formwork.gui.redo()");
  const QString session_path = dir_.filePath("sphere.session.json");
  ASSERT_TRUE(window_->SaveSessionAs(session_path));
  EXPECT_EQ(HistorySince(start).last(), QString("formwork.gui.save(%1)").arg(PythonString(session_path)));

  const QStringList echoed = HistorySince(start);
  ASSERT_EQ(echoed.size(), 6) << echoed.join("\n").toStdString();
  const Eigen::VectorXd weights = document->field("adaptive_weights")->values;
  const QString map = window_->current_map();
  const int undo_index = document->undo_stack()->index();

  // Another document, then the echoed lines typed into the console.
  ASSERT_TRUE(window_->OpenFile(other_path_));
  ASSERT_EQ(document->source_mesh().num_vertices(), formwork::MakeIcosphere(1.0, 1).num_vertices());
  ASSERT_TRUE(QFile::remove(session_path));
  const int typed_from = console_->history().size();
  for (const QString& line : echoed) {
    console_->RunLine(line);
    EXPECT_FALSE(console_->Transcript().contains("Traceback")) << line.toStdString() << "\n"
                                                               << console_->Transcript().toStdString();
  }
  // Only what was typed joins the history: the lines' own GUI actions do not echo again.
  EXPECT_EQ(HistorySince(typed_from), echoed);
  // The same document: the sphere, the map, the painted values bit for bit, the saved file.
  EXPECT_EQ(QString::fromStdString(document->session().source), sphere_path_);
  EXPECT_EQ(window_->current_map(), map);
  ASSERT_TRUE(document->field("adaptive_weights").has_value());
  EXPECT_EQ(document->field("adaptive_weights")->values, weights);
  EXPECT_EQ(document->session_path(), session_path);
  EXPECT_TRUE(QFile::exists(session_path));
  EXPECT_TRUE(document->undo_stack()->isClean());
  EXPECT_EQ(document->undo_stack()->index(), undo_index);
  // The brush shows the document's field (the main window hands it over).
  EXPECT_EQ(paint.tool().values(), weights);
}

TEST_F(ActionEchoTest, ViewMenuTurnsTheEchoOff) {
  auto* toggle = window_->findChild<QAction*>("echo_actions_action");
  ASSERT_NE(toggle, nullptr);
  ASSERT_TRUE(toggle->isChecked());
  ASSERT_TRUE(window_->OpenFile(sphere_path_));
  const int start = console_->history().size();
  toggle->trigger();
  EXPECT_FALSE(EchoEnabled());
  ASSERT_TRUE(window_->OpenFile(other_path_));
  window_->undo_action()->trigger();
  EXPECT_EQ(HistorySince(start), QStringList());
  toggle->trigger();
  EXPECT_TRUE(EchoEnabled());
  // (The history skips a line equal to its last one, so open another file than the last echo.)
  ASSERT_TRUE(window_->OpenFile(other_path_));
  EXPECT_EQ(HistorySince(start), QStringList{QString("formwork.gui.open(%1)").arg(PythonString(other_path_))});
}

TEST(PythonLiterals, ReadBackAsTheSameValues) {
  EXPECT_EQ(PythonString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
  EXPECT_EQ(PythonFloat(2.0), "2.0");
  EXPECT_EQ(PythonFloat(0.1), "0.1");
  EXPECT_EQ(PythonFloat(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(PythonFloat(-2.5e-7), "-2.5e-07");
}

}  // namespace
}  // namespace formwork_gui
