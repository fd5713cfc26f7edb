// SPDX-License-Identifier: MIT
// Tests of formwork-gui's parts below the command line: option parsing, the Mesh -> vtkPolyData
// conversion, and the main window's title, status bar, File > Open error path and Reset view
// shortcut. Runs under Xvfb (QApplication and an OpenGL context need a display), so it has its
// own main() that sets the OpenGL format first, as formwork-gui does.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QMessageBox>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "command_line.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "main_window.h"
#include "mesh_to_vtk.h"
#include "mesh_view.h"
#include "screenshot.h"
#include "workbench_settings.h"

namespace formwork_gui {
namespace {

CommandLine Parse(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "formwork-gui");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  return ParseCommandLine(static_cast<int>(argv.size()), argv.data());
}

TEST(ParseViewSize, AcceptsWidthByHeight) {
  EXPECT_EQ(ParseViewSize("800x600"), QSize(800, 600));
  EXPECT_EQ(ParseViewSize("16X16"), QSize(16, 16));
  EXPECT_EQ(ParseViewSize("8192x100"), QSize(8192, 100));
}

TEST(ParseViewSize, RefusesOtherText) {
  for (const char* text : {"", "800", "800x", "x600", "800x600x3", "-800x600", "15x600",
                           "8193x600", "800*600", "99999999x1"}) {
    EXPECT_FALSE(ParseViewSize(text).isValid()) << text;
  }
}

TEST(ParseCommandLine, ReadsMeshScreenshotAndSize) {
  const CommandLine line = Parse({"bunny.off", "--screenshot", "out.png", "--size", "640x480"});
  EXPECT_FALSE(line.exit_now);
  EXPECT_EQ(line.options.mesh_path, "bunny.off");
  EXPECT_EQ(line.options.screenshot_path, "out.png");
  EXPECT_EQ(line.options.view_size, QSize(640, 480));
}

TEST(ParseCommandLine, DefaultsToInteractiveWithoutMesh) {
  const CommandLine line = Parse({});
  EXPECT_FALSE(line.exit_now);
  EXPECT_TRUE(line.options.mesh_path.isEmpty());
  EXPECT_TRUE(line.options.screenshot_path.isEmpty());
  EXPECT_EQ(line.options.view_size, QSize(1024, 768));
}

TEST(ParseCommandLine, UsageErrorsExitWithTwoAndOneLine) {
  for (const std::vector<std::string>& arguments :
       std::vector<std::vector<std::string>>{{"--bogus"},
                                             {"a.off", "b.off"},
                                             {"--size", "big", "a.off"},
                                             {"--screenshot", "out.png"},
                                             {"a.off", "--screenshot"}}) {
    const CommandLine line = Parse(arguments);
    EXPECT_TRUE(line.exit_now) << arguments.front();
    EXPECT_EQ(line.exit_code, 2) << arguments.front();
    EXPECT_FALSE(line.message.contains('\n')) << line.message.toStdString();
    EXPECT_TRUE(line.message.startsWith("formwork-gui: ")) << line.message.toStdString();
  }
}

TEST(ParseCommandLine, HelpWinsOverMistakes) {
  const CommandLine line = Parse({"--bogus", "--help"});
  EXPECT_TRUE(line.exit_now);
  EXPECT_EQ(line.exit_code, 0);
  EXPECT_TRUE(line.message.contains("--screenshot"));
}

TEST(MeshToPolyData, CopiesPointsTrianglesAndNormals) {
  const formwork::Mesh mesh = formwork::MakeIcosphere(2.0, 2);
  const vtkSmartPointer<vtkPolyData> poly_data = MeshToPolyData(mesh);
  ASSERT_EQ(poly_data->GetNumberOfPoints(), mesh.num_vertices());
  ASSERT_EQ(poly_data->GetNumberOfPolys(), mesh.num_faces());

  const formwork::Positions positions = mesh.positions();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    double point[3];
    poly_data->GetPoint(v, point);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(point[k], positions(v, k));
  }

  const formwork::FaceIndices faces = mesh.faces();
  vtkNew<vtkIdList> ids;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    poly_data->GetPolys()->GetCellAtId(f, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(ids->GetId(k), faces(f, k));
  }

  // On a sphere around the origin the outward unit normal is the position over the radius.
  vtkDataArray* normals = poly_data->GetPointData()->GetNormals();
  ASSERT_NE(normals, nullptr);
  ASSERT_EQ(normals->GetNumberOfTuples(), mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    double normal[3];
    normals->GetTuple(v, normal);
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
    EXPECT_GT(n.dot(positions.row(v).transpose() / 2.0), 0.99);
  }
}

TEST(MeshToPolyData, EmptyMeshGivesEmptyPolyData) {
  const vtkSmartPointer<vtkPolyData> poly_data = MeshToPolyData(formwork::Mesh());
  EXPECT_EQ(poly_data->GetNumberOfPoints(), 0);
  EXPECT_EQ(poly_data->GetNumberOfPolys(), 0);
}

