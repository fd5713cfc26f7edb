// SPDX-License-Identifier: MIT
// The constraint tools and weight painting on bunny00, driven the way a user drives them: mouse
// events on the 3D view at the pixels where known vertices appear. A curve drawn by clicks gets
// a length factor of 0.5 and is solved; a painting drag must change exactly the vertices under
// the brush, as computed here from the brush radius and VTK's own projection of the vertices;
// undo must restore the field. Each state is saved as a PNG that the ctest entries after this
// one check with check_screenshot.py.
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
#include <QDir>
#include <QDoubleSpinBox>
#include <QMainWindow>
#include <QMouseEvent>
#include <QSlider>
#include <QSpinBox>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "build_tree_plugins.h"
#include "constraint_dock.h"
#include "constraint_set.h"
#include "constraint_solver.h"
#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/selection.h"
#include "formwork/session.h"
#include "mesh_view.h"
#include "paint_dock.h"
#include "paint_tool.h"
#include "screenshot.h"
#include "tools/curve_tool.h"
#include "tools/selection_tool.h"
#include "tools/tool_docks.h"
#include "tools/view_picking.h"

namespace formwork_gui {
namespace {

constexpr int kViewWidth = 640;
constexpr int kViewHeight = 480;
// Why halving a curve takes many steps: the length constraint is one global residual (the
// curve's length), and the Gauss-Newton step that meets its linearization in one go would
// shrink the curve's short segments past zero and fold triangles, so the line search keeps a
// half to a thirty-second of it (measured on bunny00, a curve between vertices 100 and 20000,
// factor 0.5, weight 100: step sizes 0.5, 0.25, 0.25, 0.0625, 0.25, 0.125, ...; length ratio
// 0.70 after 8 steps, 0.531 after 25; on this test's curve 0.645 after 8 and 0.561 after 25,
// the step sizes of the 25 between 1/2 and 1/32). Neither the weights nor the stopping test
// are the cause: F still falls by 0.1 % to 20 % per step, far above eps_F, and the solver stops
// only at max_iterations. So the test runs the dock's default solve (50 iterations, what Solve
// does unless the user changes it) and asserts what that real solve reaches: ratio 0.509.
constexpr int kSolveIterations = 50;
// |achieved / input length - 0.5| after that solve (deterministic; measured 0.0092).
constexpr double kLengthTolerance = 0.02;

const formwork::Mesh& Bunny() {
  static const formwork::Mesh mesh = formwork::ReadMesh(std::string(FORMWORK_TEST_MESH_DIR) + "/bunny00.off");
  return mesh;
}

std::string ShotPath(const std::string& name) { return std::string(FORMWORK_GUI_TOOLS_SHOT_DIR) + "/" + name; }

// A window like the application's: the view in the middle, the tool docks beside it.
struct Workbench {
  QMainWindow window;
  QUndoStack undo;
  MeshView* view = nullptr;
  ToolDocks* docks = nullptr;
  ConstraintDock* constraints = nullptr;
  PaintDock* paint = nullptr;

  Workbench() {
    view = new MeshView(&window);
    window.setCentralWidget(view);
    view->setFixedSize(kViewWidth, kViewHeight);
    docks = new ToolDocks(window, *view, &undo, formwork::testing::BuildTreePlugins());
    constraints = &docks->constraints();
    paint = &docks->paint();
    view->SetMesh(Bunny());
    docks->SetMesh(Bunny());
    window.show();
    QApplication::setActiveWindow(&window);
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&window));
    view->setFocus();
    view->renderWindow()->Render();
  }
};

// Widget coordinates of every vertex through VTK's own world -> display transform (not the
// tools' matrix code), and the display depth.
struct Projection {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> depth;
};
Projection ProjectWithRenderer(MeshView& view, const formwork::Mesh& mesh) {
  Projection projection;
  vtkRenderer* renderer = view.renderer();
  const int height = view.renderWindow()->GetSize()[1];
  const double ratio = view.devicePixelRatioF();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.point(v);
    renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    renderer->WorldToDisplay();
    const double* d = renderer->GetDisplayPoint();
    projection.xy.emplace_back(d[0] / ratio, (height - 1 - d[1]) / ratio);
    projection.depth.push_back(d[2]);
  }
  return projection;
}

