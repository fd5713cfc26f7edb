// SPDX-License-Identifier: MIT
#include "paneling_dock.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <numeric>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMetaObject>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>

#include "formwork/curve_network.h"
#include "formwork/error.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_output_folder.h"
#include "formwork/plugin_loader.h"
#include "formwork/reference_surface.h"
#include "main_window.h"
#include "paneling_ground_paths.h"
#include "paneling_histogram.h"
#include "paneling_threshold_brush.h"
#include "paneling_thresholds.h"
#include "paneling_view.h"
#include "python_console_echo.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

constexpr int kStatusMs = 6000;
constexpr const char* kViewKey = "paneling";

const formwork::PanelingMode kModes[] = {formwork::PanelingMode::kFull, formwork::PanelingMode::kSingleDiscrete,
                                         formwork::PanelingMode::kGreedyLocal};

QDoubleSpinBox* Spin(QWidget* parent, double min, double max, double value, double step, const QString& suffix) {
  auto* spin = new QDoubleSpinBox(parent);
  spin->setRange(min, max);
  spin->setDecimals(2);
  spin->setSingleStep(step);
  spin->setValue(value);
  spin->setSuffix(suffix);
  return spin;
}

bool HasPanels(const formwork::Session& session) {
  return session.kind == formwork::SessionKind::kPaneling && session.result && session.result->report.is_object() &&
         session.result->report.contains("panel_results");
}

formwork::SessionField SampleField(const std::vector<formwork::SampleOutcome>& samples, double scale,
                                   double formwork::SampleOutcome::*member) {
  formwork::SessionField field;
  field.domain = "sample";
  field.values.resize(static_cast<Eigen::Index>(samples.size()));
  for (size_t l = 0; l < samples.size(); ++l) {
    const double v = samples[l].*member * scale;
    // A value the engine could not bound (no limit: +inf) is not a finite field value.
    field.values[static_cast<Eigen::Index>(l)] = std::isfinite(v) ? v : 0.0;
  }
  return field;
}

}  // namespace

void PushPanelingRun(WorkbenchDocument& document, const PanelingRun& run, const formwork::SessionResult& result) {
  const std::string mode = formwork::PanelingModeName(run.mode);
  const std::vector<formwork::SampleOutcome>& samples = run.result.sample_thresholds.samples;
  QUndoStack* undo = document.undo_stack();
  // One undo step: the mode used (the engine's setup of a paneling session), the report and
  // the per-sample outcomes.
  undo->beginMacro(QObject::tr("Paneling (%1, %2 panels)").arg(QString::fromStdString(mode)).arg(run.result.panels.size()));
  nlohmann::json setup = document.session().setup.is_object() ? document.session().setup : nlohmann::json::object();
  if (setup.value("mode", std::string()) != mode) {
    setup["mode"] = mode;
    document.Push(new SetSetupCommand(&document, setup, QObject::tr("Paneling mode")));
  }
  using Outcome = formwork::SampleOutcome;
  document.Push(new SetFieldCommand(&document, kSampleDivergenceField, SampleField(samples, 1000.0, &Outcome::divergence)));
  document.Push(new SetFieldCommand(&document, kSampleKinkField, SampleField(samples, 180.0 / M_PI, &Outcome::kink)));
  document.Push(new SetFieldCommand(&document, kSampleDivergenceThresholdField,
                                    SampleField(samples, 1000.0, &Outcome::divergence_threshold)));
  document.Push(new SetFieldCommand(&document, kSampleKinkThresholdField,
                                    SampleField(samples, 180.0 / M_PI, &Outcome::kink_threshold)));
  document.Push(new SetResultCommand(&document, result, QObject::tr("Paneling result")));
  undo->endMacro();
}

formwork::SessionResult PanelingRunResult(const PanelingRun& run) {
  formwork::SessionResult result;
  result.report = formwork::PanelingReportJson(run.result, run.design);
  result.report["mode"] = formwork::PanelingModeName(run.mode);
  return result;
}

nlohmann::json StoredGroundPaths(const WorkbenchDocument& document) {
  const nlohmann::json& view = document.session().view;
  if (!view.is_object() || !view.contains(kViewKey) || !view[kViewKey].is_object()) return nullptr;
  const nlohmann::json& paneling = view[kViewKey];
  return paneling.contains("ground_paths") ? paneling["ground_paths"] : nlohmann::json();
}

