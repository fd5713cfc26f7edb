// SPDX-License-Identifier: MIT
// The image mode of the workbench (docs/gui.md, "Image mode"): for an image session, the photo
// textured on its triangulation (ImageView) with tools to draw the image constraints on it
// (pins that stay or are dragged to a target, straight lines, polylines with a length factor,
// polygons with an area factor), a list of them with delete, a salience brush, a deformation
// run off the GUI thread with progress and cancel, before and after side by side, and export
// of the deformed photo and the session.
//
// Everything it edits lives in the document and goes through its undo stack: the constraints
// are the session's setup (an image constraints file, docs/image_deformation.md, so a saved
// session's setup runs unchanged with `formwork image`), the salience is the session's
// "salience" field on the document's mesh (formwork::ImageSessionMesh), and a deformation is
// one SetResultCommand whose positions are the solve's map evaluated at the document's vertices
// (image_result.h).
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <QString>
#include <QWidget>
#include <nlohmann/json.hpp>

#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/plugin_registry.h"
#include "formwork/session.h"
#include "paint_brush.h"

class QAction;
class QCheckBox;
class QDockWidget;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace formwork_gui {

class ImageView;
class MainWindow;
class WorkbenchDocument;

/// The session field the salience brush paints: per vertex of the document's mesh, the weight
/// of the conformal and areal energies there (1 unpainted; formwork::ImageSessionSetup).
inline constexpr const char* kSalienceField = "salience";

class ImageModeDock : public QWidget {
  Q_OBJECT

 public:
  enum class Tool { kNavigate, kPin, kStraight, kPolyline, kPolygon, kSalience };

  /// Works on `document` (not owned; outlives the dock); solves with `registry`.
  ImageModeDock(WorkbenchDocument& document, const formwork::PluginRegistry& registry, QWidget* parent = nullptr);
  /// Cancels a running deformation and waits for it.
  ~ImageModeDock() override;

  ImageView& view() const { return *view_; }
  /// Whether the document is an image session whose photo is shown.
  bool active() const { return !photo_.empty(); }

  void SetTool(Tool tool);
  Tool tool() const { return tool_; }
  QAction* tool_action(Tool tool) const;
  /// Finishes the curve being drawn (what Enter and a double click do): it becomes a constraint
  /// if it has enough points (2 for lines, 3 for polygons), else it is dropped.
  void FinishCurve();
  const std::vector<Eigen::Vector2d>& pending() const { return pending_; }

  QListWidget& list() const { return *list_; }
  /// Removes the constraint selected in the list (one undo step).
  void DeleteSelected();
  /// The factor new polylines (length) and polygons (area) get, and that the selected one is
  /// set to when it changes.
  QDoubleSpinBox& factor() const { return *factor_; }
  BrushSettings& brush() { return brush_; }
  QCheckBox& compare() const { return *compare_; }

  /// Starts the deformation of the current session off the GUI thread (nothing if one runs).
  void Deform();
  void Cancel();
  bool running() const { return worker_.joinable(); }
  /// The last deformation this dock ran (its own triangulation, report and rendered photo).
  std::shared_ptr<const formwork::ImageDeformationResult> last_result() const { return last_result_; }

  /// Writes the deformed photo to `path` as PNG or JPEG, atomically: the engine's rendering
  /// (formwork::WarpImage with the setup's output options) on the solve's own triangulation
  /// when the result on screen came from a solve in this dock or from the opened file (a
  /// script's or the command line's solve: then the same pixels as `formwork image --out`),
  /// else (a result saved by the workbench and reopened, or set by a script) on the shown mesh. Throws formwork::Error
  /// naming `path`: no result yet, `path` is the photo itself, or the engine's write errors.
  void ExportImage(const QString& path);

 Q_SIGNALS:
  void deformStarted(int max_iterations);
  void deformProgress(int iteration, double cost);
  void deformFinished();
  void deformCancelled();
  void deformFailed(const QString& message);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void OnDocumentReset();
  void OnSetupChanged();
  void OnFieldChanged(const QString& name);
  void OnResultChanged();
  void OnSelectionInList();
  void OnFactorChanged(double value);
  void AddConstraint(nlohmann::json constraint, const QString& text);
  void PushSetup(nlohmann::json setup, const QString& text);
  void Dab(QPointF position);
  void FinishStroke();
  void OnWorkerDone(std::shared_ptr<const formwork::ImageDeformationResult> result, const QString& error,
                    bool cancelled);
  void ExportImageWithDialog();
  void SaveSessionWithDialog();
  void UpdateEnabled();

  WorkbenchDocument& document_;
  const formwork::PluginRegistry& registry_;
  formwork::Image photo_;
  ImageView* view_ = nullptr;
  QListWidget* list_ = nullptr;
  QDoubleSpinBox* factor_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* strength_ = nullptr;
  QCheckBox* compare_ = nullptr;
  QPushButton* deform_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QPushButton* export_button_ = nullptr;
  QPushButton* save_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  std::vector<QAction*> tool_actions_;
  Tool tool_ = Tool::kNavigate;
  BrushSettings brush_;

  // Drawing state.
  std::vector<Eigen::Vector2d> pending_;
  std::optional<Eigen::Vector2d> pin_start_;
  QPointF pin_press_;
  bool stroking_ = false;
  Eigen::VectorXd stroke_values_;
  std::optional<formwork::SessionField> stroke_before_;
  bool updating_list_ = false;

  // The deformation running off the GUI thread, and the last one that finished.
  std::thread worker_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  // The setup the running (or last) deformation started from: its result is saved with it.
  nlohmann::json deform_setup_;
  std::shared_ptr<const formwork::ImageDeformationResult> last_result_;
  formwork::Positions last_positions_;
  // A reopened session solved elsewhere (WorkbenchDocument::opened_image_solve_positions): the
  // solve's triangulation rebuilt from the setup, its stored positions, and what they became on
  // the shown mesh (while the document's result is that, the export renders with the former).
  struct OpenedSolve {
    formwork::Mesh mesh;
    formwork::Positions deformed;
    formwork::Positions carried;
  };
  std::optional<OpenedSolve> opened_solve_;
  // The solve-triangulation rendering of the result on screen, if it has one: this dock's last
  // solve or the reopened one.
  const formwork::Mesh* SolveMeshOfResult() const;
  const formwork::Positions* SolvePositionsOfResult() const;
};

/// Creates the image mode dock in `window` (View > Panels and Tools > Image mode show it; it
/// comes up by itself when an image session is opened). Returns the dock's widget.
ImageModeDock* AddImageModeDock(MainWindow& window);

}  // namespace formwork_gui