// The vertex a user sees near widget point `target`: of the vertices projecting within 2 pixels
// of it, the nearest to the camera.
int VisibleVertexNear(const Projection& projection, Eigen::Vector2d target) {
  int best = -1;
  for (size_t v = 0; v < projection.xy.size(); ++v) {
    if ((projection.xy[v] - target).norm() > 2.0) continue;
    if (best < 0 || projection.depth[v] < projection.depth[best]) best = static_cast<int>(v);
  }
  return best;
}

QPoint Pixel(const Projection& projection, int v) {
  return QPoint(static_cast<int>(std::lround(projection.xy[v].x())), static_cast<int>(std::lround(projection.xy[v].y())));
}

void SendMove(QWidget* widget, QPoint position) {
  QMouseEvent move(QEvent::MouseMove, position, widget->mapToGlobal(position), Qt::NoButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(widget, &move);
}

void SaveAndCheck(MeshView& view, const std::string& name) {
  const std::string path = ShotPath(name);
  SaveScreenshot(view, QString::fromStdString(path));
  const QImage image(QString::fromStdString(path));
  ASSERT_FALSE(image.isNull()) << path;
  EXPECT_EQ(image.size(), QSize(kViewWidth, kViewHeight));
}

// The soft position weight against rigid drift: the GUI's own setups get k_pos = 0.001 while
// nothing holds the mesh and 0 (the engine's default) once something does; a setup loaded with
// its own weights keeps them (so the GUI solves it as `formwork deform` does), and a weight the
// user set stays.
TEST(ConstraintSet, PositionWeightAgainstDriftOnlyWhileNothingIsFixed) {
  ConstraintSet set;
  ToolConstraint length;
  length.control_vertices = {100, 20000};
  set.Add(length);
  EXPECT_FALSE(set.holds_mesh());
  EXPECT_EQ(set.position_weight(), kDriftPositionWeight);
  EXPECT_EQ(set.ToSetupJson({})["weights"]["position"], kDriftPositionWeight);
  set.SetFixed({3, 1});
  EXPECT_TRUE(set.holds_mesh());
  EXPECT_EQ(set.position_weight(), 0.0);
  EXPECT_FALSE(set.ToSetupJson({})["weights"].contains("position"));
  set.SetFixed({});
  ToolConstraint handle;
  handle.type = "position";
  handle.vertices = {7};
  set.Add(handle);
  EXPECT_EQ(set.position_weight(), 0.0);

  set.FromSetupJson(nlohmann::json::parse(R"({"weights": {"conformal": 1, "areal": 2},
      "constraints": [{"type": "length", "path": {"vertices": [1, 2], "closed": false}, "factor": 0.5}]})"));
  EXPECT_EQ(set.position_weight(), 0.0);
  EXPECT_EQ(set.ToSetupJson({})["weights"], nlohmann::json::parse(R"({"conformal": 1, "areal": 2})"));

  set.Clear();
  set.SetPositionWeight(0.25);
  set.SetFixed({0});
  EXPECT_EQ(set.position_weight(), 0.25);
  EXPECT_EQ(set.ToSetupJson({})["weights"]["position"], 0.25);
  EXPECT_THROW(set.SetPositionWeight(-1.0), formwork::Error);
  EXPECT_THROW(set.SetPositionWeight(std::nan("")), formwork::Error);
  EXPECT_EQ(set.position_weight(), 0.25);
}

TEST(ConstraintTools, CurveDrawnByClicksWithLengthFactorHalfIsSolved) {
  Workbench bench;
  MeshView& view = *bench.view;
  ConstraintDock& dock = *bench.constraints;
  const Projection projection = ProjectWithRenderer(view, Bunny());

  // Three vertices across the bunny's body, where the user would click.
  std::vector<int> expected;
  for (const Eigen::Vector2d& target : {Eigen::Vector2d(0.36 * kViewWidth, 0.55 * kViewHeight),
                                       Eigen::Vector2d(0.50 * kViewWidth, 0.50 * kViewHeight),
                                       Eigen::Vector2d(0.64 * kViewWidth, 0.58 * kViewHeight)}) {
    const int v = VisibleVertexNear(projection, target);
    ASSERT_GE(v, 0) << "no vertex near (" << target.x() << ", " << target.y() << ")";
    expected.push_back(v);
  }

  dock.curve_action()->trigger();
  ASSERT_TRUE(dock.curve_tool().active());
  for (int v : expected) {
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, Pixel(projection, v));
    QTest::qWait(300);  // no double click
  }
  EXPECT_EQ(dock.curve_tool().controls(), expected);
  SaveAndCheck(view, "tools_curve_drawn.png");
  QTest::keyClick(&view, Qt::Key_Return);
  ASSERT_EQ(dock.constraints().size(), 1);
  EXPECT_EQ(dock.constraints().at(0).type, "length");
  EXPECT_EQ(dock.constraints().at(0).control_vertices, expected);

  // The user types 0.5 into the value cell of the curve's row.
  QTableWidget& table = dock.table();
  ASSERT_EQ(table.rowCount(), 1);
  table.item(0, ConstraintDock::kValue)->setText(QStringLiteral("0.5"));
  ASSERT_TRUE(dock.constraints().at(0).use_factor);
  ASSERT_DOUBLE_EQ(dock.constraints().at(0).value, 0.5);
  // At the default weight 1 the length energy (relative to the rest length) balances the
  // preservation energies of the whole bunny and halving a curve is a compromise; the user
  // makes the constraint dominate.
  table.item(0, ConstraintDock::kWeight)->setText(QStringLiteral("100"));
  ASSERT_EQ(dock.constraints().at(0).weight, std::optional<double>(100.0));

  // Nothing is fixed: the dock's setup holds the mesh softly in place (k_pos = 0.001, thesis
  // 3.3.2), and the weights control shows it.
  EXPECT_EQ(dock.position_weight().value(), kDriftPositionWeight);
  EXPECT_EQ(dock.SetupJson()["weights"].value("position", 0.0), kDriftPositionWeight);

  dock.max_iterations().setValue(kSolveIterations);
  // The setup solved, for running the same solve with `formwork deform -c`.
  std::printf("setup: %s\n", dock.SetupJson().dump().c_str());
  dock.Solve();
  QTRY_VERIFY_WITH_TIMEOUT(dock.result() != nullptr, 600000);
  const formwork::DeformationResult& result = *dock.result();
  ASSERT_TRUE(result.positions.allFinite());

  const formwork::SurfacePath path = formwork::ShortestSurfacePath(Bunny(), expected, false);
  formwork::Mesh deformed = Bunny();
  deformed.SetPositions(result.positions);
  const double before = path.Length(Bunny());
  const double after = path.Length(deformed);
  const double ratio = after / before;
  std::printf("curve length: input %.6g, result %.6g, ratio %.6g (target 0.5) after %d iterations, %s\n", before,
              after, ratio, result.total_iterations, result.summary.termination.c_str());
  std::printf("step sizes:");
  for (const formwork::IterationReport& r : result.summary.iterations_report) std::printf(" %g", r.step_size);
  std::printf("\n");
  EXPECT_NEAR(ratio, 0.5, kLengthTolerance);

  // The list shows the achieved value the engine measured, which is the length above.
  ASSERT_EQ(result.constraints.size(), 1u);
  EXPECT_NEAR(result.constraints[0].achieved, after, 1e-9 * before);
  EXPECT_NEAR(result.constraints[0].target, 0.5 * before, 1e-9 * before);
  ASSERT_TRUE(dock.constraints().at(0).achieved.has_value());
  EXPECT_EQ(table.item(0, ConstraintDock::kAchieved)->text(), QString::number(result.constraints[0].achieved, 'g', 6));
  EXPECT_EQ(table.item(0, ConstraintDock::kTarget)->text(), QString::number(result.constraints[0].target, 'g', 6));
  // The preservation energies do not change under rigid motions; without the soft positions
  // the 50 steps moved the whole bunny out of view (its bounding box ended near x 6.1..7.0, y
  // 23.6..24.6, z -18.7..-17.9). With them the centroid stays put.
  const Eigen::RowVector3d centroid_before = Bunny().positions().colwise().mean();
  const Eigen::RowVector3d centroid_after = result.positions.colwise().mean();
  const double diagonal =
      (Bunny().positions().colwise().maxCoeff() - Bunny().positions().colwise().minCoeff()).norm();
  const double moved = (centroid_after - centroid_before).norm();
  std::printf("centroid moved %.4g (%.4g of the bounding box diagonal %.4g)\n", moved, moved / diagonal, diagonal);
  EXPECT_LT(moved, 0.01 * diagonal);
  view.ResetView();
  SaveAndCheck(view, "tools_curve_solved.png");

  // The setup saved in a session is the one solved: the engine reads it back as the same path.
  formwork::Session session = formwork::NewSession("bunny00.off");
  dock.StoreIn(session);
  const formwork::DeformationSetup parsed = formwork::ParseDeformationSetup(session.setup, Bunny(), "session");
  ASSERT_EQ(parsed.constraints.size(), 1u);
  EXPECT_DOUBLE_EQ(parsed.constraints[0].path.Length(Bunny()), before);
  EXPECT_EQ(parsed.weights.position, kDriftPositionWeight);
  ASSERT_TRUE(session.result.has_value());
  EXPECT_EQ(session.result->positions, result.positions);
}

