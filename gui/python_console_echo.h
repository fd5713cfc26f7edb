// SPDX-License-Identifier: MIT
// The Python line equivalent to a GUI action, echoed into the console's history. Built with and
// without Python, so the main window and tools call EchoCommand without caring whether a
// console exists.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <QString>
#include <QStringList>
#include <nlohmann/json.hpp>

namespace formwork_gui {

/// Records `line` (e.g. "formwork.deform(...)") as what the user just did. The console shows it
/// and adds it to its history (Up recalls it). Lines echoed while no console listens are kept
/// (the most recent kEchoBacklog) and handed to the next one that starts listening. Dropped
/// while echoing is off (SetEchoEnabled) or suppressed (EchoSuppression). Call on the GUI
/// thread.
void EchoCommand(const QString& line);

/// View > Echo GUI actions in console: whether EchoCommand records anything (on at start).
void SetEchoEnabled(bool enabled);
bool EchoEnabled();

/// While one exists, EchoCommand drops lines: the console is running what the user typed, and
/// the GUI actions that line causes (formwork.gui.open(...) opening a file) are that line
/// itself, already in the history. Nests.
class EchoSuppression {
 public:
  EchoSuppression();
  ~EchoSuppression();
  EchoSuppression(const EchoSuppression&) = delete;
  EchoSuppression& operator=(const EchoSuppression&) = delete;
};

/// `text` as a Python str literal that evaluates back to exactly `text` ("a\"b" for a"b;
/// backslashes, quotes and control characters escaped; other characters as they are).
QString PythonString(const QString& text);
/// `value` as a Python float literal that reads back as the same double (repr's shortest
/// round-trip text: "0.1", "1e-07", "2.0").
QString PythonFloat(double value);

/// `value` as a Python literal that evaluates to the same data as json.loads would give
/// (None, True, False, ints, floats as PythonFloat, str as PythonString, lists, dicts): how a
/// setup (a constraints document) appears in an echoed line.
QString PythonLiteral(const nlohmann::json& value);

/// The line that sets field `name` at `vertices` to their `values` (`values[v]` for each v):
/// formwork.gui.set_field_values("name", {v: value, ...}) with shortest round-trip floats,
/// plus `, blank=...` when the field's unpainted value is not 1 (what other vertices get when
/// the field does not exist yet).
QString SetFieldValuesLine(const std::string& name, const Eigen::VectorXd& values, const std::vector<int>& vertices,
                           double blank = 1.0);

constexpr int kEchoBacklog = 1000;

/// Makes `receiver` (called for each echoed line) the one listener, replacing any previous
/// one; `owner` identifies it for StopListeningToEchoedCommands. Returns the lines echoed while
/// nobody listened (oldest first) and forgets them.
QStringList ListenToEchoedCommands(const void* owner, std::function<void(const QString&)> receiver);
/// Stops the listener registered by `owner`, if it is still the current one (a newer console
/// that took over keeps listening).
void StopListeningToEchoedCommands(const void* owner);

}  // namespace formwork_gui
