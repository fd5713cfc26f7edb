// SPDX-License-Identifier: MIT
// The image mode on a real main window, driven the way a user drives it: a synthetic photo is
// opened, a curved line and a pin are clicked onto it, salience is painted with a drag, the
// photo is deformed off the GUI thread (and a second run cancelled), compared side by side and
// exported. Each state is saved as a PNG that the ctest entries after this one check with
// check_screenshot.py.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRendererCollection.h>
#include <vtkTexture.h>

#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "image_mode_dock.h"
#include "image_result.h"
#include "image_view.h"
#include "main_window.h"
#include "open_file.h"
#include "paint_brush.h"
#include "screenshot.h"
#include "tools/view_picking.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

constexpr int kPhotoWidth = 160;
constexpr int kPhotoHeight = 120;
constexpr int kViewWidth = 640;
constexpr int kViewHeight = 480;

std::string ShotPath(const std::string& name) { return std::string(FORMWORK_GUI_IMAGE_SHOT_DIR) + "/" + name; }

// A photo with many colours and edges: a colour gradient under a checkerboard.
formwork::Image TestPhoto() {
  formwork::Image image;
  image.width = kPhotoWidth;
  image.height = kPhotoHeight;
  image.channels = 3;
  image.pixels.resize(static_cast<size_t>(kPhotoWidth) * kPhotoHeight * 3);
  for (int y = 0; y < kPhotoHeight; ++y) {
    for (int x = 0; x < kPhotoWidth; ++x) {
      const bool dark = ((x / 10) + (y / 10)) % 2 == 0;
      const double shade = dark ? 0.55 : 1.0;
      image.at(x, y, 0) = static_cast<std::uint8_t>(shade * (60 + 190.0 * x / kPhotoWidth));
      image.at(x, y, 1) = static_cast<std::uint8_t>(shade * (60 + 190.0 * y / kPhotoHeight));
      image.at(x, y, 2) = static_cast<std::uint8_t>(shade * 200);
    }
  }
  return image;
}

// One main window for all the tests, as the application has one. It is never destroyed: it
// lives until the process ends, so the tests do not depend on every panel's teardown.
struct SharedWindow {
  std::string photo_path;
  MainWindow* window = nullptr;
};
SharedWindow& Shared() {
  // The photo's folder is removed at exit (it needs no QApplication for that).
  static QTemporaryDir folder;
  static SharedWindow* shared = [] {
    auto* s = new SharedWindow;
    s->photo_path = folder.filePath(QStringLiteral("photo.png")).toStdString();
    formwork::WriteImage(TestPhoto(), s->photo_path);
    s->window = new MainWindow(nullptr, /*use_settings=*/false);
    s->window->show();
    return s;
  }();
  return *shared;
}

// The photo freshly opened (a new document, an empty undo stack) with the image dock floating
// at a known view size, in the pan/zoom tool.
struct Bench {
  QTemporaryDir folder;
  std::string photo_path = Shared().photo_path;
  MainWindow& window = *Shared().window;
  ImageModeDock* dock = nullptr;

  Bench() {
    EXPECT_TRUE(window.OpenFile(QString::fromStdString(photo_path)));
    dock = window.findChild<ImageModeDock*>();
    auto* dock_widget = qobject_cast<QDockWidget*>(dock->parentWidget());
    EXPECT_NE(dock_widget, nullptr);
    EXPECT_TRUE(dock_widget->isVisible()) << "the image dock shows itself for an image session";
    dock_widget->setFloating(true);
    dock->view().setFixedSize(kViewWidth, kViewHeight);
    dock_widget->adjustSize();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(dock_widget));
    QTest::qWait(100);
    dock->compare().setChecked(false);
    dock->tool_action(ImageModeDock::Tool::kNavigate)->trigger();
    dock->view().FitCamera();
  }
  WorkbenchDocument& document() { return *window.document(); }
  ImageView& view() { return dock->view(); }

  // The widget pixel where photo point `p` appears, rounded as a mouse event is.
  QPoint WidgetPixel(const Eigen::Vector2d& p) {
    formwork::Positions point(1, 3);
    point << p.x(), p.y(), 0.0;
    const ProjectedVertices projected = ProjectToWidget(view(), point);
    return QPoint(static_cast<int>(std::lround(projected.xy(0, 0))), static_cast<int>(std::lround(projected.xy(0, 1))));
  }
  void Click(const Eigen::Vector2d& p) {
    QTest::mouseClick(&view(), Qt::LeftButton, Qt::NoModifier, WidgetPixel(p));
    QTest::qWait(300);  // not a double click
  }
  const nlohmann::json& Constraints() { return document().session().setup["constraints"]; }
};