TEST(PaintTool, DragChangesExactlyTheVerticesUnderTheBrushAndUndoRestoresThem) {
  Workbench bench;
  MeshView& view = *bench.view;
  PaintTool& tool = bench.paint->tool();
  bench.paint->radius().setValue(22.0);
  bench.paint->strength().setValue(0.75);
  ASSERT_EQ(tool.settings().radius, 22.0);
  ASSERT_EQ(tool.settings().falloff, BrushFalloff::kSmooth);
  ASSERT_EQ(tool.settings().mode, BrushMode::kAdd);
  const Eigen::VectorXd unpainted = tool.values();
  ASSERT_TRUE((unpainted.array() == 1.0).all());

  bench.paint->paint_action()->trigger();
  ASSERT_TRUE(tool.active());
  const Projection projection = ProjectWithRenderer(view, Bunny());

  // A drag across the body through four visible vertices; the brush dabs at each event. A
  // vertex counts as visible when the surface pick at its pixel snaps back to it (a vertex
  // near the target with the smallest depth can still lie behind a large front triangle, and
  // with triangles of a pixel or two, rounding to the event's whole pixel can move the snap to
  // a neighbour).
  std::vector<int> dab_vertices;
  for (double x : {0.40, 0.45, 0.50, 0.55}) {
    const Eigen::Vector2d target(x * kViewWidth, 0.52 * kViewHeight);
    std::vector<int> candidates;
    for (size_t v = 0; v < projection.xy.size(); ++v) {
      if ((projection.xy[v] - target).norm() <= 6.0) candidates.push_back(static_cast<int>(v));
    }
    std::sort(candidates.begin(), candidates.end(),
              [&](int a, int b) { return projection.depth[a] < projection.depth[b]; });
    int chosen = -1;
    for (int v : candidates) {
      if (PickVertex(view, Bunny(), QPointF(Pixel(projection, v))) == std::optional<int>(v)) {
        chosen = v;
        break;
      }
    }
    ASSERT_GE(chosen, 0) << "no visible vertex near x = " << x;
    dab_vertices.push_back(chosen);
  }
  QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, Pixel(projection, dab_vertices[0]));
  for (size_t i = 1; i < dab_vertices.size(); ++i) SendMove(&view, Pixel(projection, dab_vertices[i]));
  QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, Pixel(projection, dab_vertices.back()));

  // Expected: for every dab, the vertices connected to the dab's vertex through edges inside
  // the disc (strictly) of the brush radius around the event position, each raised by
  // strength * (1 - t^2)^2.
  const double radius = 22.0, strength = 0.75;
  const formwork::TriMesh& om = Bunny().om();
  Eigen::VectorXd expected_values = unpainted;
  std::set<int> expected;
  double closest_to_rim = 1e9;
  for (int seed : dab_vertices) {
    const QPoint pixel = Pixel(projection, seed);
    const Eigen::Vector2d centre(pixel.x(), pixel.y());
    const auto distance = [&](int v) { return (projection.xy[v] - centre).norm(); };
    std::set<int> reached{seed};
    std::vector<int> stack{seed};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const auto n : om.vv_range(om.vertex_handle(v))) {
        closest_to_rim = std::min(closest_to_rim, std::abs(distance(n.idx()) - radius));
        if (distance(n.idx()) < radius && reached.insert(n.idx()).second) stack.push_back(n.idx());
      }
    }
    for (int v : reached) {
      const double t = distance(v) / radius;
      expected_values[v] += strength * (1 - t * t) * (1 - t * t);
      expected.insert(v);
    }
  }
  // A vertex on the rim would make "under the brush" depend on rounding.
  ASSERT_GT(closest_to_rim, 1e-6);

  std::set<int> changed;
  for (Eigen::Index v = 0; v < tool.values().size(); ++v) {
    if (tool.values()[v] != unpainted[v]) changed.insert(static_cast<int>(v));
  }
  std::printf("painted %zu vertices in %zu dabs (radius %.1f px)\n", changed.size(), dab_vertices.size(), radius);
  EXPECT_GT(changed.size(), 4u * dab_vertices.size());
  EXPECT_EQ(changed, expected);
  for (int v : expected) EXPECT_NEAR(tool.values()[v], expected_values[v], 1e-9) << "vertex " << v;
  const Eigen::VectorXd painted = tool.values();
  SaveAndCheck(view, "tools_painted.png");

  // One stroke, one undoable edit.
  ASSERT_EQ(bench.undo.count(), 1);
  bench.undo.undo();
  EXPECT_EQ(tool.values(), unpainted);
  bench.undo.redo();
  EXPECT_EQ(tool.values(), painted);

  // Saved in the session and read back bit for bit.
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  formwork::Session session = formwork::NewSession(std::string(FORMWORK_TEST_MESH_DIR) + "/bunny00.off");
  tool.StoreIn(session);
  const std::string session_path = dir.filePath("bunny.session.json").toStdString();
  formwork::WriteSession(session, session_path);
  const formwork::Session read = formwork::ReadSession(session_path);
  ASSERT_EQ(read.fields.count(kAdaptiveWeightsField), 1u);
  EXPECT_EQ(read.fields.at(kAdaptiveWeightsField).values, painted);
  bench.undo.undo();
  tool.LoadFrom(read, session_path);
  EXPECT_EQ(tool.values(), painted);
}

