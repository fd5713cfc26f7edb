// SPDX-License-Identifier: MIT
// CPython embedded through pybind11 with a PyConfig, and scripts run the way `python SCRIPT.py`
// runs them (see python_embed.h). Py_RunMain would do the running part, but it finalizes the
// interpreter (the GUI's console keeps one), exits the process on SystemExit inside
// PyErr_Print, and kills it with SIGINT on KeyboardInterrupt; so the few steps are done here.
#include "formwork/python_embed.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <pybind11/embed.h>

#include "formwork/error.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

std::atomic<bool> interpreter_exists{false};

// The whole file, or false with errno set. POSIX reads rather than a stream, so a folder given
// as the script fails with EISDIR (opening a folder succeeds).
bool ReadWholeFile(const std::string& path, std::string& text) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      errno = saved;
      return false;
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return true;
}

void WriteToSysStderr(const std::string& text) {
  // sys.stderr rather than std::cerr: a host (the GUI's console) may have replaced it.
  try {
    py::module_::import("sys").attr("stderr").attr("write")(text);
  } catch (const py::error_already_set&) {
    std::cerr << text;
  }
}

void FlushStandardStreams() {
  try {
    const py::module_ sys = py::module_::import("sys");
    for (const char* name : {"stdout", "stderr"}) {
      const py::object stream = sys.attr(name);
      if (!stream.is_none()) stream.attr("flush")();
    }
  } catch (const py::error_already_set&) {
    // A closed or replaced stream that cannot flush: nothing more to do, as in Python's own exit.
  }
}

// What Python's own exit does with a SystemExit: None -> 0, an int -> itself, anything else is
// printed to stderr and gives 1.
int SystemExitCode(const py::error_already_set& error) {
  try {
    const py::object code = error.value().attr("code");
    if (code.is_none()) return kScriptOk;
    if (py::isinstance<py::int_>(code)) return code.cast<int>();
    WriteToSysStderr(py::str(code).cast<std::string>() + "\n");
  } catch (const py::error_already_set&) {
  } catch (const py::cast_error&) {
  }
  return kScriptFailed;
}

}  // namespace

std::string ConfiguredPythonExecutable() { return FORMWORK_PYTHON_EXECUTABLE; }

std::string FormworkPackageParent() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&DefaultPluginDirectories), &info) == 0 || info.dli_fname == nullptr) {
    return {};
  }
  std::error_code error;
  fs::path library = fs::canonical(fs::path(info.dli_fname), error);
  if (error) library = fs::path(info.dli_fname);
  const fs::path libdir = library.parent_path();
  // Build tree: <build>/lib/libformwork_engine.so and <build>/python/formwork. Installed:
  // <prefix>/lib/libformwork_engine.so and <prefix>/<FORMWORK_PYTHON_SITE_SUBDIR>/formwork.
  for (const fs::path& candidate :
       {libdir.parent_path() / "python", libdir.parent_path() / FORMWORK_PYTHON_SITE_SUBDIR}) {
    if (fs::is_regular_file(candidate / "formwork" / "__init__.py", error)) return candidate.string();
  }
  return {};
}

struct Interpreter::State {
  std::vector<std::string> package_paths;
  std::string program;
};

Interpreter::Interpreter(const InterpreterOptions& options) : state_(std::make_unique<State>()) {
  if (interpreter_exists.exchange(true)) {
    throw Error("python", "an embedded interpreter already runs in this process");
  }
  state_->program = options.program;
  state_->package_paths = options.package_paths;
  if (state_->package_paths.empty()) {
    const std::string parent = FormworkPackageParent();
    if (!parent.empty()) state_->package_paths.push_back(parent);
  }
  const std::string executable =
      options.python_executable.empty() ? ConfiguredPythonExecutable() : options.python_executable;

  // The "Python" configuration (not the isolated one pybind11 uses by default): it reads
  // PYTHONPATH, PYTHONHOME and the other PYTHON* variables and enables site-packages, as
  // `python` does.
  PyConfig config;
  PyConfig_InitPythonConfig(&config);
  config.install_signal_handlers = options.install_signal_handlers ? 1 : 0;
  config.parse_argv = 0;  // sys.argv is set per script; the host's arguments are not Python's
  PyStatus status = PyConfig_SetBytesString(&config, &config.executable, executable.c_str());
  if (!PyStatus_Exception(status)) {
    status = PyConfig_SetBytesString(&config, &config.program_name, executable.c_str());
  }
  if (PyStatus_Exception(status)) {
    PyConfig_Clear(&config);
    interpreter_exists = false;
    throw Error("python", std::string("cannot configure the interpreter: ") +
                              (status.err_msg != nullptr ? status.err_msg : "unknown error"));
  }
  try {
    // Consumes (clears) the config.
    py::initialize_interpreter(&config, 0, nullptr, /*add_program_dir_to_path=*/false);
  } catch (const std::exception& e) {
    interpreter_exists = false;
    throw Error("python", std::string("cannot start the interpreter: ") + e.what());
  }
  try {
    py::list path = py::module_::import("sys").attr("path");
    for (auto it = state_->package_paths.rbegin(); it != state_->package_paths.rend(); ++it) {
      path.insert(0, *it);
    }
  } catch (const py::error_already_set& e) {
    py::finalize_interpreter();
    interpreter_exists = false;
    throw Error("python", std::string("cannot set sys.path: ") + e.what());
  }
}

