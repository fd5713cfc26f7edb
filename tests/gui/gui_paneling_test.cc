// SPDX-License-Identifier: MIT
// The paneling view of the workbench on a small design written here: an 8 x 4 m strip that is
// flat on one half and bent on the other (z = 0.08 x^2 for x > 0), 4 x 2 panels, so a run
// gives planes and cylinders. The run goes through the dock and its signals as a user's would;
// the checks read what VTK draws (the panel actor's cell colours) and what the document holds
// (the session's report and fields), so they fail if the view or the undo step is wrong.
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QStringList>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include "formwork/error.h"
#include "formwork/paneling_output.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "main_window.h"
#include "strip_design.h"
#include "mesh_view.h"
#include "paint_brush.h"
#include "paneling_dock.h"
#include "paneling_ground_paths.h"
#include "paneling_histogram.h"
#include "paneling_threshold_brush.h"
#include "paneling_thresholds.h"
#include "paneling_view.h"
#include "python_console_echo.h"
#include "screenshot.h"
#include "tools/view_picking.h"
#include "workbench_document.h"
#include "workbench_settings.h"

namespace formwork_gui {
namespace {

const QSize kShotSize(640, 480);
constexpr int kRunTimeoutMs = 120000;

std::string ShotPath(const std::string& name) { return std::string(FORMWORK_GUI_PANELING_SHOT_DIR) + "/" + name; }

struct Bench {
  QTemporaryDir folder;
  MainWindow window{nullptr, /*use_settings=*/false};
  PanelingPanel* panel = nullptr;
  std::string design;

  Bench() {
    window.ResizeViewTo(kShotSize, /*fixed=*/true);
    window.show();
    design = testing::WriteStripDesign(folder.path());
    panel = window.findChild<PanelingPanel*>();
  }
  WorkbenchDocument& document() { return *window.document(); }
  const nlohmann::json& report() { return document().session().result->report; }

  // Runs through the dock and waits for its signal; false if it failed or timed out.
  bool RunAndWait() {
    QSignalSpy finished(panel, &PanelingPanel::RunFinished);
    QSignalSpy failed(panel, &PanelingPanel::RunFailed);
    QTest::mouseClick(panel->run_button(), Qt::LeftButton);
    if (!finished.wait(kRunTimeoutMs) && finished.isEmpty()) {
      ADD_FAILURE() << "the run did not finish: " << (failed.isEmpty() ? std::string("timeout")
                                                                         : failed.front().front().toString().toStdString());
      return false;
    }
    return true;
  }
};

// A report without its timings, the only part two runs of one session may differ in.
nlohmann::json WithoutSeconds(nlohmann::json json) {
  if (json.is_object()) {
    json.erase("seconds");
    for (auto& [key, value] : json.items()) value = WithoutSeconds(value);
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutSeconds(value);
  }
  return json;
}

std::set<std::tuple<int, int, int>> CellColours(vtkPolyData* data) {
  std::set<std::tuple<int, int, int>> colours;
  auto* array = vtkUnsignedCharArray::SafeDownCast(data->GetCellData()->GetArray(0));
  if (array == nullptr) return colours;
  for (vtkIdType c = 0; c < array->GetNumberOfTuples(); ++c) {
    colours.emplace(array->GetValue(3 * c), array->GetValue(3 * c + 1), array->GetValue(3 * c + 2));
  }
  return colours;
}

TEST(PanelingView, RunShowsPanelTypesMoldsSamplesAndUndoRemovesIt) {
  Bench bench;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&bench.window));
  ASSERT_NE(bench.panel, nullptr);
  ASSERT_TRUE(bench.window.OpenFile(QString::fromStdString(bench.design)));
  EXPECT_TRUE(bench.panel->isEnabled());
  const int undo_before = bench.document().undo_stack()->count();
  QStringList echoed;
  const int listener = 0;
  ListenToEchoedCommands(&listener, [&echoed](const QString& line) { echoed << line; });
  ASSERT_TRUE(bench.RunAndWait());
  StopListeningToEchoedCommands(&listener);
  // The console's equivalent of the run: formwork.gui.solve on the session, as Run does it.
  EXPECT_TRUE(echoed.contains(QStringLiteral("formwork.gui.solve(mode=\"full\", threads=2)")))
      << echoed.join('|').toStdString();
  ASSERT_TRUE(bench.document().session().result.has_value());
  const nlohmann::json report = bench.report();
  const int panels = report.at("panels").get<int>();
  EXPECT_EQ(panels, 8);
  EXPECT_EQ(bench.document().undo_stack()->count(), undo_before + 1);  // one step

