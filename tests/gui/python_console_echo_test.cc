// SPDX-License-Identifier: MIT
// GUI actions echo the formwork.gui line that does the same (gui/python_console_action_echo.h):
// open, a map chosen, a brush stroke, undo, redo and save on a real main window each leave a
// line in the console's history; running those lines in the console on a fresh document gives
// the same document (field values bit for bit, map, session file). View > Echo GUI actions
// turns it off. Part of gui_python_console_test (one embedded interpreter per process).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QListWidget>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QCheckBox>
#include <QDockWidget>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include "constraint_dock.h"
#include "constraint_solver.h"
#include "formwork/generators.h"
#include "formwork/image.h"
#include "formwork/mesh_io.h"
#include "image_mode_dock.h"
#include "image_view.h"
#include "main_window.h"
#include "paint_brush.h"
#include "paneling_dock.h"
#include "paneling_threshold_brush.h"
#include "strip_design.h"
#include "tools/curve_tool.h"
#include "tools/handle_tool.h"
#include "tools/selection_tool.h"
#include "tools/view_picking.h"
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
  QStringList ExpectEchoRedoes(const std::function<void()>& action, const std::string& what);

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

// What an echoed line must reproduce: the setup, the fields and the result of the document
// (the report without its timings, the one part two equal solves differ in).
nlohmann::json WithoutSeconds(nlohmann::json json) {
  if (json.is_object()) {
    for (auto it = json.begin(); it != json.end();) {
      const std::string& key = it.key();
      if (key.size() >= 7 && key.compare(key.size() - 7, 7, "seconds") == 0) {
        it = json.erase(it);
      } else {
        *it = WithoutSeconds(*it);
        ++it;
      }
    }
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutSeconds(value);
  }
  return json;
}

struct DocumentState {
  nlohmann::json setup;
  std::map<std::string, Eigen::VectorXd> fields;
  std::optional<formwork::Positions> positions;
  nlohmann::json report;
};

DocumentState StateOf(const WorkbenchDocument& document) {
  DocumentState state;
  state.setup = document.session().setup;
  for (const auto& [name, field] : document.session().fields) state.fields[name] = field.values;
  if (document.session().result) {
    state.positions = document.session().result->positions;
    state.report = WithoutSeconds(document.session().result->report);
  }
  return state;
}

void ExpectSameState(const DocumentState& expected, const DocumentState& actual, const std::string& what) {
  EXPECT_EQ(actual.setup, expected.setup) << what << "\nexpected " << expected.setup.dump() << "\nactual   "
                                          << actual.setup.dump();
  ASSERT_EQ(actual.fields.size(), expected.fields.size()) << what;
  for (const auto& [name, values] : expected.fields) {
    ASSERT_EQ(actual.fields.count(name), 1u) << what << ": field " << name;
    EXPECT_EQ(actual.fields.at(name), values) << what << ": field " << name;
  }
  ASSERT_EQ(actual.positions.has_value(), expected.positions.has_value()) << what;
  if (expected.positions) {
    ASSERT_EQ(actual.positions->rows(), expected.positions->rows()) << what;
    EXPECT_EQ(*actual.positions, *expected.positions) << what << ": result positions differ by up to "
                                                      << (*actual.positions - *expected.positions).cwiseAbs().maxCoeff();
    EXPECT_EQ(actual.report, expected.report) << what;
  }
}

// The pattern of issue 9's item 7: a GUI action, the lines it echoed, undo of everything the
// action did, the lines run in the console: the document must be as the action left it, with as
// many undo steps. Returns the lines.
QStringList ActionEchoTest::ExpectEchoRedoes(const std::function<void()>& action, const std::string& what) {
  WorkbenchDocument* document = window_->document();
  QUndoStack* undo = document->undo_stack();
  const int start = console_->history().size();
  const int index_before = undo->index();
  action();
  const QStringList lines = HistorySince(start);
  EXPECT_FALSE(lines.isEmpty()) << what << ": nothing echoed";
  const DocumentState after = StateOf(*document);
  const int index_after = undo->index();
  EXPECT_GT(index_after, index_before) << what << ": no undo step";
  while (undo->index() > index_before) undo->undo();
  const int transcript = console_->Transcript().size();
  for (const QString& line : lines) console_->RunLine(line);
  const QString output = console_->Transcript().mid(transcript);
  EXPECT_FALSE(output.contains("Traceback")) << what << ":\n" << output.toStdString();
  ExpectSameState(after, StateOf(*document), what + " (lines: " + lines.join(" | ").left(400).toStdString() + ")");
  EXPECT_EQ(undo->index(), index_after) << what;
  return lines;
}