Interpreter::~Interpreter() {
  {
    py::gil_scoped_acquire gil;
    FlushStandardStreams();
  }
  py::finalize_interpreter();
  interpreter_exists = false;
}

int Interpreter::RunFile(const std::string& path, const std::vector<std::string>& args) {
  py::gil_scoped_acquire gil;
  std::string source;
  if (!ReadWholeFile(path, source)) {
    WriteToSysStderr(state_->program + ": " + path + ": cannot read the script: " + std::strerror(errno) + "\n");
    return kScriptUnreadable;
  }
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  // Python puts the script's real folder (symbolic links resolved) first on sys.path.
  fs::path folder = fs::canonical(absolute, error).parent_path();
  if (error) folder = absolute.parent_path();

  int exit_code = kScriptOk;
  try {
    const py::module_ sys = py::module_::import("sys");
    const py::object saved_argv = sys.attr("argv");
    py::dict modules = sys.attr("modules");
    const py::object saved_main = modules.contains("__main__") ? modules["__main__"] : py::object(py::none());
    py::list argv;
    argv.append(path);
    for (const std::string& arg : args) argv.append(arg);
    sys.attr("argv") = argv;
    py::list sys_path = sys.attr("path");
    sys_path.insert(0, folder.string());

    const py::module_ main = py::reinterpret_steal<py::module_>(PyModule_New("__main__"));
    if (!main) throw py::error_already_set();
    py::dict globals = main.attr("__dict__");
    globals["__file__"] = absolute.string();
    globals["__cached__"] = py::none();
    globals["__builtins__"] = py::module_::import("builtins");
    modules["__main__"] = main;

    try {
      // compile() on the bytes honours a PEP 263 coding line, as `python` does.
      const py::object code = py::module_::import("builtins").attr("compile")(
          py::bytes(source), absolute.string(), "exec", 0, true);
      const py::object result = py::reinterpret_steal<py::object>(PyEval_EvalCode(code.ptr(), globals.ptr(), globals.ptr()));
      if (!result) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_SystemExit)) {
        exit_code = SystemExitCode(e);
      } else {
        exit_code = e.matches(PyExc_KeyboardInterrupt) ? kScriptInterrupted : kScriptFailed;
        // PyErr_Print calls sys.excepthook (the traceback, or the host's hook) and sets
        // sys.last_value for post-mortem debugging; it would exit the process on a SystemExit,
        // which is why that case is handled above.
        e.restore();
        PyErr_Print();
      }
    }
    FlushStandardStreams();

    sys.attr("argv") = saved_argv;
    // The script may have changed sys.path; remove the entry added above only if still first.
    py::list current_path = sys.attr("path");
    if (py::len(current_path) > 0 && py::str(current_path[0]).cast<std::string>() == folder.string()) {
      current_path.attr("pop")(0);
    }
    if (saved_main.is_none()) {
      modules.attr("pop")("__main__", py::none());
    } else {
      modules["__main__"] = saved_main;
    }
  } catch (const py::error_already_set& e) {
    // The set-up itself failed (sys replaced by the script, ...), not the script.
    WriteToSysStderr(state_->program + ": " + path + ": " + e.what() + "\n");
    return kScriptFailed;
  }
  return exit_code;
}

int RunScript(const std::string& path, const std::vector<std::string>& args, const InterpreterOptions& options) {
  std::unique_ptr<Interpreter> interpreter;
  try {
    interpreter = std::make_unique<Interpreter>(options);
  } catch (const Error& e) {
    std::cerr << options.program << ": " << e.what() << "\n";
    return kScriptFailed;
  }
  return interpreter->RunFile(path, args);
}

}  // namespace formwork::python