TEST(ConstraintTools, SliderStartsALiveSolveAndCancelKeepsThePreviousResult) {
  Workbench bench;
  ConstraintDock& dock = *bench.constraints;
  ToolConstraint curve;
  curve.control_vertices = {100, 20000};
  dock.constraints().Add(curve);
  dock.SelectRow(0);
  ASSERT_TRUE(dock.factor_slider().isEnabled());
  dock.max_iterations().setValue(200);

  int iterations_seen = -1;
  bool cancelled = false;
  QObject::connect(&dock.runner(), &SolveRunner::Progress, [&](int iteration, double) { iterations_seen = iteration; });
  QObject::connect(&dock.runner(), &SolveRunner::Cancelled, [&](bool superseded) { cancelled = !superseded; });
  // Moving the slider sets the factor at once and starts the solve after a quiet time.
  dock.factor_slider().setValue(80);
  EXPECT_DOUBLE_EQ(dock.constraints().at(0).value, 0.8);
  EXPECT_FALSE(dock.runner().running());
  QTRY_VERIFY_WITH_TIMEOUT(dock.runner().running(), 10000);
  QTRY_VERIFY_WITH_TIMEOUT(iterations_seen >= 1, 120000);
  dock.Cancel();
  QTRY_VERIFY_WITH_TIMEOUT(cancelled, 120000);
  EXPECT_FALSE(dock.runner().running());
  // Nothing was solved before: the view still shows the input, and there is no result.
  EXPECT_EQ(dock.result(), nullptr);
  vtkPolyData* shown = bench.view->poly_data();
  ASSERT_NE(shown, nullptr);
  ASSERT_EQ(shown->GetNumberOfPoints(), Bunny().num_vertices());
  for (int v = 0; v < Bunny().num_vertices(); v += 97) {
    double p[3];
    shown->GetPoint(v, p);
    EXPECT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), Bunny().point(v)) << "vertex " << v;
  }
  EXPECT_LT(iterations_seen, 200);
}

