// SPDX-License-Identifier: MIT
// Python binding of the offscreen renders (render/, VTK through X11): formwork.render_mesh (a
// mesh shaded or coloured by a per-vertex field, with a colour bar) and
// formwork.render_histogram (a log-scale histogram, thesis Fig. 3.23), for reports written by
// scripts without a display of their own (under CI: xvfb-run). Built without VTK, both raise
// formwork.Error saying so.
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/mesh.h"
#ifdef FORMWORK_HAVE_RENDER
#include "formwork/render/curvature_plots.h"
#endif

namespace formwork::python {

namespace {

[[maybe_unused]] [[noreturn]] void NoRendering(const std::string& function) {
  throw Error(function, "this formwork was built without rendering (VTK comes with the GUI: configure with "
                        "-DFORMWORK_BUILD_GUI=ON)");
}

#ifdef FORMWORK_HAVE_RENDER

bool IsNumber(const py::handle& object) {
  return !py::isinstance<py::bool_>(object) && (py::isinstance<py::int_>(object) || py::isinstance<py::float_>(object));
}

// Fills the colour map and range of `options` from render_mesh's colormap and range arguments.
void ResolveColourMap(const Eigen::VectorXd& field, const std::string& colormap, const py::object& range,
                      render::ScalarFieldRenderOptions& options) {
  if (colormap != "auto" && colormap != "diverging" && colormap != "sequential") {
    throw Error("colormap", "unknown colour map '" + colormap + "' (known: auto, diverging, sequential)");
  }
  const bool pair = !range.is_none() && !IsNumber(range);
  bool sequential = colormap == "sequential";
  if (colormap == "auto") {
    // Diverging only for signed data: a map centred at 0 would spend half its colours on values
    // a non-negative field never takes. A (min, max) range asks for a sequential map.
    bool negative = false, positive = false;
    for (Eigen::Index i = 0; i < field.size(); ++i) {
      negative |= field[i] < 0;
      positive |= field[i] > 0;
    }
    sequential = pair || !(negative && positive);
  }
  options.colour_map = sequential ? render::ScalarColourMap::kSequential : render::ScalarColourMap::kDiverging;
  if (range.is_none()) return;
  if (IsNumber(range)) {
    const double half_width = range.cast<double>();
    if (!(half_width > 0) || !std::isfinite(half_width)) {
      throw Error("range", "a half-width must be a positive finite number, got " + py::repr(range).cast<std::string>());
    }
    options.range = half_width;
    options.range_min = -half_width;
    options.range_max = half_width;
    return;
  }
  if (!sequential) {
    throw Error("range", "the diverging map is centred at 0 and takes a half-width, not " +
                             py::repr(range).cast<std::string>());
  }
  std::pair<double, double> bounds;
  try {
    bounds = range.cast<std::pair<double, double>>();
  } catch (const py::cast_error&) {
    throw Error("range", "expected None, a half-width or a (min, max) pair, got " + py::repr(range).cast<std::string>());
  }
  if (!(bounds.first < bounds.second) || !std::isfinite(bounds.first) || !std::isfinite(bounds.second)) {
    throw Error("range", "expected finite min < max, got " + py::repr(range).cast<std::string>());
  }
  options.range_min = bounds.first;
  options.range_max = bounds.second;
}

#endif  // FORMWORK_HAVE_RENDER

}  // namespace

void BindRender(py::module_& m) {
  m.def(
      "render_mesh",
      [](const Mesh& mesh, const std::filesystem::path& path, const py::object& field, const std::string& title,
         const std::string& colormap, const py::object& range, int width, int height) -> py::object {
#ifdef FORMWORK_HAVE_RENDER
        render::ScalarFieldRenderOptions options;
        options.title = title;
        options.width = width;
        options.height = height;
        Eigen::VectorXd values;  // empty: shaded
        if (!field.is_none()) {
          values = VectorFromArray(field, "field", mesh.num_vertices());
          ResolveColourMap(values, colormap, range, options);
        } else if (colormap != "auto" && colormap != "diverging" && colormap != "sequential") {
          ResolveColourMap(values, colormap, range, options);  // the same message for a bad name
        }
        {
          py::gil_scoped_release release;
          render::RenderScalarField(mesh, values, path.string(), options);
        }
        if (field.is_none()) return py::none();
        const auto [low, high] = render::ScalarFieldColourRange(values, options);
        return py::make_tuple(low, high);
#else
        (void)mesh, (void)path, (void)field, (void)title, (void)colormap, (void)range, (void)width, (void)height;
        NoRendering("render_mesh");
#endif
      },
      py::arg("mesh"), py::arg("path"), py::arg("field") = py::none(), py::kw_only(), py::arg("title") = "",
      py::arg("colormap") = "auto", py::arg("range") = py::none(), py::arg("width") = 1024,
      py::arg("height") = 768, R"doc(
Writes a PNG of `mesh` (a three-quarter view, white background) to `path`, through a temporary
file renamed into place.

field: None renders the mesh shaded in one colour; else a per-vertex array of #V numbers,
interpolated over the faces, with a colour bar titled `title`.
colormap: "diverging" (blue - grey - red centred at 0, for signed quantities such as
curvatures), "sequential" (viridis, for non-negative quantities such as weights) or "auto"
(diverging if the field has values of both signs, else sequential).
range: None takes a robust range from the data (diverging: +-the 98th percentile of |field|;
sequential: the 2nd to 98th percentiles), so a few outliers do not wash out the rest; a number
r gives [-r, r]; a (min, max) pair gives that range for the sequential map (with colormap="auto",
a pair selects it). Values beyond the range get the end colours.
width, height: image size in pixels.

Returns the (min, max) colour range used, or None for a shaded render. Raises formwork.Error for
a field of the wrong length, a bad colormap or range, an unwritable path, and when there is no X
display (the message says to run under xvfb-run; Debian's VTK renders through X11 only).
)doc");

  m.def(
      "render_histogram",
      [](const py::object& values, const std::filesystem::path& path, int bins, const py::object& range,
         const std::string& title, const std::string& x_label, int width, int height) -> py::object {
#ifdef FORMWORK_HAVE_RENDER
        const py::array array = py::array::ensure(values);
        if (!array || array.ndim() != 1) throw Error("values", "expected a one-dimensional array of numbers");
        const Eigen::VectorXd data = VectorFromArray(values, "values", array.shape(0));
        double min = 0, max = 0;
        if (!range.is_none()) {
          std::pair<double, double> bounds;
          try {
            bounds = range.cast<std::pair<double, double>>();
          } catch (const py::cast_error&) {
            throw Error("range", "expected None or a (min, max) pair, got " + py::repr(range).cast<std::string>());
          }
          if (!(bounds.first < bounds.second)) {
            throw Error("range", "expected min < max, got " + py::repr(range).cast<std::string>());
          }
          std::tie(min, max) = bounds;
        }
        const render::Histogram histogram = render::ComputeHistogram(data, {}, bins, min, max);
        render::HistogramRenderOptions options;
        options.title = title;
        options.x_label = x_label;
        options.width = width;
        options.height = height;
        {
          py::gil_scoped_release release;
          render::RenderHistogram(histogram, path.string(), options);
        }
        py::dict result;
        result["min"] = histogram.min;
        result["max"] = histogram.max;
        result["counts"] = histogram.counts;
        return std::move(result);
#else
        (void)values, (void)path, (void)bins, (void)range, (void)title, (void)x_label, (void)width, (void)height;
        NoRendering("render_histogram");
#endif
      },
      py::arg("values"), py::arg("path"), py::kw_only(), py::arg("bins") = 64, py::arg("range") = py::none(),
      py::arg("title") = "", py::arg("x_label") = "", py::arg("width") = 1024, py::arg("height") = 600, R"doc(
Writes a PNG histogram of the one-dimensional `values` to `path` (temporary file + rename): `bins`
equal bins over `range` ((min, max); None: the data's range), bars of height log10(count) + 1 on
a logarithmic count axis, as the curvature histograms of thesis Fig. 3.23.

Returns a dict {min, max, counts} of the bins drawn. Raises formwork.Error for bad values, bins
< 1, a bad range, an unwritable path, and when there is no X display (run under xvfb-run).
)doc");
}

}  // namespace formwork::python
