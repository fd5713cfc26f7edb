// SPDX-License-Identifier: MIT
// Python binding of curvature filters (curvature_filter.h): formwork.curvature_targets(mesh,
// filters) -> the filtered target curvatures of every layer, without reconstructing a surface,
// so a script (or the GUI) can look at what a filter list asks for before solving for it.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/curvature_filter.h"

namespace formwork::python {

void BindCurvatureFilter(py::module_& m) {
  m.def(
      "curvature_targets",
      [](const Mesh& mesh, const py::object& filters_document) {
        const CurvatureProcessingSpec spec = ParseCurvatureProcessingSpec(PythonToJson(filters_document), mesh, "filters");
        std::vector<CurvatureTargets> targets;
        {
          py::gil_scoped_release release;
          for (const CurvatureLayer& layer : spec.layers) targets.push_back(LayerTargets(mesh, layer));
        }
        py::list layers;
        for (size_t i = 0; i < spec.layers.size(); ++i) {
          py::dict layer;
          layer["radius"] = spec.layers[i].radius;
          layer["weight"] = spec.layers[i].weight;
          layer["kappa1"] = py::cast(targets[i].kappa1);
          layer["kappa2"] = py::cast(targets[i].kappa2);
          if (targets[i].bounded()) {
            layer["kappa1_upper"] = py::cast(targets[i].kappa1_upper);
            layer["kappa2_upper"] = py::cast(targets[i].kappa2_upper);
          }
          layers.append(layer);
        }
        return layers;
      },
      py::arg("mesh"), py::arg("filters"), R"doc(
The target principal curvatures a curvature filters document asks for (thesis 3.6), per
layer, without reconstructing the surface: what process_curvature(mesh, filters) would then
try to achieve.

mesh: the input Mesh. filters: the dict of a curvature filters file (see process_curvature and
docs/curvature_filters.md); errors name the entry, as there.

Returns a list with one dict per layer ("filters" first, then each of "scales"): radius (the
scale of the region B in average one-ring radii; 0 barycentric), weight, kappa1 and kappa2
(#V float64 each, 1/length; kappa1 >= kappa2 at every vertex). After a clamp with as_bound
the targets are intervals: kappa1 and kappa2 are then their lower ends, and kappa1_upper and
kappa2_upper (#V float64 each) their upper ends.
)doc");
}

}  // namespace formwork::python
