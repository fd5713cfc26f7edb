// SPDX-License-Identifier: MIT
// The live slider and the handle drag share one debounce timer: every change restarts it,
// and when it fires the solve starts, superseding (cancelling) one still running. A user who
// drags continuously therefore gets a solve per pause, not one per mouse event, and never a
// queue of stale solves.
#include "constraint_dock.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include <QAction>
#include <QActionGroup>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "constraint_overlay.h"
#include "constraint_solver.h"
#include "document_solve.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "mesh_view.h"
#include "tools/curve_tool.h"
#include "tools/handle_tool.h"
#include "tools/selection_tool.h"
#include "tools/view_update.h"

namespace formwork_gui {
namespace {

// The factor slider's range, in hundredths: factors 0.10 to 3.00.
constexpr int kSliderMin = 10;
constexpr int kSliderMax = 300;
// Quiet time after a slider or handle change before the live solve starts.
constexpr int kLiveDelayMs = 150;

const char* const kCurveTypes[] = {"length", "normal_curvature", "path_curvature"};

QString Number(double value) { return QString::number(value, 'g', 6); }

}  // namespace

ConstraintDock::ConstraintDock(MeshView& view, const formwork::PluginRegistry& registry, QWidget* parent)
    : QDockWidget(tr("Constraints"), parent), view_(view), registry_(registry) {
  setObjectName(QStringLiteral("constraint_dock"));
  set_ = new ConstraintSet(this);
  runner_ = new SolveRunner(registry_, this);
  curve_tool_ = new CurveTool(view_, this);
  selection_tool_ = new SelectionTool(view_, this);
  handle_tool_ = new HandleTool(view_, this);
  overlay_ = std::make_unique<CurveOverlay>(view_, std::array<double, 3>{0.95, 0.2, 0.45},
                                            std::array<double, 3>{1.0, 1.0, 1.0});
  live_timer_ = new QTimer(this);
  live_timer_->setSingleShot(true);
  live_timer_->setInterval(kLiveDelayMs);
  connect(live_timer_, &QTimer::timeout, this, &ConstraintDock::SolveFromLastResult);
  BuildUi();

  connect(set_, &ConstraintSet::Changed, this, [this] {
    RebuildTable();
    UpdateOverlay();
    ShowPositionWeight();
  });
  connect(set_, &ConstraintSet::OutcomesChanged, this, &ConstraintDock::RebuildTable);
  connect(curve_tool_, &CurveTool::CurveFinished, this, &ConstraintDock::OnCurveFinished);
  connect(handle_tool_, &HandleTool::DragStarted, this, [this] {
    const int row = selected_row();
    if (row >= 0 && set_->at(row).type == "position") drag_start_translate_ = set_->at(row).translate;
  });
  connect(handle_tool_, &HandleTool::Dragged, this,
          [this](const Eigen::Vector3d& t) { OnHandleDragged(t, /*final=*/false); });
  connect(handle_tool_, &HandleTool::DragFinished, this,
          [this](const Eigen::Vector3d& t) { OnHandleDragged(t, /*final=*/true); });
  connect(runner_, &SolveRunner::Started, this, [this](int max_iterations) {
    progress_->setRange(0, std::max(1, max_iterations));
    progress_->setValue(0);
    cancel_button_->setEnabled(true);
    status_->setText(tr("Solving..."));
  });
  connect(runner_, &SolveRunner::Progress, this, [this](int iteration, double cost) {
    progress_->setValue(std::min(iteration, progress_->maximum()));
    status_->setText(tr("Iteration %1, F = %2").arg(iteration).arg(Number(cost)));
  });
  connect(runner_, &SolveRunner::Finished, this, &ConstraintDock::OnFinished);
  connect(runner_, &SolveRunner::Cancelled, this, &ConstraintDock::OnCancelled);
  connect(runner_, &SolveRunner::Failed, this, [this](const QString& message) {
    cancel_button_->setEnabled(false);
    status_->setText(message);
  });
}

ConstraintDock::~ConstraintDock() = default;

void ConstraintDock::BuildUi() {
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);

