// SPDX-License-Identifier: MIT
// Generated parameter controls. Doubles must come back bit for bit as they were set (a form
// that rounds 0.0125 to 0.013 would change a plugin's result), so the double spin box keeps
// every decimal Qt allows and shows the shortest text that reads back as the same double.
#include "parameter_form.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QSpinBox>
#include <QVBoxLayout>

#include "formwork/error.h"

namespace formwork_gui {
namespace {

using formwork::ParameterSpec;
using formwork::ParameterType;
using formwork::ParameterValue;
using formwork::ParameterValues;

// A double spin box without rounding: QDoubleSpinBox rounds every value to decimals() places
// through a fixed-point text, which is exact for any double only at the maximum Qt allows
// (DBL_MAX_10_EXP + DBL_DIG). Text is shown and read in the C locale, as in constraints files,
// and may use exponents ("1e-05"), which QDoubleSpinBox's own validator refuses.
class ExactDoubleSpinBox : public QDoubleSpinBox {
 public:
  explicit ExactDoubleSpinBox(QWidget* parent) : QDoubleSpinBox(parent) {
    setLocale(QLocale::c());
    setDecimals(std::numeric_limits<double>::max_exponent10 + std::numeric_limits<double>::digits10);
  }

  QString textFromValue(double value) const override {
    return QLocale::c().toString(value, 'g', QLocale::FloatingPointShortest);
  }

  double valueFromText(const QString& text) const override {
    return QLocale::c().toDouble(text.trimmed());
  }

  QValidator::State validate(QString& text, int& /*position*/) const override {
    const QString trimmed = text.trimmed();
    if (trimmed.isEmpty() || trimmed == "-" || trimmed == "+" || trimmed.endsWith('e') ||
        trimmed.endsWith('E') || trimmed.endsWith("e-") || trimmed.endsWith("e+")) {
      return QValidator::Intermediate;
    }
    bool ok = false;
    const double value = QLocale::c().toDouble(trimmed, &ok);
    if (!ok || !std::isfinite(value)) return QValidator::Invalid;
    return value >= minimum() && value <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
  }
};

QString RowLabel(const ParameterSpec& spec) {
  QString label = QString::fromStdString(spec.name);
  if (!spec.unit.empty()) label += QString(" [%1]").arg(QString::fromStdString(spec.unit));
  return label;
}

QString RowTooltip(const ParameterSpec& spec) {
  QString tooltip = QString::fromStdString(spec.tooltip);
  if (spec.minimum || spec.maximum) {
    const QString low = spec.minimum ? QString::number(*spec.minimum, 'g', 17) : QString("-inf");
    const QString high = spec.maximum ? QString::number(*spec.maximum, 'g', 17) : QString("inf");
    tooltip += QString(" Range [%1, %2].").arg(low, high);
  }
  tooltip += QString(" Default %1.").arg(QString::fromStdString(
                 formwork::ParameterValueToString(spec.default_value)));
  return tooltip.trimmed();
}

// A declared value of another type than the spec's (a plugin bug ResolveParameters reports)
// leaves the control at its neutral value; Validate() then shows the engine's message.
template <typename T>
const T* As(const ParameterValue& value) {
  return std::get_if<T>(&value);
}

}  // namespace

ParameterForm::ParameterForm(std::string owner, std::vector<ParameterSpec> specs,
                             const QString& description, Check check, QWidget* parent)
    : QWidget(parent), owner_(std::move(owner)), specs_(std::move(specs)), check_(std::move(check)) {
  setObjectName(QString("parameters:%1").arg(QString::fromStdString(owner_)));
  setToolTip(description);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  layout_ = new QFormLayout;
  outer->addLayout(layout_);
  error_label_ = new QLabel(this);
  error_label_->setObjectName("parameter_error");
  error_label_->setWordWrap(true);
  error_label_->setStyleSheet("color: #b00020;");
  error_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_label_->hide();
  outer->addWidget(error_label_);
  BuildRows();
}

ParameterForm* ParameterForm::ForEnergyBlock(const formwork::EnergyBlockDescriptor& descriptor,
                                             QWidget* parent) {
  const formwork::EnergyBlockDescriptor* owner = &descriptor;
  return new ParameterForm(descriptor.id, descriptor.parameters,
                           QString::fromStdString(descriptor.description),
                           [owner](const ParameterValues& resolved) { owner->create(resolved); }, parent);
}

ParameterForm* ParameterForm::ForPanelType(const formwork::PanelTypeDescriptor& descriptor,
                                           QWidget* parent) {
  const formwork::PanelTypeDescriptor* owner = &descriptor;
  return new ParameterForm(descriptor.id, descriptor.parameters,
                           QString::fromStdString(descriptor.description),
                           [owner](const ParameterValues& resolved) { owner->create(resolved); }, parent);
}

void ParameterForm::BuildRows() {
  for (const ParameterSpec& spec : specs_) {
    QWidget* control = nullptr;
    switch (spec.type) {
      case ParameterType::kDouble: {
        auto* box = new ExactDoubleSpinBox(this);
        const double lowest = std::numeric_limits<double>::lowest();
        const double highest = std::numeric_limits<double>::max();
        box->setRange(spec.minimum.value_or(lowest), spec.maximum.value_or(highest));
        const double* initial = As<double>(spec.default_value);
        const double start = initial != nullptr ? *initial : 0.0;
        box->setSingleStep(start != 0.0 && std::isfinite(start) ? std::abs(start) / 10.0 : 0.1);
        connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
                &ParameterForm::ValuesEdited);
        control = box;
        break;
      }
      case ParameterType::kInt: {
        auto* box = new QSpinBox(this);
        const double int_low = std::numeric_limits<int>::min();
        const double int_high = std::numeric_limits<int>::max();
        const double low = spec.minimum ? std::max(std::ceil(*spec.minimum), int_low) : int_low;
        const double high = spec.maximum ? std::min(std::floor(*spec.maximum), int_high) : int_high;
        box->setRange(static_cast<int>(low), static_cast<int>(high));
        connect(box, QOverload<int>::of(&QSpinBox::valueChanged), this, &ParameterForm::ValuesEdited);
        control = box;
        break;
      }
      case ParameterType::kBool: {
        auto* box = new QCheckBox(this);
        connect(box, &QCheckBox::toggled, this, &ParameterForm::ValuesEdited);
        control = box;
        break;
      }
      case ParameterType::kString: {
        if (!spec.choices.empty()) {
          // A fixed set of words: a menu, so a user cannot type one the plugin refuses.
          auto* combo = new QComboBox(this);
          for (const std::string& choice : spec.choices) combo->addItem(QString::fromStdString(choice));
          connect(combo, QOverload<int>::of(&QComboBox::currentIndexChanged), this, &ParameterForm::ValuesEdited);
          control = combo;
          break;
        }
        auto* edit = new QLineEdit(this);
        connect(edit, &QLineEdit::textChanged, this, &ParameterForm::ValuesEdited);
        control = edit;
        break;
      }
    }
    control->setObjectName(QString::fromStdString(spec.name));
    control->setToolTip(RowTooltip(spec));
    layout_->addRow(RowLabel(spec), control);
    if (QWidget* label = layout_->labelForField(control)) label->setToolTip(control->toolTip());
    controls_.push_back(control);
  }
  ResetToDefaults();
}