SetGroundPathsCommand::SetGroundPathsCommand(WorkbenchDocument* document, nlohmann::json paths,
                                             std::function<void()> applied, const QString& text)
    : DocumentCommand(document, text.isEmpty() ? QObject::tr("Ground paths") : text),
      before_(StoredGroundPaths(*document)),
      after_(std::move(paths)),
      applied_(std::move(applied)) {
  const nlohmann::json& view = document->session().view;
  section_existed_ = view.is_object() && view.contains(kViewKey);
}

void SetGroundPathsCommand::redo() { Apply(after_); }
void SetGroundPathsCommand::undo() { Apply(before_); }

void SetGroundPathsCommand::Apply(const nlohmann::json& paths) {
  nlohmann::json view = document()->session().view.is_object() ? document()->session().view : nlohmann::json::object();
  if (paths.is_null()) {
    if (view.contains(kViewKey) && view[kViewKey].is_object()) {
      view[kViewKey].erase("ground_paths");
      // Undoing the first paths of a session leaves its view state as it was read.
      if (view[kViewKey].empty() && !section_existed_) view.erase(kViewKey);
    }
  } else {
    if (!view.contains(kViewKey) || !view[kViewKey].is_object()) view[kViewKey] = nlohmann::json::object();
    view[kViewKey]["ground_paths"] = paths;
  }
  document()->SetViewState(view);
  if (applied_) applied_();
}