QString StatusCounts(const MainWindow& window) {
  QString text;
  for (const QLabel* label : window.statusBar()->findChildren<QLabel*>()) {
    if (label->text().contains("vertices") || label->text().contains("No mesh")) {
      text = label->text();
    }
  }
  return text;
}

// Closes the next modal message box once it is up and hands back its text.
void CloseNextMessageBox(QString* text) {
  QTimer::singleShot(0, [text] {
    QElapsedTimer timer;
    timer.start();
    while (timer.elapsed() < 5000) {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        *text = box->text();
        box->accept();
        return;
      }
      QApplication::processEvents();
    }
  });
}

TEST(MainWindow, StartsEmpty) {
  MainWindow window;
  EXPECT_EQ(window.windowTitle(), "Formwork");
  EXPECT_EQ(StatusCounts(window), "No mesh");
  EXPECT_FALSE(window.view()->has_mesh());
}

TEST(MainWindow, OpenMeshShowsFileNameAndCounts) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = dir.filePath("sphere.off");
  const formwork::Mesh sphere = formwork::MakeIcosphere(1.0, 2);
  formwork::WriteMesh(sphere, path.toStdString());

  MainWindow window;
  ASSERT_TRUE(window.OpenMesh(path));
  EXPECT_EQ(window.windowTitle(), "sphere.off - Formwork");
  EXPECT_EQ(StatusCounts(window), QStringLiteral("%1 vertices, %2 faces")
                                      .arg(QLocale().toString(sphere.num_vertices()))
                                      .arg(QLocale().toString(sphere.num_faces())));
  EXPECT_TRUE(window.view()->has_mesh());
}

TEST(MainWindow, OpenMeshShowsTheEngineErrorAndKeepsTheMesh) {
  MainWindow window;
  window.ShowMesh(formwork::MakeIcosphere(1.0, 1), "/meshes/first.off");
  const QString missing = QDir::temp().filePath("formwork_gui_test_no_such_mesh.off");
  std::string expected;
  try {
    formwork::ReadMesh(missing.toStdString());
  } catch (const formwork::Error& error) {
    expected = error.what();
  }
  ASSERT_FALSE(expected.empty()) << "the engine read a file that does not exist";

  QString shown;
  CloseNextMessageBox(&shown);
  EXPECT_FALSE(window.OpenMesh(missing));
  EXPECT_EQ(shown.toStdString(), expected);
  EXPECT_EQ(window.windowTitle(), "first.off - Formwork");
  EXPECT_TRUE(window.view()->has_mesh());
}

TEST(MainWindow, KeyRResetsTheViewAndOtherKeysDoNothing) {
  MainWindow window;
  window.ShowMesh(formwork::MakeTorus(1.0, 0.3, 32, 16), "torus.off");
  window.ResizeViewTo(QSize(320, 240), /*fixed=*/false);
  window.show();
  QApplication::setActiveWindow(&window);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.view()->setFocus();

  vtkCamera* camera = window.view()->renderer()->GetActiveCamera();
  double home[3];
  camera->GetPosition(home);
  camera->Azimuth(50.0);
  camera->Elevation(20.0);
  camera->Dolly(1.5);
  double moved[3];
  camera->GetPosition(moved);
  ASSERT_GT((Eigen::Vector3d(moved) - Eigen::Vector3d(home)).norm(), 0.1);

  // VTK's own bindings ('w' wireframe, 'r' reset) must not fire; the window's action does.
  QTest::keyClick(window.view(), Qt::Key_W);
  EXPECT_EQ(window.view()->actor()->GetProperty()->GetRepresentation(), VTK_SURFACE);
  QTest::keyClick(window.view(), Qt::Key_R);
  double reset[3];
  camera->GetPosition(reset);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(reset[k], home[k], 1e-9);
}

TEST(SaveScreenshot, WritesAPngOfTheViewSize) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  MainWindow window;
  window.ShowMesh(formwork::MakeIcosphere(1.0, 3), "sphere.off");
  window.ResizeViewTo(QSize(200, 150), /*fixed=*/true);
  window.show();
  const QString path = dir.filePath("shot.png");
  SaveScreenshot(*window.view(), path);
  const QImage image(path);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(200, 150));
  // The centre is on the sphere, the corner is background.
  EXPECT_NE(image.pixel(100, 75), image.pixel(0, 0));
  // Only the final file is left: the temporary file was renamed.
  EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files), QStringList{"shot.png"});
}

TEST(SaveScreenshot, UnwritablePathThrowsNamingIt) {
  MainWindow window;
  window.ShowMesh(formwork::MakeIcosphere(1.0, 1), "sphere.off");
  window.ResizeViewTo(QSize(64, 48), /*fixed=*/true);
  window.show();
  const QString path = QStringLiteral("/nonexistent_formwork_dir/shot.png");
  try {
    SaveScreenshot(*window.view(), path);
    FAIL() << "no error for an unwritable path";
  } catch (const formwork::Error& error) {
    EXPECT_EQ(error.where(), path.toStdString());
    EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace formwork_gui
