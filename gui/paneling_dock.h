// SPDX-License-Identifier: MIT
// The paneling view of the workbench (docs/gui.md, "Paneling"): for a paneling session, runs
// formwork::RunPaneling off the GUI thread with progress and cancel, stores the result in the
// document as one undoable step (the report as the session's result, the per-sample divergence
// and kink as "sample" fields), and shows it: the panels coloured by type or by mold with a
// legend, the mold-reuse histogram, the samples coloured by divergence, kink or their
// thresholds. Kink thresholds are painted on the reference surface or computed from ground
// paths (paneling_thresholds.h) and used by the next run; Export writes the engine's output
// folder (report.json, panels.obj/.mtl, samples.csv).
#pragma once

#include <functional>
#include <memory>
#include <thread>

#include <QString>
#include <QWidget>

#include <nlohmann/json.hpp>

#include "formwork/plugin_registry.h"
#include "paneling_runner.h"
#include "workbench_document.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace formwork_gui {

class GroundPathTool;
class MainWindow;
class MoldReuseChart;
class PanelingOverlay;
class ThresholdBrush;

/// The per-sample fields a run stores (domain "sample", one value per curve-network sample).
inline constexpr const char* kSampleDivergenceField = "sample_divergence_mm";
inline constexpr const char* kSampleKinkField = "sample_kink_deg";
inline constexpr const char* kSampleDivergenceThresholdField = "sample_divergence_threshold_mm";
inline constexpr const char* kSampleKinkThresholdField = "sample_kink_threshold_deg";

/// The ground paths of a paneling session as the document holds them: the view state's
/// "paneling": {"ground_paths": [...]} (GroundPathsToJson format), null when there is none.
nlohmann::json StoredGroundPaths(const WorkbenchDocument& document);

/// One undo step that replaces the session's ground paths (StoredGroundPaths) with `paths`
/// (null removes the entry); undo restores the previous entry exactly, absent included. The
/// paths are part of the session file, so this marks the document modified. `applied` runs
/// after every redo and undo, for the view to draw what the document now holds.
class SetGroundPathsCommand : public DocumentCommand {
 public:
  SetGroundPathsCommand(WorkbenchDocument* document, nlohmann::json paths, std::function<void()> applied,
                        const QString& text = QString());
  void redo() override;
  void undo() override;

 private:
  void Apply(const nlohmann::json& paths);

  nlohmann::json before_, after_;
  bool section_existed_ = false;  // the view state had a "paneling" entry before
  std::function<void()> applied_;
};

class PanelingPanel : public QWidget {
  Q_OBJECT

 public:
  /// Works on `window`'s document and view; runs with the panel types of `registry`.
  PanelingPanel(MainWindow& window, const formwork::PluginRegistry& registry);
  ~PanelingPanel() override;

  /// Starts a run with the dock's mode and threads on the session's design, with the painted
  /// kink thresholds. Returns false (the reason in the status line) when it cannot start.
  bool Run();
  void Cancel();
  bool running() const;

  /// Writes the output folder of the result on screen to `folder` (created if missing) with
  /// the engine's writer; `overwrite` allows replacing its files. Throws formwork::Error (one
  /// line) when there is no result run in this window (a reopened session: see RunAndExport)
  /// or a file cannot be written.
  void ExportTo(const QString& folder, bool overwrite);
  /// Export for a result this window did not run (a reopened session holds the report, not
  /// the panels' geometry the writer needs): runs the paneling again, as Run does (the dock's
  /// mode, the session's thresholds, one undo step that replaces the result on screen), then
  /// ExportTo(folder, overwrite) with it. Returns false when the run cannot start; ends with
  /// ExportFinished, or ExportFailed with the one-line reason (the run failed or was
  /// cancelled, a file could not be written).
  bool RunAndExport(const QString& folder, bool overwrite);
  /// Whether the result on screen can be exported without running again.
  bool can_export_directly() const;

  /// Computes the kink thresholds from the ground paths off the GUI thread and stores them as
  /// the field kink_threshold_deg (one undo step). Ends with VisibilityFinished or Failed.
  bool ComputeVisibilityThresholds();

  enum class ColourBy { kType, kMold };
  void SetColourBy(ColourBy by);
  enum class SampleMap { kNone, kDivergence, kKink, kDivergenceThreshold, kKinkThreshold };
  void SetSampleMap(SampleMap map);

