// SPDX-License-Identifier: MIT
#include "workbench_document.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "formwork/error.h"
#include "open_file.h"

namespace formwork_gui {
namespace {

QString FieldText(const std::string& name, const FieldValue& after) {
  return after ? QObject::tr("Set %1").arg(QString::fromStdString(name))
               : QObject::tr("Remove %1").arg(QString::fromStdString(name));
}

}  // namespace

WorkbenchDocument::WorkbenchDocument(QObject* parent)
    : QObject(parent), undo_stack_(new QUndoStack(this)) {}

void WorkbenchDocument::Reset(formwork::Session session, formwork::Mesh source_mesh,
                              const QString& session_path, formwork::Positions image_solve_positions) {
  // Check everything before replacing anything, so a failure keeps the old document.
  const std::string where =
      session_path.isEmpty() ? session.source : session_path.toStdString();
  if (session.kind == formwork::SessionKind::kMesh) {
    formwork::CheckSessionMesh(session, source_mesh, where);
  }
  for (const auto& [name, field] : session.fields) {
    if (field.domain == "vertex" && field.values.size() != source_mesh.num_vertices()) {
      throw formwork::Error(where, "field " + name + ": has " +
                                       std::to_string(field.values.size()) + " values for " +
                                       std::to_string(source_mesh.num_vertices()) + " vertices");
    }
  }
  if (session.result && session.result->positions.rows() > 0 &&
      (session.result->positions.rows() != source_mesh.num_vertices() ||
       session.result->positions.cols() != 3)) {
    throw formwork::Error(where, "result: positions are not #V x 3 for this mesh");
  }
  session_ = std::move(session);
  source_mesh_ = std::move(source_mesh);
  session_path_ = session_path;
  opened_image_solve_positions_ = std::move(image_solve_positions);
  image_solve_.reset();
  if (opened_image_solve_positions_.rows() > 0 && session_.result) {
    image_solve_ = ImageSolveRecord{session_.setup, {opened_image_solve_positions_, session_.result->report}};
  }
  selected_vertices_.clear();
  UpdateShownMesh();
  undo_stack_->clear();
  undo_stack_->setClean();
  Q_EMIT documentReset();
  Q_EMIT pathChanged(session_path_);
}

void WorkbenchDocument::Open(const QString& path) {
  WorkbenchFile file = ReadWorkbenchFile(path.toStdString());
  Reset(std::move(file.session), std::move(file.mesh), QString::fromStdString(file.session_path),
        std::move(file.image_solve_positions));
}

void WorkbenchDocument::SaveAs(const QString& path) {
  if (session_.kind == formwork::SessionKind::kImage && session_.result && image_solve_ &&
      image_solve_->setup == session_.setup) {
    // The engine's form, which `formwork` and scripts read and render on the rebuilt
    // triangulation; the document keeps its carried-over copy for the shown mesh.
    formwork::Session saved = session_;
    saved.result = image_solve_->result;
    formwork::WriteSession(saved, path.toStdString());
  } else {
    formwork::WriteSession(session_, path.toStdString());
  }
  session_path_ = path;
  undo_stack_->setClean();
  Q_EMIT pathChanged(session_path_);
}

QString WorkbenchDocument::display_path() const {
  if (!session_path_.isEmpty()) return session_path_;
  return QString::fromStdString(session_.source);
}

FieldValue WorkbenchDocument::field(const std::string& name) const {
  const auto found = session_.fields.find(name);
  if (found == session_.fields.end()) return std::nullopt;
  return found->second;
}

void WorkbenchDocument::CheckField(const std::string& name,
                                   const formwork::SessionField& field) const {
  const std::string where = "field " + name;
  if (name.empty()) throw formwork::Error("field", "the name is empty");
  if (field.domain != "vertex" && field.domain != "sample") {
    throw formwork::Error(where, "domain must be \"vertex\" or \"sample\", got \"" +
                                     field.domain + "\"");
  }
  if (field.domain == "vertex" && field.values.size() != source_mesh_.num_vertices()) {
    throw formwork::Error(where, "has " + std::to_string(field.values.size()) +
                                     " values for a mesh of " +
                                     std::to_string(source_mesh_.num_vertices()) + " vertices");
  }
  for (Eigen::Index i = 0; i < field.values.size(); ++i) {
    if (!std::isfinite(field.values[i])) {
      throw formwork::Error(where, "value " + std::to_string(i) + " is not finite");
    }
  }
}

void WorkbenchDocument::ApplyField(const std::string& name, const FieldValue& value) {
  if (value) {
    session_.fields[name] = *value;
  } else {
    session_.fields.erase(name);
  }
  Q_EMIT fieldChanged(QString::fromStdString(name));
}

void WorkbenchDocument::ApplySetup(const nlohmann::json& setup) {
  session_.setup = setup;
  Q_EMIT setupChanged();
}

void WorkbenchDocument::ApplySelection(std::vector<int> vertices) {
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  selected_vertices_ = std::move(vertices);
  Q_EMIT selectionChanged();
}

void WorkbenchDocument::CheckResult(const formwork::SessionResult& result) const {
  if (result.positions.rows() > 0 &&
      (result.positions.rows() != source_mesh_.num_vertices() || result.positions.cols() != 3)) {
    throw formwork::Error("result", "positions are " + std::to_string(result.positions.rows()) +
                                        " x " + std::to_string(result.positions.cols()) +
                                        " for a mesh of " +
                                        std::to_string(source_mesh_.num_vertices()) + " vertices");
  }
}

void WorkbenchDocument::ApplyResult(const std::optional<formwork::SessionResult>& result,
                                    const std::optional<ImageSolveRecord>& image_solve) {
  if (result) CheckResult(*result);
  session_.result = result;
  image_solve_ = result ? image_solve : std::nullopt;
  UpdateShownMesh();
  Q_EMIT resultChanged();
  Q_EMIT meshChanged();
}

void WorkbenchDocument::UpdateShownMesh() {
  shown_mesh_ = source_mesh_;
  if (session_.result && session_.result->positions.rows() > 0) {
    shown_mesh_.SetPositions(session_.result->positions);
  }
}

// --- Commands ---------------------------------------------------------------------------

SetFieldCommand::SetFieldCommand(WorkbenchDocument* document, const std::string& name,
                                 FieldValue after, const QString& text)
    : SetFieldCommand(document, name, document->field(name), std::move(after), text) {}

SetFieldCommand::SetFieldCommand(WorkbenchDocument* document, const std::string& name,
                                 FieldValue before, FieldValue after, const QString& text)
    : DocumentCommand(document, text.isEmpty() ? FieldText(name, after) : text),
      name_(name),
      before_(std::move(before)),
      after_(std::move(after)) {
  if (after_) document->CheckField(name_, *after_);
}

void SetFieldCommand::redo() { document()->ApplyField(name_, after_); }
void SetFieldCommand::undo() { document()->ApplyField(name_, before_); }

SetSetupCommand::SetSetupCommand(WorkbenchDocument* document, nlohmann::json setup,
                                 const QString& text, bool live)
    : DocumentCommand(document, text.isEmpty() ? QObject::tr("Change constraints") : text),
      before_(document->session().setup),
      after_(std::move(setup)),
      live_(live) {}

void SetSetupCommand::redo() { document()->ApplySetup(after_); }
void SetSetupCommand::undo() { document()->ApplySetup(before_); }

namespace {
// QUndoStack merges commands of equal id (-1: never); only live setup edits have one.
constexpr int kLiveSetupEditId = 0x5e7;
}  // namespace

int SetSetupCommand::id() const { return live_ ? kLiveSetupEditId : -1; }

bool SetSetupCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const SetSetupCommand*>(other);
  if (next == nullptr || !live_ || !next->live_) return false;
  after_ = next->after_;  // before_ stays: undo goes back to before the gesture
  return true;
}

