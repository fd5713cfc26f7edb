// SPDX-License-Identifier: MIT
#include "python_console_echo.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include <QLocale>

namespace formwork_gui {
namespace {

struct EchoState {
  bool enabled = true;
  int suppressed = 0;
  const void* owner = nullptr;
  std::function<void(const QString&)> receiver;
  QStringList backlog;
};

EchoState& State() {
  static EchoState state;
  return state;
}

}  // namespace

void EchoCommand(const QString& line) {
  EchoState& state = State();
  if (!state.enabled || state.suppressed > 0) return;
  if (state.receiver) {
    state.receiver(line);
    return;
  }
  state.backlog.append(line);
  while (state.backlog.size() > kEchoBacklog) state.backlog.removeFirst();
}

QStringList ListenToEchoedCommands(const void* owner, std::function<void(const QString&)> receiver) {
  EchoState& state = State();
  state.owner = owner;
  state.receiver = std::move(receiver);
  QStringList backlog;
  backlog.swap(state.backlog);
  return backlog;
}

void StopListeningToEchoedCommands(const void* owner) {
  EchoState& state = State();
  if (state.owner != owner) return;
  state.owner = nullptr;
  state.receiver = nullptr;
}

void SetEchoEnabled(bool enabled) { State().enabled = enabled; }
bool EchoEnabled() { return State().enabled; }

EchoSuppression::EchoSuppression() { ++State().suppressed; }
EchoSuppression::~EchoSuppression() { --State().suppressed; }

QString PythonString(const QString& text) {
  QString out = QStringLiteral("\"");
  for (const QChar c : text) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += QStringLiteral("\\n");
    } else if (c == '\t') {
      out += QStringLiteral("\\t");
    } else if (c == '\r') {
      out += QStringLiteral("\\r");
    } else if (c.unicode() < 0x20 || c.unicode() == 0x7f) {
      out += QString("\\x%1").arg(c.unicode(), 2, 16, QChar('0'));
    } else {
      out += c;
    }
  }
  return out + '"';
}

QString PythonFloat(double value) {
  if (std::isnan(value)) return QStringLiteral("float(\"nan\")");
  if (std::isinf(value)) return value > 0 ? QStringLiteral("float(\"inf\")") : QStringLiteral("-float(\"inf\")");
  QString text = QString::number(value, 'g', QLocale::FloatingPointShortest);
  // "2" would be an int in Python: keep it a float.
  if (!text.contains('.') && !text.contains('e') && !text.contains("inf") && !text.contains("nan")) text += ".0";
  return text;
}

QString PythonLiteral(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return QStringLiteral("None");
    case nlohmann::json::value_t::boolean: return value.get<bool>() ? QStringLiteral("True") : QStringLiteral("False");
    case nlohmann::json::value_t::number_integer: return QString::number(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return QString::number(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return PythonFloat(value.get<double>());
    case nlohmann::json::value_t::string: return PythonString(QString::fromStdString(value.get<std::string>()));
    case nlohmann::json::value_t::array: {
      QStringList items;
      for (const nlohmann::json& item : value) items << PythonLiteral(item);
      return QStringLiteral("[%1]").arg(items.join(QStringLiteral(", ")));
    }
    case nlohmann::json::value_t::object: {
      QStringList items;
      for (const auto& item : value.items()) {
        items << PythonString(QString::fromStdString(item.key())) + QStringLiteral(": ") + PythonLiteral(item.value());
      }
      return QStringLiteral("{%1}").arg(items.join(QStringLiteral(", ")));
    }
    default: return QStringLiteral("None");  // binary and discarded values never occur in a setup
  }
}

QString SetFieldValuesLine(const std::string& name, const Eigen::VectorXd& values, const std::vector<int>& vertices,
                           double blank) {
  QStringList items;
  for (int v : vertices) items << QStringLiteral("%1: %2").arg(v).arg(PythonFloat(values[v]));
  QString line = QStringLiteral("formwork.gui.set_field_values(%1, {%2}")
                     .arg(PythonString(QString::fromStdString(name)), items.join(QStringLiteral(", ")));
  if (blank != 1.0) line += QStringLiteral(", blank=%1").arg(PythonFloat(blank));
  return line + QLatin1Char(')');
}

}  // namespace formwork_gui
