// SPDX-License-Identifier: MIT
// formwork.Mesh: the engine's triangle mesh with its named per-vertex and per-face attributes.
// Arrays cross the boundary as copies (numpy owns what Python sees), so a script can never hold
// a view into a mesh whose storage the engine reallocates.
#include <sstream>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

py::dict AttributesDict(const Mesh& mesh, bool vertex) {
  py::dict attributes;
  for (const std::string& name :
       vertex ? mesh.VertexAttributeNames() : mesh.FaceAttributeNames()) {
    attributes[Utf8(name)] =
        py::cast(vertex ? mesh.VertexAttribute(name) : mesh.FaceAttribute(name));
  }
  return attributes;
}

}  // namespace

void BindMesh(py::module_& m) {
  py::class_<Mesh> mesh(m, "Mesh", R"doc(
A manifold triangle mesh (possibly with boundary and isolated vertices) with named per-vertex
and per-face float64 attributes. Vertex and face indices are dense and 0-based.

Mesh() is empty; Mesh(vertices, faces) builds one from arrays. Arrays returned by its
properties and methods are copies: edit them, then assign them back.
)doc");

  mesh.def(py::init<>(), "An empty mesh (0 vertices, 0 faces).");
  mesh.def(py::init([](const py::handle& vertices, const py::handle& faces) {
             return Mesh::FromArrays(PositionsFromArray(vertices, "vertices"),
                                     FaceIndicesFromArray(faces, "faces"), "mesh");
           }),
           py::arg("vertices"), py::arg("faces"), R"doc(
Builds a mesh from arrays.

Args:
    vertices: #V x 3 vertex positions (array-like, converted to float64).
    faces: #F x 3 vertex indices (integer array-like) of the triangles, counter-clockwise seen
        from outside.

Raises:
    formwork.Error: if an array has the wrong shape or type, an index is out of range, a face
        repeats a vertex, a coordinate is not finite, or a face would make an edge
        non-manifold.
)doc");

  mesh.def_property(
      "vertices", [](const Mesh& self) { return self.positions(); },
      [](Mesh& self, const py::handle& vertices) {
        Positions positions = PositionsFromArray(vertices, "vertices");
        if (positions.rows() != self.num_vertices()) {
          throw Error("vertices", "expected " + std::to_string(self.num_vertices()) +
                                      " rows (one per vertex), got " +
                                      std::to_string(positions.rows()));
        }
        self.SetPositions(positions);
      },
      R"doc(
#V x 3 float64 vertex positions (a copy: `mesh.vertices[0] = p` changes only the copy).
Assigning replaces all positions; the new array must be #V x 3 with finite values.
)doc");
  mesh.def_property_readonly(
      "vertices_view",
      [](const py::object& self_object) {
        const Mesh& self = self_object.cast<const Mesh&>();
        // OpenMesh keeps the points as one contiguous array of 3 doubles per vertex, which is
        // exactly a C-ordered #V x 3 float64 array: no copy. The array keeps the Mesh alive, and
        // is read-only because writing through it would bypass SetPositions' finiteness check.
        static_assert(sizeof(TriMesh::Point) == 3 * sizeof(double), "points must be 3 packed doubles");
        if (self.num_vertices() == 0) return py::array_t<double>(std::vector<py::ssize_t>{0, 3});
        const double* data = self.om().points()[0].data();
        py::array_t<double> view({static_cast<py::ssize_t>(self.num_vertices()), py::ssize_t{3}},
                                 {static_cast<py::ssize_t>(3 * sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                                 data, self_object);
        py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return view;
      },
      R"doc(
#V x 3 float64 vertex positions without a copy: a read-only view of the mesh's own storage,
which follows later changes of `vertices` and keeps the mesh alive. For large meshes in loops
that only read positions; use `vertices` for a copy to modify.
)doc");
  mesh.def_property_readonly(
      "faces", [](const Mesh& self) { return self.faces(); },
      "#F x 3 int32 vertex indices of the triangles (a copy), counter-clockwise seen from "
      "outside.");
  mesh.def_property_readonly("num_vertices", &Mesh::num_vertices,
                             "Number of vertices #V (isolated vertices included).");
  mesh.def_property_readonly("num_faces", &Mesh::num_faces, "Number of triangles #F.");
  mesh.def_property_readonly("num_edges", &Mesh::num_edges, "Number of edges #E.");

  mesh.def(
      "vertex_attribute",
      [](const Mesh& self, const std::string& name) { return self.VertexAttribute(name); },
      py::arg("name"), R"doc(
The per-vertex attribute `name` as a #V float64 array (a copy).

Raises:
    formwork.Error: if the mesh has no vertex attribute of that name.
)doc");
  mesh.def(
      "set_vertex_attribute",
      [](Mesh& self, const std::string& name, const py::handle& values) {
        self.SetVertexAttribute(name, VectorFromArray(values, name, self.num_vertices()));
      },
      py::arg("name"), py::arg("values"), R"doc(
Sets (adds or replaces) the per-vertex attribute `name` (e.g. "kappa1", "weight").

Args:
    name: attribute name, unique among the vertex attributes.
    values: #V numbers (array-like, converted to float64).
)doc");
  mesh.def("has_vertex_attribute", &Mesh::HasVertexAttribute, py::arg("name"),
           "True if the mesh has a per-vertex attribute `name`.");
  mesh.def("remove_vertex_attribute", &Mesh::RemoveVertexAttribute, py::arg("name"),
           "Removes the per-vertex attribute `name` (nothing happens if there is none).");
  mesh.def("vertex_attribute_names", &Mesh::VertexAttributeNames,
           "Names of the per-vertex attributes, sorted.");

  mesh.def(
      "face_attribute",
      [](const Mesh& self, const std::string& name) { return self.FaceAttribute(name); },
      py::arg("name"), R"doc(
The per-face attribute `name` as a #F float64 array (a copy).

Raises:
    formwork.Error: if the mesh has no face attribute of that name.
)doc");
  mesh.def(
      "set_face_attribute",
      [](Mesh& self, const std::string& name, const py::handle& values) {
        self.SetFaceAttribute(name, VectorFromArray(values, name, self.num_faces()));
      },
      py::arg("name"), py::arg("values"), R"doc(
Sets (adds or replaces) the per-face attribute `name`.

Args:
    name: attribute name, unique among the face attributes.
    values: #F numbers (array-like, converted to float64).
)doc");
  mesh.def("has_face_attribute", &Mesh::HasFaceAttribute, py::arg("name"),
           "True if the mesh has a per-face attribute `name`.");
  mesh.def("remove_face_attribute", &Mesh::RemoveFaceAttribute, py::arg("name"),
           "Removes the per-face attribute `name` (nothing happens if there is none).");
  mesh.def("face_attribute_names", &Mesh::FaceAttributeNames,
           "Names of the per-face attributes, sorted.");

  mesh.def(
      "copy", [](const Mesh& self) { return Mesh(self); },
      "A deep copy: positions, connectivity and attributes.");
  mesh.def("__copy__", [](const Mesh& self) { return Mesh(self); });
  mesh.def(
      "__deepcopy__", [](const Mesh& self, const py::dict&) { return Mesh(self); },
      py::arg("memo"));

  // Pickling (multiprocessing, caching) as arrays: the state is rebuilt through FromArrays, so
  // an unpickled mesh passes the same checks as a new one.
  mesh.def(py::pickle(
      [](const Mesh& self) {
        return py::make_tuple(self.positions(), self.faces(), AttributesDict(self, true),
                              AttributesDict(self, false));
      },
      [](const py::tuple& state) {
        if (state.size() != 4) throw Error("Mesh.__setstate__", "expected a tuple of 4 items");
        Mesh result = Mesh::FromArrays(PositionsFromArray(state[0], "vertices"),
                                       FaceIndicesFromArray(state[1], "faces"), "pickle");
        for (const auto& [name, values] : state[2].cast<py::dict>()) {
          const auto key = name.cast<std::string>();
          result.SetVertexAttribute(key, VectorFromArray(values, key, result.num_vertices()));
        }
        for (const auto& [name, values] : state[3].cast<py::dict>()) {
          const auto key = name.cast<std::string>();
          result.SetFaceAttribute(key, VectorFromArray(values, key, result.num_faces()));
        }
        return result;
      }));

  mesh.def("__repr__", [](const Mesh& self) {
    std::ostringstream out;
    out << "formwork.Mesh(num_vertices=" << self.num_vertices()
        << ", num_faces=" << self.num_faces() << ", num_edges=" << self.num_edges();
    const auto vertex_names = self.VertexAttributeNames();
    const auto face_names = self.FaceAttributeNames();
    if (!vertex_names.empty() || !face_names.empty()) {
      out << ", attributes=" << vertex_names.size() + face_names.size();
    }
    out << ")";
    return out.str();
  });
}

}  // namespace formwork::python