PanelingPanel::PanelingPanel(MainWindow& window, const formwork::PluginRegistry& registry)
    : QWidget(&window), window_(window), document_(*window.document()), registry_(registry) {
  runner_ = new PanelingRunner(registry_, this);
  overlay_ = std::make_unique<PanelingOverlay>(*window.view());
  brush_ = new ThresholdBrush(*window.view(), document_, this);
  connect(brush_, &ThresholdBrush::StrokeFinished, this, [this](const std::vector<int>& vertices) {
    EchoCommand(SetFieldValuesLine(kKinkThresholdField, brush_->CurrentValues(), vertices, brush_->unpainted_value()));
  });
  paths_ = new GroundPathTool(*window.view(), this);

  auto* layout = new QVBoxLayout(this);
  // --- Run ---
  auto* run_box = new QGroupBox(tr("Run"), this);
  auto* run_form = new QFormLayout(run_box);
  mode_ = new QComboBox(run_box);
  mode_->addItems({tr("full"), tr("single-discrete"), tr("greedy")});
  mode_->setToolTip(tr("full: the interleaved optimization; single-discrete: one set cover at the target "
                       "thresholds; greedy: one mold per panel"));
  run_form->addRow(tr("Mode"), mode_);
  threads_ = new QSpinBox(run_box);
  threads_->setRange(1, 64);
  threads_->setValue(2);
  run_form->addRow(tr("Threads"), threads_);
  auto* buttons = new QHBoxLayout;
  run_button_ = new QPushButton(tr("Run"), run_box);
  cancel_button_ = new QPushButton(tr("Cancel"), run_box);
  cancel_button_->setEnabled(false);
  buttons->addWidget(run_button_);
  buttons->addWidget(cancel_button_);
  run_form->addRow(buttons);
  progress_ = new QProgressBar(run_box);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  run_form->addRow(progress_);
  step_ = new QLabel(run_box);
  step_->setWordWrap(true);
  run_form->addRow(step_);
  layout->addWidget(run_box);

  // --- Result ---
  auto* view_box = new QGroupBox(tr("Result"), this);
  auto* view_form = new QFormLayout(view_box);
  show_panels_ = new QCheckBox(tr("Show panels"), view_box);
  show_panels_->setChecked(true);
  view_form->addRow(show_panels_);
  colour_by_ = new QComboBox(view_box);
  colour_by_->addItems({tr("panel type"), tr("mold")});
  view_form->addRow(tr("Colour by"), colour_by_);
  sample_map_ = new QComboBox(view_box);
  sample_map_->addItems({tr("none"), tr("divergence (mm)"), tr("kink (deg)"), tr("divergence threshold (mm)"),
                         tr("kink threshold (deg)")});
  view_form->addRow(tr("Samples"), sample_map_);
  histogram_ = new MoldReuseChart(view_box);
  view_form->addRow(histogram_);
  summary_ = new QLabel(view_box);
  summary_->setWordWrap(true);
  view_form->addRow(summary_);
  export_button_ = new QPushButton(tr("Export output folder..."), view_box);
  view_form->addRow(export_button_);
  layout->addWidget(view_box);

  // --- Thresholds ---
  auto* thresholds_box = new QGroupBox(tr("Kink thresholds"), this);
  auto* thresholds_form = new QFormLayout(thresholds_box);
  paint_ = new QCheckBox(tr("Paint on the surface"), thresholds_box);
  paint_->setToolTip(tr("Left drag paints the field kink_threshold_deg (Alt+drag rotates)"));
  thresholds_form->addRow(paint_);
  brush_mode_ = new QComboBox(thresholds_box);
  brush_mode_->addItems({tr("raise"), tr("lower"), tr("set to")});
  thresholds_form->addRow(tr("Brush"), brush_mode_);
  amount_ = Spin(thresholds_box, 0.05, 90.0, 1.0, 0.25, tr(" deg"));
  thresholds_form->addRow(tr("Amount"), amount_);
  radius_ = Spin(thresholds_box, 1.0, 500.0, 30.0, 5.0, tr(" px"));
  thresholds_form->addRow(tr("Radius"), radius_);
  draw_paths_ = new QCheckBox(tr("Draw ground paths"), thresholds_box);
  draw_paths_->setToolTip(tr("Click on the surface: a path point below it on the ground; Enter ends the path"));
  thresholds_form->addRow(draw_paths_);
  ground_z_ = Spin(thresholds_box, -1e5, 1e5, 0.0, 0.5, tr(" m"));
  thresholds_form->addRow(tr("Ground height"), ground_z_);
  eye_height_ = Spin(thresholds_box, 0.1, 100.0, 1.7, 0.1, tr(" m"));
  thresholds_form->addRow(tr("Eye height"), eye_height_);
  vis_min_ = Spin(thresholds_box, 0.05, 90.0, 1.0, 0.5, tr(" deg"));
  vis_max_ = Spin(thresholds_box, 0.05, 90.0, 6.0, 0.5, tr(" deg"));
  thresholds_form->addRow(tr("Seen most"), vis_min_);
  thresholds_form->addRow(tr("Unseen"), vis_max_);
  auto* path_buttons = new QHBoxLayout;
  visibility_button_ = new QPushButton(tr("Thresholds from paths"), thresholds_box);
  auto* clear_paths = new QPushButton(tr("Clear paths"), thresholds_box);
  path_buttons->addWidget(visibility_button_);
  path_buttons->addWidget(clear_paths);
  thresholds_form->addRow(path_buttons);
  layout->addWidget(thresholds_box);
  layout->addStretch(1);

  connect(run_button_, &QPushButton::clicked, this, [this] { Run(); });
  connect(cancel_button_, &QPushButton::clicked, this, &PanelingPanel::Cancel);
  connect(export_button_, &QPushButton::clicked, this, &PanelingPanel::ChooseAndExport);
  connect(show_panels_, &QCheckBox::toggled, this, &PanelingPanel::RefreshResult);
  connect(colour_by_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PanelingPanel::RefreshResult);
  connect(sample_map_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PanelingPanel::RefreshSamples);
  connect(runner_, &PanelingRunner::Progress, this, &PanelingPanel::OnProgress);
  connect(runner_, &PanelingRunner::Finished, this, &PanelingPanel::OnFinished);
  connect(runner_, &PanelingRunner::Cancelled, this, [this] {
    SetRunning(false);
    ShowMessage(tr("Paneling cancelled; the previous result is kept"), false);
    DropPendingExport(tr("export: the run was cancelled; nothing written"));
    Q_EMIT RunCancelled();
  });
  connect(runner_, &PanelingRunner::Failed, this, [this](const QString& message) {
    SetRunning(false);
    ShowMessage(message, true);
    DropPendingExport(message);
    Q_EMIT RunFailed(message);
  });

  auto apply_brush = [this] {
    ThresholdBrushSettings& settings = brush_->settings();
    settings.radius = radius_->value();
    settings.amount = amount_->value();
    static constexpr ThresholdBrushMode kBrushModes[] = {ThresholdBrushMode::kRaise, ThresholdBrushMode::kLower,
                                                         ThresholdBrushMode::kSet};
    settings.mode = kBrushModes[std::max(0, brush_mode_->currentIndex())];
  };
  connect(radius_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, apply_brush);
  connect(amount_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, apply_brush);
  connect(brush_mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, apply_brush);
  apply_brush();
  connect(paint_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) draw_paths_->setChecked(false);
    brush_->SetActive(on);
    // The brush picks the reference surface, which the panels hide; the field is the map.
    if (on) {
      show_panels_->setChecked(false);
      window_.ShowMap(QStringLiteral("field:") + kKinkThresholdField);
    }
  });
  connect(draw_paths_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) {
      paint_->setChecked(false);
      show_panels_->setChecked(false);
      window_.view()->setFocus();
    }
    paths_->SetActive(on);
  });
  connect(ground_z_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double z) { paths_->set_ground_height(z); });
  connect(eye_height_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double h) { paths_->set_eye_height(h); });
  connect(paths_, &GroundPathTool::PathsChanged, this, &PanelingPanel::StoreGroundPaths);
  connect(clear_paths, &QPushButton::clicked, this, [this] { paths_->SetPaths({}); });
  connect(visibility_button_, &QPushButton::clicked, this, [this] { ComputeVisibilityThresholds(); });

  connect(&document_, &WorkbenchDocument::documentReset, this, &PanelingPanel::OnDocumentReset);
  connect(&document_, &WorkbenchDocument::resultChanged, this, &PanelingPanel::RefreshResult);
  connect(&document_, &WorkbenchDocument::fieldChanged, this, [this](const QString& name) {
    if (name.startsWith(QLatin1String("sample_"))) RefreshSamples();
    // The first dab creates the field: show it from then on.
    const QString map = QStringLiteral("field:") + kKinkThresholdField;
    if (name == QLatin1String(kKinkThresholdField) && paint_->isChecked() && window_.current_map() != map) {
      window_.ShowMap(map);
    }
  });
  OnDocumentReset();
}

