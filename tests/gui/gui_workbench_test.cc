// SPDX-License-Identifier: MIT
// Tests of the workbench backbone: the document and its undo stack, session save and reopen,
// recent files and remembered settings, shading modes and reflection lines, and the curvature
// maps with their legend, range control and histogram, on bunny00. Runs under Xvfb; settings
// go to a temporary folder (FORMWORK_GUI_SETTINGS_DIR), never the user's. Screenshots of the
// states land in FORMWORK_GUI_WORKBENCH_SHOT_DIR and are checked by check_screenshot.py.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QImage>
#include <QMenu>
#include <QSet>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkUnsignedCharArray.h>

#include "color_map.h"
#include "formwork/curvature_field.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "formwork/session.h"
#include "histogram_widget.h"
#include "main_window.h"
#include "map_range_panel.h"
#include "mesh_view.h"
#include "constraint_dock.h"
#include "paint_dock.h"
#include "paint_tool.h"
#include "tools/tool_docks.h"
#include "screenshot.h"
#include "workbench_document.h"
#include "workbench_settings.h"

namespace formwork_gui {
namespace {

const std::string kBunny = std::string(FORMWORK_TEST_MESH_DIR) + "/bunny00.off";
const QSize kShotSize(640, 480);

QString ShotPath(const char* name) {
  return QDir(QStringLiteral(FORMWORK_GUI_WORKBENCH_SHOT_DIR)).filePath(name);
}

// Saves the view and checks here too that the frame is not one flat colour.
void SaveShot(MainWindow& window, const char* name) {
  const QString path = ShotPath(name);
  SaveScreenshot(*window.view(), path);
  const QImage image(path);
  ASSERT_EQ(image.size(), kShotSize) << name;
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 4) {
    for (int x = 0; x < image.width(); x += 4) colours.insert(image.pixel(x, y));
  }
  EXPECT_GT(colours.size(), 50) << name;
}

void ShowForShots(MainWindow& window) {
  window.ResizeViewTo(kShotSize, /*fixed=*/true);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
}

Eigen::VectorXd Ramp(int count, double offset) {
  Eigen::VectorXd values(count);
  for (int i = 0; i < count; ++i) values[i] = offset + 0.1 * i + 1e-3 * ((i * 7919) % 13);
  return values;
}

formwork::SessionField VertexField(Eigen::VectorXd values) {
  formwork::SessionField field;
  field.values = std::move(values);
  return field;
}

bool BitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::equal(a.data(), a.data() + a.size(), b.data(), [](double x, double y) {
           return std::memcmp(&x, &y, sizeof x) == 0;
         });
}

// --- Document and undo ----------------------------------------------------------------------

class DocumentTest : public testing::Test {
 protected:
  void SetUp() override {
    document.Reset(formwork::NewSession("/meshes/sphere.off"), formwork::MakeIcosphere(1.0, 2), "");
  }
  WorkbenchDocument document;
};

TEST_F(DocumentTest, UndoRedoOfAFieldEditRestoresTheValuesExactly) {
  const int n = document.mesh().num_vertices();
  const Eigen::VectorXd first = Ramp(n, 0.3);
  const Eigen::VectorXd second = Ramp(n, -2.7) * 3.14159;
  std::vector<QString> changed;
  QObject::connect(&document, &WorkbenchDocument::fieldChanged,
                   [&changed](const QString& name) { changed.push_back(name); });

  document.Push(new SetFieldCommand(&document, "adaptive_weights", VertexField(first)));
  document.Push(new SetFieldCommand(&document, "adaptive_weights", VertexField(second)));
  ASSERT_TRUE(document.field("adaptive_weights"));
  EXPECT_TRUE(BitwiseEqual(document.field("adaptive_weights")->values, second));
  EXPECT_TRUE(document.is_modified());

  document.undo_stack()->undo();
  EXPECT_TRUE(BitwiseEqual(document.field("adaptive_weights")->values, first));
  document.undo_stack()->undo();
  EXPECT_FALSE(document.field("adaptive_weights"));
  EXPECT_FALSE(document.is_modified());
  document.undo_stack()->redo();
  document.undo_stack()->redo();
  EXPECT_TRUE(BitwiseEqual(document.field("adaptive_weights")->values, second));
  EXPECT_EQ(changed.size(), 6u);
  for (const QString& name : changed) EXPECT_EQ(name, "adaptive_weights");
}

