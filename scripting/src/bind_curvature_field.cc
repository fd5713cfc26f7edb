// SPDX-License-Identifier: MIT
// Python binding of the per-vertex curvature field (formwork/curvature_field.h):
// formwork.curvature(mesh, scale, neighbourhood) -> dict of numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/curvature_field.h"

namespace formwork::python {

void BindCurvatureField(py::module_& m) {
  m.def(
      "curvature",
      [](const Mesh& mesh, double scale, const std::string& neighbourhood) {
        CurvatureFieldOptions options;
        options.scale = scale;
        options.neighbourhood = ParseCurvatureNeighbourhood(neighbourhood, "neighbourhood");
        CurvatureField field;
        {
          // Pure engine work on a const mesh: other Python threads may run meanwhile.
          py::gil_scoped_release release;
          field = ComputeCurvatureField(mesh, options);
        }
        py::dict result;
        result["kappa1"] = py::cast(field.kappa1);
        result["kappa2"] = py::cast(field.kappa2);
        result["mean"] = py::cast(field.mean);
        result["gaussian"] = py::cast(field.gaussian);
        result["direction1"] = py::cast(field.direction1);
        result["direction2"] = py::cast(field.direction2);
        result["flags"] = py::cast(field.flags);
        return result;
      },
      py::arg("mesh"), py::arg("scale") = 0.0, py::arg("neighbourhood") = "ball", R"doc(
Principal curvatures per vertex from the Cohen-Steiner-Morvan tensor (thesis eq. 3.13), as
`formwork curvature` computes them.

scale: radius of the neighbourhood in multiples of the average one-ring radius (the mean
distance from a vertex to its one-ring neighbours, averaged over vertices); 0 (default) is the
barycentric region of each vertex alone. neighbourhood: "ball" (the connected part of the
Euclidean ball, found by an exact KD-tree radius search), "ball-unconnected" (the whole ball)
or "rings" (ceil(scale) edge rings).

Returns a dict of numpy arrays, all in vertex order: kappa1 and kappa2 (#V float64, signed,
kappa1 >= kappa2, 1/length; convex regions of an outward-oriented surface are positive), mean
((kappa1 + kappa2) / 2), gaussian (kappa1 * kappa2), direction1 and direction2 (#V x 3 unit
principal directions of kappa1 and kappa2) and flags (#V int32 bits: 1 boundary in the region,
2 isolated vertex (values 0), 4 low valence (< 4 edges), 8 degenerate region (values 0)).
Every value is finite. Raises formwork.Error for a negative scale or an unknown neighbourhood.
)doc");
}

}  // namespace formwork::python