void SaveAndCheck(ImageView& view, const std::string& name) {
  const std::string path = ShotPath(name);
  SaveScreenshot(view, QString::fromStdString(path));
  const QImage image(QString::fromStdString(path));
  ASSERT_FALSE(image.isNull()) << path;
  EXPECT_EQ(image.size(), QSize(kViewWidth, kViewHeight));
}

void SendMove(QWidget* widget, QPoint position) {
  QMouseEvent move(QEvent::MouseMove, position, widget->mapToGlobal(position), Qt::NoButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(widget, &move);
}

// The curved line the user straightens and the pin, in photo pixels.
const std::vector<Eigen::Vector2d> kLine = {{30, 40}, {80, 56}, {130, 40}};
const Eigen::Vector2d kPin(80, 100);

// Draws kLine with the straight tool and kPin with the pin tool; returns the photo points the
// view reports under the pixels clicked (what the setup must hold).
std::vector<Eigen::Vector2d> DrawLineAndPin(Bench& bench) {
  std::vector<Eigen::Vector2d> clicked;
  bench.dock->tool_action(ImageModeDock::Tool::kStraight)->trigger();
  for (const Eigen::Vector2d& p : kLine) {
    const std::optional<Eigen::Vector2d> under = bench.view().ImagePoint(QPointF(bench.WidgetPixel(p)));
    EXPECT_TRUE(under.has_value());
    // A widget pixel is a quarter of a photo pixel here: the click lands within that of p.
    EXPECT_LT((*under - p).norm(), 0.5) << p.transpose();
    clicked.push_back(*under);
    bench.Click(p);
  }
  EXPECT_EQ(bench.dock->pending().size(), kLine.size());
  QTest::keyClick(&bench.view(), Qt::Key_Return);
  bench.dock->tool_action(ImageModeDock::Tool::kPin)->trigger();
  clicked.push_back(*bench.view().ImagePoint(QPointF(bench.WidgetPixel(kPin))));
  bench.Click(kPin);
  return clicked;
}

TEST(ImageMode, PhotoIsTexturedInATwoDimensionalView) {
  Bench bench;
  ImageView& view = bench.view();
  ASSERT_TRUE(bench.dock->active());
  ASSERT_NE(view.actor()->GetTexture(), nullptr);
  EXPECT_EQ(view.actor()->GetTexture(), view.texture());
  auto* pixels = vtkImageData::SafeDownCast(view.texture()->GetInput());
  ASSERT_NE(pixels, nullptr);
  int dims[3];
  pixels->GetDimensions(dims);
  EXPECT_EQ(dims[0], kPhotoWidth);
  EXPECT_EQ(dims[1], kPhotoHeight);
  vtkDataArray* tcoords = view.poly_data()->GetPointData()->GetTCoords();
  ASSERT_NE(tcoords, nullptr);
  const formwork::Mesh& mesh = bench.document().source_mesh();
  ASSERT_EQ(tcoords->GetNumberOfTuples(), mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); v += 7) {
    EXPECT_NEAR(tcoords->GetComponent(v, 0), mesh.positions()(v, 0) / kPhotoWidth, 1e-6);
    EXPECT_NEAR(tcoords->GetComponent(v, 1), mesh.positions()(v, 1) / kPhotoHeight, 1e-6);
  }
  // 2D camera: parallel projection, photo x to the right and y down on screen.
  EXPECT_TRUE(view.renderer()->GetActiveCamera()->GetParallelProjection());
  const QPoint left = bench.WidgetPixel({10, 60}), right = bench.WidgetPixel({150, 60});
  const QPoint top = bench.WidgetPixel({80, 10}), bottom = bench.WidgetPixel({80, 110});
  EXPECT_LT(left.x(), right.x());
  EXPECT_LT(top.y(), bottom.y());
  // A left drag in the pan/zoom tool pans: the photo moves with the mouse, without rotating.
  const QPoint before = bench.WidgetPixel({80, 60});
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, QPoint(300, 200));
  SendMove(&view, QPoint(330, 220));
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, QPoint(330, 220));
  const QPoint after = bench.WidgetPixel({80, 60});
  EXPECT_NEAR(after.x() - before.x(), 30, 2);
  EXPECT_NEAR(after.y() - before.y(), 20, 2);
  EXPECT_LT(bench.WidgetPixel({10, 60}).x(), bench.WidgetPixel({150, 60}).x());
  view.FitCamera();
  SaveAndCheck(view, "image_photo.png");
}