TEST_F(DocumentTest, AStrokeIsOneUndoStepBackToTheValueBeforeIt) {
  const int n = document.mesh().num_vertices();
  const Eigen::VectorXd start = Ramp(n, 1.0);
  document.Push(new SetFieldCommand(&document, "w", VertexField(start)));
  const FieldValue before = document.field("w");
  Eigen::VectorXd live = start;
  for (int step = 0; step < 5; ++step) {
    live[step] += 0.25;
    document.PreviewField("w", VertexField(live));
  }
  document.Push(new SetFieldCommand(&document, "w", before, VertexField(live), "Paint"));
  EXPECT_EQ(document.undo_stack()->count(), 2);
  document.undo_stack()->undo();
  EXPECT_TRUE(BitwiseEqual(document.field("w")->values, start));
  document.undo_stack()->redo();
  EXPECT_TRUE(BitwiseEqual(document.field("w")->values, live));
}

TEST_F(DocumentTest, SetupSelectionAndResultAreUndoable) {
  const nlohmann::json setup = {{"constraints", nlohmann::json::array({{{"type", "fixed"}}})}};
  document.Push(new SetSetupCommand(&document, setup));
  document.Push(new SetSelectionCommand(&document, {5, 1, 5, 3}));
  EXPECT_EQ(document.selected_vertices(), (std::vector<int>{1, 3, 5}));
  formwork::SessionResult result;
  result.positions = document.source_mesh().positions() * 2.0;
  document.Push(new SetResultCommand(&document, result));
  EXPECT_EQ(document.mesh().positions(), result.positions);

  document.undo_stack()->undo();
  EXPECT_EQ(document.mesh().positions(), document.source_mesh().positions());
  EXPECT_FALSE(document.session().result);
  document.undo_stack()->undo();
  EXPECT_TRUE(document.selected_vertices().empty());
  document.undo_stack()->undo();
  EXPECT_EQ(document.session().setup, nlohmann::json::object());
  document.undo_stack()->redo();
  EXPECT_EQ(document.session().setup, setup);
}

TEST_F(DocumentTest, CommandsRefuseEditsThatDoNotFit) {
  EXPECT_THROW(SetFieldCommand(&document, "w", VertexField(Eigen::VectorXd::Ones(3))),
               formwork::Error);
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(document.mesh().num_vertices());
  bad[2] = std::nan("");
  EXPECT_THROW(SetFieldCommand(&document, "w", VertexField(bad)), formwork::Error);
  EXPECT_THROW(SetSelectionCommand(&document, {document.mesh().num_vertices()}), formwork::Error);
  formwork::SessionResult result;
  result.positions = formwork::Positions::Zero(4, 3);
  EXPECT_THROW(SetResultCommand(&document, result), formwork::Error);
  EXPECT_EQ(document.undo_stack()->count(), 0);
}

// --- Window: maps ------------------------------------------------------------------------------

class BunnyWindowTest : public testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(window.OpenFile(QString::fromStdString(kBunny))); }
  MainWindow window;
};

