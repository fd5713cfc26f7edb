// SPDX-License-Identifier: MIT
// The console's Python side is a subclass of code.InteractiveConsole defined below in Python:
// push() and rlcompleter already decide what a complete block and a completion are, so the C++
// side only routes lines in and output out. Every entry point swaps the standard streams in and
// back out and catches BaseException itself, so no Python exception reaches C++ as an error.
#include "formwork/python_console.h"

#include <pybind11/embed.h>

#include "formwork/error.h"

namespace formwork::python {

namespace py = pybind11;

namespace {

// Defines ConsoleSession(write_out, write_err). Its streams are io.TextIOBase subclasses so that
// code probing them (isatty, writable, encoding, fileno) sees a plain non-terminal text file.
constexpr const char* kConsoleSource = R"python(
import code
import io
import rlcompleter
import sys
import traceback


class _OutputStream(io.TextIOBase):
    def __init__(self, write, name):
        super().__init__()
        self._write = write
        self._name = name

    @property
    def name(self):
        return self._name

    @property
    def encoding(self):
        return "utf-8"

    @property
    def errors(self):
        return "strict"

    def writable(self):
        return True

    def isatty(self):
        return False

    def write(self, text):
        if self.closed:
            raise ValueError("I/O operation on closed file.")
        if not isinstance(text, str):
            raise TypeError("write() argument must be str, not " + type(text).__name__)
        if text:
            self._write(text)
        return len(text)


class _EmptyInput(io.TextIOBase):
    # input() and sys.stdin.read() see end of file instead of blocking the host's event loop.
    @property
    def name(self):
        return "<console stdin>"

    def readable(self):
        return True

    def isatty(self):
        return False

    def read(self, size=-1):
        return ""

    def readline(self, size=-1):
        return ""


class ConsoleSession(code.InteractiveConsole):
    def __init__(self, write_out, write_err):
        super().__init__(locals={"__name__": "__console__", "__doc__": None,
                                 "__builtins__": __builtins__}, filename="<console>")
        self._write_out = write_out
        self._write_err = write_err
        self._completer = rlcompleter.Completer(self.locals)

    # Tracebacks and syntax errors go straight to the host: the code may have closed or
    # replaced sys.stderr.
    def write(self, data):
        self._write_err(data)

    def _run(self, action):
        saved = (sys.stdout, sys.stderr, sys.stdin)
        sys.stdout = _OutputStream(self._write_out, "<console stdout>")
        sys.stderr = _OutputStream(self._write_err, "<console stderr>")
        sys.stdin = _EmptyInput()
        try:
            return action()
        except SystemExit as exit:
            # exit(), quit() and sys.exit() end a script, not the application around the console.
            self.resetbuffer()
            self._write_err("SystemExit: %r (ignored: the console keeps running)\n" % (exit.code,))
            return None
        except BaseException:
            # KeyboardInterrupt while compiling, or an error in the reporting itself.
            self.resetbuffer()
            try:
                self._write_err("".join(traceback.format_exception(*sys.exc_info())))
            except BaseException:
                pass
            return None
        finally:
            sys.stdout, sys.stderr, sys.stdin = saved

    def push_line(self, line):
        return bool(self._run(lambda: self.push(line)))

    def execute(self, source):
        def run():
            exec(compile(source, "<console startup>", "exec"), self.locals)
            return True
        try:
            return bool(self._run(run))
        except BaseException:
            return False

    def complete(self, text, state):
        if not text.strip():
            return None
        def run():
            try:
                return self._completer.complete(text, state)
            except BaseException:
                return None
        try:
            result = self._run(run)
        except BaseException:
            return None
        return result if isinstance(result, str) else None
)python";

// Text from Python's side to the callback. Conversion to UTF-8 cannot fail for a str; a lone
// surrogate (from a decoded byte string) is replaced rather than raising inside write().
std::string Utf8(const py::str& text) {
  PyObject* bytes = PyUnicode_AsEncodedString(text.ptr(), "utf-8", "replace");
  if (bytes == nullptr) {
    PyErr_Clear();
    return "?";
  }
  std::string result(PyBytes_AS_STRING(bytes), static_cast<size_t>(PyBytes_GET_SIZE(bytes)));
  Py_DECREF(bytes);
  return result;
}

}  // namespace

