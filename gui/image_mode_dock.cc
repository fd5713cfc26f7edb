// SPDX-License-Identifier: MIT
#include "image_mode_dock.h"

#include <cmath>
#include <utility>

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QProgressBar>
#include <QPushButton>
#include <QToolBar>
#include <QVBoxLayout>

#include "formwork/error.h"
#include "formwork/image_warp.h"
#include "formwork/plugin_loader.h"
#include "formwork/plugin_registry.h"
#include "formwork/session_solve.h"
#include "document_solve.h"
#include "image_result.h"
#include "image_view.h"
#include "main_window.h"
#include "python_console_echo.h"
#include "tools/view_picking.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

// A press and release closer than this (widget pixels) is a click: the pin stays where it is.
constexpr double kDragThresholdPx = 4.0;

nlohmann::json PointJson(const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json PointsJson(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Eigen::Vector2d& p : points) list.push_back(PointJson(p));
  return list;
}

// One line per constraint for the list.
QString Describe(const nlohmann::json& c, int index) {
  const std::string type = c.is_object() ? c.value("type", std::string("?")) : std::string("?");
  auto count = [&](const char* key) { return c.contains(key) && c[key].is_array() ? int(c[key].size()) : 0; };
  auto factor = [&]() {
    return c.contains("factor") && c["factor"].is_number() ? QStringLiteral(" x%1").arg(c["factor"].get<double>(), 0, 'f', 2)
                                                           : QString();
  };
  QString text;
  if (type == "pin") {
    text = c.contains("to") ? QObject::tr("pin moved (%1 points)").arg(count("points"))
                            : QObject::tr("pin (%1 points)").arg(count("points"));
    if (count("points") == 1 && c["points"][0].is_array() && c["points"][0].size() == 2) {
      text += QStringLiteral(" at %1, %2").arg(c["points"][0][0].get<double>(), 0, 'f', 1).arg(c["points"][0][1].get<double>(), 0, 'f', 1);
    }
  } else if (type == "straight") {
    text = QObject::tr("straight line, %1 points").arg(count("polyline"));
  } else if (type == "length") {
    text = QObject::tr("polyline length%1, %2 points").arg(factor()).arg(count("polyline"));
  } else if (type == "area") {
    text = QObject::tr("polygon area%1, %2 corners").arg(factor()).arg(count("polygon"));
  } else {
    text = QString::fromStdString(type);
  }
  return QStringLiteral("%1. %2").arg(index + 1).arg(text);
}

}  // namespace