TEST_F(BunnyWindowTest, Kappa1MapHasALegendWithItsRangeAndColoursAsTheMapSays) {
  ShowForShots(window);
  ASSERT_TRUE(window.ShowMap("kappa1"));
  EXPECT_EQ(window.map_chooser()->currentData().toString(), "kappa1");

  // The range the legend shows is the automatic symmetric one of the engine's kappa1.
  const formwork::CurvatureField field =
      formwork::ComputeCurvatureField(formwork::ReadMesh(kBunny));
  const std::vector<double> kappa1(field.kappa1.data(), field.kappa1.data() + field.kappa1.size());
  const double m = std::max(std::abs(formwork::Percentile(kappa1, 5.0)),
                            std::abs(formwork::Percentile(kappa1, 95.0)));
  vtkScalarBarActor* legend = window.view()->scalar_bar();
  ASSERT_TRUE(legend->GetVisibility());
  ASSERT_NE(legend->GetLookupTable(), nullptr);
  const double* range = legend->GetLookupTable()->GetRange();
  EXPECT_DOUBLE_EQ(range[0], -m);
  EXPECT_DOUBLE_EQ(range[1], m);
  EXPECT_STREQ(legend->GetTitle(), "kappa1");
  EXPECT_DOUBLE_EQ(window.range_panel()->range().min, -m);
  EXPECT_DOUBLE_EQ(window.range_panel()->range().max, m);

  // The mapper's colours: the most convex vertex red (warm end), the most concave blue.
  const Eigen::Index high = std::max_element(kappa1.begin(), kappa1.end()) - kappa1.begin();
  const Eigen::Index low = std::min_element(kappa1.begin(), kappa1.end()) - kappa1.begin();
  ASSERT_GT(kappa1[high], m);
  ASSERT_LT(kappa1[low], -m);
  vtkPolyDataMapper* mapper = window.view()->mapper();
  ASSERT_TRUE(mapper->GetScalarVisibility());
  vtkUnsignedCharArray* colours = mapper->MapScalars(1.0);
  ASSERT_NE(colours, nullptr);
  ASSERT_EQ(colours->GetNumberOfTuples(), static_cast<vtkIdType>(kappa1.size()));
  double high_rgb[4], low_rgb[4];
  colours->GetTuple(high, high_rgb);
  colours->GetTuple(low, low_rgb);
  EXPECT_GT(high_rgb[0], high_rgb[2] + 100) << "kappa1 max should be red";
  EXPECT_GT(low_rgb[2], low_rgb[0] + 100) << "kappa1 min should be blue";
  // A vertex near zero curvature gets the neutral middle.
  const Eigen::Index flat = std::min_element(kappa1.begin(), kappa1.end(), [](double a, double b) {
                              return std::abs(a) < std::abs(b);
                            }) - kappa1.begin();
  double flat_rgb[4];
  colours->GetTuple(flat, flat_rgb);
  EXPECT_LT(std::abs(flat_rgb[0] - flat_rgb[2]), 40);
  EXPECT_GT(flat_rgb[1], 150);

  // The histogram counts every vertex once.
  int total = 0;
  for (int count : window.histogram()->counts()) total += count;
  EXPECT_EQ(total, static_cast<int>(kappa1.size()));
  SaveShot(window, "workbench_kappa1.png");
}

TEST_F(BunnyWindowTest, RangeControlSetsTheLegendAndAutoRestoresIt) {
  ASSERT_TRUE(window.ShowMap("gaussian"));
  MapRangePanel* panel = window.range_panel();
  ASSERT_TRUE(panel->is_auto());
  ASSERT_TRUE(panel->is_symmetric());
  const MapRange automatic = panel->range();
  EXPECT_DOUBLE_EQ(automatic.min, -automatic.max);

  panel->symmetric_box()->setChecked(false);
  panel->SetRange({-5.0, 20.0});
  EXPECT_FALSE(panel->is_auto());
  const double* range = window.view()->lookup_table()->GetRange();
  EXPECT_DOUBLE_EQ(range[0], -5.0);
  EXPECT_DOUBLE_EQ(range[1], 20.0);
  EXPECT_DOUBLE_EQ(window.histogram()->range().max, 20.0);

  // Typing a max with Symmetric on mirrors it.
  panel->symmetric_box()->setChecked(true);
  panel->max_box()->setValue(8.0);
  range = window.view()->lookup_table()->GetRange();
  EXPECT_DOUBLE_EQ(range[0], -8.0);
  EXPECT_DOUBLE_EQ(range[1], 8.0);

  panel->auto_box()->setChecked(true);
  range = window.view()->scalar_bar()->GetLookupTable()->GetRange();
  EXPECT_DOUBLE_EQ(range[0], automatic.min);
  EXPECT_DOUBLE_EQ(range[1], automatic.max);
}