  auto* tools = new QActionGroup(this);
  tools->setExclusive(true);
  const auto make_tool = [&](const QString& text, const QString& tip) {
    auto* action = new QAction(text, this);
    action->setCheckable(true);
    action->setStatusTip(tip);
    tools->addAction(action);
    connect(action, &QAction::triggered, this, [this, action] { ActivateTool(action); });
    return action;
  };
  camera_action_ = make_tool(tr("Camera"), tr("Left drag rotates the view"));
  curve_action_ = make_tool(tr("Curve"), tr("Click vertices to draw a curve; Enter finishes it, Escape drops it"));
  brush_select_action_ = make_tool(tr("Brush"), tr("Drag to select vertices under the brush; Ctrl removes"));
  lasso_select_action_ = make_tool(tr("Lasso"), tr("Drag a polygon to select the vertices inside; Ctrl removes"));
  handle_action_ = make_tool(tr("Handle"), tr("Drag the selected handle; the mesh re-solves live"));
  camera_action_->setChecked(true);
  auto* tool_row = new QHBoxLayout;
  for (QAction* action : tools->actions()) {
    auto* button = new QToolButton(body);
    button->setDefaultAction(action);
    tool_row->addWidget(button);
  }
  layout->addLayout(tool_row);

  auto* make_row = new QHBoxLayout;
  const auto make_button = [&](QHBoxLayout* row, const QString& text, void (ConstraintDock::*slot)()) {
    auto* button = new QPushButton(text, body);
    connect(button, &QPushButton::clicked, this, slot);
    row->addWidget(button);
    return button;
  };
  make_button(make_row, tr("Area"), &ConstraintDock::AreaFromSelection);
  make_button(make_row, tr("Fix"), &ConstraintDock::FixSelection);
  make_button(make_row, tr("Handle"), &ConstraintDock::HandleFromSelection);
  make_button(make_row, tr("Delete"), &ConstraintDock::DeleteSelected);
  layout->addLayout(make_row);