SetSelectionCommand::SetSelectionCommand(WorkbenchDocument* document, std::vector<int> vertices,
                                         const QString& text)
    : DocumentCommand(document, text.isEmpty() ? QObject::tr("Select") : text),
      before_(document->selected_vertices()),
      after_(std::move(vertices)) {
  const int count = document->source_mesh().num_vertices();
  for (int v : after_) {
    if (v < 0 || v >= count) {
      throw formwork::Error("selection", "vertex " + std::to_string(v) + " is not in 0.." +
                                             std::to_string(count - 1));
    }
  }
}

void SetSelectionCommand::redo() { document()->ApplySelection(after_); }
void SetSelectionCommand::undo() { document()->ApplySelection(before_); }

SetResultCommand::SetResultCommand(WorkbenchDocument* document,
                                   std::optional<formwork::SessionResult> result,
                                   const QString& text, std::optional<ImageSolveRecord> image_solve)
    : DocumentCommand(document, text.isEmpty() ? QObject::tr("Solve") : text),
      before_(document->session().result),
      after_(std::move(result)),
      image_solve_before_(document->image_solve()),
      image_solve_after_(std::move(image_solve)) {
  if (after_) document->CheckResult(*after_);
}

void SetResultCommand::redo() { document()->ApplyResult(after_, image_solve_after_); }
void SetResultCommand::undo() { document()->ApplyResult(before_, image_solve_before_); }

}  // namespace formwork_gui
