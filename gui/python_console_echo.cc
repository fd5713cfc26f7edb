// SPDX-License-Identifier: MIT
#include "python_console_echo.h"

#include <utility>

namespace formwork_gui {
namespace {

struct EchoState {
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

}  // namespace formwork_gui
