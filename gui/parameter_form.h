// SPDX-License-Identifier: MIT
// Controls generated from declared parameters (formwork/parameter.h): an energy block or panel
// type gets its settings panel from its ParameterSpec list alone, so a plugin needs no GUI code.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <QString>
#include <QWidget>

#include "formwork/energy_block.h"
#include "formwork/panel_type.h"
#include "formwork/parameter.h"

class QFormLayout;
class QLabel;

namespace formwork_gui {

/// A QFormLayout with one row per declared parameter, in declaration order:
///   double -> QDoubleSpinBox limited to [minimum, maximum] (unbounded where not declared),
///             showing the shortest text that reads back as the same double;
///   int    -> QSpinBox limited likewise (and to the range of a Qt int);
///   bool   -> QCheckBox;
///   string -> QComboBox of the declared choices in their order, or QLineEdit where the spec
///             declares none (any string).
/// Each row's label is the parameter name (with its unit) and its tooltip the spec's tooltip;
/// the form's tooltip is the owner's description. The controls start at the declared defaults.
///
/// Values() reads the controls back; Validate() runs them through the engine's own checks, the
/// ones a constraints file or the CLI goes through (ResolveParameters, then the owner's factory,
/// which refuses e.g. an unknown mode string), and shows the engine's one-line message inline
/// below the controls. The owner's registry entry must outlive the form.
class ParameterForm : public QWidget {
  Q_OBJECT

 public:
  /// Extra check after ResolveParameters; throws formwork::Error to refuse the values.
  using Check = std::function<void(const formwork::ParameterValues& resolved)>;

  /// A form for `specs` of `owner` (an id, named in error messages). `check` may be empty.
  ParameterForm(std::string owner, std::vector<formwork::ParameterSpec> specs,
                const QString& description, Check check, QWidget* parent = nullptr);

  /// The form of an energy block; Validate() also creates the block from the values.
  static ParameterForm* ForEnergyBlock(const formwork::EnergyBlockDescriptor& descriptor,
                                       QWidget* parent = nullptr);
  /// The form of a panel type; Validate() also creates the panel type from the values.
  static ParameterForm* ForPanelType(const formwork::PanelTypeDescriptor& descriptor,
                                     QWidget* parent = nullptr);

  const std::string& owner() const { return owner_; }
  const std::vector<formwork::ParameterSpec>& specs() const { return specs_; }

  /// What the controls hold, one entry per declared parameter, of the declared type.
  formwork::ParameterValues Values() const;
  /// Sets the controls to `values` (names not declared are refused, like a wrong type: throws
  /// formwork::Error naming the owner and parameter). A double or int outside the control's
  /// range is refused too, rather than silently clamped. Parameters not in `values` keep their
  /// control's value. A word that is not among a combo box's choices is refused too. Clears the
/// inline error.
  void SetValues(const formwork::ParameterValues& values);
  /// Puts every control back to its declared default.
  void ResetToDefaults();

  /// Checks Values() with the engine; returns the resolved values' error text ("" if valid)
  /// and shows it inline (hidden when valid).
  QString Validate();
  /// The inline error's text ("" when hidden).
  QString error_text() const;

  /// The control of parameter `name` (nullptr if not declared), for tests and for callers that
  /// want to connect to its change signal.
  QWidget* control(const std::string& name) const;
  QFormLayout* form_layout() const { return layout_; }

 Q_SIGNALS:
  /// A control's value changed (by the user or by SetValues).
  void ValuesEdited();

 private:
  void BuildRows();
  const formwork::ParameterSpec* Spec(const std::string& name) const;
  void SetControl(const formwork::ParameterSpec& spec, const formwork::ParameterValue& value);

  std::string owner_;
  std::vector<formwork::ParameterSpec> specs_;
  Check check_;
  QFormLayout* layout_ = nullptr;
  QLabel* error_label_ = nullptr;
  std::vector<QWidget*> controls_;  // parallel to specs_
};

}  // namespace formwork_gui