TEST_F(BunnyWindowTest, MapMenuAndChooserListTheCurvatureMapsAndNone) {
  QStringList ids;
  for (int i = 0; i < window.map_chooser()->count(); ++i) {
    ids << window.map_chooser()->itemData(i).toString();
  }
  EXPECT_EQ(ids, (QStringList{"", "kappa1", "kappa2", "mean", "gaussian"}));
  EXPECT_FALSE(window.ShowMap("kappa1_change"));  // no result yet
  EXPECT_FALSE(window.view()->showing_scalars());
  ASSERT_TRUE(window.ShowMap("mean"));
  ASSERT_TRUE(window.ShowMap(""));
  EXPECT_FALSE(window.view()->scalar_bar()->GetVisibility());
  EXPECT_FALSE(window.view()->mapper()->GetScalarVisibility());
}

TEST_F(BunnyWindowTest, APaintedFieldIsAMapThatFollowsUndo) {
  WorkbenchDocument* document = window.document();
  const int n = document->mesh().num_vertices();
  document->Push(new SetFieldCommand(document, "weights", VertexField(Eigen::VectorXd::Constant(n, 2.0))));
  ASSERT_TRUE(window.ShowMap("field:weights"));
  Eigen::VectorXd painted = Eigen::VectorXd::Constant(n, 2.0);
  painted.head(100).setConstant(4.0);
  document->Push(new SetFieldCommand(document, "weights", VertexField(painted)));
  vtkDataArray* shown = window.view()->poly_data()->GetPointData()->GetScalars();
  ASSERT_NE(shown, nullptr);
  EXPECT_EQ(shown->GetTuple1(0), 4.0);
  EXPECT_EQ(shown->GetTuple1(n - 1), 2.0);
  window.undo_action()->trigger();
  shown = window.view()->poly_data()->GetPointData()->GetScalars();
  EXPECT_EQ(shown->GetTuple1(0), 2.0);
  window.undo_action()->trigger();  // the field is gone: so is its map
  EXPECT_TRUE(window.current_map().isEmpty());
}

// --- Window: shading ---------------------------------------------------------------------------

TEST_F(BunnyWindowTest, ShadingModesSwitchTheActorsProperty) {
  ShowForShots(window);
  vtkProperty* property = window.view()->actor()->GetProperty();
  EXPECT_EQ(property->GetInterpolation(), VTK_PHONG);
  ASSERT_NE(window.view()->poly_data()->GetPointData()->GetNormals(), nullptr);
  SaveShot(window, "workbench_smooth.png");

  window.flat_action()->trigger();
  EXPECT_EQ(window.view()->shading(), Shading::kFlat);
  EXPECT_EQ(property->GetInterpolation(), VTK_FLAT);
  EXPECT_EQ(window.view()->poly_data()->GetPointData()->GetNormals(), nullptr);
  SaveShot(window, "workbench_flat.png");

  window.wireframe_action()->trigger();
  EXPECT_TRUE(property->GetEdgeVisibility());
  EXPECT_EQ(property->GetRepresentation(), VTK_SURFACE);
  SaveShot(window, "workbench_wireframe.png");
  window.wireframe_action()->trigger();
  EXPECT_FALSE(property->GetEdgeVisibility());

  window.smooth_action()->trigger();
  EXPECT_EQ(property->GetInterpolation(), VTK_PHONG);
  vtkDataArray* normals = window.view()->poly_data()->GetPointData()->GetNormals();
  ASSERT_NE(normals, nullptr);
  EXPECT_EQ(normals->GetNumberOfTuples(), window.document()->mesh().num_vertices());
}

// On a coarse sphere flat shading shows the facets: many pixels change against smooth shading.
TEST(Shading, FlatShowsTheFacetsOfACoarseSphere) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  MainWindow window(nullptr, /*use_settings=*/false);
  window.ShowMesh(formwork::MakeIcosphere(1.0, 1), "sphere.off");
  ShowForShots(window);
  SaveScreenshot(*window.view(), dir.filePath("smooth.png"));
  window.flat_action()->trigger();
  SaveScreenshot(*window.view(), dir.filePath("flat.png"));
  const QImage smooth(dir.filePath("smooth.png"));
  const QImage flat(dir.filePath("flat.png"));
  ASSERT_EQ(smooth.size(), flat.size());
  auto distance = [](QRgb a, QRgb b) {
    return std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)),
                     std::abs(qBlue(a) - qBlue(b))});
  };
  int on_sphere = 0, changed = 0;
  for (int y = 0; y < smooth.height(); ++y) {
    // The background gradient is vertical: one colour per row, that of the row's end.
    const QRgb background = smooth.pixel(0, y);
    for (int x = 0; x < smooth.width(); ++x) {
      const QRgb a = smooth.pixel(x, y), b = flat.pixel(x, y);
      if (distance(a, background) <= 6) continue;
      ++on_sphere;
      if (distance(a, b) > 8) ++changed;
    }
  }
  ASSERT_GT(on_sphere, 10000);
  EXPECT_GT(changed, on_sphere / 5) << changed << " of " << on_sphere;
}

