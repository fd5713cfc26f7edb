// SPDX-License-Identifier: MIT
// An interactive Python console on the embedded interpreter, for the GUI's console dock: lines
// are pushed one at a time with the semantics of Python's code.InteractiveConsole (a block is
// run once complete), completion comes from rlcompleter over the console's own namespace, and
// whatever the code writes arrives through a callback instead of the process's stdout/stderr.
// Like python_embed.h this header has no Python in it, so Qt code can include it.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formwork/python_embed.h"

namespace formwork::python {

/// Which stream a piece of console output was written to.
enum class ConsoleStream { kStdout, kStderr };

/// Receives console output as it is written (not line-buffered: print("a", end="") arrives as
/// "a"). Called on the interpreter's thread, during Push, Complete or Execute. Must not throw.
using ConsoleOutput = std::function<void(ConsoleStream stream, const std::string& text)>;

/// One interactive session: its own namespace (`__name__ == "__console__"`), its own unfinished
/// block and its own completer. While it runs code, sys.stdout and sys.stderr are streams that
/// feed `output` and sys.stdin is empty (input() raises EOFError rather than blocking the host);
/// afterwards the previous streams are put back, so a script that closes or replaces sys.stdout
/// only affects the rest of its own input line. Nothing the code does escapes as a C++
/// exception or ends the process (os._exit aside): SystemExit and KeyboardInterrupt are reported
/// on the stderr stream like any other exception.
///
/// Needs `interpreter` alive for its whole life (destroy the console first); use it from the
/// interpreter's thread. Several consoles may share an interpreter; they share its modules.
class InteractiveConsole {
 public:
  static constexpr const char* kPrompt = ">>> ";
  static constexpr const char* kContinuationPrompt = "... ";

  /// Throws formwork::Error if the console's Python side cannot be set up (the `code` or
  /// `rlcompleter` module missing from the standard library).
  InteractiveConsole(Interpreter& interpreter, ConsoleOutput output);
  ~InteractiveConsole();
  InteractiveConsole(const InteractiveConsole&) = delete;
  InteractiveConsole& operator=(const InteractiveConsole&) = delete;

  /// Adds one line (without its newline) to the current block and runs the block if
  /// code.InteractiveConsole.push says it is complete: an expression statement's value is
  /// printed (repr, on stdout), an exception's traceback goes to stderr. A syntax error ends the
  /// block. Returns true if the block needs more lines (show kContinuationPrompt).
  bool Push(const std::string& line);
  /// True while a block is unfinished (the last Push returned true).
  bool NeedsMore() const { return needs_more_; }
  /// Drops an unfinished block (what Ctrl-C does at a `...` prompt).
  void ResetBuffer();

  /// rlcompleter's `state`-th completion of `text` (a name or dotted name, e.g. "formwork.ma")
  /// over the console's namespace and the builtins: callables end in "(". nullopt when there are
  /// no more, for an empty `text`, or when evaluating the dotted prefix raised (that exception
  /// is swallowed: completion must never disturb the session).
  std::optional<std::string> Complete(const std::string& text, int state);
  /// All completions of `text` (Complete for state 0, 1, ... until nullopt), at most `limit`.
  std::vector<std::string> Completions(const std::string& text, int limit = 1000);

  /// Runs `source` (several statements) in the console's namespace without touching the
  /// current block, as a host runs its own set-up ("import formwork"). Output and a traceback
  /// go to the callback as for Push. Returns false if it raised.
  bool Execute(const std::string& source);

 private:
  struct State;
  std::unique_ptr<State> state_;
  bool needs_more_ = false;
};

}  // namespace formwork::python
