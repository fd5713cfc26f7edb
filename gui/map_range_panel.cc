// SPDX-License-Identifier: MIT
#include "map_range_panel.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QSignalBlocker>

namespace formwork_gui {
namespace {

QDoubleSpinBox* MakeBoundBox(QWidget* parent) {
  auto* box = new QDoubleSpinBox(parent);
  box->setDecimals(6);
  box->setRange(-1e12, 1e12);
  box->setKeyboardTracking(false);  // one change per typed number, not per keystroke
  box->setAccelerated(true);
  return box;
}

}  // namespace

MapRangePanel::MapRangePanel(QWidget* parent) : QWidget(parent) {
  min_box_ = MakeBoundBox(this);
  max_box_ = MakeBoundBox(this);
  min_box_->setObjectName(QStringLiteral("map_min"));
  max_box_->setObjectName(QStringLiteral("map_max"));
  auto_box_ = new QCheckBox(tr("Auto (5th to 95th percentile)"), this);
  auto_box_->setChecked(true);
  symmetric_box_ = new QCheckBox(tr("Symmetric about zero"), this);

  auto* layout = new QFormLayout(this);
  layout->addRow(tr("Max"), max_box_);
  layout->addRow(tr("Min"), min_box_);
  layout->addRow(auto_box_);
  layout->addRow(symmetric_box_);

  connect(min_box_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this] { OnBoundEdited(false); });
  connect(max_box_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this] { OnBoundEdited(true); });
  connect(auto_box_, &QCheckBox::toggled, this, [this] {
    if (!updating_) Recompute();
  });
  connect(symmetric_box_, &QCheckBox::toggled, this, [this] {
    if (!updating_) Recompute();
  });
  Clear();
}

void MapRangePanel::SetValues(const Eigen::VectorXd& values, bool symmetric) {
  values_ = values;
  setEnabled(true);
  {
    const QSignalBlocker blocker(symmetric_box_);
    symmetric_box_->setChecked(symmetric);
  }
  Recompute();
}

void MapRangePanel::Clear() {
  values_.resize(0);
  setEnabled(false);
}

MapRange MapRangePanel::range() const { return range_; }
bool MapRangePanel::is_auto() const { return auto_box_->isChecked(); }
bool MapRangePanel::is_symmetric() const { return symmetric_box_->isChecked(); }
void MapRangePanel::SetAuto(bool on) { auto_box_->setChecked(on); }
void MapRangePanel::SetSymmetric(bool on) { symmetric_box_->setChecked(on); }

void MapRangePanel::SetRange(MapRange range) {
  {
    const QSignalBlocker blocker(auto_box_);
    auto_box_->setChecked(false);
  }
  if (is_symmetric()) range = SymmetricRange(range);
  ShowRange(range);
  Q_EMIT rangeChanged(this->range());
}

void MapRangePanel::ShowRange(MapRange range) {
  range_ = range;
  updating_ = true;
  // The step and the shown decimals follow the range's size: arrows move a bound by about a
  // hundredth of the range, and four significant digits of the span are shown.
  const int magnitude =
      static_cast<int>(std::floor(std::log10(std::max(1e-12, range.max - range.min))));
  const QSignalBlocker block_min(min_box_);
  const QSignalBlocker block_max(max_box_);
  for (QDoubleSpinBox* box : {min_box_, max_box_}) {
    box->setDecimals(std::clamp(3 - magnitude, 0, 14));
    box->setSingleStep(std::pow(10.0, magnitude - 2));
  }
  min_box_->setValue(range.min);
  max_box_->setValue(range.max);
  updating_ = false;
}

void MapRangePanel::Recompute() {
  MapRange range = this->range();
  if (is_auto()) {
    range = AutoMapRange(values_, is_symmetric());
  } else if (is_symmetric()) {
    range = SymmetricRange(range);
  }
  ShowRange(range);
  Q_EMIT rangeChanged(this->range());
}

void MapRangePanel::OnBoundEdited(bool edited_max) {
  if (updating_) return;
  {
    const QSignalBlocker blocker(auto_box_);
    auto_box_->setChecked(false);
  }
  MapRange range{min_box_->value(), max_box_->value()};
  if (is_symmetric()) {
    const double m = std::abs(edited_max ? range.max : range.min);
    range = SymmetricRange({-m, m});
  } else if (!(range.max > range.min)) {
    // Keep min < max: the bound not edited moves out of the way.
    if (edited_max) {
      range.min = range.max - std::max(1e-12, std::abs(range.max) * 1e-3);
    } else {
      range.max = range.min + std::max(1e-12, std::abs(range.min) * 1e-3);
    }
  }
  ShowRange(range);
  Q_EMIT rangeChanged(this->range());
}

}  // namespace formwork_gui
