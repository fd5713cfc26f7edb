// SPDX-License-Identifier: MIT
// The document of the workbench: the formwork::Session being worked on (kind, source, setup,
// painted fields, result, view state), the mesh it shows, the vertex selection, and the undo
// stack through which every edit goes. Panels and tools never keep their own copy of this
// state; they read it here and listen to the signals.
//
// Contract for code that edits the document (tools, docks, the console):
//  - An edit is a QUndoCommand pushed onto undo_stack() (or Push()). Use the commands below
//    (SetFieldCommand, SetSetupCommand, SetSelectionCommand, SetResultCommand) or derive from
//    DocumentCommand; redo() and undo() must restore the state exactly (store the values, not
//    deltas). QUndoStack::push calls redo() once, so the edit happens on push.
//  - The Apply* functions change the state and emit the signals without touching the undo
//    stack. Only commands call them (from redo()/undo()), and PreviewField for live feedback.
//  - A drag (brush stroke, slider) previews with PreviewField and pushes one SetFieldCommand
//    at the end with the value from before the drag as `before`: one undo step per stroke.
//  - Several commands that form one user action go between undo_stack()->beginMacro(text)
//    and endMacro().
//  - Loading a file (Open, Reset) is not an edit: it clears the undo stack.
//
// Contract for code that listens: connect to the signals. documentReset() comes after a new
// document replaced the old one (every other state changed too; no per-part signals follow).
// meshChanged() means the shown mesh's positions changed (a result was applied or removed);
// the connectivity only changes with documentReset(). fieldChanged(name) fires when a field
// was added, changed or removed. Signals are emitted after the state changed, synchronously.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QUndoCommand>
#include <QUndoStack>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"
#include "formwork/session.h"

namespace formwork_gui {

/// A field as a command stores it: std::nullopt = the field does not exist.
using FieldValue = std::optional<formwork::SessionField>;

/// An image session's result in the form the engine's session format holds it
/// (formwork::ImageSessionResult: the deformed vertices of the solve's own triangulation, which
/// formwork::ImageSolveMesh rebuilds from `setup`), next to the document's result, which is the
/// same map carried over to the shown mesh. It is what SaveAs writes while the document's setup
/// is still `setup`, so a saved session exports and re-solves as a script-solved one does.
struct ImageSolveRecord {
  /// The setup the solve ran with (its curves make the triangulation).
  nlohmann::json setup;
  /// positions `#V_solve x 3`, and the report.
  formwork::SessionResult result;
};

class WorkbenchDocument : public QObject {
  Q_OBJECT

 public:
  explicit WorkbenchDocument(QObject* parent = nullptr);

  /// Replaces the whole document: `session` (its source absolute), `source_mesh` the mesh of
  /// its source (mesh sessions: the mesh read; image sessions: the triangulated photo; paneling:
  /// the design's reference surface), `session_path` the session file it came from ("" for a
  /// session made from a plain input file). Clears the selection and the undo stack (clean).
  /// Throws formwork::Error naming the session when its fields or result do not fit the mesh.
  /// `image_solve_positions`: WorkbenchFile::image_solve_positions of the file opened (empty
  /// for anything else); they become image_solve() with the session's setup and report.
  void Reset(formwork::Session session, formwork::Mesh source_mesh, const QString& session_path,
             formwork::Positions image_solve_positions = {});

  /// Reads `path` (a session file, mesh, photo or paneling design; see ReadWorkbenchFile) and
  /// Resets to it. Throws formwork::Error (one line, naming the file) and keeps the current
  /// document if it cannot be read.
  void Open(const QString& path);

  /// Writes the session to `path` with formwork::WriteSession (atomic; refuses the source),
  /// an image session's result as image_solve() holds it when that solve's setup is the
  /// current one (else as session().result, on the shown mesh), then makes `path` the document's session file and marks the undo stack clean. Throws
  /// formwork::Error naming `path`; the document is unchanged then.
  void SaveAs(const QString& path);

  bool has_mesh() const { return shown_mesh_.num_vertices() > 0; }
  const formwork::Session& session() const { return session_; }
  /// The source's mesh as read (before any result).
  const formwork::Mesh& source_mesh() const { return source_mesh_; }
  /// The mesh to show: the source mesh moved to the result's positions when the session has a
  /// mesh result, else the source mesh.
  const formwork::Mesh& mesh() const { return shown_mesh_; }
  /// An image session opened from a file whose result lies on the solve's own triangulation
  /// (solved by a script or the command line): those positions as stored (`#V_solve x 3`;
  /// session().result holds them carried over to mesh()). Empty for every other document. It
  /// describes the file as opened, not an edit: undo and redo leave it alone.
  const formwork::Positions& opened_image_solve_positions() const { return opened_image_solve_positions_; }
  /// The solve behind an image session's current result (this document's Deform, a console
  /// solve, or the file as opened), or nullopt when the result has none (no result, a result
  /// set by a script, any other kind of session). Changes with the result, undo included.
  const std::optional<ImageSolveRecord>& image_solve() const { return image_solve_; }
  /// The session file ("" until saved or when opened from a plain input file).
  const QString& session_path() const { return session_path_; }
  /// The file the user opened: the session file if any, else the source.
  QString display_path() const;
  /// Whether there are edits since the last open or save.
  bool is_modified() const { return !undo_stack_->isClean(); }