TEST_F(BunnyWindowTest, ReflectionLinesFollowTheCamera) {
  ShowForShots(window);
  ASSERT_TRUE(window.ShowMap("kappa1"));
  window.reflection_action()->trigger();
  MeshView* view = window.view();
  EXPECT_EQ(view->actor()->GetTexture(), view->reflection_texture());
  EXPECT_FALSE(view->mapper()->GetScalarVisibility());  // the stripes replace the map
  EXPECT_FALSE(view->scalar_bar()->GetVisibility());
  view->Redraw();
  vtkDataArray* coordinates = view->poly_data()->GetPointData()->GetTCoords();
  ASSERT_NE(coordinates, nullptr);
  ASSERT_EQ(coordinates->GetNumberOfTuples(), view->poly_data()->GetNumberOfPoints());
  std::vector<double> before(coordinates->GetNumberOfTuples());
  double lowest = 1e9, highest = -1e9;
  for (vtkIdType i = 0; i < coordinates->GetNumberOfTuples(); ++i) {
    before[i] = coordinates->GetComponent(i, 0);
    lowest = std::min(lowest, before[i]);
    highest = std::max(highest, before[i]);
  }
  // The reflected directions cover many stripes; the coordinate is in [0, stripes].
  EXPECT_GE(lowest, 0.0);
  EXPECT_LE(highest, view->reflection_stripes());
  EXPECT_GT(highest - lowest, 3.0);
  SaveShot(window, "workbench_reflection.png");

  view->renderer()->GetActiveCamera()->Azimuth(30.0);
  view->Redraw();
  coordinates = view->poly_data()->GetPointData()->GetTCoords();
  int moved = 0;
  for (vtkIdType i = 0; i < coordinates->GetNumberOfTuples(); ++i) {
    if (std::abs(coordinates->GetComponent(i, 0) - before[i]) > 1e-3) ++moved;
  }
  EXPECT_GT(moved, coordinates->GetNumberOfTuples() / 2);

  window.reflection_action()->trigger();
  EXPECT_EQ(view->actor()->GetTexture(), nullptr);
  EXPECT_TRUE(view->mapper()->GetScalarVisibility());
  EXPECT_TRUE(view->scalar_bar()->GetVisibility());
}

// --- Sessions, recent files, settings ---------------------------------------------------------