ImageModeDock::ImageModeDock(WorkbenchDocument& document, const formwork::PluginRegistry& registry, QWidget* parent)
    : QWidget(parent), document_(document), registry_(registry) {
  setObjectName(QStringLiteral("image_mode"));
  auto* layout = new QVBoxLayout(this);

  auto* tools = new QToolBar(this);
  auto* group = new QActionGroup(this);
  const std::pair<Tool, QString> entries[] = {
      {Tool::kNavigate, tr("Pan/zoom")}, {Tool::kPin, tr("Pin")},         {Tool::kStraight, tr("Straight")},
      {Tool::kPolyline, tr("Polyline")}, {Tool::kPolygon, tr("Polygon")}, {Tool::kSalience, tr("Salience")}};
  for (const auto& [tool, name] : entries) {
    QAction* action = tools->addAction(name);
    action->setCheckable(true);
    group->addAction(action);
    const Tool chosen = tool;
    connect(action, &QAction::triggered, this, [this, chosen] { SetTool(chosen); });
    tool_actions_.push_back(action);
  }
  tool_actions_.front()->setChecked(true);
  layout->addWidget(tools);

  view_ = new ImageView(this);
  view_->set_preferred_size(QSize(640, 480));
  view_->installEventFilter(this);
  view_->setFocusPolicy(Qt::StrongFocus);
  layout->addWidget(view_, 1);

  auto* bottom = new QHBoxLayout;
  list_ = new QListWidget(this);
  list_->setMaximumHeight(140);
  bottom->addWidget(list_, 1);
  auto* controls = new QFormLayout;
  factor_ = new QDoubleSpinBox(this);
  factor_->setRange(0.05, 20.0);
  factor_->setSingleStep(0.1);
  factor_->setValue(1.0);
  factor_->setKeyboardTracking(false);
  controls->addRow(tr("Length/area factor"), factor_);
  radius_ = new QDoubleSpinBox(this);
  radius_->setRange(2.0, 300.0);
  radius_->setValue(brush_.radius);
  controls->addRow(tr("Brush radius (px)"), radius_);
  strength_ = new QDoubleSpinBox(this);
  strength_->setRange(0.05, 20.0);
  strength_->setValue(2.0);
  brush_.strength = 2.0;
  controls->addRow(tr("Brush strength"), strength_);
  auto* mode = new QComboBox(this);
  mode->addItems({tr("add"), tr("erase"), tr("smooth")});
  controls->addRow(tr("Brush mode"), mode);
  bottom->addLayout(controls);
  layout->addLayout(bottom);

  auto* actions = new QHBoxLayout;
  auto* delete_button = new QPushButton(tr("Delete"), this);
  deform_button_ = new QPushButton(tr("Deform"), this);
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  compare_ = new QCheckBox(tr("Before | after"), this);
  export_button_ = new QPushButton(tr("Export photo..."), this);
  save_button_ = new QPushButton(tr("Save session..."), this);
  for (QWidget* w : std::initializer_list<QWidget*>{delete_button, deform_button_, cancel_button_, compare_,
                                                    export_button_, save_button_}) {
    actions->addWidget(w);
  }
  layout->addLayout(actions);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  layout->addWidget(progress_);
  status_ = new QLabel(tr("Open a photo (File > Open) to deform it."), this);
  status_->setWordWrap(true);
  layout->addWidget(status_);

  connect(delete_button, &QPushButton::clicked, this, &ImageModeDock::DeleteSelected);
  connect(deform_button_, &QPushButton::clicked, this, &ImageModeDock::Deform);
  connect(cancel_button_, &QPushButton::clicked, this, &ImageModeDock::Cancel);
  connect(compare_, &QCheckBox::toggled, view_, &ImageView::SetCompare);
  connect(export_button_, &QPushButton::clicked, this, &ImageModeDock::ExportImageWithDialog);
  connect(save_button_, &QPushButton::clicked, this, &ImageModeDock::SaveSessionWithDialog);
  connect(list_, &QListWidget::currentRowChanged, this, &ImageModeDock::OnSelectionInList);
  connect(factor_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, &ImageModeDock::OnFactorChanged);
  connect(radius_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double r) { brush_.radius = r; });
  connect(strength_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double s) { brush_.strength = s; });
  connect(mode, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int index) {
    brush_.mode = index == 0 ? BrushMode::kAdd : index == 1 ? BrushMode::kErase : BrushMode::kSmooth;
  });
  connect(this, &ImageModeDock::deformStarted, this, [this](int max_iterations) {
    progress_->setRange(0, std::max(1, max_iterations));
    progress_->setValue(0);
    status_->setText(tr("Deforming..."));
  });
  connect(this, &ImageModeDock::deformProgress, this, [this](int iteration, double cost) {
    progress_->setValue(std::min(iteration, progress_->maximum()));
    status_->setText(tr("Iteration %1, energy %2").arg(iteration).arg(cost, 0, 'g', 6));
  });

  connect(&document_, &WorkbenchDocument::documentReset, this, &ImageModeDock::OnDocumentReset);
  connect(&document_, &WorkbenchDocument::setupChanged, this, &ImageModeDock::OnSetupChanged);
  connect(&document_, &WorkbenchDocument::fieldChanged, this, &ImageModeDock::OnFieldChanged);
  connect(&document_, &WorkbenchDocument::resultChanged, this, &ImageModeDock::OnResultChanged);
  OnDocumentReset();
}

ImageModeDock::~ImageModeDock() {
  if (cancel_) cancel_->store(true);
  if (worker_.joinable()) worker_.join();
}

