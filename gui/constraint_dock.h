// SPDX-License-Identifier: MIT
// The constraint list dock: the constraints the tools made (type, target as a factor or an
// absolute value, weight, and the achieved value after each solve), the tools that make them
// (curves, brush and lasso selection, handles), Solve and Cancel with progress, and a factor
// slider that re-solves live while it moves. Solves run formwork::Deform on the input mesh in
// a SolveRunner thread; the view shows the last completed result.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QDockWidget>
#include <QString>
#include <nlohmann/json.hpp>

#include "constraint_set.h"
#include "formwork/deformation.h"
#include "formwork/mesh.h"
#include "formwork/plugin_registry.h"
#include "formwork/session.h"

class QAction;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;
class QTableWidget;
class QTimer;
class QToolButton;

namespace formwork_gui {

class CurveOverlay;
class CurveTool;
class HandleTool;
class MeshView;
class SelectionTool;
class SolveRunner;

class ConstraintDock : public QDockWidget {
  Q_OBJECT

 public:
  /// Table columns.
  enum Column { kType, kMode, kValue, kWeight, kTarget, kAchieved, kColumns };

  /// Works on what `view` shows; solves with the energy blocks of `registry` (both must
  /// outlive the dock).
  ConstraintDock(MeshView& view, const formwork::PluginRegistry& registry, QWidget* parent = nullptr);
  ~ConstraintDock() override;

  /// The input of the deformations (what the view shows now). Drops constraints and result.
  void SetInput(const formwork::Mesh& mesh);
  const formwork::Mesh& input() const { return input_; }
  /// Per-vertex adaptive weights for each solve (the painted field), or nothing for none.
  void SetWeightsProvider(std::function<std::optional<Eigen::VectorXd>()> provider) {
    weights_provider_ = std::move(provider);
  }

  ConstraintSet& constraints() { return *set_; }
  CurveTool& curve_tool() { return *curve_tool_; }
  SelectionTool& selection_tool() { return *selection_tool_; }
  HandleTool& handle_tool() { return *handle_tool_; }
  SolveRunner& runner() { return *runner_; }
  QTableWidget& table() { return *table_; }
  QSlider& factor_slider() { return *factor_slider_; }
  QSpinBox& max_iterations() { return *max_iterations_; }
  /// The soft position weight k_pos of the solves (ConstraintSet::position_weight: 1e-3
  /// against rigid drift while nothing is fixed); editing it is an edit of the setup.
  QDoubleSpinBox& position_weight() { return *position_weight_; }
  QLabel& status() { return *status_; }
  /// The tool actions (exclusive among themselves), for the main window's toolbar.
  QAction* camera_action() const { return camera_action_; }
  QAction* curve_action() const { return curve_action_; }
  QAction* brush_select_action() const { return brush_select_action_; }
  QAction* lasso_select_action() const { return lasso_select_action_; }
  QAction* handle_action() const { return handle_action_; }
  /// Turns every tool of this dock off (another dock's tool took the mouse).
  void DeactivateTools();

  /// The last completed result (nullptr before the first, and after SetInput).
  std::shared_ptr<const formwork::DeformationResult> result() const { return result_; }
  /// The mesh as shown: the input with the last result's positions.
  formwork::Mesh ShownMesh() const;
  int selected_row() const;
  void SelectRow(int row);

  /// Writes the setup (docs/constraints.md) and the result into a mesh session.
  void StoreIn(formwork::Session& session) const;
  /// The list as a constraints document with the dock's solver limits (what Solve solves).
  nlohmann::json SetupJson() const;
  /// Shows the constraints document `setup` (a session's or a script's setup) as the list
  /// (ConstraintSet::FromSetupJson; Iterations takes its solver.max_iterations). Not an edit:
  /// SetupEdited does not fire.
  void LoadSetup(const nlohmann::json& setup);
  /// Makes `positions` (`#V x 3`, a result the document got elsewhere: undo, redo, a script)
  /// the last result, shown and used as the live re-solves' start; nothing clears it. The
  /// list's achieved values are dropped (they belong to the dock's own solves).
  void ShowResult(const std::optional<formwork::Positions>& positions);

 public Q_SLOTS:
  /// Deforms the input with the current constraints (a running solve is superseded), starting
  /// from the input: the result does not depend on earlier solves.
  void Solve();
  /// The live re-solve of the factor slider and the handle drag: the same deformation, but the
  /// solver starts from the last completed result (DeformationSetup::initial_positions), so a
  /// small change of a target costs a few iterations. Targets stay relative to the input.
  void SolveFromLastResult();
  /// Cancels the running solve; the view keeps (or returns to) the previous result, and a
  /// slider or handle change that was not solved yet is taken back.
  void Cancel();
  void DeleteSelected();
  /// New constraints from the current selection: an area constraint on its faces, the fixed
  /// set, or a handle (a position constraint with a zero translation to drag).
  void AreaFromSelection();
  void FixSelection();
  void HandleFromSelection();

 Q_SIGNALS:
  /// After a completed solve, or a result given by ShowResult, was shown (positions `#V x 3`).
  void ResultShown(const formwork::Positions& positions);
  void ToolActivated();
  /// The user changed the list (a curve, a cell, a type, Area, Fix, Handle, Delete; `live`:
  /// the factor slider or a handle drag, whose many small changes form one edit).
  void SetupEdited(bool live);
  /// A solve of SetupJson() is about to start (`from_last_result`: a live re-solve).
  void SolveRequested(bool from_last_result);
  /// A solve requested last finished and its result is result().
  void SolveFinished(bool from_last_result);

 private:
  void BuildUi();
  void StartSolve(bool from_last_result);
  void RebuildTable();
  void UpdateOverlay();
  void ShowShownMesh();
  void OnCurveFinished(const std::vector<int>& controls, bool closed, int edited_index);
  void OnSelectionChanged(int row);
  void OnCellChanged(int row, int column);
  void OnSliderMoved(int value);
  void OnPositionWeightChanged(double weight);
  void ShowPositionWeight();
  void OnHandleDragged(const Eigen::Vector3d& translation, bool final);
  void OnFinished(std::shared_ptr<const formwork::DeformationResult> result);
  void OnCancelled(bool superseded);
  void ActivateTool(QAction* action);

  MeshView& view_;
  const formwork::PluginRegistry& registry_;
  formwork::Mesh input_;
  std::shared_ptr<const formwork::DeformationResult> result_;
  std::vector<ToolConstraint> solved_items_;  // the items of the last completed solve
  std::function<std::optional<Eigen::VectorXd>()> weights_provider_;

  ConstraintSet* set_ = nullptr;
  SolveRunner* runner_ = nullptr;
  CurveTool* curve_tool_ = nullptr;
  SelectionTool* selection_tool_ = nullptr;
  HandleTool* handle_tool_ = nullptr;
  std::unique_ptr<CurveOverlay> overlay_;

  QTableWidget* table_ = nullptr;
  QSlider* factor_slider_ = nullptr;
  QLabel* slider_label_ = nullptr;
  QSpinBox* max_iterations_ = nullptr;
  QDoubleSpinBox* position_weight_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QPushButton* solve_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QTimer* live_timer_ = nullptr;
  QAction* camera_action_ = nullptr;
  QAction* curve_action_ = nullptr;
  QAction* brush_select_action_ = nullptr;
  QAction* lasso_select_action_ = nullptr;
  QAction* handle_action_ = nullptr;
  bool rebuilding_ = false;
  bool last_request_from_result_ = false;  // of the solve started last
  Eigen::Vector3d drag_start_translate_ = Eigen::Vector3d::Zero();
};

}  // namespace formwork_gui
