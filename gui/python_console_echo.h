// SPDX-License-Identifier: MIT
// The Python line equivalent to a GUI action, echoed into the console's history. Built with and
// without Python, so the main window and tools call EchoCommand without caring whether a
// console exists.
#pragma once

#include <functional>

#include <QString>
#include <QStringList>

namespace formwork_gui {

/// Records `line` (e.g. "formwork.deform(...)") as what the user just did. The console shows it
/// and adds it to its history (Up recalls it). Lines echoed while no console listens are kept
/// (the most recent kEchoBacklog) and handed to the next one that starts listening. Call on the
/// GUI thread.
void EchoCommand(const QString& line);

constexpr int kEchoBacklog = 1000;

/// Makes `receiver` (called for each echoed line) the one listener, replacing any previous
/// one; `owner` identifies it for StopListeningToEchoedCommands. Returns the lines echoed while
/// nobody listened (oldest first) and forgets them.
QStringList ListenToEchoedCommands(const void* owner, std::function<void(const QString&)> receiver);
/// Stops the listener registered by `owner`, if it is still the current one (a newer console
/// that took over keeps listening).
void StopListeningToEchoedCommands(const void* owner);

}  // namespace formwork_gui