  // Panel types: one cell per panel, one colour per type that made panels, each the type's.
  PanelingOverlay& overlay = bench.panel->overlay();
  ASSERT_TRUE(overlay.showing_panels());
  vtkPolyData* cells = overlay.panel_poly_data();
  EXPECT_EQ(cells->GetNumberOfPolys(), panels);
  int types_used = 0;
  for (const auto& [type, count] : report.at("by_type").items()) types_used += count.at("panels").get<int>() > 0;
  EXPECT_GE(types_used, 2) << report.at("by_type").dump();
  EXPECT_EQ(static_cast<int>(CellColours(cells).size()), types_used);
  auto* colours = vtkUnsignedCharArray::SafeDownCast(cells->GetCellData()->GetArray(0));
  ASSERT_NE(colours, nullptr);
  for (int i = 0; i < panels; ++i) {
    const Eigen::Vector3d expected = formwork::PanelTypeColour(report["panel_results"][i]["type"]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(colours->GetValue(3 * i + k), std::lround(255 * expected[k])) << "panel " << i;
  }
  EXPECT_EQ(overlay.legend()->GetNumberOfEntries(), types_used);
  EXPECT_FALSE(bench.window.view()->actor()->GetVisibility());  // the panels replace the surface

  // Mold reuse: the bars add up to the panels, most reused first.
  const std::vector<MoldReuseChart::Bar>& bars = bench.panel->histogram()->bars();
  int sum = 0;
  for (size_t b = 0; b < bars.size(); ++b) {
    sum += bars[b].panels;
    if (b > 0) EXPECT_GE(bars[b - 1].panels, bars[b].panels);
  }
  EXPECT_EQ(sum, panels);
  EXPECT_EQ(static_cast<int>(bars.size()), report.at("molds").get<int>());
  ASSERT_NO_THROW(SaveScreenshot(*bench.window.view(), QString::fromStdString(ShotPath("paneling_types.png"))));

  // By mold: one colour per mold.
  bench.panel->SetColourBy(PanelingPanel::ColourBy::kMold);
  EXPECT_EQ(static_cast<int>(CellColours(overlay.panel_poly_data()).size()), report.at("molds").get<int>());

  // Samples coloured by their kink, one point per curve-network sample.
  bench.panel->SetSampleMap(PanelingPanel::SampleMap::kKink);
  ASSERT_TRUE(overlay.showing_samples());
  EXPECT_EQ(overlay.num_samples(), report.at("samples").get<int>());
  const FieldValue kink = bench.document().field(kSampleKinkField);
  ASSERT_TRUE(kink.has_value());
  EXPECT_EQ(kink->domain, "sample");
  EXPECT_EQ(kink->values.size(), report.at("samples").get<int>());
  EXPECT_NEAR(kink->values.maxCoeff(), report.at("max_kink_deg").get<double>(), 1e-9);
  ASSERT_NO_THROW(SaveScreenshot(*bench.window.view(), QString::fromStdString(ShotPath("paneling_kink.png"))));

  // Save writes the result and the sample fields.
  const QString session_path = bench.folder.filePath("strip.session.json");
  ASSERT_TRUE(bench.window.SaveSessionAs(session_path));
  const formwork::Session saved = formwork::ReadSession(session_path.toStdString());
  ASSERT_TRUE(saved.result.has_value());
  EXPECT_EQ(saved.result->report.at("panels"), report.at("panels"));
  EXPECT_EQ(saved.setup.at("mode"), "full");
  EXPECT_EQ(saved.fields.count(kSampleDivergenceField), 1u);
  {
    // Reopened, the saved session shows the same panels, histogram and sample maps; it cannot
    // export as it is (the session holds the report, not the panels' geometry).
    MainWindow reopened(nullptr, /*use_settings=*/false);
    reopened.ResizeViewTo(kShotSize, /*fixed=*/true);
    reopened.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&reopened));
    ASSERT_TRUE(reopened.OpenFile(session_path));
    auto* panel = reopened.findChild<PanelingPanel*>();
    ASSERT_NE(panel, nullptr);
    QTRY_VERIFY(panel->overlay().showing_panels());
    EXPECT_FALSE(reopened.view()->actor()->GetVisibility());
    EXPECT_EQ(panel->overlay().panel_poly_data()->GetNumberOfPolys(), panels);
    EXPECT_EQ(static_cast<int>(CellColours(panel->overlay().panel_poly_data()).size()), types_used);
    EXPECT_EQ(panel->histogram()->bars().size(), bars.size());
    panel->SetSampleMap(PanelingPanel::SampleMap::kDivergence);
    EXPECT_TRUE(panel->overlay().showing_samples());
    EXPECT_EQ(panel->mode_combo()->currentText(), "full");
    const QString reopened_out = bench.folder.filePath("reopened_out");
    try {
      panel->ExportTo(reopened_out, false);
      ADD_FAILURE() << "a reopened result exported without its geometry";
    } catch (const formwork::Error& e) {
      EXPECT_NE(std::string(e.what()).find("run the paneling again to export"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(QFileInfo::exists(reopened_out));
    EXPECT_FALSE(panel->can_export_directly());

    // Export of a reopened session runs it again (one undo step), then writes that run.
    QUndoStack* undo = reopened.document()->undo_stack();
    const int steps = undo->count();
    const nlohmann::json stored = reopened.document()->session().result->report;
    QSignalSpy exported(panel, &PanelingPanel::ExportFinished);
    QSignalSpy export_failed(panel, &PanelingPanel::ExportFailed);
    ASSERT_TRUE(panel->RunAndExport(reopened_out, false));
    ASSERT_TRUE(exported.wait(kRunTimeoutMs) || !exported.isEmpty())
        << (export_failed.isEmpty() ? std::string("timeout") : export_failed.front().front().toString().toStdString());
    EXPECT_TRUE(export_failed.isEmpty());
    EXPECT_EQ(exported.front().front().toString(), reopened_out);
    EXPECT_EQ(undo->count(), steps + 1);
    EXPECT_TRUE(panel->can_export_directly());
    const nlohmann::json rerun = reopened.document()->session().result->report;
    EXPECT_EQ(rerun.at("mode"), "full");
    EXPECT_EQ(rerun.at("panels"), report.at("panels"));
    for (const char* file : {"report.json", "panels.obj", "panels.mtl", "samples.csv"}) {
      EXPECT_TRUE(QFileInfo(QDir(reopened_out).filePath(file)).size() > 0) << file;
    }
    nlohmann::json written;
    std::ifstream(QDir(reopened_out).filePath("report.json").toStdString()) >> written;
    EXPECT_EQ(written.at("panel_results"), rerun.at("panel_results"));
    EXPECT_EQ(written.at("cost"), rerun.at("cost"));
    // One group per panel in the OBJ, one row per sample (and a header) in the CSV.
    std::ifstream obj(QDir(reopened_out).filePath("panels.obj").toStdString());
    int groups = 0;
    for (std::string line; std::getline(obj, line);) groups += line.rfind("g panel_", 0) == 0;
    EXPECT_EQ(groups, panels);
    std::ifstream csv(QDir(reopened_out).filePath("samples.csv").toStdString());
    int rows = 0;
    for (std::string line; std::getline(csv, line);) rows += !line.empty();
    EXPECT_EQ(rows, report.at("samples").get<int>() + 1);
    // Undo gives back the reopened result exactly.
    undo->undo();
    EXPECT_EQ(reopened.document()->session().result->report, stored);
    EXPECT_FALSE(panel->can_export_directly());
  }

  // Export: the engine's output folder.
  const QString out = bench.folder.filePath("out");
  ASSERT_NO_THROW(bench.panel->ExportTo(out, false));
  for (const char* file : {"report.json", "panels.obj", "panels.mtl", "samples.csv"}) {
    EXPECT_TRUE(QFileInfo(QDir(out).filePath(file)).size() > 0) << file;
  }
  nlohmann::json exported;
  std::ifstream(QDir(out).filePath("report.json").toStdString()) >> exported;
  EXPECT_EQ(exported.at("panels"), report.at("panels"));
  EXPECT_EQ(exported.at("cost"), report.at("cost"));
  EXPECT_THROW(bench.panel->ExportTo(out, false), formwork::Error);  // no silent overwrite

  // Undo removes the result and everything shown of it; redo brings it back.
  bench.document().undo_stack()->undo();
  EXPECT_FALSE(bench.document().session().result.has_value());
  EXPECT_FALSE(bench.document().field(kSampleKinkField).has_value());
  EXPECT_FALSE(overlay.showing_panels());
  EXPECT_FALSE(overlay.showing_samples());
  EXPECT_TRUE(bench.panel->histogram()->bars().empty());
  EXPECT_TRUE(bench.window.view()->actor()->GetVisibility());
  bench.document().undo_stack()->redo();
  ASSERT_TRUE(bench.document().session().result.has_value());
  EXPECT_EQ(bench.report(), report);
  EXPECT_TRUE(overlay.showing_panels());
}

TEST(PanelingView, CancelRightAfterStartKeepsThePreviousResult) {
  Bench bench;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&bench.window));
  ASSERT_TRUE(bench.window.OpenFile(QString::fromStdString(bench.design)));
  bench.panel->mode_combo()->setCurrentIndex(2);  // greedy: the quickest previous result
  ASSERT_TRUE(bench.RunAndWait());
  const nlohmann::json previous = bench.report();
  EXPECT_EQ(previous.at("mode"), "greedy");
  const int steps = bench.document().undo_stack()->count();

