// SPDX-License-Identifier: MIT
// The GUI's embedded interpreter and what `formwork.gui` reaches in it: the built-in module
// `_formwork_gui`, registered before CPython starts (so plain `python -c "import formwork"`
// never sees it), forwards to the ScriptHost the main window installs. Only built with
// FORMWORK_BUILD_PYTHON (FORMWORK_GUI_HAVE_PYTHON defined).
#pragma once

#include <map>
#include <optional>
#include <string>

#include <QString>

#include "formwork/mesh.h"
#include "formwork/python_embed.h"

namespace formwork_gui {

/// What scripts may do with the application. Every call comes from the console, on the GUI
/// thread, while Python code runs. Failures throw formwork::Error with a one-line message; the
/// script sees it as a Python exception.
class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  /// The mesh on screen; nullptr when nothing is open.
  virtual const formwork::Mesh* CurrentMesh() const = 0;
  /// Shows `mesh` in place of the current one (as an edit of the open document).
  virtual void ReplaceMesh(formwork::Mesh mesh) = 0;
  /// Redraws the view (after changes a script made through other means).
  virtual void RefreshView() = 0;
  /// Writes what the view shows as a PNG (atomically) to `path`.
  virtual void SaveViewScreenshot(const QString& path) = 0;
  /// Writes the open document's session as it is now (unsaved edits included) with
  /// formwork::WriteSession to `path`, for formwork.gui.session().
  virtual void WriteSessionSnapshot(const std::string& path) const = 0;
  /// The session file of the open document, if it was opened from or saved to one.
  virtual std::optional<std::string> SessionFile() const = 0;
  /// The input file of the open document (the mesh, photo or design); nullopt if none.
  virtual std::optional<std::string> SourceFile() const = 0;

  // What the GUI's actions do, so the lines they echo (python_console_echo.h) can be run. The
  // defaults refuse (formwork::Error "formwork.gui.<name>: ...") for hosts without a window.
  /// Opens a mesh, photo, design or session file as File > Open does.
  virtual void OpenFile(const std::string& path);
  /// Saves the session to `path`, or to its own file when `path` is empty (File > Save).
  virtual void Save(const std::string& path);
  /// Shows map `id` ("" hides it) as the map chooser does.
  virtual void ShowMap(const std::string& id);
  /// Edit > Undo and Edit > Redo (no-ops when there is nothing to undo or redo).
  virtual void Undo();
  virtual void Redo();
  /// One undoable edit of the per-vertex field `name`: `values` maps vertex ids to new values;
  /// the others keep theirs (`blank` where the field did not exist yet: 1 for the weight
  /// brushes, the design's kink threshold for kink_threshold_deg).
  virtual void SetFieldValues(const std::string& name, const std::map<int, double>& values, double blank);
  /// The open document's setup (a constraints document for mesh sessions, docs/constraints.md;
  /// an image constraints document for image sessions) as JSON text.
  virtual std::string SetupJson() const;
  /// One undoable edit replacing the setup by the JSON object `json_text`, checked as the
  /// session's kind reads it (formwork::Error with the engine's one line if it does not parse).
  virtual void SetSetup(const std::string& json_text);
  /// What a solve of the open document runs: the constraint dock's Solve (mesh sessions;
  /// from_last_result: its live re-solve from the last result), the image mode's Deform, or
  /// the paneling dock's Run (`mode`, `threads`; empty / 0: the setup's mode, 2 threads).
  struct SolveRequest {
    bool from_last_result = false;
    std::string mode;
    int threads = 0;
  };
  /// Runs it on the GUI thread and stores the result as the button does (one undo step).
  virtual void Solve(const SolveRequest& request);
};

/// Makes `host` what formwork.gui talks to (nullptr: nothing, and formwork.gui's calls raise
/// "no document is open"). The host must stay alive until replaced. Returns the previous one.
ScriptHost* SetScriptHost(ScriptHost* host);
ScriptHost* CurrentScriptHost();

/// The process's one embedded interpreter, started on first use with `_formwork_gui` built in
/// and without Python's signal handlers (Qt owns SIGINT); finalized at exit. Throws
/// formwork::Error if CPython cannot start.
formwork::python::Interpreter& ScriptingInterpreter();

}  // namespace formwork_gui