const ParameterSpec* ParameterForm::Spec(const std::string& name) const {
  for (const ParameterSpec& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

QWidget* ParameterForm::control(const std::string& name) const {
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return controls_[i];
  }
  return nullptr;
}

void ParameterForm::SetControl(const ParameterSpec& spec, const ParameterValue& value) {
  QWidget* widget = control(spec.name);
  switch (spec.type) {
    case ParameterType::kDouble: {
      auto* box = static_cast<QDoubleSpinBox*>(widget);
      double number = 0.0;
      if (const double* d = As<double>(value)) {
        number = *d;
      } else if (const std::int64_t* i = As<std::int64_t>(value)) {
        number = static_cast<double>(*i);  // as ResolveParameters accepts an int for a double
      }
      box->setValue(number);
      break;
    }
    case ParameterType::kInt: {
      const std::int64_t* i = As<std::int64_t>(value);
      static_cast<QSpinBox*>(widget)->setValue(i != nullptr ? static_cast<int>(*i) : 0);
      break;
    }
    case ParameterType::kBool: {
      const bool* b = As<bool>(value);
      static_cast<QCheckBox*>(widget)->setChecked(b != nullptr && *b);
      break;
    }
    case ParameterType::kString: {
      const std::string* s = As<std::string>(value);
      const QString text = s != nullptr ? QString::fromStdString(*s) : QString();
      if (auto* combo = qobject_cast<QComboBox*>(widget)) {
        // A default that is not a choice (a plugin bug) selects the first; Validate() reports it.
        combo->setCurrentIndex(std::max(0, combo->findText(text, Qt::MatchFixedString | Qt::MatchCaseSensitive)));
      } else {
        static_cast<QLineEdit*>(widget)->setText(text);
      }
      break;
    }
  }
}

void ParameterForm::ResetToDefaults() {
  const QSignalBlocker blocker(this);
  for (const ParameterSpec& spec : specs_) {
    // A default outside the control's range (a plugin bug) is clamped by the control; Validate()
    // reports the declared default through ResolveParameters anyway.
    SetControl(spec, spec.default_value);
  }
  error_label_->clear();
  error_label_->hide();
  Q_EMIT ValuesEdited();
}

void ParameterForm::SetValues(const ParameterValues& values) {
  // Check everything first, so a refused call changes nothing.
  for (const auto& [name, value] : values) {
    const ParameterSpec* spec = Spec(name);
    if (spec == nullptr) throw formwork::Error(owner_, "unknown parameter '" + name + "'");
    const bool int_for_double = spec->type == ParameterType::kDouble && As<std::int64_t>(value) != nullptr;
    const bool type_ok = int_for_double || (spec->type == ParameterType::kBool && As<bool>(value)) ||
                         (spec->type == ParameterType::kInt && As<std::int64_t>(value)) ||
                         (spec->type == ParameterType::kDouble && As<double>(value)) ||
                         (spec->type == ParameterType::kString && As<std::string>(value));
    if (!type_ok) {
      throw formwork::Error(owner_, "parameter '" + name + "' expects " +
                                        formwork::ParameterTypeName(spec->type) + ", got " +
                                        formwork::ParameterValueToString(value));
    }
    if (spec->type == ParameterType::kString && !spec->choices.empty()) {
      // The combo box cannot hold another word; refuse it rather than show a different one.
      const std::string& word = std::get<std::string>(value);
      if (std::find(spec->choices.begin(), spec->choices.end(), word) == spec->choices.end()) {
        throw formwork::Error(owner_, "parameter '" + name + "' = \"" + word +
                                          "\" is not one of the control's choices");
      }
    }
    double number = 0.0;
    double low = 0.0;
    double high = 0.0;
    if (spec->type == ParameterType::kDouble) {
      const auto* box = static_cast<const QDoubleSpinBox*>(control(name));
      number = int_for_double ? static_cast<double>(std::get<std::int64_t>(value)) : std::get<double>(value);
      low = box->minimum();
      high = box->maximum();
    } else if (spec->type == ParameterType::kInt) {
      const auto* box = static_cast<const QSpinBox*>(control(name));
      number = static_cast<double>(std::get<std::int64_t>(value));
      low = box->minimum();
      high = box->maximum();
    } else {
      continue;
    }
    if (!(number >= low && number <= high)) {
      throw formwork::Error(owner_, "parameter '" + name + "' = " + formwork::ParameterValueToString(value) +
                                        " is outside the control's range");
    }
  }
  {
    const QSignalBlocker blocker(this);
    for (const auto& [name, value] : values) SetControl(*Spec(name), value);
  }
  error_label_->clear();
  error_label_->hide();
  Q_EMIT ValuesEdited();
}

ParameterValues ParameterForm::Values() const {
  ParameterValues values;
  for (size_t i = 0; i < specs_.size(); ++i) {
    const ParameterSpec& spec = specs_[i];
    QWidget* widget = controls_[i];
    switch (spec.type) {
      case ParameterType::kDouble:
        values.emplace(spec.name, static_cast<QDoubleSpinBox*>(widget)->value());
        break;
      case ParameterType::kInt:
        values.emplace(spec.name, static_cast<std::int64_t>(static_cast<QSpinBox*>(widget)->value()));
        break;
      case ParameterType::kBool:
        values.emplace(spec.name, static_cast<QCheckBox*>(widget)->isChecked());
        break;
      case ParameterType::kString:
        if (const auto* combo = qobject_cast<const QComboBox*>(widget)) {
          values.emplace(spec.name, combo->currentText().toStdString());
        } else {
          values.emplace(spec.name, static_cast<QLineEdit*>(widget)->text().toStdString());
        }
        break;
    }
  }
  return values;
}

QString ParameterForm::Validate() {
  QString message;
  try {
    const ParameterValues resolved = formwork::ResolveParameters(owner_, specs_, Values());
    if (check_) check_(resolved);
  } catch (const std::exception& e) {
    message = QString::fromStdString(e.what());
    // A factory's own std::exception (not a formwork::Error) does not name the owner.
    if (!message.startsWith(QString::fromStdString(owner_))) {
      message = QString::fromStdString(owner_) + ": " + message;
    }
  }
  error_label_->setText(message);
  error_label_->setVisible(!message.isEmpty());
  return message;
}

QString ParameterForm::error_text() const { return error_label_->isHidden() ? QString() : error_label_->text(); }

}  // namespace formwork_gui
