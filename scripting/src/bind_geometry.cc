// SPDX-License-Identifier: MIT
// Per-element geometric measures (formwork/geometry.h). Each returns a new numpy array computed
// from the mesh's current positions.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/geometry.h"

namespace formwork::python {

void BindGeometry(py::module_& m) {
  m.def("face_areas", &FaceAreas, py::arg("mesh"),
        "#F float64 triangle areas, in squared length units of the positions.");
  m.def("barycentric_vertex_areas", &BarycentricVertexAreas, py::arg("mesh"), R"doc(
#V float64 barycentric vertex areas: one third of the area of each incident triangle (thesis
Fig. 3.4). They sum to the surface area; isolated vertices get 0.
)doc");
  m.def("inner_angles", &InnerAngles, py::arg("mesh"), R"doc(
#F x 3 float64 inner angles in radians; column k is the angle at the face's k-th vertex (the
order of Mesh.faces). Zero where an edge has zero length.
)doc");
  m.def("face_normals", &FaceNormals, py::arg("mesh"), R"doc(
#F x 3 float64 unit face normals (right-hand rule on the vertex order, so outward for the
closed fixture meshes); zero rows for zero-area faces.
)doc");
  m.def("vertex_normals", &VertexNormals, py::arg("mesh"), R"doc(
#V x 3 float64 unit vertex normals: incident face normals weighted by the inner angle at the
vertex; zero rows for isolated vertices.
)doc");
  m.def("edge_lengths", &EdgeLengths, py::arg("mesh"),
        "#E float64 edge lengths, in the engine's (OpenMesh) edge order.");
  m.def("signed_dihedral_angles", &SignedDihedralAngles, py::arg("mesh"), R"doc(
#E float64 signed dihedral angles in radians, in edge order: the angle between the normals of
the two faces of an edge, positive where the crease is convex and negative where concave (the
sign of beta(e) in the curvature tensor, thesis eq. 3.13). 0 on boundary edges.
)doc");
  m.def(
      "bounding_box",
      [](const Mesh& mesh) {
        const BoundingBox box = ComputeBoundingBox(mesh);
        return py::make_tuple(py::cast(Eigen::Vector3d(box.min)),
                              py::cast(Eigen::Vector3d(box.max)));
      },
      py::arg("mesh"), R"doc(
Axis-aligned bounding box of the vertices as a tuple (min, max) of two float64 arrays of
shape (3,). Both are zero for an empty mesh.
)doc");
  m.def("surface_area", &SurfaceArea, py::arg("mesh"),
        "Total surface area (sum of face areas), in squared length units.");
}

}  // namespace formwork::python
