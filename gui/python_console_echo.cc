// SPDX-License-Identifier: MIT
#include "python_console_echo.h"

#include <cmath>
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

}  // namespace formwork_gui