TEST(ImageMode, LineAndPinByClicksAreUndoable) {
  Bench bench;
  const std::vector<Eigen::Vector2d> clicked = DrawLineAndPin(bench);
  const nlohmann::json& list = bench.Constraints();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["type"], "straight");
  ASSERT_EQ(list[0]["polyline"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(list[0]["polyline"][i][0].get<double>(), clicked[i].x());
    EXPECT_DOUBLE_EQ(list[0]["polyline"][i][1].get<double>(), clicked[i].y());
  }
  EXPECT_EQ(list[1]["type"], "pin");
  EXPECT_FALSE(list[1].contains("to"));
  EXPECT_DOUBLE_EQ(list[1]["points"][0][0].get<double>(), clicked[3].x());
  EXPECT_DOUBLE_EQ(list[1]["points"][0][1].get<double>(), clicked[3].y());
  EXPECT_EQ(bench.dock->list().count(), 2);
  SaveAndCheck(bench.view(), "image_constraints.png");

  // Undo removes the pin, then the line; redo brings both back.
  QUndoStack* undo = bench.document().undo_stack();
  undo->undo();
  EXPECT_EQ(bench.Constraints().size(), 1u);
  undo->undo();
  EXPECT_TRUE(!bench.document().session().setup.contains("constraints") || bench.Constraints().empty());
  EXPECT_EQ(bench.dock->list().count(), 0);
  undo->redo();
  undo->redo();
  ASSERT_EQ(bench.Constraints().size(), 2u);
  EXPECT_DOUBLE_EQ(bench.Constraints()[1]["points"][0][0].get<double>(), clicked[3].x());

  // A pin dragged to a target, then deleted from the list.
  const QPoint from = bench.WidgetPixel({20, 100}), to = bench.WidgetPixel({28, 104});
  const Eigen::Vector2d from_point = *bench.view().ImagePoint(QPointF(from));
  const Eigen::Vector2d to_point = *bench.view().ImagePoint(QPointF(to));
  QTest::mousePress(&bench.view(), Qt::LeftButton, Qt::NoModifier, from);
  SendMove(&bench.view(), to);
  QTest::mouseRelease(&bench.view(), Qt::LeftButton, Qt::NoModifier, to);
  ASSERT_EQ(bench.Constraints().size(), 3u);
  EXPECT_DOUBLE_EQ(bench.Constraints()[2]["points"][0][0].get<double>(), from_point.x());
  EXPECT_DOUBLE_EQ(bench.Constraints()[2]["to"][0][0].get<double>(), to_point.x());
  EXPECT_DOUBLE_EQ(bench.Constraints()[2]["to"][0][1].get<double>(), to_point.y());
  bench.dock->list().setCurrentRow(2);
  bench.dock->DeleteSelected();
  EXPECT_EQ(bench.Constraints().size(), 2u);
  undo->undo();
  EXPECT_EQ(bench.Constraints().size(), 3u);
}

