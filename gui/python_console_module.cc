// SPDX-License-Identifier: MIT
// `_formwork_gui`, the host side of formwork.gui (scripting/python/formwork/gui.py is the
// documented front). Meshes cross as formwork.Mesh: the type is registered by the `formwork`
// extension, whose pybind11 type registry this embedded module shares, so each call imports
// `formwork` first.
#include "python_console_module.h"

#include <memory>

#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include "formwork/error.h"

namespace formwork_gui {
namespace {

namespace py = pybind11;

ScriptHost* current_host = nullptr;

ScriptHost& Host(const char* function) {
  if (current_host == nullptr) {
    throw formwork::Error(std::string("formwork.gui.") + function, "no document window is attached to the console");
  }
  return *current_host;
}

const formwork::Mesh& OpenMesh(const char* function) {
  const formwork::Mesh* mesh = Host(function).CurrentMesh();
  if (mesh == nullptr) throw formwork::Error(std::string("formwork.gui.") + function, "no mesh is open");
  return *mesh;
}

// formwork.Error where the extension defines it, so scripts catch the engine's own type.
void RaiseAsPython(const std::exception& e) {
  try {
    const py::object error_type = py::module_::import("formwork").attr("Error");
    PyErr_SetString(error_type.ptr(), e.what());
  } catch (const py::error_already_set&) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
  throw py::error_already_set();
}

// Runs `body`, turning a formwork::Error into the Python exception formwork.Error.
template <typename Body>
auto Call(Body body) -> decltype(body()) {
  try {
    return body();
  } catch (const formwork::Error& e) {
    RaiseAsPython(e);
  }
  throw py::error_already_set();  // not reached: RaiseAsPython throws
}

}  // namespace

void ScriptHost::OpenFile(const std::string&) { throw formwork::Error("formwork.gui.open", "this console has no window"); }
void ScriptHost::Save(const std::string&) { throw formwork::Error("formwork.gui.save", "this console has no window"); }
void ScriptHost::ShowMap(const std::string&) { throw formwork::Error("formwork.gui.show_map", "this console has no window"); }
void ScriptHost::Undo() { throw formwork::Error("formwork.gui.undo", "this console has no window"); }
void ScriptHost::Redo() { throw formwork::Error("formwork.gui.redo", "this console has no window"); }
void ScriptHost::SetFieldValues(const std::string&, const std::map<int, double>&, double) {
  throw formwork::Error("formwork.gui.set_field_values", "this console has no window");
}
std::string ScriptHost::SetupJson() const { throw formwork::Error("formwork.gui.setup", "this console has no window"); }
void ScriptHost::SetSetup(const std::string&) { throw formwork::Error("formwork.gui.set_setup", "this console has no window"); }
void ScriptHost::Solve(const SolveRequest&) { throw formwork::Error("formwork.gui.solve", "this console has no window"); }

ScriptHost* SetScriptHost(ScriptHost* host) {
  ScriptHost* previous = current_host;
  current_host = host;
  return previous;
}

ScriptHost* CurrentScriptHost() { return current_host; }

}  // namespace formwork_gui

PYBIND11_EMBEDDED_MODULE(_formwork_gui, m) {
  namespace py = pybind11;
  using formwork_gui::Call;
  using formwork_gui::Host;
  using formwork_gui::OpenMesh;
  m.doc() = "Host side of formwork.gui inside formwork-gui; use formwork.gui.";
  m.def("has_mesh", [] {
    return formwork_gui::current_host != nullptr && formwork_gui::current_host->CurrentMesh() != nullptr;
  });
  m.def("mesh", []() {
    return Call([]() -> py::object {
      py::module_::import("formwork");
      return py::cast(formwork::Mesh(OpenMesh("mesh")));
    });
  });
  m.def("set_mesh", [](const py::object& mesh) {
    Call([&]() {
      py::module_::import("formwork");
      formwork::Mesh copy;
      try {
        copy = mesh.cast<formwork::Mesh>();
      } catch (const py::cast_error&) {
        throw py::type_error("formwork.gui.set_mesh: expected a formwork.Mesh, got " +
                             std::string(py::str(py::type::of(mesh).attr("__name__"))));
      }
      Host("set_mesh").ReplaceMesh(std::move(copy));
    });
  });
  m.def("refresh", [] { Call([] { Host("refresh").RefreshView(); }); });
  m.def("screenshot", [](const std::string& path) {
    Call([&] { Host("screenshot").SaveViewScreenshot(QString::fromStdString(path)); });
  });
  m.def("write_session_snapshot", [](const std::string& path) {
    Call([&] { Host("session").WriteSessionSnapshot(path); });
  });
  m.def("open", [](const std::string& path) { Call([&] { Host("open").OpenFile(path); }); });
  m.def("save", [](const std::string& path) { Call([&] { Host("save").Save(path); }); });
  m.def("show_map", [](const std::string& id) { Call([&] { Host("show_map").ShowMap(id); }); });
  m.def("undo", [] { Call([] { Host("undo").Undo(); }); });
  m.def("redo", [] { Call([] { Host("redo").Redo(); }); });
  m.def("set_field_values", [](const std::string& name, const std::map<int, double>& values, double blank) {
    Call([&] { Host("set_field_values").SetFieldValues(name, values, blank); });
  });
  m.def("setup_json", [] { return Call([] { return Host("setup").SetupJson(); }); });
  m.def("set_setup_json", [](const std::string& text) { Call([&] { Host("set_setup").SetSetup(text); }); });
  m.def("solve", [](bool from_last_result, const std::string& mode, int threads) {
    Call([&] {
      formwork_gui::ScriptHost::SolveRequest request;
      request.from_last_result = from_last_result;
      request.mode = mode;
      request.threads = threads;
      Host("solve").Solve(request);
    });
  });
  m.def("session_file", [] { return Call([] { return Host("session_file").SessionFile(); }); });
  m.def("source_file", [] { return Call([] { return Host("source_file").SourceFile(); }); });
}

namespace formwork_gui {

formwork::python::Interpreter& ScriptingInterpreter() {
  // PYBIND11_EMBEDDED_MODULE registered `_formwork_gui` in the inittab when this file's static
  // initializers ran, which is before this function can be called. A function-local static:
  // created on first use, finalized after main returns.
  static const std::unique_ptr<formwork::python::Interpreter> interpreter = [] {
    formwork::python::InterpreterOptions options;
    options.install_signal_handlers = false;
    options.program = "formwork-gui";
    return std::make_unique<formwork::python::Interpreter>(options);
  }();
  return *interpreter;
}

}  // namespace formwork_gui
