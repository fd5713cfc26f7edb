// SPDX-License-Identifier: MIT
// formwork.gui's view of the main window: the ScriptHost (python_console_module.h) on a
// MainWindow's WorkbenchDocument and view. A script's set_mesh is an edit of the document like
// any other (one undo step), so Edit > Undo takes it back.
#pragma once

#include <optional>
#include <string>

#include <QDockWidget>

#include "python_console_module.h"

namespace formwork_gui {

class MainWindow;

/// Adds the "Python console" dock to `window` (bottom, toggled in View > Panels; closed unless
/// the saved layout had it open). The console
/// and the embedded interpreter start when the dock is first shown, so a window that never
/// shows it (the --screenshot path) never starts Python; from then on formwork.gui works on
/// this window. If CPython cannot start, the dock shows the one-line reason instead.
QDockWidget* AddPythonConsoleDock(MainWindow& window);

class MainWindowScriptHost : public ScriptHost {
 public:
  /// `window` must outlive the host.
  explicit MainWindowScriptHost(MainWindow* window) : window_(window) {}

  /// The mesh the view shows (the source moved to the result, if any).
  const formwork::Mesh* CurrentMesh() const override;
  /// Pushes a SetResultCommand with `mesh`'s positions. Refuses (formwork::Error) a mesh whose
  /// vertex count or faces differ from the document's: a result keeps the source's
  /// connectivity (open a new file to change it).
  void ReplaceMesh(formwork::Mesh mesh) override;
  void RefreshView() override;
  void SaveViewScreenshot(const QString& path) override;
  /// The document's session written by formwork::WriteSession to `path` (unsaved edits
  /// included), for formwork.gui.session().
  void WriteSessionSnapshot(const std::string& path) const override;
  std::optional<std::string> SessionFile() const override;
  std::optional<std::string> SourceFile() const override;
  /// WorkbenchDocument::Open: a failure is the script's formwork.Error, not a message box.
  void OpenFile(const std::string& path) override;
  /// MainWindow::SaveSessionAs (the view state and the tool docks' state go in as with
  /// File > Save); an empty `path` is the session's own file, refused if it has none.
  void Save(const std::string& path) override;
  /// MainWindow::ShowMap; refuses an id the window does not offer now.
  void ShowMap(const std::string& id) override;
  void Undo() override;
  void Redo() override;
  /// One SetFieldCommand with the changed values; refuses unknown vertices and non-finite
  /// values (adaptive_weights: values <= 0 too, as the brush and the solve do).
  void SetFieldValues(const std::string& name, const std::map<int, double>& values, double blank) override;
  std::string SetupJson() const override;
  /// A SetSetupCommand; refuses what formwork::ParseDeformationSetup (mesh sessions),
  /// formwork::ImageSessionSetup (image sessions) or the paneling mode refuses.
  void SetSetup(const std::string& json_text) override;
  /// Mesh sessions: MeshSolveSetup (document_solve.h) of the setup and the "adaptive_weights"
  /// field, formwork::Deform, MeshSolveResult. Image sessions: formwork::ImageSessionSetup,
  /// formwork::DeformImage, ImageSolveResult. Paneling sessions: formwork::PanelingSessionDesign,
  /// formwork::RunPaneling, PushPanelingRun. The engine's failures are formwork::Error.
  void Solve(const SolveRequest& request) override;

 private:
  MainWindow* window_;
};

}  // namespace formwork_gui
