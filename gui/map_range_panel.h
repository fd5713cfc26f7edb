// SPDX-License-Identifier: MIT
// The range control of the scalar map on screen: min and max spin boxes, "Auto" (follow the
// values: AutoMapRange) and "Symmetric" (keep the range [-m, m], centred at zero). Editing a
// spin box turns Auto off; with Symmetric on, editing one bound mirrors the other.
#pragma once

#include <Eigen/Core>
#include <QWidget>

#include "color_map.h"

class QCheckBox;
class QDoubleSpinBox;

namespace formwork_gui {

class MapRangePanel : public QWidget {
  Q_OBJECT

 public:
  explicit MapRangePanel(QWidget* parent = nullptr);

  /// A new map: its values (for Auto) and whether it is symmetric by default. Sets Symmetric
  /// to `symmetric`, and the range to the automatic one if Auto is on (else keeps the typed
  /// range, made symmetric if asked). Emits rangeChanged.
  void SetValues(const Eigen::VectorXd& values, bool symmetric);
  /// No map: the controls are disabled.
  void Clear();

  MapRange range() const;
  bool is_auto() const;
  bool is_symmetric() const;
  void SetAuto(bool on);
  void SetSymmetric(bool on);
  /// Types a range (turns Auto off); emits rangeChanged.
  void SetRange(MapRange range);

  QDoubleSpinBox* min_box() const { return min_box_; }
  QDoubleSpinBox* max_box() const { return max_box_; }
  QCheckBox* auto_box() const { return auto_box_; }
  QCheckBox* symmetric_box() const { return symmetric_box_; }

 Q_SIGNALS:
  void rangeChanged(formwork_gui::MapRange range);

 private:
  void ShowRange(MapRange range);
  void Recompute();
  void OnBoundEdited(bool edited_max);

  QDoubleSpinBox* min_box_;
  QDoubleSpinBox* max_box_;
  QCheckBox* auto_box_;
  QCheckBox* symmetric_box_;
  Eigen::VectorXd values_;
  // The exact range: the spin boxes show it rounded to their decimals.
  MapRange range_;
  bool updating_ = false;
};

}  // namespace formwork_gui
