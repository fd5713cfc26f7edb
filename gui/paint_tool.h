// SPDX-License-Identifier: MIT
// Painting the per-vertex adaptive weights of the preservation energies (thesis 3.5: k_areal
// and k_conf scaled per vertex; the session's "adaptive_weights" field) with a screen-space
// brush on the 3D view. The field is shown as a colour map while the tool is on; each stroke
// (press, drag, release) is one QUndoCommand.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <QObject>
#include <QPointF>

#include "formwork/mesh.h"
#include "formwork/session.h"
#include "paint_brush.h"

class QEvent;
class QMouseEvent;
class QUndoStack;

namespace formwork_gui {

class MeshView;

/// The session field the tool paints.
inline constexpr const char* kAdaptiveWeightsField = "adaptive_weights";

class PaintTool : public QObject {
  Q_OBJECT

 public:
  /// Paints on what `view` shows. `undo` receives one command per stroke (not owned; may be
  /// nullptr, then strokes are not undoable). Both must outlive the tool.
  PaintTool(MeshView& view, QUndoStack* undo, QObject* parent = nullptr);
  ~PaintTool() override;

  /// The mesh the view shows (faces in the view's order); resets the field to 1 everywhere
  /// unless `values` (one per vertex) is given.
  void SetMesh(const formwork::Mesh& mesh);
  void SetMeshAndValues(const formwork::Mesh& mesh, const Eigen::VectorXd& values);
  /// After the view's geometry changed (a solve result shown): the brush projects these
  /// positions, and the colour map is put back on the new geometry.
  void SetShownPositions(const formwork::Positions& positions);

  /// While active, left-button strokes on the view paint (Alt+left still rotates the camera)
  /// and the field is shown as a colour map; inactive, the view's surface colour returns.
  void SetActive(bool active);
  bool active() const { return active_; }

  BrushSettings& settings() { return settings_; }
  const Eigen::VectorXd& values() const { return values_; }

  /// Sets the values of `vertices` to `values` (same length) and refreshes the map. What the
  /// undo commands call; not itself an undoable edit.
  void AssignValues(const std::vector<int>& vertices, const std::vector<double>& values);

  /// Writes the field into `session.fields["adaptive_weights"]` (domain "vertex").
  void StoreIn(formwork::Session& session) const;
  /// Reads the field from a session (or 1 everywhere if it has none); the mesh must be set.
  /// Throws formwork::Error naming `where` if the field does not have one positive value per
  /// vertex.
  void LoadFrom(const formwork::Session& session, const std::string& where);

  /// Puts the colour map on the view's current geometry (after ShowPositions replaced it).
  void RefreshMap();

 Q_SIGNALS:
  /// After every dab, undo and redo.
  void ValuesChanged();
  /// After a stroke became an undo command: the vertices it changed (sorted).
  void StrokeFinished(const std::vector<int>& vertices);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Dab(QPointF position);
  void FinishStroke();
  void ShowMap();
  void HideMap();

  MeshView& view_;
  QUndoStack* undo_;
  formwork::Mesh mesh_;
  Eigen::VectorXd values_;
  BrushSettings settings_;
  bool active_ = false;
  bool stroking_ = false;
  Eigen::VectorXd stroke_before_;
  std::vector<char> stroke_touched_;
};

}  // namespace formwork_gui