TEST(ImageMode, SaliencePaintedWithADragChangesOnlyVerticesUnderTheBrush) {
  Bench bench;
  ImageModeDock& dock = *bench.dock;
  dock.tool_action(ImageModeDock::Tool::kSalience)->trigger();
  const double radius = 60.0;
  dock.brush().radius = radius;
  dock.brush().strength = 3.0;
  const formwork::Mesh& mesh = bench.document().source_mesh();
  ASSERT_FALSE(bench.document().field(kSalienceField).has_value());

  std::vector<QPoint> dabs;
  for (double x : {50.0, 60.0, 70.0, 80.0}) dabs.push_back(bench.WidgetPixel({x, 60}));
  QTest::mousePress(&bench.view(), Qt::LeftButton, Qt::NoModifier, dabs[0]);
  for (size_t i = 1; i < dabs.size(); ++i) SendMove(&bench.view(), dabs[i]);
  QTest::mouseRelease(&bench.view(), Qt::LeftButton, Qt::NoModifier, dabs.back());

  const FieldValue painted = bench.document().field(kSalienceField);
  ASSERT_TRUE(painted.has_value());
  ASSERT_EQ(painted->values.size(), mesh.num_vertices());
  const ProjectedVertices projected = ProjectToWidget(bench.view(), mesh.positions());
  int changed = 0, inside = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    double nearest = 1e9;
    for (const QPoint& d : dabs) nearest = std::min(nearest, std::hypot(projected.xy(v, 0) - d.x(), projected.xy(v, 1) - d.y()));
    if (nearest < radius) ++inside;
    if (painted->values[v] != 1.0) {
      ++changed;
      EXPECT_LT(nearest, radius) << "vertex " << v << " changed outside the brush";
      EXPECT_GT(painted->values[v], 1.0);
    }
  }
  std::printf("salience stroke: %d vertices changed, %d within the brush of a dab\n", changed, inside);
  // Only vertices under the brush change, and most of those do (a vertex in the disc is only
  // skipped when no edge inside the disc joins it to the dab's vertex).
  EXPECT_GT(changed, 5);
  EXPECT_GE(2 * changed, inside);
  SaveAndCheck(bench.view(), "image_salience.png");

  // One stroke, one undo step.
  bench.document().undo_stack()->undo();
  EXPECT_FALSE(bench.document().field(kSalienceField).has_value());
  bench.document().undo_stack()->redo();
  EXPECT_EQ(bench.document().field(kSalienceField)->values, painted->values);
}

