// SPDX-License-Identifier: MIT
// Python binding of the selectors (formwork/selection.h): vertex sets, face patches and surface
// paths, the same functions the constraints file's selectors and the GUI use. Index sets come
// back as sorted int32 numpy arrays, paths as formwork.SurfacePath.
#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/selection.h"

namespace formwork::python {
namespace {

// A point or direction: any array-like of 3 numbers.
Eigen::Vector3d Vector3FromArray(const py::handle& object, const std::string& what) {
  return VectorFromArray(object, what, 3);
}

py::array_t<int> IndexArray(const std::vector<int>& indices) {
  py::array_t<int> array(static_cast<py::ssize_t>(indices.size()));
  std::copy(indices.begin(), indices.end(), array.mutable_data());
  return array;
}

}  // namespace

void BindSelection(py::module_& m) {
  // Every selector: indices sorted ascending without duplicates; formwork.Error naming the
  // selector if the selection is empty or an argument is invalid (selection.h).
  m.def(
      "select_vertices_in_box",
      [](const Mesh& mesh, const py::handle& min, const py::handle& max) {
        return IndexArray(SelectVerticesInBox(mesh, Vector3FromArray(min, "min"), Vector3FromArray(max, "max")));
      },
      py::arg("mesh"), py::arg("min"), py::arg("max"),
      "Vertices with min <= p <= max componentwise (min, max: 3 numbers), as a sorted int32 array.\n"
      "Raises formwork.Error if none is inside or the box is invalid.");
  m.def(
      "select_vertices_below_plane",
      [](const Mesh& mesh, const py::handle& point, const py::handle& normal) {
        return IndexArray(
            SelectVerticesBelowPlane(mesh, Vector3FromArray(point, "point"), Vector3FromArray(normal, "normal")));
      },
      py::arg("mesh"), py::arg("point"), py::arg("normal"),
      "Vertices with (p - point) . normal < 0, strictly below the plane (normal need not be unit),\n"
      "as a sorted int32 array. Raises formwork.Error if there are none.");
  m.def(
      "select_vertices_in_sphere",
      [](const Mesh& mesh, const py::handle& center, double radius) {
        return IndexArray(SelectVerticesInSphere(mesh, Vector3FromArray(center, "center"), radius));
      },
      py::arg("mesh"), py::arg("center"), py::arg("radius"),
      "Vertices within Euclidean distance `radius` of `center`, as a sorted int32 array. Raises\n"
      "formwork.Error for a non-positive radius or an empty selection.");
  m.def(
      "select_vertices",
      [](const Mesh& mesh, const py::handle& vertices) {
        return IndexArray(SelectVertices(mesh, IndicesFromArray(vertices, "vertices")));
      },
      py::arg("mesh"), py::arg("vertices"),
      "Checks an explicit list of vertex indices (range; duplicates removed, sorted).");
  m.def(
      "select_faces_in_sphere",
      [](const Mesh& mesh, const py::handle& center, double radius) {
        return IndexArray(SelectFacesInSphere(mesh, Vector3FromArray(center, "center"), radius));
      },
      py::arg("mesh"), py::arg("center"), py::arg("radius"),
      "Faces whose three vertices are all within `radius` of `center`, as a sorted int32 array.");
  m.def(
      "select_faces_in_box",
      [](const Mesh& mesh, const py::handle& min, const py::handle& max) {
        return IndexArray(SelectFacesInBox(mesh, Vector3FromArray(min, "min"), Vector3FromArray(max, "max")));
      },
      py::arg("mesh"), py::arg("min"), py::arg("max"),
      "Faces whose three vertices are all inside the box, as a sorted int32 array.");
  m.def(
      "select_faces",
      [](const Mesh& mesh, const py::handle& faces) {
        return IndexArray(SelectFaces(mesh, IndicesFromArray(faces, "faces")));
      },
      py::arg("mesh"), py::arg("faces"),
      "Checks an explicit list of face indices (range; duplicates removed, sorted).");
  m.def(
      "select_faces_inside_path",
      [](const Mesh& mesh, const SurfacePath& boundary, int seed_face) {
        return IndexArray(SelectFacesInsidePath(mesh, boundary, seed_face));
      },
      py::arg("mesh"), py::arg("boundary"), py::arg("seed_face"), R"doc(
The faces reachable from `seed_face` without crossing `boundary`, a closed SurfacePath along
mesh edges (e.g. shortest_surface_path(..., closed=True)), as a sorted int32 array. Raises
formwork.Error if the path does not run along edges or does not separate the surface.
)doc");
  m.def(
      "shortest_surface_path",
      [](const Mesh& mesh, const py::handle& vertices, bool closed) {
        return ShortestSurfacePath(mesh, IndicesFromArray(vertices, "vertices"), closed);
      },
      py::arg("mesh"), py::arg("vertices"), py::arg("closed") = false, R"doc(
Joins consecutive `vertices` (indices) by shortest paths along mesh edges (Dijkstra on edge
lengths); closed=True also joins the last to the first. Returns a SurfacePath whose points sit
at vertices.
)doc");
  m.def(
      "plane_section",
      [](const Mesh& mesh, const py::handle& point, const py::handle& normal) {
        return PlaneSection(mesh, Vector3FromArray(point, "point"), Vector3FromArray(normal, "normal"));
      },
      py::arg("mesh"), py::arg("point"), py::arg("normal"), R"doc(
The section of the mesh with the plane through `point` with `normal` (3 numbers each): the
connected polyline nearest to `point`, closed where it loops around the surface and open where
it meets a boundary. Its points lie on edges. Returns a SurfacePath.
)doc");
}

}  // namespace formwork::python