  table_ = new QTableWidget(0, kColumns, body);
  table_->setHorizontalHeaderLabels({tr("Type"), tr("Target as"), tr("Value"), tr("Weight"), tr("Target"), tr("Achieved")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  connect(table_, &QTableWidget::cellChanged, this, &ConstraintDock::OnCellChanged);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { OnSelectionChanged(selected_row()); });
  layout->addWidget(table_);

  auto* slider_row = new QHBoxLayout;
  slider_row->addWidget(new QLabel(tr("Factor"), body));
  factor_slider_ = new QSlider(Qt::Horizontal, body);
  factor_slider_->setRange(kSliderMin, kSliderMax);
  factor_slider_->setValue(100);
  factor_slider_->setEnabled(false);
  connect(factor_slider_, &QSlider::valueChanged, this, &ConstraintDock::OnSliderMoved);
  slider_row->addWidget(factor_slider_, 1);
  slider_label_ = new QLabel(QStringLiteral("1.00"), body);
  slider_row->addWidget(slider_label_);
  layout->addLayout(slider_row);

  auto* solve_row = new QHBoxLayout;
  solve_row->addWidget(new QLabel(tr("Iterations"), body));
  max_iterations_ = new QSpinBox(body);
  max_iterations_->setRange(1, 1000);
  max_iterations_->setValue(50);
  solve_row->addWidget(max_iterations_);
  solve_row->addWidget(new QLabel(tr("Position weight"), body));
  position_weight_ = new QDoubleSpinBox(body);
  position_weight_->setDecimals(6);
  position_weight_->setRange(0.0, 1e6);
  position_weight_->setSingleStep(kDriftPositionWeight);
  position_weight_->setValue(set_->position_weight());
  position_weight_->setToolTip(
      tr("k_pos: pulls every vertex softly towards the input. 0.001 by default while nothing is fixed, "
         "so a solve does not drift the whole mesh (the other energies ignore rigid motions)"));
  connect(position_weight_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          &ConstraintDock::OnPositionWeightChanged);
  solve_row->addWidget(position_weight_);
  solve_button_ = make_button(solve_row, tr("Solve"), &ConstraintDock::Solve);
  cancel_button_ = make_button(solve_row, tr("Cancel"), &ConstraintDock::Cancel);
  cancel_button_->setEnabled(false);
  layout->addLayout(solve_row);

  progress_ = new QProgressBar(body);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  layout->addWidget(progress_);
  status_ = new QLabel(body);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  setWidget(body);
}

void ConstraintDock::SetInput(const formwork::Mesh& mesh) {
  runner_->Cancel();
  input_ = mesh;
  result_.reset();
  solved_items_.clear();
  curve_tool_->SetMesh(mesh);
  selection_tool_->SetMesh(mesh);
  handle_tool_->SetHandle({}, mesh.positions());
  set_->Clear();
  status_->clear();
}

formwork::Mesh ConstraintDock::ShownMesh() const {
  formwork::Mesh mesh = input_;
  if (result_ && result_->positions.rows() == mesh.num_vertices()) mesh.SetPositions(result_->positions);
  return mesh;
}

int ConstraintDock::selected_row() const {
  const QList<QTableWidgetItem*> items = table_->selectedItems();
  return items.isEmpty() ? -1 : items.front()->row();
}

void ConstraintDock::SelectRow(int row) { table_->selectRow(row); }

void ConstraintDock::DeactivateTools() {
  camera_action_->setChecked(true);
  ActivateTool(camera_action_);
}

void ConstraintDock::ActivateTool(QAction* action) {
  if (action != curve_action_ && curve_tool_->active()) curve_tool_->Finish();
  curve_tool_->SetActive(action == curve_action_);
  selection_tool_->SetActive(action == brush_select_action_ || action == lasso_select_action_);
  selection_tool_->SetMode(action == lasso_select_action_ ? SelectionTool::Mode::kLasso : SelectionTool::Mode::kBrush);
  handle_tool_->SetActive(action == handle_action_);
  if (action != camera_action_) Q_EMIT ToolActivated();
}

void ConstraintDock::RebuildTable() {
  rebuilding_ = true;
  const int keep = selected_row();
  table_->setRowCount(set_->size());
  for (int row = 0; row < set_->size(); ++row) {
    const ToolConstraint& c = set_->at(row);
    if (!c.raw.is_null()) {
      // An entry the tools cannot edit: shown as it is in the setup, read-only.
      table_->removeCellWidget(row, kType);
      table_->removeCellWidget(row, kMode);
      const QString cells[kColumns] = {QString::fromStdString(c.type), tr("(script)"),
                                       QString::fromStdString(c.raw.dump()), QString(), QString(), QString()};
      for (int column = 0; column < kColumns; ++column) {
        const std::optional<double>& outcome = column == kTarget ? c.target_value : c.achieved;
        const bool measured = (column == kTarget || column == kAchieved) && outcome;
        auto* item = new QTableWidgetItem(measured ? Number(*outcome) : cells[column]);
        item->setFlags(item->flags() & ~Qt::ItemIsEditable);
        table_->setItem(row, column, item);
      }
      continue;
    }
    const bool scalar = c.type != "position";
    if (IsCurveType(c.type)) {
      auto* type = new QComboBox(table_);
      for (const char* name : kCurveTypes) type->addItem(QString::fromLatin1(name));
      type->setCurrentText(QString::fromStdString(c.type));
      connect(type, &QComboBox::currentTextChanged, this, [this, row](const QString& text) {
        if (rebuilding_ || row >= set_->size()) return;
        ToolConstraint changed = set_->at(row);
        changed.type = text.toStdString();
        // A curvature target is no multiple of a length: start from a straightening 0.
        if (changed.type != "length") {
          changed.use_factor = false;
          changed.value = 0.0;
        }
        set_->Replace(row, std::move(changed));
        Q_EMIT SetupEdited(/*live=*/false);
      });
      table_->setCellWidget(row, kType, type);
    } else {
      table_->removeCellWidget(row, kType);
    }
    auto* type_item = new QTableWidgetItem(QString::fromStdString(c.type));
    type_item->setFlags(type_item->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, kType, type_item);
    if (scalar) {
      auto* mode = new QComboBox(table_);
      mode->addItems({tr("factor"), tr("absolute")});
      mode->setCurrentIndex(c.use_factor ? 0 : 1);
      connect(mode, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this, row](int index) {
        if (rebuilding_ || row >= set_->size()) return;
        ToolConstraint changed = set_->at(row);
        // Keep the same target: a factor f of the initial value is the absolute f * initial.
        changed.use_factor = index == 0;
        set_->Replace(row, std::move(changed));
        Q_EMIT SetupEdited(/*live=*/false);
      });
      table_->setCellWidget(row, kMode, mode);
    } else {
      table_->removeCellWidget(row, kMode);
    }
    auto* mode_item = new QTableWidgetItem(scalar ? QString() : tr("translate"));
    mode_item->setFlags(mode_item->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, kMode, mode_item);
    table_->setItem(row, kValue,
                    new QTableWidgetItem(scalar ? Number(c.value)
                                                : QStringLiteral("%1 %2 %3")
                                                      .arg(Number(c.translate.x()), Number(c.translate.y()),
                                                           Number(c.translate.z()))));
    table_->setItem(row, kWeight, new QTableWidgetItem(c.weight ? Number(*c.weight) : tr("default")));
    for (int column : {kTarget, kAchieved}) {
      const std::optional<double>& value = column == kTarget ? c.target_value : c.achieved;
      auto* item = new QTableWidgetItem(value ? Number(*value) : QString());
      item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      table_->setItem(row, column, item);
    }
  }
  if (keep >= 0 && keep < set_->size()) table_->selectRow(keep);
  rebuilding_ = false;
}