// Waits for the constraint dock's solve started by `action` to finish and land in the document.
void RunAndWaitForSolve(ConstraintDock& dock, const std::function<void()>& action) {
  QSignalSpy finished(&dock, &ConstraintDock::SolveFinished);
  action();
  ASSERT_TRUE(finished.wait(120000) || !finished.isEmpty()) << "the solve did not finish: " << dock.status().text().toStdString();
}

// Every edit of the constraint dock and each of its solves (Solve, the factor slider's live
// re-solve, a handle drag) echoes formwork.gui lines that, run after undoing the edit, give the
// same document: the setup the dock lists and the same result bit for bit.
TEST_F(ActionEchoTest, ConstraintDockEditsAndSolvesEchoLinesThatRedoThem) {
  ASSERT_TRUE(window_->OpenFile(sphere_path_));
  WorkbenchDocument* document = window_->document();
  ConstraintDock& dock = window_->tool_docks()->constraints();
  dock.show();
  dock.max_iterations().setValue(4);

  QStringList lines = ExpectEchoRedoes(
      [&] {
        dock.curve_tool().Begin({0, 40, 120});
        dock.curve_tool().Finish();
      },
      "a curve");
  ASSERT_EQ(lines.size(), 1);
  EXPECT_TRUE(lines[0].startsWith("formwork.gui.set_setup({")) << lines[0].toStdString();
  ASSERT_EQ(dock.constraints().size(), 1);
  EXPECT_EQ(document->session().setup["constraints"][0]["path"]["vertices"], nlohmann::json::array({0, 40, 120}));
  // The dock follows the document both ways: its list is the setup.
  EXPECT_EQ(dock.SetupJson(), document->session().setup);

  dock.SelectRow(0);
  ExpectEchoRedoes([&] { dock.table().item(0, ConstraintDock::kValue)->setText("0.8"); }, "the value cell");
  EXPECT_EQ(document->session().setup["constraints"][0]["factor"], 0.8);
  ExpectEchoRedoes([&] { dock.table().item(0, ConstraintDock::kWeight)->setText("20"); }, "the weight cell");
  ExpectEchoRedoes(
      [&] {
        dock.selection_tool().SetSelected({300, 301, 302, 303, 304, 305, 306, 307, 308, 309, 310});
        dock.FixSelection();
      },
      "Fix");
  ASSERT_TRUE(document->session().setup.contains("fixed"));

  dock.SelectRow(0);
  lines = ExpectEchoRedoes([&] { RunAndWaitForSolve(dock, [&] { dock.Solve(); }); }, "Solve");
  EXPECT_EQ(lines.last(), "formwork.gui.solve()");
  ASSERT_TRUE(document->session().result.has_value());
  EXPECT_EQ(dock.result()->positions, document->session().result->positions);

  // The factor slider: the live re-solve from the last result, one undo step for the move and
  // one for its result.
  dock.SelectRow(0);
  ASSERT_TRUE(dock.factor_slider().isEnabled());
  lines = ExpectEchoRedoes([&] { RunAndWaitForSolve(dock, [&] { dock.factor_slider().setValue(70); }); },
                           "the factor slider");
  ASSERT_EQ(lines.size(), 2) << lines.join("\n").toStdString();
  EXPECT_TRUE(lines[0].contains("\"factor\": 0.7")) << lines[0].toStdString();
  EXPECT_EQ(lines[1], "formwork.gui.solve(from_last_result=True)");
  // The comparison can tell solves apart: the same setup solved from the input (Solve's line
  // instead of the live one) ends elsewhere after these few iterations.
  {
    const formwork::Positions live = document->session().result->positions;
    document->undo_stack()->undo();
    console_->RunLine("formwork.gui.solve()");
    ASSERT_TRUE(document->session().result.has_value());
    const double apart = (document->session().result->positions - live).cwiseAbs().maxCoeff();
    std::printf("factor 0.7 solved from the input instead of the last result: positions differ by up to %.3g\n", apart);
    EXPECT_GT(apart, 1e-6);
    document->undo_stack()->undo();
    console_->RunLine("formwork.gui.solve(from_last_result=True)");  // the live result again
    EXPECT_EQ(document->session().result->positions, live);
  }

  // A handle made from a selection and dragged: a live solve from the last result on release.
  ExpectEchoRedoes(
      [&] {
        dock.selection_tool().SetSelected({500, 501, 502});
        dock.HandleFromSelection();
      },
      "Handle");
  const int handle_row = dock.constraints().size() - 1;
  ASSERT_EQ(dock.constraints().at(handle_row).type, "position");
  dock.SelectRow(handle_row);
  lines = ExpectEchoRedoes(
      [&] {
        RunAndWaitForSolve(dock, [&] {
          Q_EMIT dock.handle_tool().DragStarted();
          Q_EMIT dock.handle_tool().Dragged(Eigen::Vector3d(0.02, 0.0, 0.0));
          Q_EMIT dock.handle_tool().DragFinished(Eigen::Vector3d(0.05, 0.01, 0.0));
        });
      },
      "a handle drag");
  EXPECT_EQ(lines.last(), "formwork.gui.solve(from_last_result=True)");
  EXPECT_EQ(document->session().setup["constraints"][handle_row]["translate"], nlohmann::json::array({0.05, 0.01, 0.0}));

  // The type column, the target mode, and Delete.
  dock.SelectRow(0);
  ExpectEchoRedoes(
      [&] { qobject_cast<QComboBox*>(dock.table().cellWidget(0, ConstraintDock::kType))->setCurrentText("path_curvature"); },
      "the type column");
  EXPECT_EQ(document->session().setup["constraints"][0]["type"], "path_curvature");
  dock.SelectRow(handle_row);
  ExpectEchoRedoes([&] { dock.DeleteSelected(); }, "Delete");
  EXPECT_EQ(document->session().setup["constraints"].size(), 1u);

  // formwork.gui.setup() is the list; a setup set from the console is what the dock lists.
  console_->RunLine("s = formwork.gui.setup(); s['constraints'][0]['target'] = 0.25; formwork.gui.set_setup(s)");
  EXPECT_EQ(dock.constraints().at(0).value, 0.25);
  EXPECT_EQ(dock.SetupJson(), document->session().setup);
  // A bad setup is the engine's one line, and no edit.
  const int steps = document->undo_stack()->index();
  const int transcript = console_->Transcript().size();
  console_->RunLine("formwork.gui.add_constraint({'type': 'length', 'path': {'vertices': [0, 99999]}, 'factor': 1})");
  const QString refused = console_->Transcript().mid(transcript);
  EXPECT_TRUE(refused.contains("Error: formwork.gui.set_setup")) << refused.toStdString();
  EXPECT_TRUE(refused.contains("constraints[1]")) << refused.toStdString();
  EXPECT_EQ(document->undo_stack()->index(), steps);
}

