// SPDX-License-Identifier: MIT
// Python binding of sessions (session.h, session_solve.h): formwork.Session, the same files
// the GUI opens. The C++ Session is held by value; every accessor copies, so a dict or array
// taken from a session never changes behind the caller's back.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "paneling_progress_bridge.h"

namespace formwork::python {
namespace {

// A session together with the file it was last read from or written to, which names it in
// messages and is where save() writes by default.
struct PySession {
  Session session;
  std::optional<std::string> path;

  std::string where() const { return path ? *path : std::string("session"); }
};

Eigen::VectorXd FieldValues(const py::handle& values, const std::string& what) {
  py::array array = py::array::ensure(values);
  if (!array || array.ndim() != 1) {
    throw Error(what, "expected a one-dimensional array of numbers");
  }
  Eigen::VectorXd vector = VectorFromArray(array, what, array.shape(0));
  for (Eigen::Index i = 0; i < vector.size(); ++i) {
    if (!std::isfinite(vector[i])) throw Error(what, fmt::format("value {} is not finite", i));
  }
  return vector;
}

py::object ResultToPython(const SessionResult& result) {
  py::dict out;
  out["positions"] = py::cast(result.positions);
  out["report"] = JsonToPython(result.report);
  return std::move(out);
}

}  // namespace

void BindSession(py::module_& m) {
  py::class_<PySession>(m, "Session", R"doc(
A session: one input (a mesh, a photo or a paneling design), its setup, painted fields and last
result, saved as a versioned JSON file beside the input (docs/sessions.md). The GUI opens the
same files.

    s = formwork.Session("fandisk.off")              # kind from the extension
    s.setup = {"weights": {"conformal": 1}, "constraints": [...]}   # a constraints file as a dict
    s.set_field("adaptive_weights", weights)         # one value per vertex, > 0
    report = s.solve(progress=print)
    s.save("fandisk.session.json")                    # atomic; the source stored relative
    again = formwork.Session.load("fandisk.session.json")

Kinds: "mesh" (setup: docs/constraints.md; "adaptive_weights" multiplies the preservation
energies per vertex), "image" (setup: docs/image_deformation.md) and "paneling" (the source is
a design file, docs/paneling.md; setup: {"mode": "full" | "single-discrete" | "greedy"}).
)doc")
      .def(py::init([](const std::filesystem::path& source, const std::optional<std::string>& kind) {
             std::optional<SessionKind> parsed;
             if (kind) parsed = ParseSessionKind(*kind, "kind");
             return PySession{NewSession(source.string(), parsed), std::nullopt};
           }),
           py::arg("source"), py::arg("kind") = py::none(),
           "A new session on `source` (str or os.PathLike, made absolute; not read yet). `kind`\n"
           "is \"mesh\", \"image\" or \"paneling\"; None infers it from the extension.")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            Session session;
            {
              py::gil_scoped_release release;
              session = ReadSession(path.string());
            }
            return PySession{std::move(session), path.string()};
          },
          py::arg("path"),
          "Reads a session file. Raises formwork.Error naming the file for a file that is not a\n"
          "session, one written by a newer Formwork (its format version is newer), unknown keys\n"
          "and wrong types. The source is not opened until it is needed.")
      .def(
          "save",
          [](PySession& self, const std::optional<std::filesystem::path>& path) {
            const std::string target = path ? path->string() : self.path.value_or("");
            if (target.empty()) throw Error("session", "save() needs a path: this session was never saved");
            {
              py::gil_scoped_release release;
              WriteSession(self.session, target);
            }
            self.path = target;
            return target;
          },
          py::arg("path") = py::none(),
          "Writes the session to `path` (default: the file it was loaded from or last saved to)\n"
          "through a temporary file and a rename, so an interrupted save leaves the old file\n"
          "intact; the source path is stored relative to the file's folder. Returns the path.\n"
          "Raises formwork.Error if `path` is the session's own source or cannot be written.")
      .def_property_readonly(
          "kind", [](const PySession& self) { return std::string(SessionKindName(self.session.kind)); },
          "\"mesh\", \"image\" or \"paneling\".")
      .def_property_readonly(
          "source", [](const PySession& self) { return self.session.source; },
          "The input file, absolute.")
      .def_property_readonly(
          "path", [](const PySession& self) { return self.path; },
          "The session file last loaded or saved, or None.")
      .def_property(
          "setup", [](const PySession& self) { return JsonToPython(self.session.setup); },
          [](PySession& self, const py::object& setup) {
            nlohmann::json document = PythonToJson(setup);
            if (!document.is_object()) throw Error("setup", "expected a dict");
            self.session.setup = std::move(document);
          },
          "The setup as a dict (a copy): for a mesh the constraints file's keys (weights, fixed,\n"
          "constraints, solver), for a photo the image constraints file's, for a design\n"
          "{\"mode\": ...}. Checked when solved, by the parser of that file.")
      .def_property(
          "view", [](const PySession& self) { return JsonToPython(self.session.view); },
          [](PySession& self, const py::object& view) {
            nlohmann::json document = PythonToJson(view);
            if (!document.is_object()) throw Error("view", "expected a dict");
            self.session.view = std::move(document);
          },
          "GUI state (camera, visible maps) as a dict; kept as is.")
      .def_property_readonly(
          "fields",
          [](const PySession& self) {
            py::dict fields;
            for (const auto& [name, field] : self.session.fields) fields[py::str(name)] = py::cast(field.values);
            return fields;
          },
          "The painted fields as a dict name -> float64 array (copies); change them with\n"
          "set_field and remove_field.")
      .def(
          "set_field",
          [](PySession& self, const std::string& name, const py::object& values, const std::string& domain) {
            if (name.empty()) throw Error("set_field", "the field name is empty");
            if (domain != "vertex" && domain != "sample") {
              throw Error("set_field", fmt::format("unknown domain '{}' (expected vertex or sample)", domain));
            }
            SessionField field;
            field.domain = domain;
            field.values = FieldValues(values, "field '" + name + "'");
            if (domain == "vertex" && self.session.source_vertices > 0 &&
                field.values.size() != self.session.source_vertices) {
              throw Error("field '" + name + "'",
                          fmt::format("has {} values, but the mesh has {} vertices", field.values.size(),
                                      self.session.source_vertices));
            }
            self.session.fields[name] = std::move(field);
          },
          py::arg("name"), py::arg("values"), py::arg("domain") = "vertex",
          "Sets field `name` to `values` (one-dimensional, finite; one per vertex for domain\n"
          "\"vertex\", one per curve-network sample for \"sample\").")
      .def(
          "remove_field",
          [](PySession& self, const std::string& name) {
            if (self.session.fields.erase(name) == 0) {
              throw Error("remove_field", "the session has no field '" + name + "'");
            }
          },
          py::arg("name"))
      .def_property_readonly(
          "result",
          [](const PySession& self) -> py::object {
            if (!self.session.result) return py::none();
            return ResultToPython(*self.session.result);
          },
          "None before the first solve, else a dict {positions: #V x 3 float64 (mesh: the\n"
          "deformed vertices; image: the deformed vertices of the triangulated photo in pixels;\n"
          "paneling: empty), report: the report dict of the CLI command}.")
      .def("clear_result", [](PySession& self) { self.session.result.reset(); })
      .def(
          "mesh",
          [](PySession& self) {
            if (self.session.kind != SessionKind::kMesh) {
              throw Error(self.where(), fmt::format("this is a '{}' session; only mesh sessions have a source mesh", SessionKindName(self.session.kind)));
            }
            Mesh mesh;
            {
              py::gil_scoped_release release;
              mesh = ReadMesh(self.session.source);
            }
            CheckSessionMesh(self.session, mesh, self.where());
            return mesh;
          },
          "The source mesh, read now and checked against the session (vertex count, field sizes).")
      .def(
          "result_mesh",
          [](PySession& self) {
            if (self.session.kind != SessionKind::kMesh) {
              throw Error(self.where(), fmt::format("this is a '{}' session; only mesh sessions have a result mesh", SessionKindName(self.session.kind)));
            }
            Mesh mesh;
            {
              py::gil_scoped_release release;
              mesh = ReadMesh(self.session.source);
            }
            return SessionResultMesh(self.session, mesh, self.where());
          },
          "The source mesh with the result's positions; raises formwork.Error before a solve.")
      .def(
          "solve",
          [](PySession& self, const py::object& progress, int threads) {
            SessionSolveOptions options;
            options.where = self.where();
            options.num_threads = threads;
            ProgressBridge solver_bridge(progress);
            options.solver_progress = solver_bridge.Callback();
            PanelingProgressBridge paneling_bridge(progress);
            if (self.session.kind == SessionKind::kPaneling) options.paneling_progress = paneling_bridge.Callback();
            try {
              py::gil_scoped_release release;
              SolveSession(self.session, GlobalPluginRegistry(), options);
            } catch (const Error&) {
              // "paneling: cancelled" after a Python exception in the callback: raise that one.
              if (paneling_bridge.failed()) paneling_bridge.Rethrow();
              throw;
            }
            if (paneling_bridge.failed()) paneling_bridge.Rethrow();
            solver_bridge.RethrowIfFailed();
            return JsonToPython(self.session.result->report);
          },
          py::arg("progress") = py::none(), py::arg("threads") = 2, R"doc(
Runs the session (formwork.deform, deform_image or panel on its source, setup and fields) and
stores the result; returns its report dict. `progress` is called after every iteration (mesh,
image: dict iteration, cost, max_gradient, ...) or step (paneling: dict iteration, stage,
cost, molds, ...); returning False cancels. The same session gives the same result bit for bit.
Raises formwork.Error naming the session file and the entry of the setup that is wrong.
)doc")
      .def("__repr__", [](const PySession& self) {
        return fmt::format("<formwork.Session {} '{}', {} field(s), {}>", SessionKindName(self.session.kind),
                           self.session.source, self.session.fields.size(),
                           self.session.result ? "solved" : "not solved");
      });

  m.attr("SESSION_FORMAT_VERSION") = kSessionFormatVersion;
  m.def(
      "load_session",
      [](const std::filesystem::path& path) {
        Session session;
        {
          py::gil_scoped_release release;
          session = ReadSession(path.string());
        }
        return PySession{std::move(session), path.string()};
      },
      py::arg("path"), "Same as Session.load(path).");
}

}  // namespace formwork::python
