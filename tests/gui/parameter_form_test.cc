// SPDX-License-Identifier: MIT
// The generated parameter controls (gui/parameter_form.h) on every energy block and panel type
// the build tree registers and on the out-of-tree examples (resources/plugin_examples, built
// here as modules of their own folder): each gets a form from its declaration alone, whose
// controls match the declared types, defaults, ranges and tooltips, and give back exactly the
// values they were set to. Validation shows the engine's own message. Runs under Xvfb.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <QTest>

#include "build_tree_plugins.h"
#include "formwork/error.h"
#include "formwork/plugin_loader.h"
#include "formwork/plugin_registry.h"
#include "parameter_form.h"

namespace formwork_gui {
namespace {

using formwork::ParameterSpec;
using formwork::ParameterType;
using formwork::ParameterValue;
using formwork::ParameterValues;

const formwork::PluginRegistry& ExamplePlugins() {
  static formwork::PluginRegistry registry;
  static const bool loaded = [] {
    const formwork::PluginLoadReport report = formwork::LoadPlugins(registry, {FORMWORK_GUI_EXAMPLE_PLUGIN_DIR});
    EXPECT_TRUE(report.failures.empty()) << report.FailureSummary();
    return true;
  }();
  (void)loaded;
  return registry;
}

// A value of the spec's type that differs from its default, inside its range, and is not a
// "round" number, so a control that rounds or truncates would be caught.
ParameterValue OtherValue(const ParameterSpec& spec) {
  switch (spec.type) {
    case ParameterType::kBool:
      return !std::get<bool>(spec.default_value);
    case ParameterType::kInt: {
      const std::int64_t start = std::get<std::int64_t>(spec.default_value);
      const bool up = !spec.maximum || static_cast<double>(start + 3) <= *spec.maximum;
      return up ? start + 3 : start - 3;
    }
    case ParameterType::kDouble: {
      const double start = std::get<double>(spec.default_value);
      double value;
      if (spec.minimum && spec.maximum) {
        value = *spec.minimum + (*spec.maximum - *spec.minimum) * 0.3183098861837907;
      } else if (spec.maximum) {
        value = *spec.maximum - 1.0 / 3.0 - std::abs(start) * 0.1;
      } else {
        value = start + 0.1234567890123 + std::abs(start) * 0.7;
      }
      return value == start ? value + 1e-3 : value;
    }
    case ParameterType::kString:
      // A word of a fixed set: another of its words (the last one not the default).
      for (auto it = spec.choices.rbegin(); it != spec.choices.rend(); ++it) {
        if (*it != std::get<std::string>(spec.default_value)) return *it;
      }
      return std::string("some text, not a mode: ünïcode");
  }
  return {};
}

// What the engine itself says about `values` for this owner: the CLI's check.
template <typename Descriptor>
std::string EngineMessage(const Descriptor& descriptor, const ParameterValues& values) {
  try {
    descriptor.create(formwork::ResolveParameters(descriptor.id, descriptor.parameters, values));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

template <typename Descriptor>
void CheckForm(const Descriptor& descriptor, ParameterForm& form) {
  SCOPED_TRACE(descriptor.id);
  ASSERT_EQ(form.form_layout()->rowCount(), static_cast<int>(descriptor.parameters.size()));
  EXPECT_EQ(form.toolTip().toStdString(), descriptor.description);

  // One control per parameter, of the declared kind, at the declared default, with its range.
  for (const ParameterSpec& spec : descriptor.parameters) {
    SCOPED_TRACE(spec.name);
    QWidget* control = form.control(spec.name);
    ASSERT_NE(control, nullptr);
    EXPECT_TRUE(control->toolTip().startsWith(QString::fromStdString(spec.tooltip)));
    const auto* label = qobject_cast<QLabel*>(form.form_layout()->labelForField(control));
    ASSERT_NE(label, nullptr);
    EXPECT_TRUE(label->text().startsWith(QString::fromStdString(spec.name)));
    switch (spec.type) {
      case ParameterType::kDouble: {
        auto* box = qobject_cast<QDoubleSpinBox*>(control);
        ASSERT_NE(box, nullptr);
        EXPECT_EQ(box->value(), std::get<double>(spec.default_value));
        EXPECT_EQ(box->minimum(), spec.minimum.value_or(std::numeric_limits<double>::lowest()));
        EXPECT_EQ(box->maximum(), spec.maximum.value_or(std::numeric_limits<double>::max()));
        break;
      }
      case ParameterType::kInt: {
        auto* box = qobject_cast<QSpinBox*>(control);
        ASSERT_NE(box, nullptr);
        EXPECT_EQ(box->value(), std::get<std::int64_t>(spec.default_value));
        if (spec.minimum) EXPECT_EQ(box->minimum(), static_cast<int>(std::ceil(*spec.minimum)));
        if (spec.maximum) EXPECT_EQ(box->maximum(), static_cast<int>(std::floor(*spec.maximum)));
        break;
      }
      case ParameterType::kBool: {
        auto* box = qobject_cast<QCheckBox*>(control);
        ASSERT_NE(box, nullptr);
        EXPECT_EQ(box->isChecked(), std::get<bool>(spec.default_value));
        break;
      }
      case ParameterType::kString: {
        if (!spec.choices.empty()) {
          auto* combo = qobject_cast<QComboBox*>(control);
          ASSERT_NE(combo, nullptr);
          ASSERT_EQ(combo->count(), static_cast<int>(spec.choices.size()));
          for (int i = 0; i < combo->count(); ++i) {
            EXPECT_EQ(combo->itemText(i).toStdString(), spec.choices[static_cast<size_t>(i)]);
          }
          EXPECT_EQ(combo->currentText().toStdString(), std::get<std::string>(spec.default_value));
          EXPECT_FALSE(combo->isEditable());
          break;
        }
        auto* edit = qobject_cast<QLineEdit*>(control);
        ASSERT_NE(edit, nullptr);
        EXPECT_EQ(edit->text().toStdString(), std::get<std::string>(spec.default_value));
        break;
      }
    }
  }

  // The defaults read back as the engine resolves them, and pass its check.
  EXPECT_EQ(form.Values(), formwork::ResolveParameters(descriptor.id, descriptor.parameters, {}));
  EXPECT_EQ(form.Validate().toStdString(), "");
  EXPECT_EQ(form.error_text().toStdString(), "");

  // Other values come back exactly, through SetValues and through the controls themselves.
  ParameterValues other;
  for (const ParameterSpec& spec : descriptor.parameters) other[spec.name] = OtherValue(spec);
  form.SetValues(other);
  EXPECT_EQ(form.Values(), other);
  for (const ParameterSpec& spec : descriptor.parameters) {
    if (spec.type != ParameterType::kDouble) continue;
    auto* box = qobject_cast<QDoubleSpinBox*>(form.control(spec.name));
    const double value = std::get<double>(other.at(spec.name));
    EXPECT_EQ(box->valueFromText(box->textFromValue(value)), value) << box->textFromValue(value).toStdString();
  }
  // Whatever the engine says of those values, the form says too, word for word.
  EXPECT_EQ(form.Validate().toStdString(), EngineMessage(descriptor, other));

  form.ResetToDefaults();
  EXPECT_EQ(form.Values(), formwork::ResolveParameters(descriptor.id, descriptor.parameters, {}));
}

template <typename Descriptor>
int CheckAll(const std::vector<const Descriptor*>& descriptors,
             ParameterForm* (*make)(const Descriptor&, QWidget*)) {
  int parameters = 0;
  for (const Descriptor* descriptor : descriptors) {
    std::unique_ptr<ParameterForm> form(make(*descriptor, nullptr));
    CheckForm(*descriptor, *form);
    parameters += static_cast<int>(descriptor->parameters.size());
  }
  return parameters;
}

TEST(ParameterForm, EveryBuildTreeEnergyBlock) {
  const auto blocks = formwork::testing::BuildTreePlugins().energy_blocks();
  ASSERT_GE(blocks.size(), 5u);
  EXPECT_GT(CheckAll(blocks, &ParameterForm::ForEnergyBlock), 0);
}

TEST(ParameterForm, EveryBuildTreePanelType) {
  const auto types = formwork::testing::BuildTreePlugins().panel_types();
  ASSERT_GE(types.size(), 2u);
  CheckAll(types, &ParameterForm::ForPanelType);
}

TEST(ParameterForm, OutOfTreeExamples) {
  const formwork::PluginRegistry& examples = ExamplePlugins();
  const formwork::EnergyBlockDescriptor* bending = examples.FindEnergyBlock("energy.bending");
  const formwork::PanelTypeDescriptor* cone = examples.FindPanelType("panel.cone");
  ASSERT_NE(bending, nullptr);
  ASSERT_NE(cone, nullptr);
  EXPECT_FALSE(bending->parameters.empty());
  CheckAll(examples.energy_blocks(), &ParameterForm::ForEnergyBlock);
  CheckAll(examples.panel_types(), &ParameterForm::ForPanelType);
}

// energy.conformal's "form" declares its three words: the form offers exactly those in a combo
// box, and picking one with the keyboard is what the block gets.
TEST(ParameterForm, ChoicesAreAComboBox) {
  const formwork::EnergyBlockDescriptor& conformal =
      formwork::testing::BuildTreePlugins().GetEnergyBlock("energy.conformal");
  std::unique_ptr<ParameterForm> form(ParameterForm::ForEnergyBlock(conformal));
  form->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(form.get()));
  auto* combo = qobject_cast<QComboBox*>(form->control("form"));
  ASSERT_NE(combo, nullptr);
  QStringList items;
  for (int i = 0; i < combo->count(); ++i) items << combo->itemText(i);
  EXPECT_EQ(items, QStringList({"incircle", "cotangent", "angle"}));
  EXPECT_EQ(combo->currentText(), "incircle");
  int edits = 0;
  QObject::connect(form.get(), &ParameterForm::ValuesEdited, [&edits] { ++edits; });
  // Down twice from incircle: angle, as a user would pick it.
  combo->setFocus();
  QTest::keyClick(combo, Qt::Key_Down);
  QTest::keyClick(combo, Qt::Key_Down);
  EXPECT_EQ(combo->currentText(), "angle");
  EXPECT_EQ(edits, 2);
  EXPECT_EQ(form->Values().at("form"), ParameterValue(std::string("angle")));
  EXPECT_EQ(form->Validate(), QString());
  // The engine builds the block the form describes.
  EXPECT_NE(conformal.create(formwork::ResolveParameters(conformal.id, conformal.parameters, form->Values())),
            nullptr);
  // A word outside the choices cannot be put into the combo box; a refused call changes nothing.
  try {
    form->SetValues({{"form", std::string("bogus")}});
    ADD_FAILURE() << "a word outside the choices was accepted";
  } catch (const formwork::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "energy.conformal: parameter 'form' = \"bogus\" is not one of the control's choices");
  }
  EXPECT_EQ(combo->currentText(), "angle");
  form->SetValues({{"form", std::string("cotangent")}});
  EXPECT_EQ(combo->currentText(), "cotangent");
  form->ResetToDefaults();
  EXPECT_EQ(combo->currentText(), "incircle");
}

// A free string parameter stays a line edit, and the engine's refusal of what was typed is
// shown inline, word for word.
TEST(ParameterForm, ShowsTheEnginesRefusalInline) {
  ParameterSpec mode;
  mode.name = "mode";
  mode.type = ParameterType::kString;
  mode.default_value = std::string("fast");
  mode.tooltip = "How to run.";
  const ParameterForm::Check check = [](const ParameterValues& resolved) {
    const std::string& value = formwork::GetString(resolved, "mode");
    if (value != "fast" && value != "exact") throw formwork::Error("energy.test", "unknown mode '" + value + "'");
  };
  std::unique_ptr<ParameterForm> form(new ParameterForm("energy.test", {mode}, "A test block.", check));
  form->show();
  auto* edit = qobject_cast<QLineEdit*>(form->control("mode"));
  ASSERT_NE(edit, nullptr);
  // Typed like a user: select all, type a mode the block does not know.
  edit->selectAll();
  QTest::keyClicks(edit, "bogus");
  ASSERT_EQ(std::get<std::string>(form->Values().at("mode")), "bogus");
  const QString message = form->Validate();
  EXPECT_EQ(message.toStdString(), "energy.test: unknown mode 'bogus'");
  const auto* label = form->findChild<QLabel*>("parameter_error");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isVisible());
  EXPECT_EQ(label->text(), message);
  // Fixing the value clears the message.
  edit->setText("exact");
  EXPECT_EQ(form->Validate(), QString());
  EXPECT_FALSE(label->isVisible());
}

TEST(ParameterForm, RefusesValuesTheControlsCannotHold) {
  const formwork::EnergyBlockDescriptor& conformal =
      formwork::testing::BuildTreePlugins().GetEnergyBlock("energy.conformal");
  std::unique_ptr<ParameterForm> form(ParameterForm::ForEnergyBlock(conformal));
  const ParameterValues before = form->Values();
  // weight has minimum 0: a spin box would clamp -1 to 0 silently; the form refuses instead.
  EXPECT_THROW(form->SetValues({{"weight", -1.0}, {"form", std::string("angle")}}), formwork::Error);
  EXPECT_THROW(form->SetValues({{"no_such_parameter", 1.0}}), formwork::Error);
  EXPECT_THROW(form->SetValues({{"weight", std::string("heavy")}}), formwork::Error);
  EXPECT_EQ(form->Values(), before);  // a refused call changes nothing
  // An int for a double parameter is accepted, as ResolveParameters accepts it.
  form->SetValues({{"weight", std::int64_t{3}}});
  EXPECT_EQ(form->Values().at("weight"), ParameterValue(3.0));
}

TEST(ParameterForm, DoubleSpinBoxTakesTypedExponents) {
  const formwork::EnergyBlockDescriptor& conformal =
      formwork::testing::BuildTreePlugins().GetEnergyBlock("energy.conformal");
  std::unique_ptr<ParameterForm> form(ParameterForm::ForEnergyBlock(conformal));
  form->show();
  auto* box = qobject_cast<QDoubleSpinBox*>(form->control("weight"));
  ASSERT_NE(box, nullptr);
  box->selectAll();
  QTest::keyClicks(box, "2.5e-07");
  QTest::keyClick(box, Qt::Key_Return);
  EXPECT_EQ(box->value(), 2.5e-07);
  EXPECT_EQ(box->text(), "2.5e-07");
  EXPECT_EQ(form->Values().at("weight"), ParameterValue(2.5e-07));
}

}  // namespace
}  // namespace formwork_gui
