// SPDX-License-Identifier: MIT
// Python binding of image deformation (thesis 3.5): formwork.deform_image(photo, constraints,
// progress) -> ImageDeformation, as `formwork image` does.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/image_deformation.h"
#include "formwork/plugin_loader.h"

namespace formwork::python {

namespace {

// What deform_image returns; plain data, so Python sees attributes.
struct PythonImageDeformation {
  py::array_t<std::uint8_t> image;
  Mesh rest_mesh;
  Mesh deformed_mesh;
  Eigen::MatrixXf source_x, source_y;
  py::object report;
};

}  // namespace

void BindImageDeformation(py::module_& m) {
  py::class_<PythonImageDeformation>(m, "ImageDeformation", R"doc(
The result of formwork.deform_image: `image` (the rendered photo, uint8 array), `rest_mesh`
(the triangulated photo, pixel coordinates, z = 0), `deformed_mesh`, `source_x` and `source_y`
(float32 arrays of the output's shape: the photo coordinates each output pixel shows, NaN
outside the deformed domain) and `report` (the dict of `formwork image --report`).
)doc")
      .def_readonly("image", &PythonImageDeformation::image)
      .def_readonly("rest_mesh", &PythonImageDeformation::rest_mesh)
      .def_readonly("deformed_mesh", &PythonImageDeformation::deformed_mesh)
      .def_readonly("source_x", &PythonImageDeformation::source_x)
      .def_readonly("source_y", &PythonImageDeformation::source_y)
      .def_readonly("report", &PythonImageDeformation::report);

  m.def(
      "deform_image",
      [](const py::object& photo_object, const py::object& constraints, const py::object& progress) {
        const Image photo = py::isinstance<py::str>(photo_object)
                                ? ReadImage(photo_object.cast<std::string>())
                                : ImageFromArray(photo_object, "photo");
        ImageDeformationSetup setup =
            py::isinstance<py::str>(constraints)
                ? ReadImageDeformationSetup(constraints.cast<std::string>(), photo.width, photo.height)
                : ParseImageDeformationSetup(PythonToJson(constraints), photo.width, photo.height, "constraints");
        ProgressBridge bridge(progress);
        setup.deformation.solver.callback = bridge.Callback();
        ImageDeformationResult result;
        {
          py::gil_scoped_release release;
          result = DeformImage(photo, setup, GlobalPluginRegistry());
        }
        bridge.RethrowIfFailed();
        PythonImageDeformation out;
        out.image = ImageToArray(result.warp.image);
        out.rest_mesh = result.mesh.mesh;
        out.deformed_mesh = result.mesh.mesh;
        out.deformed_mesh.SetPositions(result.deformed);
        out.source_x = result.warp.source_x;
        out.source_y = result.warp.source_y;
        out.report = JsonToPython(result.ToJson());
        return out;
      },
      py::arg("photo"), py::arg("constraints"), py::arg("progress") = py::none(), R"doc(
Image deformation (thesis 3.5), as `formwork image PHOTO --constraints FILE` does.

photo: a PNG/JPEG path or a uint8 array (height, width[, channels]). constraints: the path of an
image constraints file, or a dict with its keys (docs/image_deformation.md): "mesh"
(max_edge_px, curve_edge_px, min_angle_deg), "weights" (conformal, areal, position), "salience"
(image, min, max), "constraints" (a list of pin, straight, path_curvature, length, area and
triangles entries in pixel coordinates), "output" (framing: keep_size | fit_all | crop, width,
height, supersampling, background) and "solver". Relative paths in a dict resolve against the
working directory. progress: optional callable taking a dict per iteration; returning False
cancels. Raises formwork.Error naming the entry for bad input.

Returns an ImageDeformation (image, rest_mesh, deformed_mesh, source_x, source_y, report).
)doc");
}

}  // namespace formwork::python
