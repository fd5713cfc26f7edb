// SPDX-License-Identifier: MIT
// Analytic fixture meshes (formwork/generators.h) with known area and curvature, for tests,
// demos and scripted designs.
#include <pybind11/functional.h>

#include "bindings.h"
#include "formwork/generators.h"

namespace formwork::python {

void BindGenerators(py::module_& m) {
  m.def("icosphere", &MakeIcosphere, py::arg("radius") = 1.0, py::arg("subdivisions") = 3,
        R"doc(
Icosahedron subdivided `subdivisions` times (each step splits every triangle into four), with
its vertices projected onto the sphere of `radius` around the origin: 10 * 4^s + 2 vertices,
outward normals.
)doc");
  m.def("uv_sphere", &MakeUvSphere, py::arg("radius") = 1.0, py::arg("rings") = 16,
        py::arg("segments") = 32, R"doc(
Latitude-longitude sphere of `radius` around the origin: `rings` >= 2 bands from pole to pole
and `segments` >= 3 around the z axis; outward normals.
)doc");
  m.def("cylinder", &MakeCylinder, py::arg("radius") = 1.0, py::arg("height") = 1.0,
        py::arg("rings") = 8, py::arg("segments") = 32, R"doc(
Open cylinder of `radius` around the z axis from z = 0 to z = `height`, with `rings` >= 1
bands and `segments` >= 3 around; outward normals and two boundary loops.
)doc");
  m.def("torus", &MakeTorus, py::arg("major_radius") = 1.0, py::arg("minor_radius") = 0.25,
        py::arg("major_segments") = 48, py::arg("minor_segments") = 16, R"doc(
Torus around the z axis: the tube's centre circle has radius `major_radius`, the tube radius
`minor_radius` (< major_radius). Genus 1, outward normals.
)doc");
  m.def("plane_grid", &MakePlaneGrid, py::arg("size_x") = 1.0, py::arg("size_y") = 1.0,
        py::arg("nx") = 10, py::arg("ny") = 10, R"doc(
Grid in the z = 0 plane over [0, size_x] x [0, size_y] with `nx` x `ny` cells, each split into
two triangles along alternating diagonals; normals +z. (nx + 1) * (ny + 1) vertices.
)doc");
  m.def("surface_of_revolution", &MakeSurfaceOfRevolution, py::arg("radius_of_z"),
        py::arg("z0"), py::arg("z1"), py::arg("rings") = 16, py::arg("segments") = 32, R"doc(
Surface of revolution around the z axis of the profile r = radius_of_z(z) for z in [z0, z1],
with `rings` bands and `segments` around; open at both ends (e.g. a vase).

Args:
    radius_of_z: callable float -> float, r(z) > 0 on [z0, z1]. Exceptions it raises
        propagate to the caller.
)doc");
}

}  // namespace formwork::python