PanelingPanel::~PanelingPanel() {
  if (visibility_worker_.joinable()) visibility_worker_.join();
}

bool PanelingPanel::is_paneling() const {
  return document_.has_mesh() && document_.session().kind == formwork::SessionKind::kPaneling;
}

bool PanelingPanel::running() const { return runner_->running(); }

void PanelingPanel::OnDocumentReset() {
  ++document_generation_;
  if (runner_->running()) runner_->Cancel();  // its result would belong to the old document
  DropPendingExport(tr("export: another file was opened during the run; nothing written"));
  last_run_.reset();
  geometry_ready_ = false;
  overlay_->ClearGeometry();
  paint_->setChecked(false);
  // A path still being drawn belonged to the previous document: finishing it (the tool does
  // when it is switched off) is no edit of this one.
  applying_paths_ = true;
  draw_paths_->setChecked(false);
  paths_->SetPaths({});
  applying_paths_ = false;
  const bool paneling = is_paneling();
  setEnabled(paneling);
  if (!paneling) {
    histogram_->Clear();
    summary_->clear();
    return;
  }
  const formwork::Session& session = document_.session();
  if (session.setup.is_object() && session.setup.contains("mode") && session.setup["mode"].is_string()) {
    const int index = mode_->findText(QString::fromStdString(session.setup["mode"].get<std::string>()));
    if (index >= 0) mode_->setCurrentIndex(index);
  }
  // The ground starts at the lowest point of the surface, where a design usually stands.
  const formwork::Positions positions = document_.mesh().positions();
  if (positions.rows() > 0) ground_z_->setValue(positions.col(2).minCoeff());
  try {
    brush_->set_unpainted_value(formwork::ReadPanelingDesign(session.source).thresholds.kink * 180.0 / M_PI);
  } catch (const std::exception&) {
    // The design opened a moment ago; if it has become unreadable, Run reports why.
  }
  vis_max_->setValue(std::max(vis_max_->value(), vis_min_->value()));
  ShowStoredGroundPaths();
  // After the main window has shown the new mesh (its own handler of this signal runs later
  // and makes the surface visible again): a reopened session's panels go on top of that.
  QTimer::singleShot(0, this, [this, generation = document_generation_] {
    if (generation == document_generation_) RefreshResult();
  });
}