void ConstraintDock::OnCellChanged(int row, int column) {
  if (rebuilding_ || row < 0 || row >= set_->size() || !set_->at(row).raw.is_null()) return;
  ToolConstraint changed = set_->at(row);
  const QString text = table_->item(row, column)->text().trimmed();
  bool ok = false;
  if (column == kValue) {
    if (changed.type == "position") {
      const QStringList parts = text.split(' ', Qt::SkipEmptyParts);
      Eigen::Vector3d t;
      ok = parts.size() == 3;
      for (int k = 0; ok && k < 3; ++k) t[k] = parts[k].toDouble(&ok);
      if (ok) changed.translate = t;
    } else {
      const double value = text.toDouble(&ok);
      ok = ok && std::isfinite(value);
      if (ok) changed.value = value;
    }
  } else if (column == kWeight) {
    if (text.isEmpty() || text == tr("default")) {
      changed.weight.reset();
      ok = true;
    } else {
      const double weight = text.toDouble(&ok);
      ok = ok && std::isfinite(weight) && weight > 0;
      if (ok) changed.weight = weight;
    }
  } else {
    return;
  }
  if (!ok) status_->setText(tr("Not a valid value: %1").arg(text));
  set_->Replace(row, std::move(changed));  // also puts a refused text back as it was
  if (ok) Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::OnSelectionChanged(int row) {
  const bool editable = row >= 0 && set_->at(row).raw.is_null();
  const bool factor = editable && set_->at(row).type != "position" && set_->at(row).use_factor;
  factor_slider_->setEnabled(factor);
  if (factor) {
    const QSignalBlocker block(factor_slider_);
    factor_slider_->setValue(static_cast<int>(std::lround(set_->at(row).value * 100)));
    slider_label_->setText(QString::number(set_->at(row).value, 'f', 2));
  }
  if (editable && set_->at(row).type == "position") {
    handle_tool_->SetHandle(set_->at(row).vertices, ShownMesh().positions());
  }
  if (editable && IsCurveType(set_->at(row).type) && curve_tool_->active() && curve_tool_->controls().empty()) {
    curve_tool_->Begin(set_->at(row).control_vertices, row, set_->at(row).closed);
  }
}

void ConstraintDock::OnSliderMoved(int value) {
  const int row = selected_row();
  if (row < 0 || set_->at(row).type == "position" || !set_->at(row).raw.is_null()) return;
  ToolConstraint changed = set_->at(row);
  changed.use_factor = true;
  changed.value = value / 100.0;
  slider_label_->setText(QString::number(changed.value, 'f', 2));
  set_->Replace(row, std::move(changed));
  Q_EMIT SetupEdited(/*live=*/true);
  live_timer_->start();
}

void ConstraintDock::OnHandleDragged(const Eigen::Vector3d& translation, bool final) {
  const int row = selected_row();
  if (row < 0 || set_->at(row).type != "position" || !set_->at(row).raw.is_null()) return;
  ToolConstraint changed = set_->at(row);
  changed.translate = drag_start_translate_ + translation;
  set_->Replace(row, std::move(changed));
  Q_EMIT SetupEdited(/*live=*/true);
  if (final) {
    live_timer_->stop();
    SolveFromLastResult();
  } else {
    live_timer_->start();
  }
}

void ConstraintDock::OnCurveFinished(const std::vector<int>& controls, bool closed, int edited_index) {
  if (edited_index >= 0 && edited_index < set_->size()) {
    ToolConstraint changed = set_->at(edited_index);
    changed.control_vertices = controls;
    changed.closed = closed;
    set_->Replace(edited_index, std::move(changed));
    Q_EMIT SetupEdited(/*live=*/false);
    return;
  }
  ToolConstraint curve;
  curve.type = "length";
  curve.control_vertices = controls;
  curve.closed = closed;
  SelectRow(set_->Add(std::move(curve)));
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::AreaFromSelection() {
  const std::vector<int> faces = selection_tool_->SelectedFaces();
  if (faces.empty()) {
    status_->setText(tr("Select a patch first (no face has all three vertices selected)"));
    return;
  }
  ToolConstraint area;
  area.type = "area";
  area.faces = faces;
  SelectRow(set_->Add(std::move(area)));
  selection_tool_->Clear();
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::FixSelection() {
  set_->SetFixed(selection_tool_->selected());
  status_->setText(tr("%1 vertices fixed").arg(set_->fixed().size()));
  selection_tool_->Clear();
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::HandleFromSelection() {
  if (selection_tool_->selected().empty()) {
    status_->setText(tr("Select the handle's vertices first"));
    return;
  }
  ToolConstraint handle;
  handle.type = "position";
  handle.vertices = selection_tool_->selected();
  const int row = set_->Add(std::move(handle));
  selection_tool_->Clear();
  SelectRow(row);
  handle_tool_->SetHandle(set_->at(row).vertices, ShownMesh().positions());
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::DeleteSelected() {
  const int row = selected_row();
  if (row < 0) return;
  if (curve_tool_->edited_index() == row) curve_tool_->Abandon();
  set_->Remove(row);
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::Solve() { StartSolve(/*from_last_result=*/false); }

void ConstraintDock::SolveFromLastResult() { StartSolve(/*from_last_result=*/true); }

void ConstraintDock::StartSolve(bool from_last_result) {
  live_timer_->stop();
  if (input_.num_vertices() == 0) return;
  std::optional<Eigen::VectorXd> weights;
  if (weights_provider_) weights = weights_provider_();
  if (!weights || weights->size() != input_.num_vertices()) weights = Eigen::VectorXd::Ones(input_.num_vertices());
  const bool from_result = from_last_result && result_ && result_->positions.rows() == input_.num_vertices();
  formwork::DeformationSetup setup;
  try {
    setup = MeshSolveSetup(SetupJson(), input_, *weights, from_result ? &result_->positions : nullptr);
  } catch (const std::exception& error) {
    status_->setText(QString::fromStdString(error.what()));
    return;
  }
  last_request_from_result_ = from_result;
  Q_EMIT SolveRequested(from_result);
  runner_->Start(input_, std::move(setup));
}

void ConstraintDock::Cancel() {
  live_timer_->stop();
  runner_->Cancel();
  // Take back edits made since the last completed solve's setup, where they are edits of the
  // same constraints (a slider, a handle), so the list matches what the view shows.
  bool taken_back = false;
  if (!solved_items_.empty() && solved_items_.size() == set_->items().size()) {
    for (int row = 0; row < set_->size(); ++row) {
      ToolConstraint restored = set_->at(row);
      restored.value = solved_items_[row].value;
      restored.use_factor = solved_items_[row].use_factor;
      restored.translate = solved_items_[row].translate;
      if (restored.value != set_->at(row).value || restored.translate != set_->at(row).translate ||
          restored.use_factor != set_->at(row).use_factor) {
        set_->Replace(row, std::move(restored));
        taken_back = true;
      }
    }
    OnSelectionChanged(selected_row());
    if (taken_back) Q_EMIT SetupEdited(/*live=*/false);
  }
}

void ConstraintDock::OnFinished(std::shared_ptr<const formwork::DeformationResult> result) {
  cancel_button_->setEnabled(runner_->running());
  result_ = std::move(result);
  solved_items_ = set_->items();
  set_->SetOutcomes(result_->constraints);
  status_->setText(tr("%1 after %2 iterations (%3)")
                       .arg(result_->summary.converged ? tr("Converged") : tr("Stopped"))
                       .arg(result_->total_iterations)
                       .arg(QString::fromStdString(result_->summary.termination)));
  progress_->setValue(progress_->maximum());
  ShowShownMesh();
  Q_EMIT ResultShown(result_->positions);
  Q_EMIT SolveFinished(last_request_from_result_);
}

void ConstraintDock::OnCancelled(bool superseded) {
  if (superseded) return;  // the newer solve is already running
  cancel_button_->setEnabled(false);
  status_->setText(tr("Cancelled; showing the previous result"));
  progress_->setValue(0);
  ShowShownMesh();
}

void ConstraintDock::ShowShownMesh() {
  const formwork::Mesh shown = ShownMesh();
  ShowPositions(view_, shown);
  curve_tool_->SetShownPositions(shown.positions());
  selection_tool_->SetShownPositions(shown.positions());
  const int row = selected_row();
  if (row >= 0 && set_->at(row).type == "position") handle_tool_->SetHandle(set_->at(row).vertices, shown.positions());
  UpdateOverlay();
}

void ConstraintDock::UpdateOverlay() {
  const formwork::Mesh shown = ShownMesh();
  std::vector<formwork::SurfacePath> paths;
  std::vector<int> dots;
  for (const ToolConstraint& c : set_->items()) {
    if (IsCurveType(c.type) && c.control_vertices.size() >= 2) {
      try {
        paths.push_back(CurvePath(shown, c));
      } catch (const formwork::Error&) {
        // Controls on different components: the constraint's solve will say so.
      }
    } else if (c.type == "position") {
      dots.insert(dots.end(), c.vertices.begin(), c.vertices.end());
    }
  }
  if (shown.num_vertices() > 0) {
    overlay_->Show(shown, paths, dots);
  } else {
    overlay_->Clear();
  }
  if (view_.has_mesh()) RenderView(view_);
}

void ConstraintDock::ShowPositionWeight() {
  if (position_weight_ == nullptr) return;
  const QSignalBlocker block(position_weight_);
  position_weight_->setValue(set_->position_weight());
}

void ConstraintDock::OnPositionWeightChanged(double weight) {
  if (weight == set_->position_weight()) return;
  set_->SetPositionWeight(weight);
  Q_EMIT SetupEdited(/*live=*/false);
}

void ConstraintDock::StoreIn(formwork::Session& session) const {
  session.setup = SetupJson();
  if (result_) session.result = MeshSolveResult(*result_);
}

nlohmann::json ConstraintDock::SetupJson() const {
  SolveLimits limits;
  limits.max_iterations = max_iterations_->value();
  return set_->ToSetupJson(limits);
}

void ConstraintDock::LoadSetup(const nlohmann::json& setup) {
  if (curve_tool_->edited_index() >= 0) curve_tool_->Abandon();
  const std::optional<int> iterations = set_->FromSetupJson(setup);
  const QSignalBlocker block(max_iterations_);
  max_iterations_->setValue(iterations ? std::clamp(*iterations, max_iterations_->minimum(), max_iterations_->maximum())
                                       : SolveLimits().max_iterations);
  solved_items_.clear();
  OnSelectionChanged(selected_row());
}

void ConstraintDock::ShowResult(const std::optional<formwork::Positions>& positions) {
  if (!positions || positions->rows() != input_.num_vertices()) {
    if (!result_) return;
    result_.reset();
    solved_items_.clear();
    set_->ClearOutcomes();
    ShowShownMesh();
    Q_EMIT ResultShown(input_.positions());
    return;
  }
  if (result_ && result_->positions == *positions) return;
  auto shown = std::make_shared<formwork::DeformationResult>();
  shown->positions = *positions;
  result_ = std::move(shown);
  solved_items_ = set_->items();
  set_->ClearOutcomes();
  ShowShownMesh();
  Q_EMIT ResultShown(result_->positions);
}

}  // namespace formwork_gui
