// SPDX-License-Identifier: MIT
#include "paint_dock.h"

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QToolButton>

#include "paint_tool.h"

namespace formwork_gui {

PaintDock::PaintDock(MeshView& view, QUndoStack* undo, QWidget* parent)
    : QDockWidget(tr("Paint weights"), parent) {
  setObjectName(QStringLiteral("paint_dock"));
  tool_ = new PaintTool(view, undo, this);

  auto* body = new QWidget(this);
  auto* form = new QFormLayout(body);
  paint_action_ = new QAction(tr("Paint"), this);
  paint_action_->setCheckable(true);
  paint_action_->setStatusTip(tr("Left drag paints adaptive weights of k_areal and k_conf (Alt+drag rotates)"));
  connect(paint_action_, &QAction::toggled, this, [this](bool on) {
    tool_->SetActive(on);
    if (on) Q_EMIT ToolActivated();
  });
  auto* paint_button = new QToolButton(body);
  paint_button->setDefaultAction(paint_action_);
  form->addRow(paint_button);

  radius_ = new QDoubleSpinBox(body);
  radius_->setRange(1.0, 500.0);
  radius_->setSuffix(tr(" px"));
  radius_->setValue(tool_->settings().radius);
  form->addRow(tr("Radius"), radius_);
  strength_ = new QDoubleSpinBox(body);
  strength_->setRange(0.01, 10.0);
  strength_->setSingleStep(0.05);
  strength_->setValue(tool_->settings().strength);
  form->addRow(tr("Strength"), strength_);
  falloff_ = new QComboBox(body);
  falloff_->addItems({tr("smooth"), tr("linear"), tr("constant")});
  form->addRow(tr("Falloff"), falloff_);
  mode_ = new QComboBox(body);
  mode_->addItems({tr("add"), tr("erase"), tr("smooth")});
  form->addRow(tr("Mode"), mode_);
  range_ = new QLabel(body);
  form->addRow(tr("Weights"), range_);
  setWidget(body);

  connect(radius_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, &PaintDock::ApplySettings);
  connect(strength_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, &PaintDock::ApplySettings);
  connect(falloff_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, &PaintDock::ApplySettings);
  connect(mode_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, &PaintDock::ApplySettings);
  connect(tool_, &PaintTool::ValuesChanged, this, &PaintDock::UpdateRangeLabel);
  ApplySettings();
}

void PaintDock::Deactivate() { paint_action_->setChecked(false); }

void PaintDock::ApplySettings() {
  BrushSettings& settings = tool_->settings();
  settings.radius = radius_->value();
  settings.strength = strength_->value();
  static constexpr BrushFalloff kFalloffs[] = {BrushFalloff::kSmooth, BrushFalloff::kLinear, BrushFalloff::kConstant};
  static constexpr BrushMode kModes[] = {BrushMode::kAdd, BrushMode::kErase, BrushMode::kSmooth};
  settings.falloff = kFalloffs[std::max(0, falloff_->currentIndex())];
  settings.mode = kModes[std::max(0, mode_->currentIndex())];
}

void PaintDock::UpdateRangeLabel() {
  const Eigen::VectorXd& values = tool_->values();
  if (values.size() == 0) {
    range_->clear();
    return;
  }
  range_->setText(tr("%1 to %2").arg(values.minCoeff(), 0, 'g', 4).arg(values.maxCoeff(), 0, 'g', 4));
}

}  // namespace formwork_gui