bool PanelingPanel::EnsureGeometry() {
  if (geometry_ready_) return true;
  try {
    const formwork::PanelingDesign design = formwork::ReadPanelingDesign(document_.session().source);
    const formwork::ReferenceSurface reference = design.limit_surface
                                                     ? formwork::ReferenceSurface(design.limit_surface)
                                                     : formwork::ReferenceSurface(design.reference);
    const formwork::CurveNetwork network =
        formwork::BuildCurveNetwork(reference, design.layout, design.samples_per_edge);
    std::vector<std::vector<Eigen::Vector3d>> loops;
    for (const std::vector<int>& loop : network.segment_loops) {
      std::vector<Eigen::Vector3d> points;
      for (int l : loop) points.push_back(network.rest.row(l).transpose());
      loops.push_back(std::move(points));
    }
    overlay_->SetGeometry(std::move(loops), network.rest);
    geometry_ready_ = true;
  } catch (const std::exception& e) {
    ShowMessage(QString::fromStdString(e.what()), true);
  }
  return geometry_ready_;
}

void PanelingPanel::RefreshResult() {
  const formwork::Session& session = document_.session();
  if (!is_paneling() || !HasPanels(session)) {
    overlay_->HidePanels();
    overlay_->HideSamples();
    histogram_->Clear();
    summary_->clear();
    export_button_->setEnabled(false);
    return;
  }
  const nlohmann::json& report = session.result->report;
  histogram_->SetReport(report);
  summary_->setText(tr("%1 panels, %2 molds, cost %3; %4% of panels and %5 of %6 samples within thresholds")
                        .arg(report.value("panels", 0))
                        .arg(report.value("molds", 0))
                        .arg(report.value("cost", 0.0), 0, 'g', 6)
                        .arg(report.value("within_thresholds_pct", 0.0), 0, 'f', 1)
                        .arg(report.contains("sample_thresholds") ? report["sample_thresholds"].value("samples_met", 0) : 0)
                        .arg(report.value("samples", 0)));
  // A reopened result can be exported too, after running again (ChooseAndExport asks).
  export_button_->setEnabled(true);
  if (!show_panels_->isChecked()) {
    overlay_->HidePanels();
  } else if (EnsureGeometry()) {
    try {
      overlay_->ShowPanels(report, colour_by_->currentIndex() == 1 ? ColourPanelsByMold(report)
                                                                    : ColourPanelsByType(report));
    } catch (const std::exception& e) {
      ShowMessage(QString::fromStdString(e.what()), true);
    }
  }
  RefreshSamples();
}

void PanelingPanel::RefreshSamples() {
  static const char* const kFields[] = {nullptr, kSampleDivergenceField, kSampleKinkField,
                                        kSampleDivergenceThresholdField, kSampleKinkThresholdField};
  const int index = std::max(0, sample_map_->currentIndex());
  const FieldValue field = kFields[index] != nullptr ? document_.field(kFields[index]) : std::nullopt;
  if (!is_paneling() || !field || field->domain != "sample" || field->values.size() == 0 || !EnsureGeometry() ||
      field->values.size() != overlay_->num_samples()) {
    overlay_->HideSamples();
    return;
  }
  // Achieved values share the scale of their thresholds, so a sample over its threshold
  // shows as the upper colours: [0, the larger of the largest value and largest threshold].
  const char* threshold_name = index == 1 || index == 3 ? kSampleDivergenceThresholdField : kSampleKinkThresholdField;
  const FieldValue threshold = document_.field(threshold_name);
  double top = field->values.maxCoeff();
  if (threshold && threshold->values.size() > 0) top = std::max(top, threshold->values.maxCoeff());
  if (!(top > 0)) top = 1.0;
  QString title = sample_map_->currentText();
  if (threshold && threshold->values.size() > 0 && (index == 1 || index == 2)) {
    title += tr("\nthreshold %1-%2").arg(threshold->values.minCoeff(), 0, 'g', 3).arg(threshold->values.maxCoeff(), 0, 'g', 3);
  }
  try {
    overlay_->ShowSamples(field->values, ColorScale::kSequential, MapRange{0.0, top}, title);
  } catch (const std::exception& e) {
    ShowMessage(QString::fromStdString(e.what()), true);
  }
}

void PanelingPanel::SetColourBy(ColourBy by) { colour_by_->setCurrentIndex(by == ColourBy::kMold ? 1 : 0); }