TEST(ImageMode, DeformStraightensTheLineKeepsThePinComparesAndExports) {
  Bench bench;
  ImageModeDock& dock = *bench.dock;
  const std::vector<Eigen::Vector2d> clicked = DrawLineAndPin(bench);
  ASSERT_EQ(bench.Constraints().size(), 2u);

  // A cancelled run leaves no result.
  QSignalSpy cancelled(&dock, &ImageModeDock::deformCancelled);
  dock.Deform();
  EXPECT_TRUE(dock.running());
  dock.Cancel();
  ASSERT_TRUE(cancelled.wait(60000));
  EXPECT_FALSE(bench.document().session().result.has_value());

  QSignalSpy finished(&dock, &ImageModeDock::deformFinished);
  QSignalSpy progress(&dock, &ImageModeDock::deformProgress);
  dock.Deform();
  ASSERT_TRUE(finished.wait(120000));
  EXPECT_GT(progress.count(), 0);
  ASSERT_TRUE(bench.document().session().result.has_value());
  const auto result = dock.last_result();
  ASSERT_NE(result, nullptr);

  // The line: its mesh vertices end on a straight line.
  const formwork::ImageConstraintOutcome& line = result->constraints[0];
  std::printf("straight line: rms deviation %.4f px (max %.4f), before %.3f px (max %.3f)\n", line.rms_deviation_px,
              line.max_deviation_px, line.initial_rms_deviation_px, line.initial_max_deviation_px);
  EXPECT_GT(line.initial_max_deviation_px, 5.0);
  EXPECT_LT(line.max_deviation_px, 0.1);
  // The same from the solve's own vertices, independently of the report.
  std::vector<Eigen::Vector2d> chain;
  for (int v : result->mesh.curve_vertices[0]) chain.push_back(result->deformed.row(v).head<2>());
  EXPECT_LT(formwork::LineDeviation(chain).second, 0.1);
  // The pin: a hard pin stays exactly where it was clicked.
  const int pin_vertex = result->mesh.point_vertices[0];
  EXPECT_DOUBLE_EQ(result->deformed(pin_vertex, 0), clicked[3].x());
  EXPECT_DOUBLE_EQ(result->deformed(pin_vertex, 1), clicked[3].y());
  // The document's result is the solve's map on the document's own mesh; the map itself keeps
  // the pinned point exactly.
  const formwork::Mesh& mesh = bench.document().source_mesh();
  ASSERT_EQ(bench.document().session().result->positions.rows(), mesh.num_vertices());
  formwork::Positions pin_point(1, 3);
  pin_point << clicked[3].x(), clicked[3].y(), 0.0;
  const formwork::Positions pin_mapped = MapThroughDeformation(pin_point, result->mesh.mesh.positions(), result->deformed,
                                                               result->mesh.mesh.faces());
  EXPECT_NEAR(pin_mapped(0, 0), clicked[3].x(), 1e-9);
  EXPECT_NEAR(pin_mapped(0, 1), clicked[3].y(), 1e-9);

  // Before and after side by side: two renderers sharing one camera.
  dock.compare().setChecked(true);
  vtkRenderWindow* window = bench.view().renderWindow();
  EXPECT_EQ(window->GetRenderers()->GetNumberOfItems(), 2);
  EXPECT_EQ(bench.view().after_renderer()->GetActiveCamera(), bench.view().renderer()->GetActiveCamera());
  EXPECT_TRUE(bench.view().after_actor()->GetVisibility());
  EXPECT_EQ(bench.view().after_actor()->GetTexture(), bench.view().texture());
  // The deformed side is the solve's own triangulation, whose edges follow the line.
  EXPECT_EQ(vtkPolyData::SafeDownCast(bench.view().after_actor()->GetMapper()->GetInput())->GetNumberOfPoints(),
            result->mesh.mesh.num_vertices());
  // The drawn constraints are carried over to the deformed side.
  EXPECT_TRUE(bench.view().after_overlay_actor()->GetVisibility());
  SaveAndCheck(bench.view(), "image_compare.png");

  // Export: the engine's rendering, the photo's size; the photo itself is refused.
  const std::string out = bench.folder.filePath(QStringLiteral("deformed.png")).toStdString();
  dock.ExportImage(QString::fromStdString(out));
  const formwork::Image exported = formwork::ReadImage(out);
  EXPECT_EQ(exported.width, kPhotoWidth);
  EXPECT_EQ(exported.height, kPhotoHeight);
  EXPECT_THROW(dock.ExportImage(QString::fromStdString(bench.photo_path)), formwork::Error);
  EXPECT_EQ(formwork::ReadImage(bench.photo_path).pixels, TestPhoto().pixels);

  // The session saves the setup and the result in the engine's form, as SolveSession stores
  // it: the solve's own vertices, on the triangulation the setup rebuilds.
  const QString session = bench.folder.filePath(QStringLiteral("photo.session.json"));
  ASSERT_TRUE(bench.window.SaveSessionAs(session));
  const formwork::Session saved = formwork::ReadSession(session.toStdString());
  EXPECT_EQ(saved.setup, bench.document().session().setup);
  // The setup as a constraints file, for running the same solve with `formwork image`.
  std::printf("setup: %s\n", saved.setup.dump().c_str());
  ASSERT_TRUE(saved.result.has_value());
  EXPECT_EQ(saved.result->positions, result->deformed);
  EXPECT_EQ(saved.result->report, result->ToJson());
  const formwork::Image photo = formwork::ReadImage(bench.photo_path);
  const formwork::ImageDeformationSetup saved_setup = formwork::ImageSessionSetup(saved, photo);
  EXPECT_EQ(formwork::ImageSolveMesh(photo.width, photo.height, saved_setup).mesh.faces(), result->mesh.mesh.faces());
  // The document keeps its own copy on the shown mesh.
  EXPECT_EQ(bench.document().session().result->positions.rows(), mesh.num_vertices());
  bench.document().undo_stack()->undo();
  EXPECT_FALSE(bench.document().session().result.has_value());
  EXPECT_FALSE(bench.document().image_solve().has_value());
  EXPECT_FALSE(bench.view().after_actor()->GetVisibility());
  EXPECT_THROW(dock.ExportImage(QString::fromStdString(out)), formwork::Error);

  // The saved session reopens with its constraints and result and exports the engine's
  // rendering of that session (what `formwork image PHOTO --constraints SETUP --out` writes),
  // byte for byte, and the same as the export before saving.
  ASSERT_TRUE(bench.window.OpenFile(session));
  ASSERT_TRUE(dock.active());
  EXPECT_EQ(dock.list().count(), 2);
  EXPECT_EQ(dock.last_result(), nullptr);
  ASSERT_TRUE(bench.document().session().result.has_value());
  EXPECT_TRUE(bench.view().after_actor()->GetVisibility());
  EXPECT_EQ(vtkPolyData::SafeDownCast(bench.view().after_actor()->GetMapper()->GetInput())->GetNumberOfPoints(),
            result->mesh.mesh.num_vertices());
  const std::string again = bench.folder.filePath(QStringLiteral("again.png")).toStdString();
  dock.ExportImage(QString::fromStdString(again));
  const formwork::Image reopened = formwork::ReadImage(again);
  const formwork::Image engine = formwork::DeformImage(photo, saved_setup, formwork::GlobalPluginRegistry()).warp.image;
  ASSERT_EQ(reopened.width, engine.width);
  ASSERT_EQ(reopened.height, engine.height);
  ASSERT_EQ(reopened.channels, engine.channels);
  size_t differing = 0;
  for (size_t i = 0; i < engine.pixels.size(); ++i) differing += reopened.pixels[i] != engine.pixels[i];
  std::printf("export after save and reopen against the engine's rendering of the session: %zu of %zu bytes differ\n",
              differing, engine.pixels.size());
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(reopened.pixels, exported.pixels);
  // The saved file is a script's session: solving it again there gives the stored result.
  formwork::Session resolved = formwork::ReadSession(session.toStdString());
  formwork::SolveSession(resolved, formwork::GlobalPluginRegistry());
  EXPECT_EQ(resolved.result->positions, saved.result->positions);

  // Saved again after the setup changed, the old solve's triangulation no longer fits: the
  // result is saved on the shown mesh (and exported on it) instead.
  nlohmann::json edited = bench.document().session().setup;
  edited["constraints"].push_back(nlohmann::json::parse(R"({"type": "pin", "points": [[100, 100]]})"));
  bench.document().Push(new SetSetupCommand(&bench.document(), edited, "pin"));
  const QString resaved = bench.folder.filePath(QStringLiteral("edited.session.json"));
  ASSERT_TRUE(bench.window.SaveSessionAs(resaved));
  const formwork::Session edited_saved = formwork::ReadSession(resaved.toStdString());
  ASSERT_TRUE(edited_saved.result.has_value());
  EXPECT_EQ(edited_saved.result->positions, bench.document().session().result->positions);
  EXPECT_EQ(edited_saved.result->positions.rows(), mesh.num_vertices());
}