QAction* ImageModeDock::tool_action(Tool tool) const { return tool_actions_[static_cast<size_t>(tool)]; }

void ImageModeDock::SetTool(Tool tool) {
  tool_ = tool;
  tool_action(tool)->setChecked(true);
  pending_.clear();
  pin_start_.reset();
  view_->SetPending({}, false);
  const FieldValue salience = document_.field(kSalienceField);
  view_->SetSalience(tool == Tool::kSalience ? std::optional<Eigen::VectorXd>(
                                                   salience ? salience->values
                                                            : Eigen::VectorXd::Ones(document_.source_mesh().num_vertices()))
                                             : std::nullopt);
}

void ImageModeDock::OnDocumentReset() {
  if (cancel_) cancel_->store(true);
  last_result_.reset();
  opened_solve_.reset();
  photo_ = formwork::Image();
  pending_.clear();
  if (document_.session().kind == formwork::SessionKind::kImage && document_.has_mesh()) {
    try {
      photo_ = formwork::ReadImage(document_.session().source);
      view_->SetPhoto(photo_, document_.source_mesh());
      const formwork::Positions& stored = document_.opened_image_solve_positions();
      if (stored.rows() > 0 && document_.session().result) {
        // The same triangulation the solve ran on: the setup rebuilds it exactly.
        formwork::SessionSolveOptions options;
        options.where = document_.display_path().toStdString();
        const formwork::ImageDeformationSetup setup = formwork::ImageSessionSetup(document_.session(), photo_, options);
        formwork::Mesh solve_mesh = formwork::ImageSolveMesh(photo_.width, photo_.height, setup).mesh;
        if (solve_mesh.num_vertices() == stored.rows()) {
          opened_solve_ = OpenedSolve{std::move(solve_mesh), stored, document_.session().result->positions};
        }
      }
      status_->setText(tr("%1 x %2 pixels, %3 vertices. Draw constraints, then Deform.")
                           .arg(photo_.width)
                           .arg(photo_.height)
                           .arg(document_.source_mesh().num_vertices()));
    } catch (const std::exception& error) {
      photo_ = formwork::Image();
      status_->setText(QString::fromStdString(error.what()));
    }
  }
  OnSetupChanged();
  OnResultChanged();
  SetTool(tool_);
  UpdateEnabled();
}

void ImageModeDock::UpdateEnabled() {
  const bool on = active();
  for (QAction* action : tool_actions_) action->setEnabled(on);
  deform_button_->setEnabled(on && !running());
  cancel_button_->setEnabled(running());
  export_button_->setEnabled(on && document_.session().result.has_value());
  save_button_->setEnabled(on);
}

void ImageModeDock::OnSetupChanged() {
  updating_list_ = true;
  const int row = list_->currentRow();
  list_->clear();
  const nlohmann::json& setup = document_.session().setup;
  if (active() && setup.is_object() && setup.contains("constraints") && setup["constraints"].is_array()) {
    const nlohmann::json& list = setup["constraints"];
    for (size_t k = 0; k < list.size(); ++k) list_->addItem(Describe(list[k], static_cast<int>(k)));
  }
  if (row >= 0 && row < list_->count()) list_->setCurrentRow(row);
  updating_list_ = false;
  if (active()) view_->SetConstraints(setup, list_->currentRow());
}

void ImageModeDock::OnFieldChanged(const QString& name) {
  if (name == kSalienceField && tool_ == Tool::kSalience && !stroking_) SetTool(tool_);
}

const formwork::Mesh* ImageModeDock::SolveMeshOfResult() const {
  const auto& result = document_.session().result;
  if (!active() || !result) return nullptr;
  if (last_result_ && last_positions_.rows() == result->positions.rows() && last_positions_ == result->positions) {
    return &last_result_->mesh.mesh;
  }
  if (opened_solve_ && opened_solve_->carried.rows() == result->positions.rows() &&
      opened_solve_->carried == result->positions) {
    return &opened_solve_->mesh;
  }
  return nullptr;
}