void PanelingPanel::SetSampleMap(SampleMap map) { sample_map_->setCurrentIndex(static_cast<int>(map)); }

bool PanelingPanel::Run() {
  if (!is_paneling()) {
    ShowMessage(tr("paneling: open a paneling design first"), true);
    return false;
  }
  if (runner_->running()) return false;
  formwork::PanelingDesign design;
  try {
    // Messages name the session file, or the design while the session is unsaved.
    const std::string where = document_.session_path().isEmpty() ? document_.session().source
                                                                 : document_.session_path().toStdString();
    design = formwork::PanelingSessionDesign(document_.session(), where);
  } catch (const std::exception& e) {
    ShowMessage(QString::fromStdString(e.what()), true);
    Q_EMIT RunFailed(QString::fromStdString(e.what()));
    return false;
  }
  const formwork::PanelingMode mode = kModes[std::max(0, mode_->currentIndex())];
  SetRunning(true);
  step_->setStyleSheet(QString());
  progress_->setRange(0, std::max(1, design.iterations + 2));
  progress_->setValue(0);
  step_->setText(tr("starting %1").arg(QString::fromStdString(formwork::PanelingModeName(mode))));
  run_generation_ = document_generation_;
  run_threads_ = threads_->value();
  runner_->Start(std::move(design), mode, run_threads_);
  return true;
}

void PanelingPanel::Cancel() {
  runner_->Cancel();
  step_->setText(tr("cancelling after the current step..."));
}

void PanelingPanel::SetRunning(bool running) {
  run_button_->setEnabled(!running);
  cancel_button_->setEnabled(running);
  mode_->setEnabled(!running);
  threads_->setEnabled(!running);
}

void PanelingPanel::OnProgress(const formwork::PanelingProgress& p) {
  progress_->setRange(0, std::max(1, p.num_iterations + 1));
  progress_->setValue(std::min(p.iteration, p.num_iterations + 1));
  step_->setText(tr("iteration %1/%2: %3, cost %4, %5 molds (%6 s)")
                     .arg(p.iteration)
                     .arg(p.num_iterations)
                     .arg(QString::fromStdString(p.stage))
                     .arg(p.cost, 0, 'g', 6)
                     .arg(p.molds)
                     .arg(p.seconds, 0, 'f', 1));
}

void PanelingPanel::OnFinished(std::shared_ptr<const PanelingRun> run) {
  SetRunning(false);
  if (run_generation_ != document_generation_) {
    ShowMessage(tr("Paneling of the previous document dropped"), false);
    DropPendingExport(tr("export: another file was opened during the run; nothing written"));
    Q_EMIT RunCancelled();
    return;
  }
  formwork::SessionResult result;
  try {
    result = PanelingRunResult(*run);
  } catch (const std::exception& e) {
    ShowMessage(QString::fromStdString(e.what()), true);
    DropPendingExport(QString::fromStdString(e.what()));
    Q_EMIT RunFailed(QString::fromStdString(e.what()));
    return;
  }
  last_run_ = run;
  progress_->setValue(progress_->maximum());
  // The run's own geometry: each panel's trim loop and each sample at its final position (the
  // design may have changed on disk since the view last read it).
  std::vector<std::vector<Eigen::Vector3d>> loops(run->design.layout.faces.size());
  for (const formwork::PanelResult& panel : run->result.panels) {
    if (panel.segment >= 0 && panel.segment < static_cast<int>(loops.size())) loops[panel.segment] = panel.boundary;
  }
  const std::vector<formwork::SampleOutcome>& outcomes = run->result.sample_thresholds.samples;
  Eigen::MatrixX3d positions(static_cast<Eigen::Index>(outcomes.size()), 3);
  for (size_t l = 0; l < outcomes.size(); ++l) positions.row(static_cast<Eigen::Index>(l)) = outcomes[l].position.transpose();
  overlay_->SetGeometry(std::move(loops), std::move(positions));
  geometry_ready_ = true;
  PushPanelingRun(document_, *run, result);
  // The console's equivalent: the same run of the session's design, its painted or computed
  // kink thresholds included (PanelingSessionDesign), stored the same way.
  EchoCommand(QStringLiteral("formwork.gui.solve(mode=%1, threads=%2)")
                  .arg(PythonString(QString::fromStdString(formwork::PanelingModeName(run->mode))))
                  .arg(run_threads_));
  step_->setText(tr("done: %1 panels, %2 molds, cost %3 in %4 s")
                     .arg(run->result.panels.size())
                     .arg(run->result.molds.size())
                     .arg(run->result.cost, 0, 'g', 6)
                     .arg(run->result.seconds, 0, 'f', 1));
  Q_EMIT RunFinished();
  if (!pending_export_.isEmpty()) {
    const QString folder = pending_export_;
    pending_export_.clear();
    try {
      ExportTo(folder, pending_overwrite_);
      ShowMessage(tr("Ran again and wrote report.json, panels.obj, panels.mtl and samples.csv to %1").arg(folder), false);
      Q_EMIT ExportFinished(folder);
    } catch (const std::exception& e) {
      ShowMessage(QString::fromStdString(e.what()), true);
      Q_EMIT ExportFailed(QString::fromStdString(e.what()));
    }
  }
}