  bench.panel->mode_combo()->setCurrentIndex(0);
  QSignalSpy cancelled(bench.panel, &PanelingPanel::RunCancelled);
  QSignalSpy finished(bench.panel, &PanelingPanel::RunFinished);
  ASSERT_TRUE(bench.panel->Run());
  EXPECT_FALSE(bench.panel->run_button()->isEnabled());
  EXPECT_TRUE(bench.panel->cancel_button()->isEnabled());
  QTest::mouseClick(bench.panel->cancel_button(), Qt::LeftButton);
  ASSERT_TRUE(cancelled.wait(kRunTimeoutMs) || !cancelled.isEmpty());
  EXPECT_TRUE(finished.isEmpty());
  EXPECT_EQ(bench.report(), previous);
  EXPECT_EQ(bench.document().undo_stack()->count(), steps);
  EXPECT_TRUE(bench.panel->run_button()->isEnabled());
  EXPECT_FALSE(bench.panel->cancel_button()->isEnabled());
  EXPECT_TRUE(bench.panel->overlay().showing_panels());
  // The window still works: a second run after the cancel finishes.
  bench.panel->mode_combo()->setCurrentIndex(1);
  ASSERT_TRUE(bench.RunAndWait());
  EXPECT_EQ(bench.report().at("mode"), "single-discrete");
}