const formwork::Positions* ImageModeDock::SolvePositionsOfResult() const {
  const formwork::Mesh* mesh = SolveMeshOfResult();
  if (mesh == nullptr) return nullptr;
  return last_result_ && mesh == &last_result_->mesh.mesh ? &last_result_->deformed : &opened_solve_->deformed;
}

void ImageModeDock::OnResultChanged() {
  const auto& result = document_.session().result;
  if (const formwork::Mesh* solve_mesh = SolveMeshOfResult()) {
    // The result of a solve whose own triangulation is known: shown on it, its edges along
    // the drawn curves.
    view_->SetDeformedMesh(*solve_mesh, *SolvePositionsOfResult());
  } else if (active() && result && result->positions.rows() == document_.source_mesh().num_vertices()) {
    view_->SetDeformed(result->positions);
  } else {
    view_->SetDeformed(std::nullopt);
  }
  UpdateEnabled();
}

void ImageModeDock::OnSelectionInList() {
  if (updating_list_ || !active()) return;
  const int row = list_->currentRow();
  view_->SetConstraints(document_.session().setup, row);
  const nlohmann::json& setup = document_.session().setup;
  if (row >= 0 && setup.contains("constraints") && setup["constraints"][row].contains("factor")) {
    const QSignalBlocker block(factor_);
    factor_->setValue(setup["constraints"][row]["factor"].get<double>());
  }
}

void ImageModeDock::OnFactorChanged(double value) {
  const int row = list_->currentRow();
  nlohmann::json setup = document_.session().setup;
  if (row < 0 || !setup.contains("constraints") || row >= static_cast<int>(setup["constraints"].size())) return;
  nlohmann::json& c = setup["constraints"][row];
  const std::string type = c.value("type", std::string());
  if (type != "length" && type != "area") return;
  c["factor"] = value;
  c.erase("target");
  PushSetup(std::move(setup), tr("Set factor %1").arg(value));
}

void ImageModeDock::PushSetup(nlohmann::json setup, const QString& text) {
  const QString line = QStringLiteral("formwork.gui.set_setup(%1)").arg(PythonLiteral(setup));
  try {
    document_.Push(new SetSetupCommand(&document_, std::move(setup), text));
  } catch (const std::exception& error) {
    status_->setText(QString::fromStdString(error.what()));
    return;
  }
  EchoCommand(line);
}

void ImageModeDock::AddConstraint(nlohmann::json constraint, const QString& text) {
  nlohmann::json setup = document_.session().setup;
  if (!setup.is_object()) setup = nlohmann::json::object();
  if (!setup.contains("constraints") || !setup["constraints"].is_array()) setup["constraints"] = nlohmann::json::array();
  setup["constraints"].push_back(std::move(constraint));
  PushSetup(std::move(setup), text);
  list_->setCurrentRow(list_->count() - 1);
}

void ImageModeDock::DeleteSelected() {
  const int row = list_->currentRow();
  nlohmann::json setup = document_.session().setup;
  if (row < 0 || !setup.contains("constraints") || row >= static_cast<int>(setup["constraints"].size())) return;
  setup["constraints"].erase(static_cast<size_t>(row));
  PushSetup(std::move(setup), tr("Delete constraint %1").arg(row + 1));
}

void ImageModeDock::FinishCurve() {
  std::vector<Eigen::Vector2d> points = std::move(pending_);
  pending_.clear();
  view_->SetPending({}, false);
  nlohmann::json c;
  if (tool_ == Tool::kStraight && points.size() >= 2) {
    c = {{"type", "straight"}, {"polyline", PointsJson(points)}};
    AddConstraint(std::move(c), tr("Add straight line"));
  } else if (tool_ == Tool::kPolyline && points.size() >= 2) {
    c = {{"type", "length"}, {"polyline", PointsJson(points)}, {"factor", factor_->value()}};
    AddConstraint(std::move(c), tr("Add polyline"));
  } else if (tool_ == Tool::kPolygon && points.size() >= 3) {
    c = {{"type", "area"}, {"polygon", PointsJson(points)}, {"factor", factor_->value()}};
    AddConstraint(std::move(c), tr("Add polygon"));
  }
}

