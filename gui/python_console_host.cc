// SPDX-License-Identifier: MIT
#include "python_console_host.h"

#include <cmath>
#include <memory>

#include <QLabel>
#include <QPointer>
#include <QVBoxLayout>
#include <vtkRenderWindow.h>

#include "document_solve.h"
#include "formwork/deformation.h"
#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/paneling.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_session.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "main_window.h"
#include "paint_tool.h"
#include "paneling_dock.h"
#include "python_console_action_echo.h"
#include "mesh_view.h"
#include "python_console.h"
#include "screenshot.h"
#include "workbench_document.h"

namespace formwork_gui {

const formwork::Mesh* MainWindowScriptHost::CurrentMesh() const {
  const WorkbenchDocument* document = window_->document();
  return document->has_mesh() ? &document->mesh() : nullptr;
}

void MainWindowScriptHost::ReplaceMesh(formwork::Mesh mesh) {
  WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error("formwork.gui.set_mesh", "no mesh is open");
  if (document->session().kind == formwork::SessionKind::kPaneling) {
    throw formwork::Error("formwork.gui.set_mesh", "a paneling session's result is its panels, not a mesh");
  }
  const formwork::Mesh& source = document->source_mesh();
  if (mesh.num_vertices() != source.num_vertices() || mesh.num_faces() != source.num_faces() ||
      mesh.faces() != source.faces()) {
    throw formwork::Error("formwork.gui.set_mesh",
                          "the mesh must keep the open document's vertices and faces (" +
                              std::to_string(source.num_vertices()) + " vertices, " +
                              std::to_string(source.num_faces()) + " faces, same order); got " +
                              std::to_string(mesh.num_vertices()) + " vertices, " +
                              std::to_string(mesh.num_faces()) + " faces");
  }
  formwork::SessionResult result;
  result.positions = mesh.positions();
  result.report = nlohmann::json{{"source", "formwork.gui.set_mesh"}};
  document->Push(new SetResultCommand(document, std::move(result), "Set mesh from the console"));
}

void MainWindowScriptHost::RefreshView() { window_->view()->Redraw(); }

void MainWindowScriptHost::SaveViewScreenshot(const QString& path) { SaveScreenshot(*window_->view(), path); }

void MainWindowScriptHost::WriteSessionSnapshot(const std::string& path) const {
  const WorkbenchDocument* document = window_->document();
  if (document->session().source.empty()) throw formwork::Error("formwork.gui.session", "no document is open");
  formwork::WriteSession(document->session(), path);
}

std::optional<std::string> MainWindowScriptHost::SessionFile() const {
  const QString& path = window_->document()->session_path();
  if (path.isEmpty()) return std::nullopt;
  return path.toStdString();
}

std::optional<std::string> MainWindowScriptHost::SourceFile() const {
  const std::string& source = window_->document()->session().source;
  if (source.empty()) return std::nullopt;
  return source;
}

void MainWindowScriptHost::OpenFile(const std::string& path) {
  window_->document()->Open(QString::fromStdString(path));
}

void MainWindowScriptHost::Save(const std::string& path) {
  WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error("formwork.gui.save", "no document is open");
  QString target = QString::fromStdString(path);
  if (target.isEmpty()) target = document->session_path();
  if (target.isEmpty()) {
    throw formwork::Error("formwork.gui.save", "the session has no file yet: give a path");
  }
  if (!window_->SaveSessionAs(target)) throw formwork::Error("formwork.gui.save", "could not save " + target.toStdString());
}

void MainWindowScriptHost::ShowMap(const std::string& id) {
  if (!window_->ShowMap(QString::fromStdString(id))) {
    throw formwork::Error("formwork.gui.show_map", "map '" + id + "' is not available for the open document");
  }
}

void MainWindowScriptHost::Undo() { window_->document()->undo_stack()->undo(); }

void MainWindowScriptHost::Redo() { window_->document()->undo_stack()->redo(); }

void MainWindowScriptHost::SetFieldValues(const std::string& name, const std::map<int, double>& values, double blank) {
  WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error("formwork.gui.set_field_values", "no mesh is open");
  if (!std::isfinite(blank)) throw formwork::Error("formwork.gui.set_field_values", "blank is not finite");
  const int num_vertices = document->source_mesh().num_vertices();
  const FieldValue before = document->field(name);
  formwork::SessionField after;
  after.values = before && before->values.size() == num_vertices ? before->values
                                                                 : Eigen::VectorXd::Constant(num_vertices, blank);
  for (const auto& [vertex, value] : values) {
    if (vertex < 0 || vertex >= num_vertices) {
      throw formwork::Error("formwork.gui.set_field_values", "vertex " + std::to_string(vertex) +
                                                                 " is out of range (the mesh has " +
                                                                 std::to_string(num_vertices) + " vertices)");
    }
    if (!std::isfinite(value) || (name == kAdaptiveWeightsField && !(value > 0))) {
      throw formwork::Error("formwork.gui.set_field_values",
                            "vertex " + std::to_string(vertex) + ": value " + std::to_string(value) +
                                (name == kAdaptiveWeightsField ? " (adaptive weights must be positive)" : " is not finite"));
    }
    after.values[vertex] = value;
  }
  document->Push(new SetFieldCommand(document, name, before, FieldValue(std::move(after)),
                                     QString("Set %1 from the console").arg(QString::fromStdString(name))));
}

std::string MainWindowScriptHost::SetupJson() const {
  const WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error("formwork.gui.setup", "no document is open");
  const nlohmann::json& setup = document->session().setup;
  return (setup.is_null() ? nlohmann::json::object() : setup).dump();
}

void MainWindowScriptHost::SetSetup(const std::string& json_text) {
  const char* const kWhere = "formwork.gui.set_setup";
  WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error(kWhere, "no document is open");
  nlohmann::json setup;
  try {
    setup = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw formwork::Error(kWhere, std::string("not JSON: ") + e.what());
  }
  if (!setup.is_object()) throw formwork::Error(kWhere, "the setup must be a dict");
  // Refused here, with the engine's one line, rather than at the next solve.
  formwork::Session checked = document->session();
  checked.setup = setup;
  switch (checked.kind) {
    case formwork::SessionKind::kMesh:
      formwork::ParseDeformationSetup(setup, document->source_mesh(), kWhere);
      break;
    case formwork::SessionKind::kImage: {
      formwork::SessionSolveOptions options;
      options.where = document->display_path().toStdString();  // also where relative paths start
      formwork::ImageSessionSetup(checked, formwork::ReadImage(checked.source), options);
      break;
    }
    case formwork::SessionKind::kPaneling:
      if (setup.contains("mode")) {
        if (!setup["mode"].is_string()) throw formwork::Error(kWhere, "mode must be a string");
        formwork::ParsePanelingMode(setup["mode"].get<std::string>(), kWhere);
      }
      break;
  }
  document->Push(new SetSetupCommand(document, std::move(setup), "Set the setup from the console"));
}

void MainWindowScriptHost::Solve(const SolveRequest& request) {
  const char* const kWhere = "formwork.gui.solve";
  WorkbenchDocument* document = window_->document();
  if (!document->has_mesh()) throw formwork::Error(kWhere, "no document is open");
  const formwork::Session& session = document->session();
  const formwork::PluginRegistry& registry = formwork::GlobalPluginRegistry();
  const std::string where = document->display_path().toStdString();
  if (session.kind != formwork::SessionKind::kPaneling && (!request.mode.empty() || request.threads != 0)) {
    throw formwork::Error(kWhere, "mode and threads are for paneling sessions");
  }
  if (request.threads < 0) throw formwork::Error(kWhere, "threads must be at least 1");
  if (session.kind != formwork::SessionKind::kMesh && request.from_last_result) {
    throw formwork::Error(kWhere, "from_last_result is for mesh sessions");
  }
  switch (session.kind) {
    case formwork::SessionKind::kMesh: {
      const formwork::Mesh& input = document->source_mesh();
      const FieldValue painted = document->field(kAdaptiveWeightsField);
      const Eigen::VectorXd weights = painted && painted->domain == "vertex" && painted->values.size() == input.num_vertices()
                                          ? painted->values
                                          : Eigen::VectorXd::Ones(input.num_vertices());
      const bool from_result = request.from_last_result && session.result && session.result->positions.rows() == input.num_vertices();
      const formwork::DeformationSetup setup =
          MeshSolveSetup(session.setup, input, weights, from_result ? &session.result->positions : nullptr);
      const formwork::DeformationResult result = formwork::Deform(input, setup, registry);
      if (!result.positions.allFinite()) throw formwork::Error(kWhere, "the deformation gave non-finite positions");
      document->Push(new SetResultCommand(document, MeshSolveResult(result), "Solve from the console"));
      break;
    }
    case formwork::SessionKind::kImage: {
      const formwork::Image photo = formwork::ReadImage(session.source);
      formwork::SessionSolveOptions options;
      options.where = where;
      options.num_threads = 2;
      const formwork::ImageDeformationSetup setup = formwork::ImageSessionSetup(session, photo, options);
      const formwork::ImageDeformationResult result = formwork::DeformImage(photo, setup, registry);
      if (!result.deformed.allFinite()) throw formwork::Error(kWhere, "the image deformation gave non-finite positions");
      document->Push(new SetResultCommand(document, ImageSolveResult(document->source_mesh(), result),
                                          "Deform photo from the console", ImageSolveRecordOf(session.setup, result)));
      break;
    }
    case formwork::SessionKind::kPaneling: {
      PanelingRun run;
      run.mode = formwork::ParsePanelingMode(
          !request.mode.empty() ? request.mode : session.setup.is_object() ? session.setup.value("mode", std::string("full"))
                                                                             : std::string("full"),
          kWhere);
      formwork::PanelingOptions options;
      options.mode = run.mode;
      options.num_threads = request.threads > 0 ? request.threads : 2;
      run.design = formwork::PanelingSessionDesign(session, where);
      run.result = formwork::RunPaneling(run.design, registry, options);
      PushPanelingRun(*document, run, PanelingRunResult(run));
      break;
    }
  }
}

namespace {

// The dock's content: empty until first shown, then the console. Owns the host, and detaches
// it from formwork.gui when the window goes away.
class ConsolePane : public QWidget {
 public:
  ConsolePane(MainWindow* window, QWidget* parent) : QWidget(parent), host_(window) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
  }
  ~ConsolePane() override {
    if (CurrentScriptHost() == &host_) SetScriptHost(nullptr);
  }

  void Start() {
    if (started_) return;
    started_ = true;
    try {
      auto* console = new PythonConsole(ScriptingInterpreter(), this);
      layout()->addWidget(console);
      setFocusProxy(console);
      SetScriptHost(&host_);
    } catch (const std::exception& e) {
      auto* label = new QLabel(QString("The Python console is not available: %1").arg(e.what()), this);
      label->setWordWrap(true);
      layout()->addWidget(label);
    }
  }

 private:
  MainWindowScriptHost host_;
  bool started_ = false;
};

}  // namespace

QDockWidget* AddPythonConsoleDock(MainWindow& window) {
  // GUI actions echo from the start (kept until the console first opens).
  InstallActionEcho(window);
  auto* pane = new ConsolePane(&window, nullptr);
  QDockWidget* dock = window.AddDock("python_console_dock", "Python console", pane, Qt::BottomDockWidgetArea);
  QObject::connect(dock, &QDockWidget::visibilityChanged, pane, [pane](bool visible) {
    if (visible) pane->Start();
  });
  // Closed until asked for (a saved layout that had it open opens it again).
  dock->hide();
  return dock;
}

}  // namespace formwork_gui