TEST(PanelingView, ABrokenDesignIsOneLineAndNoRun) {
  Bench bench;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&bench.window));
  ASSERT_TRUE(bench.window.OpenFile(QString::fromStdString(bench.design)));
  // The design changes on disk after it was opened: the run reads it again and refuses it.
  std::ofstream(bench.design) << R"({"reference": "strip_reference.obj", "layout": "strip_layout.obj",
    "thresholds": {"kink_deg": 0}})";
  QSignalSpy failed(bench.panel, &PanelingPanel::RunFailed);
  EXPECT_FALSE(bench.panel->Run());
  ASSERT_EQ(failed.size(), 1);
  const QString message = failed.front().front().toString();
  EXPECT_TRUE(message.contains("strip.json")) << message.toStdString();
  EXPECT_TRUE(message.contains("thresholds.kink_deg")) << message.toStdString();
  EXPECT_FALSE(message.contains('\n'));
  EXPECT_EQ(bench.panel->step_label()->text(), message);
  EXPECT_TRUE(bench.panel->run_button()->isEnabled());
  EXPECT_FALSE(bench.document().session().result.has_value());
  EXPECT_EQ(bench.document().undo_stack()->count(), 0);
}

TEST(PanelingView, KinkThresholdStrokeChangesOnlyTheVerticesUnderTheBrush) {
  Bench bench;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&bench.window));
  ASSERT_TRUE(bench.window.OpenFile(QString::fromStdString(bench.design)));
  MeshView& view = *bench.window.view();
  bench.panel->paint_toggle()->setChecked(true);
  ThresholdBrush& brush = bench.panel->brush();
  EXPECT_DOUBLE_EQ(brush.unpainted_value(), 3.0);  // the design's global kink threshold
  const formwork::Mesh& mesh = bench.document().mesh();
  view.Redraw();
  const ProjectedVertices projected = ProjectToWidget(view, mesh.positions());
  const QPoint centre(view.width() / 2 + 40, view.height() / 2);
  const std::optional<int> seed = PickVertex(view, mesh, centre);
  ASSERT_TRUE(seed.has_value());
  const std::vector<int> expected =
      VerticesUnderBrush(mesh, projected, *seed, centre, brush.settings().radius);
  ASSERT_GT(expected.size(), 3u);
  ASSERT_LT(expected.size(), static_cast<size_t>(mesh.num_vertices()) / 2);

  QSignalSpy strokes(&brush, &ThresholdBrush::StrokeFinished);
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, centre);
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, centre);
  ASSERT_EQ(strokes.size(), 1);
  const FieldValue field = bench.document().field(kKinkThresholdField);
  ASSERT_TRUE(field.has_value());
  ASSERT_EQ(field->values.size(), mesh.num_vertices());
  std::vector<int> changed;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (field->values[v] != 3.0) changed.push_back(v);
  }
  EXPECT_EQ(changed, expected);
  for (int v : expected) {
    EXPECT_GT(field->values[v], 3.0);
    EXPECT_LE(field->values[v], 3.0 + brush.settings().amount);
  }
  EXPECT_EQ(bench.window.current_map(), QStringLiteral("field:kink_threshold_deg"));

  // The run holds the samples to the painted field. (single-discrete: a mode whose runs repeat
  // bit for bit, so a second run of the saved session can be compared with this one whole.)
  bench.panel->mode_combo()->setCurrentIndex(1);
  const formwork::PanelingDesign design = formwork::PanelingSessionDesign(bench.document().session(), "session");
  EXPECT_EQ(design.adaptive.kink.source, formwork::ThresholdSource::kField);
  ASSERT_TRUE(bench.RunAndWait());
  EXPECT_EQ(bench.report().at("sample_thresholds").at("kink_deg").at("source"), "field");
  EXPECT_GT(bench.report().at("sample_thresholds").at("kink_deg").at("max").get<double>(), 3.0);
  ASSERT_NO_THROW(SaveScreenshot(view, QString::fromStdString(ShotPath("paneling_painted.png"))));

  // Saved and solved as a script would (formwork.Session.solve): the report the GUI stored,
  // and not the one of the same session without the painted field.
  const QString saved = bench.folder.filePath(QStringLiteral("painted.session.json"));
  ASSERT_NO_THROW(bench.document().SaveAs(saved));
  formwork::Session reread = formwork::ReadSession(saved.toStdString());
  formwork::SessionSolveOptions options;
  options.where = saved.toStdString();
  options.num_threads = bench.panel->threads()->value();
  const nlohmann::json solved = formwork::SolveSession(reread, formwork::GlobalPluginRegistry(), options).report;
  EXPECT_EQ(WithoutSeconds(solved), WithoutSeconds(bench.report()));
  reread.fields.erase(kKinkThresholdField);
  const nlohmann::json plain = formwork::SolveSession(reread, formwork::GlobalPluginRegistry(), options).report;
  EXPECT_EQ(plain.at("sample_thresholds").at("kink_deg").at("source"), "global");
  EXPECT_NE(plain.at("sample_thresholds").at("kink_deg"), solved.at("sample_thresholds").at("kink_deg"));

  bench.document().undo_stack()->undo();  // the run
  bench.document().undo_stack()->undo();  // the stroke
  EXPECT_FALSE(bench.document().field(kKinkThresholdField).has_value());
}