// A session solved by a script (SolveSession: the result on the solve's own triangulation)
// opens in the workbench with its result carried over to the photo mesh the workbench shows:
// where the two meshes share a rest vertex the position is the solve's own, and the window
// shows the deformed mesh.
TEST(ImageMode, AScriptSolvedSessionOpensWithItsResultOnTheShownMesh) {
  QTemporaryDir folder;
  const std::string photo = Shared().photo_path;
  formwork::Session session = formwork::NewSession(photo);
  session.setup = nlohmann::json::parse(R"({"constraints": [
      {"type": "straight", "polyline": [[20, 30], [80, 42], [140, 30]]},
      {"type": "pin", "points": [[20, 100]]}]})");
  formwork::SolveSession(session, formwork::GlobalPluginRegistry());
  const std::string path = folder.filePath(QStringLiteral("scripted.session.json")).toStdString();
  formwork::WriteSession(session, path);

  const formwork::Image image = formwork::ReadImage(photo);
  const formwork::Mesh solve_mesh =
      formwork::ImageSolveMesh(image.width, image.height, formwork::ImageSessionSetup(session, image)).mesh;
  ASSERT_EQ(session.result->positions.rows(), solve_mesh.num_vertices());
  const WorkbenchFile file = ReadWorkbenchFile(path);
  ASSERT_NE(solve_mesh.num_vertices(), file.mesh.num_vertices());
  ASSERT_TRUE(file.session.result.has_value());
  ASSERT_EQ(file.session.result->positions.rows(), file.mesh.num_vertices());
  int shared = 0;
  for (int v = 0; v < file.mesh.num_vertices(); ++v) {
    for (int w = 0; w < solve_mesh.num_vertices(); ++w) {
      if (file.mesh.positions().row(v) != solve_mesh.positions().row(w)) continue;
      ++shared;
      EXPECT_NEAR((file.session.result->positions.row(v) - session.result->positions.row(w)).norm(), 0.0, 1e-9)
          << "vertex " << v;
    }
  }
  // The photo's corners and border vertices at least (66 of 192 here: the curves move the
  // interior Steiner points).
  EXPECT_GE(shared, 4);

  MainWindow& window = *Shared().window;
  ASSERT_TRUE(window.OpenFile(QString::fromStdString(path)));
  EXPECT_EQ(window.document()->mesh().positions(), file.session.result->positions);

  // Export renders on the solve's own triangulation, as `formwork image PHOTO --constraints
  // SETUP --out` does: the engine's DeformImage of the same setup, pixel for pixel.
  auto* dock = window.findChild<ImageModeDock*>();
  ASSERT_NE(dock, nullptr);
  ASSERT_TRUE(dock->active());
  const std::string exported_path = folder.filePath(QStringLiteral("exported.png")).toStdString();
  dock->ExportImage(QString::fromStdString(exported_path));
  const formwork::Image exported = formwork::ReadImage(exported_path);
  const formwork::Image engine =
      formwork::DeformImage(image, formwork::ImageSessionSetup(session, image), formwork::GlobalPluginRegistry()).warp.image;
  ASSERT_EQ(exported.width, engine.width);
  ASSERT_EQ(exported.height, engine.height);
  ASSERT_EQ(exported.channels, engine.channels);
  size_t differing = 0;
  for (size_t i = 0; i < engine.pixels.size(); ++i) differing += exported.pixels[i] != engine.pixels[i];
  std::printf("export of the script-solved session against DeformImage's rendering: %zu of %zu bytes differ\n",
              differing, engine.pixels.size());
  EXPECT_EQ(differing, 0u);
  // The compare view shows the same triangulation.
  EXPECT_EQ(vtkPolyData::SafeDownCast(dock->view().after_actor()->GetMapper()->GetInput())->GetNumberOfPoints(),
            solve_mesh.num_vertices());
  // With another result on screen (here none) the stored solve is not exported; undo brings
  // the opened result back, and with it the same export.
  window.document()->Push(new SetResultCommand(window.document(), std::nullopt, "clear"));
  EXPECT_THROW(dock->ExportImage(QString::fromStdString(exported_path)), formwork::Error);
  window.document()->undo_stack()->undo();
  dock->ExportImage(QString::fromStdString(exported_path));
  EXPECT_EQ(formwork::ReadImage(exported_path).pixels, engine.pixels);
}