// The slider's live solve starts from the last result: its first iterate is that result, so its
// initial energy is the new setup's energy there (formwork::DeformationFaceEnergies of the new
// setup at the old positions), while Solve starts from the input.
TEST(ConstraintTools, SliderReSolvesFromTheLastResult) {
  Workbench bench;
  ConstraintDock& dock = *bench.constraints;
  ToolConstraint curve;
  curve.control_vertices = {100, 20000};
  curve.value = 0.9;
  dock.constraints().Add(curve);
  dock.SelectRow(0);
  dock.max_iterations().setValue(4);
  dock.Solve();
  QTRY_VERIFY_WITH_TIMEOUT(dock.result() != nullptr && !dock.runner().running(), 600000);
  const std::shared_ptr<const formwork::DeformationResult> first = dock.result();

  // The energy the new setup (factor 0.85) has at a given set of positions.
  const auto setup_energy = [&](const formwork::Positions& positions) {
    formwork::Session session = formwork::NewSession("bunny00.off");
    dock.StoreIn(session);
    formwork::DeformationSetup setup = formwork::ParseDeformationSetup(session.setup, Bunny(), "constraints");
    setup.weights.vertex_weights = Eigen::VectorXd::Ones(Bunny().num_vertices());
    return formwork::DeformationFaceEnergies(Bunny(), setup, positions, formwork::testing::BuildTreePlugins())
        .Total()
        .sum();
  };

  dock.factor_slider().setValue(85);
  ASSERT_DOUBLE_EQ(dock.constraints().at(0).value, 0.85);
  QTRY_VERIFY_WITH_TIMEOUT(dock.result() != first && !dock.runner().running(), 600000);
  const std::shared_ptr<const formwork::DeformationResult> live = dock.result();
  const double at_first = setup_energy(first->positions);
  const double at_input = setup_energy(Bunny().positions());
  std::printf("factor 0.9 -> 0.85: live solve starts at F = %.9g (new setup at the 0.9 result %.9g, at the input "
              "%.9g)\n", live->summary.initial_cost, at_first, at_input);
  EXPECT_NEAR(live->summary.initial_cost, at_first, 1e-9 * at_first);
  EXPECT_GT(std::abs(at_input - at_first), 1e-3 * at_first);
  EXPECT_LT(live->summary.final_cost, live->summary.initial_cost);

  // Solve (the button) starts from the input again.
  dock.Solve();
  QTRY_VERIFY_WITH_TIMEOUT(dock.result() != live && !dock.runner().running(), 600000);
  EXPECT_NEAR(dock.result()->summary.initial_cost, at_input, 1e-9 * at_input);
}

}  // namespace
}  // namespace formwork_gui