TEST(PanelingView, GroundPathClicksGiveVisibilityThresholds) {
  Bench bench;
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&bench.window));
  ASSERT_TRUE(bench.window.OpenFile(QString::fromStdString(bench.design)));
  MeshView& view = *bench.window.view();
  bench.panel->path_toggle()->setChecked(true);
  const nlohmann::json view_before = bench.document().session().view;
  const int steps_before = bench.document().undo_stack()->count();
  const formwork::Mesh& mesh = bench.document().mesh();
  view.Redraw();
  // Two clicks across the flat half, then Enter: one path on the ground below them.
  const ProjectedVertices projected = ProjectToWidget(view, mesh.positions());
  QPoint a(0, 0), b(0, 0);
  int va = -1, vb = -1;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.point(v);
    if (std::abs(p.x() + 3.0) < 1e-9 && std::abs(p.y() + 1.0) < 1e-9) va = v;
    if (std::abs(p.x() + 1.0) < 1e-9 && std::abs(p.y() - 1.0) < 1e-9) vb = v;
  }
  ASSERT_GE(va, 0);
  ASSERT_GE(vb, 0);
  a = QPoint(std::lround(projected.xy(va, 0)), std::lround(projected.xy(va, 1)));
  b = QPoint(std::lround(projected.xy(vb, 0)), std::lround(projected.xy(vb, 1)));
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, a);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, b);
  QTest::keyClick(&view, Qt::Key_Return);
  const std::vector<formwork::GroundPath>& paths = bench.panel->ground_paths().paths();
  ASSERT_EQ(paths.size(), 1u);
  ASSERT_EQ(paths[0].points.size(), 2u);
  EXPECT_NEAR(paths[0].points[0].x(), -3.0, 0.1);
  EXPECT_NEAR(paths[0].points[1].y(), 1.0, 0.1);
  EXPECT_DOUBLE_EQ(paths[0].points[0].z(), 0.0);  // the ground: the lowest point of the strip
  // Stored in the session (its view state), so a save keeps them, as one undo step.
  EXPECT_EQ(GroundPathsFromJson(bench.document().session().view.at("paneling").at("ground_paths")).size(), 1u);
  QUndoStack* undo = bench.document().undo_stack();
  EXPECT_EQ(undo->count(), steps_before + 1);
  const std::vector<formwork::GroundPath> drawn = paths;
  const nlohmann::json stored = bench.document().session().view;
  auto expect_drawn = [&] {
    const std::vector<formwork::GroundPath>& now = bench.panel->ground_paths().paths();
    ASSERT_EQ(now.size(), drawn.size());
    for (size_t p = 0; p < drawn.size(); ++p) {
      EXPECT_EQ(now[p].points, drawn[p].points);
      EXPECT_EQ(now[p].eye_height, drawn[p].eye_height);
    }
    EXPECT_EQ(bench.document().session().view, stored);
  };
  undo->undo();
  EXPECT_TRUE(bench.panel->ground_paths().paths().empty());
  EXPECT_EQ(bench.document().session().view, view_before);
  EXPECT_TRUE(StoredGroundPaths(bench.document()).is_null());
  undo->redo();
  expect_drawn();
  // Clearing is one more step, undone back to the same path.
  bench.panel->ground_paths().SetPaths({});
  EXPECT_EQ(undo->count(), steps_before + 2);
  EXPECT_TRUE(StoredGroundPaths(bench.document()).empty());
  undo->undo();
  expect_drawn();
  // Clearing no paths is no edit.
  undo->undo();
  bench.panel->ground_paths().SetPaths({});
  EXPECT_EQ(undo->index(), steps_before);
  undo->redo();
  expect_drawn();

  QSignalSpy done(bench.panel, &PanelingPanel::VisibilityFinished);
  ASSERT_TRUE(bench.panel->ComputeVisibilityThresholds());
  ASSERT_TRUE(done.wait(60000) || !done.isEmpty());
  const FieldValue field = bench.document().field(kKinkThresholdField);
  ASSERT_TRUE(field.has_value());
  const double low = bench.panel->visibility_min()->value(), high = bench.panel->visibility_max()->value();
  EXPECT_GE(field->values.minCoeff(), low);
  EXPECT_LE(field->values.maxCoeff(), high);
  EXPECT_LT(field->values.minCoeff(), field->values.maxCoeff());  // near and far differ
  // The same numbers as the engine's mapping computed directly.
  VisibilityKinkSettings settings;
  settings.min_deg = low;
  settings.max_deg = high;
  EXPECT_EQ(field->values, VisibilityKinkThresholds(mesh, paths, settings, 2));
  EXPECT_EQ(bench.window.current_map(), QStringLiteral("field:kink_threshold_deg"));
  ASSERT_NO_THROW(SaveScreenshot(view, QString::fromStdString(ShotPath("paneling_visibility.png"))));
  bench.document().undo_stack()->undo();
  EXPECT_FALSE(bench.document().field(kKinkThresholdField).has_value());
}

}  // namespace
}  // namespace formwork_gui
