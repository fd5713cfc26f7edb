// SPDX-License-Identifier: MIT
// formwork::Error as the Python exception formwork.Error, with the two parts of the message
// (`where`, `problem`) as attributes so scripts can report or match them without parsing.
#include "bindings.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

// Owned by the module object for the life of the interpreter; a plain pointer because a static
// py::object would be released after the interpreter has shut down.
PyObject* error_type = nullptr;

constexpr const char* kErrorDoc =
    "Raised for invalid input or a failed operation (C++ formwork::Error).\n\n"
    "str(error) is one line \"<where>: <problem>\", e.g. \"bunny.off:12: face 3 references\n"
    "vertex 99, but the file has 40 vertices\". The attributes `where` (file and line,\n"
    "argument, parameter) and `problem` hold the two parts. Derives from ValueError, since\n"
    "almost every cause is bad input (a file, an array shape, a parameter value).";

}  // namespace

void BindError(py::module_& m) {
  error_type = PyErr_NewExceptionWithDoc("formwork.Error", kErrorDoc, PyExc_ValueError, nullptr);
  if (!error_type) throw py::error_already_set();
  // add_object takes its own reference; ours stays for the translator.
  m.add_object("Error", py::handle(error_type));

  py::register_exception_translator([](std::exception_ptr exception) {
    try {
      if (exception) std::rethrow_exception(exception);
    } catch (const Error& error) {
      py::object instance = py::handle(error_type)(Utf8(error.what()));
      instance.attr("where") = Utf8(error.where());
      instance.attr("problem") = Utf8(error.problem());
      PyErr_SetObject(error_type, instance.ptr());
    }
  });
}

}  // namespace formwork::python