// The image mode's edits (a straight line and a pin clicked on the photo, the factor of a
// polygon, a salience stroke) and its Deform echo lines that redo them.
TEST_F(ActionEchoTest, ImageModeEditsAndDeformEchoLinesThatRedoThem) {
  formwork::Image photo;
  photo.width = 96;
  photo.height = 64;
  photo.channels = 3;
  photo.pixels.resize(static_cast<size_t>(photo.width) * photo.height * 3);
  for (size_t i = 0; i < photo.pixels.size(); ++i) photo.pixels[i] = static_cast<std::uint8_t>((i * 37) % 251);
  const QString photo_path = dir_.filePath("photo.png");
  formwork::WriteImage(photo, photo_path.toStdString());
  ASSERT_TRUE(window_->OpenFile(photo_path));
  auto* dock = window_->findChild<ImageModeDock*>();
  ASSERT_NE(dock, nullptr);
  ASSERT_TRUE(dock->active());
  auto* dock_widget = qobject_cast<QDockWidget*>(dock->parentWidget());
  dock_widget->setFloating(true);
  dock->view().setFixedSize(480, 320);
  dock_widget->adjustSize();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(dock_widget));
  QTest::qWait(50);
  dock->view().FitCamera();
  ImageView& view = dock->view();
  const auto pixel = [&](double x, double y) {
    formwork::Positions point(1, 3);
    point << x, y, 0.0;
    const ProjectedVertices projected = ProjectToWidget(view, point);
    return QPoint(static_cast<int>(std::lround(projected.xy(0, 0))), static_cast<int>(std::lround(projected.xy(0, 1))));
  };
  const auto click = [&](double x, double y) {
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, pixel(x, y));
    QTest::qWait(300);  // not a double click
  };

  QStringList lines = ExpectEchoRedoes(
      [&] {
        dock->tool_action(ImageModeDock::Tool::kStraight)->trigger();
        click(15, 20);
        click(48, 30);
        click(80, 20);
        QTest::keyClick(&view, Qt::Key_Return);
      },
      "a straight line");
  EXPECT_TRUE(lines[0].startsWith("formwork.gui.set_setup({\"constraints\": [{")) << lines[0].toStdString();
  ExpectEchoRedoes(
      [&] {
        dock->tool_action(ImageModeDock::Tool::kPin)->trigger();
        click(48, 55);
      },
      "a pin");
  ExpectEchoRedoes(
      [&] {
        dock->tool_action(ImageModeDock::Tool::kPolygon)->trigger();
        click(10, 40);
        click(30, 40);
        click(30, 58);
        QTest::keyClick(&view, Qt::Key_Return);
      },
      "a polygon");
  dock->list().setCurrentRow(2);
  ExpectEchoRedoes([&] { dock->factor().setValue(1.25); }, "the factor of the selected polygon");
  EXPECT_EQ(window_->document()->session().setup["constraints"][2]["factor"], 1.25);
  lines = ExpectEchoRedoes(
      [&] {
        dock->tool_action(ImageModeDock::Tool::kSalience)->trigger();
        dock->brush().radius = 40.0;
        QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, pixel(40, 30));
        SendMove(&view, pixel(50, 32));
        QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, pixel(55, 34));
      },
      "a salience stroke");
  EXPECT_TRUE(lines[0].startsWith("formwork.gui.set_field_values(\"salience\", {")) << lines[0].toStdString();
  lines = ExpectEchoRedoes(
      [&] {
        QSignalSpy finished(dock, &ImageModeDock::deformFinished);
        dock->Deform();
        ASSERT_TRUE(finished.wait(120000) || !finished.isEmpty());
      },
      "Deform");
  EXPECT_EQ(lines, QStringList{"formwork.gui.solve()"});
  ASSERT_TRUE(window_->document()->session().result.has_value());
}