// The main window's own view shows an image session's photo textured too (the image mode's
// view is only one of the two): the texture is the photo, each vertex's texture coordinates
// are its rest position over the photo's size, also after a deformation moved the vertices,
// and the reflection lines or a map take the photo's place while they are on.
TEST(ImageMode, TheCentralViewShowsThePhotoTextured) {
  Bench bench;
  MeshView& central = *bench.window.view();
  ASSERT_NE(central.photo_texture(), nullptr);
  EXPECT_EQ(central.actor()->GetTexture(), central.photo_texture());
  auto* pixels = vtkImageData::SafeDownCast(central.photo_texture()->GetInput());
  ASSERT_NE(pixels, nullptr);
  int dims[3];
  pixels->GetDimensions(dims);
  EXPECT_EQ(dims[0], kPhotoWidth);
  EXPECT_EQ(dims[1], kPhotoHeight);
  const formwork::Mesh& mesh = bench.document().source_mesh();
  const auto check_coordinates = [&] {
    vtkDataArray* tcoords = central.poly_data()->GetPointData()->GetTCoords();
    ASSERT_NE(tcoords, nullptr);
    ASSERT_EQ(tcoords->GetNumberOfTuples(), mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      ASSERT_NEAR(tcoords->GetComponent(v, 0), mesh.positions()(v, 0) / kPhotoWidth, 1e-6) << v;
      ASSERT_NEAR(tcoords->GetComponent(v, 1), mesh.positions()(v, 1) / kPhotoHeight, 1e-6) << v;
    }
  };
  check_coordinates();
  // Upright: photo x to the right and y down on screen, as in the image mode's view.
  central.ResetView();
  const auto on_screen = [&](double x, double y) {
    formwork::Positions point(1, 3);
    point << x, y, 0.0;
    const ProjectedVertices projected = ProjectToWidget(central, point);
    return Eigen::Vector2d(projected.xy(0, 0), projected.xy(0, 1));
  };
  EXPECT_LT(on_screen(10, 60).x(), on_screen(150, 60).x());
  EXPECT_LT(on_screen(80, 10).y(), on_screen(80, 110).y());
  const std::string path = ShotPath("image_central.png");
  SaveScreenshot(central, QString::fromStdString(path));
  ASSERT_FALSE(QImage(QString::fromStdString(path)).isNull());

  // A result moves the vertices; the texture coordinates stay those of the rest positions.
  formwork::SessionResult moved;
  moved.positions = mesh.positions();
  moved.positions.col(0) *= 0.8;
  bench.document().Push(new SetResultCommand(&bench.document(), moved, "squeeze"));
  double p[3];
  central.poly_data()->GetPoint(5, p);
  EXPECT_DOUBLE_EQ(p[0], moved.positions(5, 0));
  EXPECT_EQ(central.actor()->GetTexture(), central.photo_texture());
  check_coordinates();

  // Reflection lines replace the photo while they are on.
  bench.window.reflection_action()->setChecked(true);
  EXPECT_EQ(central.actor()->GetTexture(), central.reflection_texture());
  bench.window.reflection_action()->setChecked(false);
  EXPECT_EQ(central.actor()->GetTexture(), central.photo_texture());
  check_coordinates();
  bench.document().undo_stack()->undo();

  // A mesh session shows no photo.
  QTemporaryDir folder;
  const QString mesh_path = folder.filePath(QStringLiteral("flat.off"));
  formwork::WriteMesh(mesh, mesh_path.toStdString());
  ASSERT_TRUE(bench.window.OpenFile(mesh_path));
  EXPECT_FALSE(central.has_photo_texture());
  EXPECT_EQ(central.actor()->GetTexture(), nullptr);
}