TEST(WorkbenchFiles, SaveSessionAndReopenGivesTheSameMeshFieldsResultAndMap) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString mesh_path = dir.filePath("sphere.off");
  formwork::WriteMesh(formwork::MakeIcosphere(1.0, 3), mesh_path.toStdString());

  MainWindow window;
  ASSERT_TRUE(window.OpenFile(mesh_path));
  WorkbenchDocument* document = window.document();
  const int n = document->mesh().num_vertices();
  const Eigen::VectorXd weights = Ramp(n, 0.5).array().sqrt();
  document->Push(new SetFieldCommand(document, "adaptive_weights", VertexField(weights)));
  formwork::SessionResult result;
  result.positions = document->source_mesh().positions();
  result.positions.col(2) *= 1.7;
  result.report = {{"note", "stretched"}};
  document->Push(new SetResultCommand(document, result));
  ASSERT_TRUE(window.ShowMap("kappa1_change"));
  EXPECT_TRUE(window.windowTitle().startsWith("sphere.off*"));

  const QString session_path = dir.filePath("sphere");  // the suffix is added
  ASSERT_TRUE(window.SaveSessionAs(session_path));
  EXPECT_FALSE(document->is_modified());
  EXPECT_EQ(document->session_path(), session_path + ".session.json");
  EXPECT_EQ(window.windowTitle(), "sphere.session.json - Formwork");
  // Atomic write: only the input and the session are in the folder.
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files),
            (QStringList{"sphere.off", "sphere.session.json"}));

  MainWindow reopened;
  ASSERT_TRUE(reopened.OpenFile(session_path + ".session.json"));
  const WorkbenchDocument* again = reopened.document();
  EXPECT_EQ(again->source_mesh().positions(), document->source_mesh().positions());
  EXPECT_EQ(again->mesh().faces(), document->mesh().faces());
  EXPECT_EQ(again->mesh().positions(), result.positions);
  ASSERT_TRUE(again->field("adaptive_weights"));
  EXPECT_TRUE(BitwiseEqual(again->field("adaptive_weights")->values, weights));
  EXPECT_EQ(again->session().result->report, result.report);
  EXPECT_EQ(reopened.current_map(), "kappa1_change");
  EXPECT_FALSE(again->is_modified());

  // Saving onto the input is refused by the engine, and the input stays as it was.
  const QByteArray input_before = [&] {
    QFile file(mesh_path);
    file.open(QIODevice::ReadOnly);
    return file.readAll();
  }();
  EXPECT_THROW(reopened.document()->SaveAs(mesh_path), formwork::Error);
  QFile input(mesh_path);
  ASSERT_TRUE(input.open(QIODevice::ReadOnly));
  EXPECT_EQ(input.readAll(), input_before);
}

TEST(WorkbenchFiles, RecentFilesListTheLastOpenedFirst) {
  OpenWorkbenchSettings()->remove("files/recent");
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString a = dir.filePath("a.off");
  const QString b = dir.filePath("b.off");
  formwork::WriteMesh(formwork::MakeIcosphere(1.0, 1), a.toStdString());
  formwork::WriteMesh(formwork::MakeTorus(1.0, 0.3, 16, 8), b.toStdString());

  MainWindow window;
  ASSERT_TRUE(window.OpenFile(a));
  ASSERT_TRUE(window.OpenFile(b));
  EXPECT_EQ(RecentFiles(), (QStringList{b, a}));
  ASSERT_TRUE(window.OpenFile(a));
  EXPECT_EQ(RecentFiles(), (QStringList{a, b}));

  // The menu lists them, and a new window shows the same list.
  MainWindow other;
  QStringList listed;
  for (QAction* action : other.recent_menu()->actions()) {
    if (!action->data().toString().isEmpty()) listed << action->data().toString();
  }
  EXPECT_EQ(listed, (QStringList{a, b}));
  // Choosing one opens it.
  for (QAction* action : other.recent_menu()->actions()) {
    if (action->data().toString() == b) action->trigger();
  }
  EXPECT_EQ(QFileInfo(other.document()->display_path()).fileName(), "b.off");
  EXPECT_EQ(RecentFiles().front(), b);

  for (int i = 0; i < kMaxRecentFiles + 3; ++i) AddRecentFile(dir.filePath(QString("m%1.off").arg(i)));
  EXPECT_EQ(RecentFiles().size(), kMaxRecentFiles);
  EXPECT_EQ(RemoveRecentFile(dir.filePath("m12.off")).front(), dir.filePath("m11.off"));
}

