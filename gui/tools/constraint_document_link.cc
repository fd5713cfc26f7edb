// SPDX-License-Identifier: MIT
// The echo is of the document's edits, not of the dock's widgets: a line per setup command
// and per result command this link pushes, so undo steps and lines correspond one to one (a
// merged live gesture is one command and one line).
#include "tools/constraint_document_link.h"

#include "constraint_dock.h"
#include "document_solve.h"
#include "python_console_echo.h"
#include "workbench_document.h"

namespace formwork_gui {

ConstraintDocumentLink::ConstraintDocumentLink(ConstraintDock& dock, WorkbenchDocument& document, QObject* parent)
    : QObject(parent), dock_(dock), document_(document) {
  connect(&dock_, &ConstraintDock::SetupEdited, this, &ConstraintDocumentLink::OnSetupEdited);
  connect(&dock_, &ConstraintDock::SolveRequested, this, &ConstraintDocumentLink::OnSolveRequested);
  connect(&dock_, &ConstraintDock::SolveFinished, this, &ConstraintDocumentLink::OnSolveFinished);
  connect(&document_, &WorkbenchDocument::setupChanged, this, [this] {
    if (applying_ || !applies()) return;
    if (document_.session().setup != dock_.SetupJson()) dock_.LoadSetup(document_.session().setup);
  });
  connect(&document_, &WorkbenchDocument::resultChanged, this, [this] {
    if (applying_ || !applies()) return;
    const auto& result = document_.session().result;
    dock_.ShowResult(result ? std::optional<formwork::Positions>(result->positions) : std::nullopt);
  });
}

bool ConstraintDocumentLink::applies() const {
  return document_.session().kind == formwork::SessionKind::kMesh && document_.has_mesh() &&
         dock_.input().num_vertices() == document_.source_mesh().num_vertices();
}

void ConstraintDocumentLink::LoadFromDocument() {
  pending_live_echo_.reset();
  if (!applies()) return;
  const formwork::Session& session = document_.session();
  if (session.setup.is_object() && !session.setup.empty()) dock_.LoadSetup(session.setup);
  if (session.result && session.result->positions.rows() > 0) dock_.ShowResult(session.result->positions);
}

void ConstraintDocumentLink::FlushEcho() {
  if (!pending_live_echo_) return;
  EchoCommand(QStringLiteral("formwork.gui.set_setup(%1)").arg(PythonLiteral(*pending_live_echo_)));
  pending_live_echo_.reset();
}

void ConstraintDocumentLink::PushSetup(const nlohmann::json& setup, bool live) {
  applying_ = true;
  document_.Push(new SetSetupCommand(&document_, setup, live ? tr("Drag constraint") : tr("Edit constraints"), live));
  applying_ = false;
}

void ConstraintDocumentLink::OnSetupEdited(bool live) {
  if (!applies()) return;
  const nlohmann::json setup = dock_.SetupJson();
  if (setup == document_.session().setup) return;
  if (!live) FlushEcho();
  PushSetup(setup, live);
  if (live) {
    pending_live_echo_ = setup;
  } else {
    EchoCommand(QStringLiteral("formwork.gui.set_setup(%1)").arg(PythonLiteral(setup)));
  }
}

void ConstraintDocumentLink::OnSolveRequested() {
  // What is solved is the document's setup: a change the list holds but the document does
  // not yet (the Iterations box) goes in first, as its own edit.
  OnSetupEdited(/*live=*/false);
}

void ConstraintDocumentLink::OnSolveFinished(bool from_last_result) {
  if (!applies() || !dock_.result()) return;
  FlushEcho();
  applying_ = true;
  document_.Push(new SetResultCommand(&document_, MeshSolveResult(*dock_.result()),
                                      from_last_result ? tr("Re-solve") : tr("Solve")));
  applying_ = false;
  EchoCommand(from_last_result ? QStringLiteral("formwork.gui.solve(from_last_result=True)")
                               : QStringLiteral("formwork.gui.solve()"));
}

}  // namespace formwork_gui