TEST(ImageMode, PolygonClosedByDoubleClickAndABadOneFailsWithOneLine) {
  Bench bench;
  ImageModeDock& dock = *bench.dock;
  dock.factor().setValue(1.5);
  dock.tool_action(ImageModeDock::Tool::kPolygon)->trigger();
  // A bow tie: its edges cross, which the engine refuses for an area constraint.
  bench.Click({40, 30});
  bench.Click({120, 90});
  bench.Click({120, 30});
  // A double click as the window system delivers it: press, release, then the second press as
  // a double-click event (QTest::mouseDClick sends only that last part).
  const QPoint last = bench.WidgetPixel({40, 90});
  QTest::mousePress(&bench.view(), Qt::LeftButton, Qt::NoModifier, last);
  QTest::mouseRelease(&bench.view(), Qt::LeftButton, Qt::NoModifier, last);
  QTest::mouseDClick(&bench.view(), Qt::LeftButton, Qt::NoModifier, last);
  ASSERT_EQ(bench.Constraints().size(), 1u);
  EXPECT_EQ(bench.Constraints()[0]["type"], "area");
  EXPECT_EQ(bench.Constraints()[0]["polygon"].size(), 4u);
  EXPECT_DOUBLE_EQ(bench.Constraints()[0]["factor"].get<double>(), 1.5);
  EXPECT_TRUE(dock.pending().empty());

  QSignalSpy failed(&dock, &ImageModeDock::deformFailed);
  dock.Deform();
  // The setup may be refused before the thread starts (then the signal has already come).
  if (failed.isEmpty()) ASSERT_TRUE(failed.wait(60000));
  const QString message = failed.at(0).at(0).toString();
  std::printf("bad polygon: %s\n", qPrintable(message));
  EXPECT_TRUE(message.contains(QStringLiteral("constraints[0]"))) << message.toStdString();
  EXPECT_FALSE(message.contains(QLatin1Char('\n')));
  EXPECT_FALSE(bench.document().session().result.has_value());
  EXPECT_FALSE(dock.running());
}

}  // namespace
}  // namespace formwork_gui
