// SPDX-License-Identifier: MIT
// Global topology of a mesh (formwork/topology.h): boundary loops, components, genus.
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/topology.h"

namespace formwork::python {

void BindTopology(py::module_& m) {
  m.def("boundary_loops", &BoundaryLoops, py::arg("mesh"), R"doc(
Each boundary loop as a list of its vertex indices, in order along the boundary half-edges.
A closed mesh has none; an open cylinder has two.
)doc");
  m.def("connected_components", &ConnectedComponents, py::arg("mesh"),
        "Number of connected components of faces (isolated vertices are not counted).");
  m.def("genus", &Genus, py::arg("mesh"), R"doc(
Genus of an orientable surface, summed over components: with chi = V - E + F (isolated
vertices excluded), c components and b boundary loops, g = (2c - b - chi) / 2. A sphere has
genus 0, a torus 1. Returns -1 for an empty mesh.
)doc");
}

}  // namespace formwork::python
