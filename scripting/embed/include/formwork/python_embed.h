// SPDX-License-Identifier: MIT
// The embedded CPython that runs Formwork scripts: `formwork run SCRIPT.py [ARGS]`, and the GUI's
// console later. A script runs as `python SCRIPT.py ARGS` would run it, with the `formwork`
// package of this build importable and sharing this process's engine library (so its plugin
// registry is the one the host program uses, not a second copy). This header has no Python in
// it, so Qt code can include it (Qt's `slots` macro breaks Python.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace formwork::python {

/// Exit codes of Interpreter::RunFile and RunScript: those `python SCRIPT.py` gives, except an
/// uncaught KeyboardInterrupt, which returns 130 (128 + SIGINT, what a shell reports for a
/// program stopped by Ctrl-C) instead of killing the process with SIGINT.
enum ScriptExitCode : int {
  kScriptOk = 0,             ///< the script ran to its end, or called sys.exit() / sys.exit(0)
  kScriptFailed = 1,         ///< uncaught exception (traceback on sys.stderr), or sys.exit("text")
  kScriptUnreadable = 2,     ///< the script file is missing or unreadable (one line on sys.stderr)
  kScriptInterrupted = 130,  ///< uncaught KeyboardInterrupt (Ctrl-C)
};
// sys.exit(n) with an integer n returns n itself.

/// How the interpreter is set up. Defaults are what `formwork run` uses.
struct InterpreterOptions {
  /// sys.executable, and the program CPython derives its prefix (standard library) from. The
  /// host program's own path would be wrong for both; left to CPython, sys.executable may become
  /// a pyenv shim found on PATH. Default: the Python the build was configured with.
  std::string python_executable;
  /// Folders put at the front of sys.path, before PYTHONPATH's (which is honoured, as by
  /// `python`). Empty: FormworkPackageParent(), if it finds the package.
  std::vector<std::string> package_paths;
  /// Installs Python's signal handlers, so Ctrl-C raises KeyboardInterrupt (long engine calls
  /// check for it between steps) instead of killing the process. Off for hosts that handle
  /// SIGINT themselves.
  bool install_signal_handlers = true;
  /// Prefix of the one-line message about an unreadable script: "<program>: <path>: ...".
  std::string program = "formwork run";
};

/// The Python the build was configured with (CMake's Python_EXECUTABLE), e.g.
/// "/usr/bin/python3.11".
std::string ConfiguredPythonExecutable();

/// The folder that holds the `formwork` package belonging to this process's engine library
/// (located with dladdr, not from the executable, as the plugin folder is): <libdir>/../python in
/// the build tree, <libdir>/python3.x/site-packages when installed. Empty if neither holds
/// formwork/__init__.py.
std::string FormworkPackageParent();

/// One embedded CPython for the life of the object. CPython cannot be restarted reliably once
/// extension modules (numpy, formwork) were imported, so a process should create one
/// Interpreter and keep it; a second one while the first is alive throws. Use it from the thread
/// that created it (Python's signal handlers only work on the main thread).
class Interpreter {
 public:
  /// Starts CPython with `options`; sys.argv is [""] until a script runs. Throws formwork::Error
  /// if an Interpreter already exists or CPython fails to start.
  explicit Interpreter(const InterpreterOptions& options = {});
  /// Flushes sys.stdout and sys.stderr and finalizes CPython.
  ~Interpreter();
  Interpreter(const Interpreter&) = delete;
  Interpreter& operator=(const Interpreter&) = delete;

  /// Runs the script at `path` as `python path args...` does: in a fresh module `__main__`
  /// (`__name__ == "__main__"`, `__file__` = the absolute path), sys.argv = [path, args...]
  /// (args untouched, also those starting with '-'), the script's folder first on sys.path.
  /// Uncaught exceptions are printed by sys.excepthook (the traceback, on sys.stderr). Returns a
  /// ScriptExitCode or the integer given to sys.exit. Afterwards sys.argv, sys.path's first entry
  /// and sys.modules["__main__"] are put back; modules the script imported stay imported.
  /// Never throws for anything the script does.
  int RunFile(const std::string& path, const std::vector<std::string>& args);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Starts an Interpreter with `options`, runs one script (Interpreter::RunFile) and finalizes.
/// Returns the exit code; kScriptFailed with the message on stderr if CPython cannot start.
int RunScript(const std::string& path, const std::vector<std::string>& args,
              const InterpreterOptions& options = {});

}  // namespace formwork::python