// A paneling run with painted kink thresholds: the stroke echoes its values (with the design's
// threshold as the blank), the run formwork.gui.solve on the session, which reads that field.
TEST_F(ActionEchoTest, PanelingStrokeAndRunEchoLinesThatRedoThem) {
  const std::string design = testing::WriteStripDesign(dir_.path());
  ASSERT_TRUE(window_->OpenFile(QString::fromStdString(design)));
  auto* panel = window_->findChild<PanelingPanel*>();
  ASSERT_NE(panel, nullptr);
  auto* panel_dock = qobject_cast<QDockWidget*>(panel->parentWidget());
  ASSERT_NE(panel_dock, nullptr);
  panel_dock->show();
  MeshView& view = *window_->view();
  view.ResetView();
  panel->paint_toggle()->setChecked(true);
  ThresholdBrush& brush = panel->brush();
  ASSERT_EQ(brush.unpainted_value(), 3.0);
  const QPoint centre(view.width() / 2 + 30, view.height() / 2);
  QStringList lines = ExpectEchoRedoes(
      [&] {
        QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, centre);
        QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, centre);
      },
      "a kink threshold stroke");
  ASSERT_EQ(lines.size(), 1);
  EXPECT_TRUE(lines[0].startsWith("formwork.gui.set_field_values(\"kink_threshold_deg\", {")) << lines[0].toStdString();
  EXPECT_TRUE(lines[0].endsWith(", blank=3.0)")) << lines[0].toStdString();
  panel->paint_toggle()->setChecked(false);

  panel->mode_combo()->setCurrentIndex(1);  // single-discrete: runs repeat bit for bit
  panel->threads()->setValue(2);
  lines = ExpectEchoRedoes(
      [&] {
        QSignalSpy finished(panel, &PanelingPanel::RunFinished);
        ASSERT_TRUE(panel->Run());
        ASSERT_TRUE(finished.wait(120000) || !finished.isEmpty());
      },
      "a paneling run");
  EXPECT_EQ(lines, QStringList{"formwork.gui.solve(mode=\"single-discrete\", threads=2)"});
  const nlohmann::json& report = window_->document()->session().result->report;
  EXPECT_EQ(report.at("sample_thresholds").at("kink_deg").at("source"), "field");
}

TEST(PythonLiterals, ReadBackAsTheSameValues) {
  EXPECT_EQ(PythonString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
  EXPECT_EQ(PythonFloat(2.0), "2.0");
  EXPECT_EQ(PythonFloat(0.1), "0.1");
  EXPECT_EQ(PythonFloat(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(PythonFloat(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(PythonLiteral(nlohmann::json::parse(R"({"a": [1, 2.5, true, null], "b\"": {"c": false}, "d": "x"})")),
            "{\"a\": [1, 2.5, True, None], \"b\\\"\": {\"c\": False}, \"d\": \"x\"}");
  EXPECT_EQ(SetFieldValuesLine("kink_threshold_deg", Eigen::Vector3d(3.0, 4.5, 3.0), {1}, 3.0),
            "formwork.gui.set_field_values(\"kink_threshold_deg\", {1: 4.5}, blank=3.0)");
}

}  // namespace
}  // namespace formwork_gui
