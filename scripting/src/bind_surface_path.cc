// SPDX-License-Identifier: MIT
// Python binding of surface points and paths (formwork/surface_path.h): formwork.SurfacePath,
// the polyline of (face, barycentric) points that length and curvature constraints act on, with
// its points as numpy arrays, and formwork.mesh_point_at_vertex.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/surface_path.h"

namespace formwork::python {
namespace {

// The mesh to measure on: `mesh` itself, or a copy with `positions` (#V x 3) as its geometry.
Mesh WithPositions(const Mesh& mesh, const py::object& positions) {
  Mesh result = mesh;
  if (positions.is_none()) return result;
  const Positions p = PositionsFromArray(positions, "positions");
  if (p.rows() != mesh.num_vertices()) {
    throw Error("positions", fmt::format("{} rows for a mesh with {} vertices", p.rows(), mesh.num_vertices()));
  }
  result.SetPositions(p);
  return result;
}

// What the energy plugins require of each point (constraint_support.h, MakeStencil), checked
// at construction so a bad path is refused where it was made rather than in a solve.
SurfacePath MakePath(const py::handle& faces_object, const py::handle& barycentric_object, bool closed) {
  const std::vector<int> faces = IndicesFromArray(faces_object, "faces");
  const Positions barycentric = PositionsFromArray(barycentric_object, "barycentric");
  if (barycentric.rows() != static_cast<Eigen::Index>(faces.size())) {
    throw Error("barycentric", fmt::format("{} rows for {} faces", barycentric.rows(), faces.size()));
  }
  SurfacePath path;
  path.closed = closed;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Eigen::Vector3d b = barycentric.row(static_cast<Eigen::Index>(i)).transpose();
    if (faces[i] < 0) throw Error("faces", fmt::format("point {}: face {} is negative", i, faces[i]));
    if (!b.allFinite() || b.minCoeff() < 0 || std::abs(b.sum() - 1) > 1e-9) {
      throw Error("barycentric", fmt::format("point {}: ({}, {}, {}) must be non-negative and sum to 1",
                                             i, b.x(), b.y(), b.z()));
    }
    path.points.push_back({faces[i], b});
  }
  return path;
}

}  // namespace

void BindSurfacePath(py::module_& m) {
  py::class_<SurfacePath> path(m, "SurfacePath", R"doc(
A polyline of points on a triangle mesh (thesis Fig. 3.4, 3.16), open or closed (the last point
then joins the first): what length, normal-curvature and path-curvature energies act on. Each
point is a face index and barycentric coordinates with respect to that face's three vertices
in Mesh.faces order (non-negative, summing to 1); a point with a zero coordinate lies on an
edge (or at a vertex) and moves only with the vertices of non-zero weight.

Made by shortest_surface_path and plane_section, or from arrays:
SurfacePath(faces, barycentric, closed=False) with faces #P ints and barycentric #P x 3. The
face range is checked against a mesh when the path is used with one.
)doc");
  path.def(py::init(&MakePath), py::arg("faces"), py::arg("barycentric"), py::arg("closed") = false,
           "Raises formwork.Error naming the argument and the point for a shape mismatch, a negative "
           "face, or coordinates that are negative, not finite or do not sum to 1 (within 1e-9).");
  path.def_property_readonly(
      "faces",
      [](const SurfacePath& self) {
        py::array_t<int> faces(static_cast<py::ssize_t>(self.points.size()));
        for (size_t i = 0; i < self.points.size(); ++i) faces.mutable_at(static_cast<py::ssize_t>(i)) = self.points[i].face;
        return faces;
      },
      "#P int32 face index of each point (a copy).");
  path.def_property_readonly(
      "barycentric",
      [](const SurfacePath& self) {
        Positions b(static_cast<Eigen::Index>(self.points.size()), 3);
        for (size_t i = 0; i < self.points.size(); ++i) b.row(static_cast<Eigen::Index>(i)) = self.points[i].barycentric.transpose();
        return b;
      },
      "#P x 3 float64 barycentric coordinates of each point (a copy).");
  path.def_readonly("closed", &SurfacePath::closed, "True if the last point joins the first.");
  path.def_property_readonly("num_points", [](const SurfacePath& self) { return self.points.size(); });
  path.def_property_readonly("num_segments", &SurfacePath::num_segments,
                             "Segments of the polyline: #P - 1 open, #P closed (0 below 2 points).");
  path.def("__len__", [](const SurfacePath& self) { return self.points.size(); });
  path.def(
      "points",
      [](const SurfacePath& self, const Mesh& mesh, const py::object& positions) {
        const Mesh on = WithPositions(mesh, positions);
        Positions result(static_cast<Eigen::Index>(self.points.size()), 3);
        for (size_t i = 0; i < self.points.size(); ++i) {
          result.row(static_cast<Eigen::Index>(i)) = self.points[i].Position(on).transpose();
        }
        return result;
      },
      py::arg("mesh"), py::arg("positions") = py::none(), R"doc(
The #P x 3 positions of the points on `mesh`, at its own geometry or at `positions` (#V x 3,
e.g. a deformed copy's vertices). Raises formwork.Error for a face out of range.
)doc");
  path.def(
      "length",
      [](const SurfacePath& self, const Mesh& mesh, const py::object& positions) {
        return self.Length(WithPositions(mesh, positions));
      },
      py::arg("mesh"), py::arg("positions") = py::none(), R"doc(
Sum of the segment lengths on `mesh` (at `positions` if given, #V x 3), in the mesh's units.
)doc");
  path.def("__repr__", [](const SurfacePath& self) {
    return fmt::format("formwork.SurfacePath({} points, {})", self.points.size(), self.closed ? "closed" : "open");
  });

  m.def(
      "mesh_point_at_vertex",
      [](const Mesh& mesh, int vertex) {
        const MeshPoint point = MeshPointAtVertex(mesh, vertex);
        return py::make_tuple(point.face, Eigen::Vector3d(point.barycentric));
      },
      py::arg("mesh"), py::arg("vertex"), R"doc(
The surface point at vertex `vertex`: (face, barycentric) with one of its faces and coordinate 1
at the vertex. Raises formwork.Error for an isolated vertex or an index out of range.
)doc");
}

}  // namespace formwork::python