  QComboBox* mode_combo() const { return mode_; }
  QSpinBox* threads() const { return threads_; }
  QPushButton* run_button() const { return run_button_; }
  QPushButton* cancel_button() const { return cancel_button_; }
  QProgressBar* progress_bar() const { return progress_; }
  QLabel* step_label() const { return step_; }
  MoldReuseChart* histogram() const { return histogram_; }
  PanelingOverlay& overlay() const { return *overlay_; }
  ThresholdBrush& brush() const { return *brush_; }
  GroundPathTool& ground_paths() const { return *paths_; }
  QCheckBox* paint_toggle() const { return paint_; }
  QCheckBox* path_toggle() const { return draw_paths_; }
  QDoubleSpinBox* visibility_min() const { return vis_min_; }
  QDoubleSpinBox* visibility_max() const { return vis_max_; }

 Q_SIGNALS:
  void RunFinished();
  void RunCancelled();
  void RunFailed(const QString& message);
  void VisibilityFinished();
  void ExportFinished(const QString& folder);
  void ExportFailed(const QString& message);

 private:
  void OnDocumentReset();
  void RefreshResult();
  void RefreshSamples();
  bool EnsureGeometry();
  void OnProgress(const formwork::PanelingProgress& progress);
  void OnFinished(std::shared_ptr<const PanelingRun> run);
  void SetRunning(bool running);
  void ShowMessage(const QString& message, bool error);
  void ChooseAndExport();
  void DropPendingExport(const QString& message);
  void StoreGroundPaths();
  void ShowStoredGroundPaths();
  bool is_paneling() const;

  MainWindow& window_;
  WorkbenchDocument& document_;
  const formwork::PluginRegistry& registry_;
  PanelingRunner* runner_ = nullptr;
  std::unique_ptr<PanelingOverlay> overlay_;
  ThresholdBrush* brush_ = nullptr;
  GroundPathTool* paths_ = nullptr;
  // The last run of this window: the output folder needs the full result, which the session
  // (the report) does not hold. Export is possible while it is the result on screen.
  std::shared_ptr<const PanelingRun> last_run_;
  bool geometry_ready_ = false;
  // Counts documents: a run or visibility computation started on one document must not land
  // in the next one (the user opened another file meanwhile).
  int document_generation_ = 0;
  int run_generation_ = -1;
  int run_threads_ = 1;  // of the run going on (its echoed line names them)
  std::thread visibility_worker_;
  // Set while the tool is given the document's paths (undo, redo, a new document), whose
  // PathsChanged is then not a new edit.
  bool applying_paths_ = false;
  // The folder RunAndExport writes once its run is in (empty: no export waiting).
  QString pending_export_;
  bool pending_overwrite_ = false;

  QComboBox* mode_ = nullptr;
  QSpinBox* threads_ = nullptr;
  QPushButton* run_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* step_ = nullptr;
  QCheckBox* show_panels_ = nullptr;
  QComboBox* colour_by_ = nullptr;
  QComboBox* sample_map_ = nullptr;
  MoldReuseChart* histogram_ = nullptr;
  QLabel* summary_ = nullptr;
  QCheckBox* paint_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* amount_ = nullptr;
  QComboBox* brush_mode_ = nullptr;
  QCheckBox* draw_paths_ = nullptr;
  QDoubleSpinBox* ground_z_ = nullptr;
  QDoubleSpinBox* eye_height_ = nullptr;
  QDoubleSpinBox* vis_min_ = nullptr;
  QDoubleSpinBox* vis_max_ = nullptr;
  QPushButton* visibility_button_ = nullptr;
  QPushButton* export_button_ = nullptr;
};

/// What a finished run stores in a paneling session: the report (PanelingReportJson of the
/// run's result and design, with "mode"); positions stay empty.
formwork::SessionResult PanelingRunResult(const PanelingRun& run);
/// Stores a finished run in `document` as one undo step: the setup's "mode", the per-sample
/// fields (divergence and kink, achieved and thresholds) and `result` (PanelingRunResult).
/// What the dock's Run and formwork.gui.solve() on a paneling session both do.
void PushPanelingRun(WorkbenchDocument& document, const PanelingRun& run, const formwork::SessionResult& result);

/// Creates the paneling panel in `window`: a dock "Paneling" (closed until shown, listed in
/// View > Panels) and Tools > Paneling to open it. Returns the panel (owned by the window).
PanelingPanel* InstallPanelingPanel(MainWindow& window);

}  // namespace formwork_gui