void PanelingPanel::DropPendingExport(const QString& message) {
  if (pending_export_.isEmpty()) return;
  pending_export_.clear();
  Q_EMIT ExportFailed(message);
}

bool PanelingPanel::can_export_directly() const {
  const formwork::Session& session = document_.session();
  if (!last_run_ || !HasPanels(session)) return false;
  nlohmann::json expected = formwork::PanelingReportJson(last_run_->result, last_run_->design);
  expected["mode"] = formwork::PanelingModeName(last_run_->mode);
  return expected == session.result->report;
}

bool PanelingPanel::RunAndExport(const QString& folder, bool overwrite) {
  if (folder.isEmpty() || runner_->running()) return false;
  if (!Run()) return false;
  pending_export_ = folder;
  pending_overwrite_ = overwrite;
  step_->setText(step_->text() + tr(" (then export to %1)").arg(folder));
  return true;
}

void PanelingPanel::ExportTo(const QString& folder, bool overwrite) {
  const formwork::Session& session = document_.session();
  if (!HasPanels(session)) {
    throw formwork::Error("export", "no paneling result to write (run the paneling first)");
  }
  if (!last_run_) {
    throw formwork::Error("export", "this result was opened from a session, which holds the report but not the "
                                    "panels' geometry; run the paneling again to export (Export offers to)");
  }
  nlohmann::json expected = formwork::PanelingReportJson(last_run_->result, last_run_->design);
  expected["mode"] = formwork::PanelingModeName(last_run_->mode);
  if (expected != session.result->report) {
    throw formwork::Error("export", "the result on screen is not the last run of this window (run it again)");
  }
  const formwork::PanelingOutputFiles files = formwork::PanelingOutputFilesIn(folder.toStdString(), false);
  formwork::PreparePanelingOutputFolder(files, session.source, overwrite, "export",
                                        "confirm replacing them");
  formwork::WritePanelingOutputFiles(files, last_run_->result, last_run_->design, last_run_->mode, registry_);
}

void PanelingPanel::ChooseAndExport() {
  const bool rerun = !can_export_directly();
  if (rerun && QMessageBox::question(
                   this, tr("Export"),
                   tr("The result on screen was not run in this window (a reopened session holds the report, "
                      "not the panels' geometry the output folder needs).\n\nRun the paneling again "
                      "(mode %1, the session's kink thresholds, %2 threads) and export that run? Its result "
                      "replaces the one on screen (one undo step).")
                       .arg(mode_->currentText())
                       .arg(threads_->value())) != QMessageBox::Yes) {
    return;
  }
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Export the paneling output folder"));
  if (folder.isEmpty()) return;
  const formwork::PanelingOutputFiles files = formwork::PanelingOutputFilesIn(folder.toStdString(), false);
  bool overwrite = false;
  for (const std::string* file : {&files.report, &files.panels_obj, &files.panels_mtl, &files.samples_csv}) {
    if (std::filesystem::exists(*file)) overwrite = true;
  }
  if (overwrite && QMessageBox::question(this, tr("Export"),
                                         tr("%1 already holds paneling output. Replace it?").arg(folder)) !=
                       QMessageBox::Yes) {
    return;
  }
  if (rerun) {
    RunAndExport(folder, overwrite);  // failures are shown by the run, and ExportFailed
    return;
  }
  try {
    ExportTo(folder, overwrite);
    ShowMessage(tr("Wrote report.json, panels.obj, panels.mtl and samples.csv to %1").arg(folder), false);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Export"), QString::fromStdString(e.what()));
  }
}