TEST(WorkbenchSettings, LiveInTheTestFolderAndRestoreViewOptionsAndLayout) {
  const QString folder = QString::fromLocal8Bit(qgetenv(kSettingsDirVariable));
  ASSERT_FALSE(folder.isEmpty());
  EXPECT_TRUE(OpenWorkbenchSettings()->fileName().startsWith(folder));

  {
    MainWindow window;
    window.ShowMesh(formwork::MakeIcosphere(1.0, 2), "sphere.off");
    window.resize(900, 700);
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    window.flat_action()->trigger();
    window.wireframe_action()->setChecked(true);
    window.findChild<QDockWidget*>("histogram_dock")->hide();
    window.SaveWindowSettings();
  }
  MainWindow restored;
  EXPECT_TRUE(restored.flat_action()->isChecked());
  EXPECT_EQ(restored.view()->shading(), Shading::kFlat);
  EXPECT_TRUE(restored.view()->wireframe());
  EXPECT_EQ(restored.size(), QSize(900, 700));
  restored.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&restored));
  EXPECT_FALSE(restored.findChild<QDockWidget*>("histogram_dock")->isVisible());
  EXPECT_TRUE(restored.findChild<QDockWidget*>("map_range_dock")->isVisible());

  // A dock added later takes its saved place too, and gets a View > Panels toggle.
  restored.SaveWindowSettings();
  // Without settings (the screenshot path) the defaults hold.
  MainWindow fresh(nullptr, /*use_settings=*/false);
  EXPECT_TRUE(fresh.smooth_action()->isChecked());
  EXPECT_FALSE(fresh.view()->wireframe());

  // Back to the defaults for the other tests.
  OpenWorkbenchSettings()->clear();
}

TEST(WorkbenchSettings, AddDockPutsAToggleInViewPanels) {
  MainWindow window(nullptr, /*use_settings=*/false);
  auto* widget = new QWidget;
  QDockWidget* dock = window.AddDock("test_dock", "Test panel", widget, Qt::LeftDockWidgetArea);
  EXPECT_EQ(dock->widget(), widget);
  EXPECT_EQ(window.dockWidgetArea(dock), Qt::LeftDockWidgetArea);
  bool listed = false;
  for (QAction* view_action : window.menu(MainWindow::MenuId::kView)->actions()) {
    if (QMenu* submenu = view_action->menu()) {
      for (QAction* action : submenu->actions()) listed |= action == dock->toggleViewAction();
    }
  }
  EXPECT_TRUE(listed);
}

// The tool docks live in the main window, closed, listed in View > Panels, and the brush and
// the document share one "adaptive_weights" field in both directions.
TEST(WorkbenchTools, DocksAreListedAndTheBrushSharesTheDocumentsWeights) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString mesh_path = dir.filePath("sphere.off");
  formwork::WriteMesh(formwork::MakeIcosphere(1.0, 2), mesh_path.toStdString());
  MainWindow window(nullptr, /*use_settings=*/false);
  ASSERT_TRUE(window.OpenFile(mesh_path));
  ASSERT_NE(window.tool_docks(), nullptr);
  ConstraintDock& constraints = window.tool_docks()->constraints();
  PaintTool& brush = window.tool_docks()->paint().tool();
  EXPECT_FALSE(constraints.isVisible());
  int listed = 0;
  for (QAction* view_action : window.menu(MainWindow::MenuId::kView)->actions()) {
    if (QMenu* submenu = view_action->menu()) {
      for (QAction* action : submenu->actions()) {
        listed += action == constraints.toggleViewAction() ||
                  action == window.tool_docks()->paint().toggleViewAction();
      }
    }
  }
  EXPECT_EQ(listed, 2);
  WorkbenchDocument* document = window.document();
  // Opening a mesh paints nothing: no field appears by itself.
  EXPECT_FALSE(document->field("adaptive_weights"));

  // Document -> brush.
  const int n = document->mesh().num_vertices();
  const Eigen::VectorXd weights = Ramp(n, 0.5).array() + 0.25;
  document->Push(new SetFieldCommand(document, "adaptive_weights", VertexField(weights)));
  EXPECT_TRUE(BitwiseEqual(brush.values(), weights));

  // Brush -> document (what a stroke's command does), and undo of the field edit reaches the
  // brush again.
  brush.AssignValues({0, 5}, {3.0, 4.0});
  ASSERT_TRUE(document->field("adaptive_weights"));
  EXPECT_EQ(document->field("adaptive_weights")->values[0], 3.0);
  EXPECT_EQ(document->field("adaptive_weights")->values[5], 4.0);
  EXPECT_EQ(document->field("adaptive_weights")->values[1], weights[1]);
  document->undo_stack()->undo();  // the SetFieldCommand: back to no field
  EXPECT_FALSE(document->field("adaptive_weights"));
  EXPECT_TRUE(BitwiseEqual(brush.values(), Eigen::VectorXd::Ones(n)));
}

}  // namespace
}  // namespace formwork_gui