bool ImageModeDock::eventFilter(QObject* watched, QEvent* event) {
  if (watched != view_ || !active() || tool_ == Tool::kNavigate) return QWidget::eventFilter(watched, event);
  const bool curve_tool = tool_ == Tool::kStraight || tool_ == Tool::kPolyline || tool_ == Tool::kPolygon;
  switch (event->type()) {
    case QEvent::KeyPress: {
      auto* key = static_cast<QKeyEvent*>(event);
      if (curve_tool && (key->key() == Qt::Key_Return || key->key() == Qt::Key_Enter)) {
        FinishCurve();
        return true;
      }
      if (key->key() == Qt::Key_Escape) {
        pending_.clear();
        view_->SetPending({}, false);
        return true;
      }
      if (key->key() == Qt::Key_Delete) {
        DeleteSelected();
        return true;
      }
      break;
    }
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      // Middle and right buttons, and Alt+left, still pan and zoom in every tool.
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) break;
      const std::optional<Eigen::Vector2d> point = view_->ImagePoint(mouse->localPos());
      if (tool_ == Tool::kSalience) {
        const FieldValue before = document_.field(kSalienceField);
        stroke_before_ = before;
        stroke_values_ = before ? before->values : Eigen::VectorXd::Ones(document_.source_mesh().num_vertices());
        stroking_ = true;
        Dab(mouse->localPos());
        return true;
      }
      if (!point) return true;
      if (tool_ == Tool::kPin) {
        pin_start_ = point;
        pin_press_ = mouse->localPos();
      } else {
        pending_.push_back(*point);
        view_->SetPending(pending_, tool_ == Tool::kPolygon);
      }
      return true;
    }
    case QEvent::MouseMove: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (!(mouse->buttons() & Qt::LeftButton)) break;
      if (tool_ == Tool::kSalience && stroking_) {
        Dab(mouse->localPos());
        return true;
      }
      if (tool_ == Tool::kPin && pin_start_) {
        if (const auto point = view_->ImagePoint(mouse->localPos())) view_->SetPending({*pin_start_, *point}, false);
        return true;
      }
      break;
    }
    case QEvent::MouseButtonRelease: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton) break;
      if (tool_ == Tool::kSalience && stroking_) {
        FinishStroke();
        return true;
      }
      if (tool_ == Tool::kPin && pin_start_) {
        const Eigen::Vector2d start = *pin_start_;
        pin_start_.reset();
        view_->SetPending({}, false);
        const QPointF moved = mouse->localPos() - pin_press_;
        const std::optional<Eigen::Vector2d> end = view_->ImagePoint(mouse->localPos());
        if (std::hypot(moved.x(), moved.y()) < kDragThresholdPx || !end) {
          AddConstraint({{"type", "pin"}, {"points", PointsJson({start})}}, tr("Add pin"));
        } else {
          AddConstraint({{"type", "pin"}, {"points", PointsJson({start})}, {"to", PointsJson({*end})}},
                        tr("Add moved pin"));
        }
        return true;
      }
      if (curve_tool) return true;
      break;
    }
    case QEvent::MouseButtonDblClick: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() == Qt::LeftButton && curve_tool) {
        // The double click's first press already placed the last point.
        FinishCurve();
        return true;
      }
      break;
    }
    default:
      break;
  }
  return QWidget::eventFilter(watched, event);
}

void ImageModeDock::Dab(QPointF position) {
  const formwork::Mesh& mesh = document_.source_mesh();
  const std::optional<int> seed = PickVertex(*view_, mesh, position);
  if (!seed) return;
  const ProjectedVertices projected = ProjectToWidget(*view_, mesh.positions());
  const std::vector<int> vertices = VerticesUnderBrush(mesh, projected, *seed, position, brush_.radius);
  if (vertices.empty()) return;
  ApplyDab(mesh, projected, vertices, position, brush_, stroke_values_);
  formwork::SessionField field;
  field.values = stroke_values_;
  document_.PreviewField(kSalienceField, field);
  view_->SetSalience(stroke_values_);
}