void PanelingPanel::StoreGroundPaths() {
  if (!is_paneling() || applying_paths_) return;
  nlohmann::json after = GroundPathsToJson(paths_->paths());
  const nlohmann::json before = StoredGroundPaths(document_);
  if (after == before || (after.empty() && before.is_null())) return;
  QPointer<PanelingPanel> self(this);
  const QString text = paths_->paths().empty() ? tr("Clear ground paths")
                                               : tr("Ground paths (%1)").arg(paths_->paths().size());
  document_.Push(new SetGroundPathsCommand(
      &document_, std::move(after), [self] {
        if (self) self->ShowStoredGroundPaths();
      },
      text));
}

void PanelingPanel::ShowStoredGroundPaths() {
  applying_paths_ = true;
  const nlohmann::json stored = StoredGroundPaths(document_);
  paths_->SetPaths(stored.is_null() ? std::vector<formwork::GroundPath>{} : GroundPathsFromJson(stored));
  applying_paths_ = false;
}

bool PanelingPanel::ComputeVisibilityThresholds() {
  if (!is_paneling() || visibility_worker_.joinable()) return false;
  VisibilityKinkSettings settings;
  settings.min_deg = vis_min_->value();
  settings.max_deg = vis_max_->value();
  const std::vector<formwork::GroundPath> paths = paths_->paths();
  if (paths.empty()) {
    ShowMessage(tr("visibility thresholds: draw at least one ground path (Draw ground paths, clicks, Enter)"), true);
    return false;
  }
  visibility_button_->setEnabled(false);
  step_->setText(tr("computing visibility from %1 paths...").arg(paths.size()));
  QPointer<PanelingPanel> self(this);
  const int generation = document_generation_;
  visibility_worker_ = std::thread([this, self, generation, mesh = document_.mesh(), paths, settings,
                                    threads = threads_->value()] {
    Eigen::VectorXd values;
    QString error;
    try {
      values = VisibilityKinkThresholds(mesh, paths, settings, threads);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(this, [self, generation, values, error] {
      if (!self) return;
      self->visibility_worker_.join();
      self->visibility_button_->setEnabled(true);
      if (!error.isEmpty() || generation != self->document_generation_) {
        self->ShowMessage(error.isEmpty() ? tr("visibility thresholds: the design changed meanwhile") : error, true);
        Q_EMIT self->RunFailed(error);
        return;
      }
      formwork::SessionField field;
      field.values = values;
      self->document_.Push(new SetFieldCommand(&self->document_, kKinkThresholdField, field,
                                               tr("Kink thresholds from ground paths")));
      // Every vertex gets a computed value: the line names them all.
      std::vector<int> all(static_cast<size_t>(values.size()));
      std::iota(all.begin(), all.end(), 0);
      EchoCommand(SetFieldValuesLine(kKinkThresholdField, values, all));
      self->window_.ShowMap(QStringLiteral("field:") + kKinkThresholdField);
      self->step_->setText(tr("kink thresholds from visibility: %1 to %2 deg")
                               .arg(values.minCoeff(), 0, 'g', 3)
                               .arg(values.maxCoeff(), 0, 'g', 3));
      Q_EMIT self->VisibilityFinished();
    }, Qt::QueuedConnection);
  });
  return true;
}

void PanelingPanel::ShowMessage(const QString& message, bool error) {
  step_->setText(message);
  step_->setStyleSheet(error ? QStringLiteral("color: #b00020") : QString());
  window_.statusBar()->showMessage(message, kStatusMs);
}

PanelingPanel* InstallPanelingPanel(MainWindow& window) {
  auto* panel = new PanelingPanel(window, formwork::GlobalPluginRegistry());
  QDockWidget* dock = window.AddDock(QStringLiteral("paneling_dock"), QObject::tr("Paneling"), panel);
  dock->hide();  // closed until asked for, like the other tool docks
  QAction* open = window.menu(MainWindow::MenuId::kTools)->addAction(QObject::tr("&Paneling..."));
  open->setStatusTip(QObject::tr("Run, view and export the paneling of a design"));
  QObject::connect(open, &QAction::triggered, dock, [dock] {
    dock->show();
    dock->raise();
  });
  return panel;
}

}  // namespace formwork_gui
