// SPDX-License-Identifier: MIT
// The constraint dock and the document kept as one (mesh sessions): every edit of the dock's
// list becomes a SetSetupCommand on the document (the factor slider's and a handle drag's many
// small changes merged into one undo step), every completed solve a SetResultCommand, and a
// setup or result the document gets another way (undo, redo, a script, an opened session) is
// what the dock shows next. Each of these edits echoes the formwork.gui line that makes it
// (formwork.gui.set_setup({...}), formwork.gui.solve()), so the console's history replays the
// dock: run after undoing the edit, the line leaves the document as the edit did.
#pragma once

#include <optional>

#include <QObject>
#include <nlohmann/json.hpp>

namespace formwork_gui {

class ConstraintDock;
class WorkbenchDocument;

class ConstraintDocumentLink : public QObject {
  Q_OBJECT

 public:
  /// `dock` and `document` must outlive the link.
  ConstraintDocumentLink(ConstraintDock& dock, WorkbenchDocument& document, QObject* parent = nullptr);

  /// The dock shows the document's setup and result (after the document was replaced and the
  /// dock was given its mesh). Other kinds than mesh sessions leave the dock empty.
  void LoadFromDocument();
  /// Echoes the line of a live edit not echoed yet (a slider or handle gesture echoes once,
  /// with its final setup, when something else happens). The main window calls it before an
  /// undo or redo echoes its own line, so the history keeps the order of the edits.
  void FlushEcho();

 private:
  bool applies() const;
  void OnSetupEdited(bool live);
  void OnSolveRequested();
  void OnSolveFinished(bool from_last_result);
  void PushSetup(const nlohmann::json& setup, bool live);

  ConstraintDock& dock_;
  WorkbenchDocument& document_;
  // Set while the link itself changes the document, whose signals must not come back.
  bool applying_ = false;
  std::optional<nlohmann::json> pending_live_echo_;
};

}  // namespace formwork_gui