void ImageModeDock::FinishStroke() {
  stroking_ = false;
  formwork::SessionField after;
  after.values = stroke_values_;
  const bool changed = !stroke_before_ ? (stroke_values_.array() != 1.0).any() : stroke_before_->values != stroke_values_;
  if (!changed) {
    document_.PreviewField(kSalienceField, stroke_before_);
    return;
  }
  std::vector<int> vertices;
  for (Eigen::Index v = 0; v < stroke_values_.size(); ++v) {
    const double old = stroke_before_ ? stroke_before_->values[v] : 1.0;
    if (stroke_values_[v] != old) vertices.push_back(static_cast<int>(v));
  }
  document_.Push(new SetFieldCommand(&document_, kSalienceField, stroke_before_, after, tr("Paint salience")));
  EchoCommand(SetFieldValuesLine(kSalienceField, stroke_values_, vertices));
}

void ImageModeDock::Deform() {
  if (!active() || running()) return;
  const formwork::Session session = document_.session();
  const formwork::Image photo = photo_;
  const std::string where = document_.display_path().toStdString();
  int max_iterations = 0;
  try {
    formwork::SessionSolveOptions options;
    options.where = where;
    max_iterations = formwork::ImageSessionSetup(session, photo, options).deformation.solver.max_iterations;
  } catch (const std::exception& error) {
    status_->setText(QString::fromStdString(error.what()));
    Q_EMIT deformFailed(QString::fromStdString(error.what()));
    return;
  }
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  cancel_ = cancel;
  deform_setup_ = session.setup;
  Q_EMIT deformStarted(max_iterations);
  const formwork::PluginRegistry* registry = &registry_;
  worker_ = std::thread([this, session, photo, where, cancel, registry] {
    std::shared_ptr<const formwork::ImageDeformationResult> result;
    QString error;
    try {
      formwork::SessionSolveOptions options;
      options.where = where;
      options.num_threads = 2;
      options.solver_progress = [this, cancel](const formwork::IterationReport& report) {
        const int iteration = report.iteration;
        const double cost = report.cost;
        QMetaObject::invokeMethod(this, [this, iteration, cost] { Q_EMIT deformProgress(iteration, cost); },
                                  Qt::QueuedConnection);
        return !cancel->load();
      };
      const formwork::ImageDeformationSetup setup = formwork::ImageSessionSetup(session, photo, options);
      result = std::make_shared<const formwork::ImageDeformationResult>(formwork::DeformImage(photo, setup, *registry));
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    const bool cancelled = cancel->load();
    QMetaObject::invokeMethod(this, [this, result, error, cancelled] { OnWorkerDone(result, error, cancelled); },
                              Qt::QueuedConnection);
  });
  UpdateEnabled();
}

void ImageModeDock::Cancel() {
  if (cancel_) cancel_->store(true);
}

void ImageModeDock::OnWorkerDone(std::shared_ptr<const formwork::ImageDeformationResult> result, const QString& error,
                                 bool cancelled) {
  if (worker_.joinable()) worker_.join();
  cancel_.reset();
  UpdateEnabled();
  if (!error.isEmpty()) {
    status_->setText(error);
    Q_EMIT deformFailed(error);
    return;
  }
  if (cancelled || !result || !active()) {
    // A cancelled solve leaves the document as it was: no half-done result.
    status_->setText(tr("Cancelled."));
    progress_->setValue(0);
    Q_EMIT deformCancelled();
    return;
  }
  try {
    formwork::SessionResult stored = ImageSolveResult(document_.source_mesh(), *result);
    last_result_ = result;
    last_positions_ = stored.positions;
    document_.Push(new SetResultCommand(&document_, std::move(stored), tr("Deform photo"),
                                        ImageSolveRecordOf(deform_setup_, *result)));
    EchoCommand(QStringLiteral("formwork.gui.solve()"));
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
    Q_EMIT deformFailed(QString::fromStdString(e.what()));
    return;
  }
  progress_->setValue(progress_->maximum());
  status_->setText(tr("Deformed: %1 iterations, %2 vertices, %3 s.")
                       .arg(result->deformation.summary.iterations)
                       .arg(result->mesh.mesh.num_vertices())
                       .arg(result->total_seconds, 0, 'f', 2));
  Q_EMIT deformFinished();
}

void ImageModeDock::ExportImage(const QString& path) {
  const std::string target = path.toStdString();
  const auto& result = document_.session().result;
  if (!active() || !result || result->positions.rows() != document_.source_mesh().num_vertices()) {
    throw formwork::Error(target, "there is no deformed photo yet; deform first");
  }
  if (QFileInfo(path).absoluteFilePath() == QFileInfo(QString::fromStdString(document_.session().source)).absoluteFilePath()) {
    throw formwork::Error(target, "is the photo being deformed; inputs are never overwritten");
  }
  if (last_result_ && last_positions_.rows() == result->positions.rows() && last_positions_ == result->positions) {
    // The engine's own rendering on the solve's triangulation, exact along the curves.
    formwork::WriteImage(last_result_->warp.image, target);
    return;
  }
  const formwork::ImageDeformationSetup setup = formwork::ImageSessionSetup(document_.session(), photo_);
  if (const formwork::Mesh* solve_mesh = SolveMeshOfResult()) {
    // A reopened session solved elsewhere: the render DeformImage made of that solve.
    const formwork::ImageWarp warp = formwork::WarpImage(photo_, solve_mesh->positions(), *SolvePositionsOfResult(),
                                                         solve_mesh->faces(), setup.output);
    formwork::WriteImage(warp.image, target);
    return;
  }
  // A result without its solve's triangulation (set by a script, or saved after the setup
  // changed): rendered on the document's mesh.
  const formwork::ImageWarp warp = formwork::WarpImage(photo_, document_.source_mesh().positions(), result->positions,
                                                       document_.source_mesh().faces(), setup.output);
  formwork::WriteImage(warp.image, target);
}

void ImageModeDock::ExportImageWithDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export deformed photo"), QString(),
                                                    tr("Images (*.png *.jpg *.jpeg)"));
  if (path.isEmpty()) return;
  try {
    ExportImage(path);
    status_->setText(tr("Wrote %1").arg(path));
  } catch (const std::exception& error) {
    QMessageBox::critical(this, tr("Cannot export"), QString::fromStdString(error.what()));
  }
}

