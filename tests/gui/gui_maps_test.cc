// SPDX-License-Identifier: MIT
// The "energy per face" map of a solved mesh session (gui/workbench_maps.h): a face map whose
// values are the engine's per-face energies of the solve and sum to the report's final cost,
// shown with a legend, one map per term, refused with a one-line status message where there is
// no result. Runs under Xvfb; writes a screenshot that check_screenshot.py checks.
#include <string>
#include <vector>

#include <QApplication>
#include <QComboBox>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPolyData.h>
#include <vtkScalarBarActor.h>

#include <gtest/gtest.h>

#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "main_window.h"
#include "mesh_view.h"
#include "screenshot.h"
#include "workbench_document.h"
#include "workbench_maps.h"
#include "workbench_settings.h"

namespace formwork_gui {
namespace {

// A sphere whose upper cap is shrunk to 70 % of its area, solved by the engine and saved.
struct SolvedSphere {
  QTemporaryDir dir;
  std::string mesh_path;
  std::string session_path;
  formwork::Session session;

  SolvedSphere() {
    mesh_path = dir.filePath("sphere.off").toStdString();
    session_path = dir.filePath("sphere.session.json").toStdString();
    const formwork::Mesh sphere = formwork::MakeIcosphere(1.0, 3);
    formwork::WriteMesh(sphere, mesh_path);
    nlohmann::json cap = nlohmann::json::array();
    const formwork::FaceIndices faces = sphere.faces();
    for (int f = 0; f < sphere.num_faces(); ++f) {
      double z = 0;
      for (int k = 0; k < 3; ++k) z += sphere.point(faces(f, k)).z() / 3;
      if (z > 0.5) cap.push_back(f);
    }
    session = formwork::NewSession(mesh_path);
    session.setup = {{"weights", {{"conformal", 1.0}, {"areal", 1.0}, {"position", 0.001}}},
                     {"constraints", {{{"type", "area"}, {"patch", {{"faces", cap}}}, {"factor", 0.7}}}},
                     {"solver", {{"max_iterations", 30}}}};
    formwork::SolveSession(session, formwork::GlobalPluginRegistry());
    formwork::WriteSession(session, session_path);
  }
};

TEST(EnergyMap, ShowsThePerFaceEnergiesOfTheSolveWithALegend) {
  SolvedSphere solved;
  const double final_cost = solved.session.result->report.at("final_cost").get<double>();
  MainWindow window(nullptr, /*use_settings=*/false);
  window.ResizeViewTo(QSize(640, 480), /*fixed=*/true);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.OpenFile(QString::fromStdString(solved.session_path)));
  ASSERT_GE(window.map_chooser()->findData(QStringLiteral("energy")), 0);

  ASSERT_TRUE(window.ShowMap("energy"));
  const formwork::Mesh& mesh = window.document()->source_mesh();
  vtkDataArray* shown = window.view()->poly_data()->GetCellData()->GetScalars();
  ASSERT_NE(shown, nullptr);
  ASSERT_EQ(shown->GetNumberOfTuples(), mesh.num_faces());
  double sum = 0, lowest = 1e300, highest = -1e300;
  for (vtkIdType f = 0; f < shown->GetNumberOfTuples(); ++f) {
    const double value = shown->GetTuple1(f);
    sum += value;
    lowest = std::min(lowest, value);
    highest = std::max(highest, value);
  }
  std::printf("energy per face: sum %.9g, report's final cost %.9g, faces %.3g to %.3g\n", sum, final_cost, lowest,
              highest);
  EXPECT_NEAR(sum, final_cost, 1e-9 * final_cost);
  EXPECT_GE(lowest, 0.0);
  vtkScalarBarActor* legend = window.view()->scalar_bar();
  ASSERT_TRUE(legend->GetVisibility());
  EXPECT_STREQ(legend->GetTitle(), "F per face");
  SaveScreenshot(*window.view(), QString(FORMWORK_GUI_MAPS_SHOT_DIR) + "/maps_energy.png");

  // One map per term, named as in the report, now listed; their sum is the total map.
  WorkbenchMaps maps(window.document());
  maps.Compute("energy");
  double terms_sum = 0;
  int terms = 0;
  for (const MapInfo& info : maps.Available()) {
    if (!info.id.startsWith("energy:")) continue;
    ++terms;
    const MapValues values = maps.Compute(info.id);
    EXPECT_EQ(values.domain, MapDomain::kFace);
    terms_sum += values.values.sum();
  }
  EXPECT_EQ(terms, 4);  // conformal, areal, position, the area constraint
  // The area constraint's energy lies on the cap: on every face it constrains, and only on
  // faces whose corners are all corners of the cap.
  const MapValues area = maps.Compute("energy:constraints[0] (area)");
  const formwork::FaceIndices faces = mesh.faces();
  std::vector<bool> cap_face(mesh.num_faces(), false), cap_vertex(mesh.num_vertices(), false);
  for (const auto& f : solved.session.setup["constraints"][0]["patch"]["faces"]) {
    cap_face[f.get<int>()] = true;
    for (int k = 0; k < 3; ++k) cap_vertex[faces(f.get<int>(), k)] = true;
  }
  int loaded = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (cap_face[f]) EXPECT_GT(area.values[f], 0.0) << "face " << f;
    if (area.values[f] == 0.0) continue;
    ++loaded;
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(cap_vertex[faces(f, k)]) << "face " << f;
  }
  std::printf("area constraint: %.6g over %d faces\n", area.values.sum(), loaded);
  EXPECT_NEAR(terms_sum, final_cost, 1e-9 * final_cost);
  ASSERT_TRUE(window.ShowMap("energy:energy.conformal"));
  EXPECT_STREQ(window.view()->scalar_bar()->GetTitle(), "energy.conformal");
}

TEST(EnergyMap, IsNotOfferedWithoutAResultAndRefusedInOneLine) {
  QTemporaryDir dir;
  const std::string mesh_path = dir.filePath("plain.off").toStdString();
  formwork::WriteMesh(formwork::MakeIcosphere(1.0, 2), mesh_path);
  MainWindow window(nullptr, /*use_settings=*/false);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.OpenFile(QString::fromStdString(mesh_path)));
  EXPECT_LT(window.map_chooser()->findData(QStringLiteral("energy")), 0);
  EXPECT_FALSE(window.ShowMap("energy"));
  EXPECT_EQ(window.statusBar()->currentMessage(), "map energy: not available for this document");
}

}  // namespace
}  // namespace formwork_gui
