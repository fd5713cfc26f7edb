// SPDX-License-Identifier: MIT
// Painting the kink thresholds of a paneling session on its reference surface: a left drag on
// the 3D view changes the document's field "kink_threshold_deg" (degrees per vertex of F) at
// the vertices the brush reaches (VerticesUnderBrush of paint_brush.h: within the radius on
// screen and connected to the vertex under the cursor). A vertex never painted starts at the
// design's global kink threshold. Each stroke is one undoable SetFieldCommand.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <QObject>
#include <QPointF>

#include "paint_brush.h"
#include "workbench_document.h"

class QEvent;

namespace formwork_gui {

class MeshView;

enum class ThresholdBrushMode {
  kRaise,  ///< threshold += amount * falloff (looser)
  kLower,  ///< threshold -= amount * falloff (tighter), never below kMinimumKinkThresholdDeg
  kSet,    ///< threshold moves towards `amount` by the falloff (all the way at the centre)
};

/// Thresholds stay positive: the engine refuses a field value <= 0.
inline constexpr double kMinimumKinkThresholdDeg = 0.05;

struct ThresholdBrushSettings {
  double radius = 30.0;  ///< widget pixels
  double amount = 1.0;   ///< degrees per dab (raise, lower) or the target (set)
  BrushFalloff falloff = BrushFalloff::kSmooth;
  ThresholdBrushMode mode = ThresholdBrushMode::kRaise;
};

/// One dab's effect on `values` at `vertices` (distance from `centre` on screen by `projected`).
void ApplyThresholdDab(const ProjectedVertices& projected, const std::vector<int>& vertices, QPointF centre,
                       const ThresholdBrushSettings& settings, Eigen::VectorXd& values);

class ThresholdBrush : public QObject {
  Q_OBJECT

 public:
  ThresholdBrush(MeshView& view, WorkbenchDocument& document, QObject* parent = nullptr);

  /// Active: left strokes on the view paint (Alt+left still rotates).
  void SetActive(bool active);
  bool active() const { return active_; }
  ThresholdBrushSettings& settings() { return settings_; }
  /// The value of a vertex that has never been painted (the design's global kink, degrees).
  void set_unpainted_value(double degrees) { unpainted_ = degrees; }
  double unpainted_value() const { return unpainted_; }

  /// The document's field, or the unpainted value everywhere.
  Eigen::VectorXd CurrentValues() const;

 Q_SIGNALS:
  /// After a stroke became an undo command: the vertices it changed (sorted).
  void StrokeFinished(const std::vector<int>& vertices);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Dab(QPointF position);
  void FinishStroke();

  MeshView& view_;
  WorkbenchDocument& document_;
  ThresholdBrushSettings settings_;
  double unpainted_ = 3.0;
  bool active_ = false;
  bool stroking_ = false;
  FieldValue before_;
  Eigen::VectorXd values_;
  std::vector<char> touched_;
};

}  // namespace formwork_gui