void ImageModeDock::SaveSessionWithDialog() {
  QString path = QFileDialog::getSaveFileName(this, tr("Save session"), QString(), tr("Sessions (*.session.json)"));
  if (path.isEmpty()) return;
  if (!path.endsWith(QStringLiteral(".session.json"), Qt::CaseInsensitive)) path += QStringLiteral(".session.json");
  try {
    document_.SaveAs(path);
    status_->setText(tr("Saved %1").arg(path));
  } catch (const std::exception& error) {
    QMessageBox::critical(this, tr("Cannot save session"), QString::fromStdString(error.what()));
  }
}

ImageModeDock* AddImageModeDock(MainWindow& window) {
  auto* widget = new ImageModeDock(*window.document(), formwork::GlobalPluginRegistry(), &window);
  QDockWidget* dock = window.AddDock(QStringLiteral("image_mode_dock"), QObject::tr("Image mode"), widget);
  if (!widget->active()) dock->hide();
  QAction* show = window.menu(MainWindow::MenuId::kTools)->addAction(QObject::tr("Image mode"));
  QObject::connect(show, &QAction::triggered, dock, [dock] {
    dock->show();
    dock->raise();
  });
  QObject::connect(window.document(), &WorkbenchDocument::documentReset, dock, [dock, widget] {
    if (widget->active()) {
      dock->show();
      dock->raise();
    }
  });
  return widget;
}

}  // namespace formwork_gui