struct InteractiveConsole::State {
  // Shared with the write functions handed to Python: a stream object the code kept (s =
  // sys.stdout) may outlive the console, and then finds an empty callback instead of a
  // dangling one.
  std::shared_ptr<ConsoleOutput> output;
  // A strong reference, held raw: a py::object member would give State (declared in a header
  // without pybind11) more visibility than pybind11's hidden types.
  PyObject* session_ptr = nullptr;
  py::object session() const { return py::reinterpret_borrow<py::object>(session_ptr); }
  void Write(ConsoleStream stream, const std::string& text) const {
    if (*output) (*output)(stream, text);
  }
};

InteractiveConsole::InteractiveConsole(Interpreter& /*interpreter*/, ConsoleOutput output)
    : state_(std::make_unique<State>()) {
  state_->output = std::make_shared<ConsoleOutput>(std::move(output));
  py::gil_scoped_acquire gil;
  try {
    py::dict scope;
    scope["__builtins__"] = py::module_::import("builtins");
    scope["__name__"] = "formwork_console";
    py::exec(kConsoleSource, scope);
    const std::shared_ptr<ConsoleOutput> sink = state_->output;
    const py::cpp_function write_out([sink](const py::str& text) {
      if (*sink) (*sink)(ConsoleStream::kStdout, Utf8(text));
    });
    const py::cpp_function write_err([sink](const py::str& text) {
      if (*sink) (*sink)(ConsoleStream::kStderr, Utf8(text));
    });
    state_->session_ptr = scope["ConsoleSession"](write_out, write_err).release().ptr();
  } catch (const py::error_already_set& e) {
    throw Error("python console", std::string("cannot set up the console: ") + e.what());
  }
}

InteractiveConsole::~InteractiveConsole() {
  py::gil_scoped_acquire gil;
  *state_->output = nullptr;
  Py_XDECREF(state_->session_ptr);
  state_->session_ptr = nullptr;
}

bool InteractiveConsole::Push(const std::string& line) {
  py::gil_scoped_acquire gil;
  try {
    needs_more_ = state_->session().attr("push_line")(line).cast<bool>();
  } catch (const py::error_already_set& e) {
    // Only reachable if the session object itself was broken from Python.
    needs_more_ = false;
    state_->Write(ConsoleStream::kStderr, std::string(e.what()) + "\n");
  }
  return needs_more_;
}

void InteractiveConsole::ResetBuffer() {
  py::gil_scoped_acquire gil;
  try {
    state_->session().attr("resetbuffer")();
  } catch (const py::error_already_set&) {
  }
  needs_more_ = false;
}

std::optional<std::string> InteractiveConsole::Complete(const std::string& text, int state) {
  py::gil_scoped_acquire gil;
  try {
    const py::object result = state_->session().attr("complete")(text, state);
    if (result.is_none()) return std::nullopt;
    return Utf8(py::str(result));
  } catch (const py::error_already_set&) {
    return std::nullopt;
  }
}

std::vector<std::string> InteractiveConsole::Completions(const std::string& text, int limit) {
  std::vector<std::string> all;
  for (int state = 0; state < limit; ++state) {
    std::optional<std::string> next = Complete(text, state);
    if (!next) break;
    all.push_back(std::move(*next));
  }
  return all;
}

bool InteractiveConsole::Execute(const std::string& source) {
  py::gil_scoped_acquire gil;
  try {
    return state_->session().attr("execute")(source).cast<bool>();
  } catch (const py::error_already_set& e) {
    state_->Write(ConsoleStream::kStderr, std::string(e.what()) + "\n");
    return false;
  }
}

}  // namespace formwork::python