  /// Sorted, unique vertex ids.
  const std::vector<int>& selected_vertices() const { return selected_vertices_; }

  QUndoStack* undo_stack() const { return undo_stack_; }
  /// undo_stack()->push(command): takes ownership, runs command->redo().
  void Push(QUndoCommand* command) { undo_stack_->push(command); }

  /// The value of field `name`, or nullopt.
  FieldValue field(const std::string& name) const;

  /// Checks that `field` fits this document: values finite, a "vertex" field one value per
  /// mesh vertex. Throws formwork::Error "field <name>: <problem>".
  void CheckField(const std::string& name, const formwork::SessionField& field) const;

  /// Checks that a mesh result's positions are `#V x 3`. Throws formwork::Error "result: ...".
  void CheckResult(const formwork::SessionResult& result) const;

  // --- State changes without undo (for commands; see the contract above) ---
  void ApplyField(const std::string& name, const FieldValue& value);
  void ApplySetup(const nlohmann::json& setup);
  void ApplySelection(std::vector<int> vertices);
  /// Sets or clears the result; a mesh result's positions must be `#V x 3` (checked).
  /// `image_solve`: the solve behind it (image sessions), or nullopt.
  void ApplyResult(const std::optional<formwork::SessionResult>& result,
                   const std::optional<ImageSolveRecord>& image_solve = std::nullopt);
  /// Live feedback during a drag: same as ApplyField, documented separately so a reader sees
  /// that the caller owes one SetFieldCommand at the end.
  void PreviewField(const std::string& name, const FieldValue& value) { ApplyField(name, value); }

  /// GUI state saved in the session ("view"): not an edit, not undoable, does not mark the
  /// document modified.
  void SetViewState(const nlohmann::json& view) { session_.view = view; }

 Q_SIGNALS:
  void documentReset();
  void meshChanged();
  void fieldChanged(const QString& name);
  void setupChanged();
  void selectionChanged();
  void resultChanged();
  /// The session file changed (after SaveAs or Reset).
  void pathChanged(const QString& session_path);

 private:
  void UpdateShownMesh();

  formwork::Session session_;
  formwork::Mesh source_mesh_;
  formwork::Mesh shown_mesh_;
  QString session_path_;
  formwork::Positions opened_image_solve_positions_;
  std::optional<ImageSolveRecord> image_solve_;
  std::vector<int> selected_vertices_;
  QUndoStack* undo_stack_;
};

/// Base of the document's commands: holds the document. Subclasses implement redo()/undo()
/// with the Apply* functions.
class DocumentCommand : public QUndoCommand {
 public:
  DocumentCommand(WorkbenchDocument* document, const QString& text, QUndoCommand* parent = nullptr)
      : QUndoCommand(text, parent), document_(document) {}

 protected:
  WorkbenchDocument* document() const { return document_; }

 private:
  WorkbenchDocument* document_;
};

/// Sets, replaces or removes (after = nullopt) the per-element field `name`. `before` is the
/// value undo restores; the first constructor takes the document's current value. Throws
/// formwork::Error (from CheckField) when `after` does not fit the document.
class SetFieldCommand : public DocumentCommand {
 public:
  SetFieldCommand(WorkbenchDocument* document, const std::string& name, FieldValue after,
                  const QString& text = QString());
  SetFieldCommand(WorkbenchDocument* document, const std::string& name, FieldValue before,
                  FieldValue after, const QString& text = QString());
  void redo() override;
  void undo() override;

 private:
  std::string name_;
  FieldValue before_, after_;
};

/// Replaces the setup document (the constraint set: a constraints file's JSON for mesh
/// sessions, docs/constraints.md). `live`: one of the many small changes of one gesture (the
/// factor slider, a handle drag); a live command pushed right after another live one merges
/// into it, so the gesture is one undo step (undo goes back to before its first change).
class SetSetupCommand : public DocumentCommand {
 public:
  SetSetupCommand(WorkbenchDocument* document, nlohmann::json setup,
                  const QString& text = QString(), bool live = false);
  void redo() override;
  void undo() override;
  int id() const override;
  bool mergeWith(const QUndoCommand* other) override;

 private:
  nlohmann::json before_, after_;
  bool live_ = false;
};

/// Replaces the vertex selection (ids out of range throw formwork::Error).
class SetSelectionCommand : public DocumentCommand {
 public:
  SetSelectionCommand(WorkbenchDocument* document, std::vector<int> vertices,
                      const QString& text = QString());
  void redo() override;
  void undo() override;

 private:
  std::vector<int> before_, after_;
};

/// Sets (a solve) or clears the result; `image_solve` is the image solve behind it
/// (WorkbenchDocument::image_solve), if any. Undo restores both.
class SetResultCommand : public DocumentCommand {
 public:
  SetResultCommand(WorkbenchDocument* document, std::optional<formwork::SessionResult> result,
                   const QString& text = QString(), std::optional<ImageSolveRecord> image_solve = std::nullopt);
  void redo() override;
  void undo() override;

 private:
  std::optional<formwork::SessionResult> before_, after_;
  std::optional<ImageSolveRecord> image_solve_before_, image_solve_after_;
};

}  // namespace formwork_gui
