// SPDX-License-Identifier: MIT
// Python binding of raster images (formwork/image.h): read_image and write_image with numpy
// uint8 arrays of shape (height, width) or (height, width, channels).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>

#include <fmt/format.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/image_warp.h"

namespace formwork::python {

py::array_t<std::uint8_t> ImageToArray(const Image& image) {
  std::vector<py::ssize_t> shape = {image.height, image.width};
  if (image.channels > 1) shape.push_back(image.channels);
  py::array_t<std::uint8_t> array(shape);
  std::memcpy(array.mutable_data(), image.pixels.data(), image.pixels.size());
  return array;
}

Image ImageFromArray(const py::handle& object, const std::string& what) {
  // forcecast converts any numeric dtype; values are checked to fit 0..255 below.
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array) throw Error(what, "expected an array of pixel values");
  if (array.ndim() != 2 && array.ndim() != 3) {
    throw Error(what, fmt::format("expected shape (height, width) or (height, width, channels), got {} dimensions",
                                  array.ndim()));
  }
  Image image;
  image.height = static_cast<int>(array.shape(0));
  image.width = static_cast<int>(array.shape(1));
  image.channels = array.ndim() == 3 ? static_cast<int>(array.shape(2)) : 1;
  if (image.width < 1 || image.height < 1 || image.channels < 1 || image.channels > 4) {
    throw Error(what, fmt::format("shape ({}, {}, {}) is not an image with 1 to 4 channels", image.height,
                                  image.width, image.channels));
  }
  image.pixels.resize(static_cast<size_t>(array.size()));
  const double* data = array.data();
  for (size_t k = 0; k < image.pixels.size(); ++k) {
    if (!(data[k] >= 0 && data[k] <= 255)) throw Error(what, fmt::format("pixel value {} is outside [0, 255]", data[k]));
    image.pixels[k] = static_cast<std::uint8_t>(std::lround(data[k]));
  }
  return image;
}

void BindImage(py::module_& m) {
  m.def(
      "read_image", [](const std::string& path) { return ImageToArray(ReadImage(path)); }, py::arg("path"),
      R"doc(
Reads a PNG or JPEG file into a uint8 array of shape (height, width) for gray images or
(height, width, channels) with 2 (gray, alpha), 3 (RGB) or 4 (RGBA) channels. Raises
formwork.Error naming the file for missing, truncated or unsupported files.
)doc");
  m.def(
      "write_image",
      [](const std::string& path, const py::object& pixels, int jpeg_quality) {
        WriteImage(ImageFromArray(pixels, "pixels"), path, jpeg_quality);
      },
      py::arg("path"), py::arg("pixels"), py::arg("jpeg_quality") = 95, R"doc(
Writes an array of shape (height, width) or (height, width, 1-4) with values in [0, 255] as
PNG or JPEG (by the extension of path), to a temporary file that is then renamed.
)doc");
  m.def(
      "warp_image",
      [](const py::object& photo, const py::object& rest, const py::object& deformed, const py::object& faces,
         const std::string& framing, int width, int height, int supersampling) {
        ImageWarpOptions options;
        if (framing == "keep_size") {
          options.framing = ImageFraming::kKeepSize;
        } else if (framing == "fit_all") {
          options.framing = ImageFraming::kFitAll;
        } else if (framing == "crop") {
          options.framing = ImageFraming::kCropValid;
        } else {
          throw Error("framing", fmt::format("unknown framing '{}' (expected keep_size, fit_all or crop)", framing));
        }
        options.width = width;
        options.height = height;
        options.supersampling = supersampling;
        const ImageWarp warp = WarpImage(ImageFromArray(photo, "photo"), PositionsFromArray(rest, "rest"),
                                         PositionsFromArray(deformed, "deformed"), FaceIndicesFromArray(faces, "faces"),
                                         options);
        return py::make_tuple(ImageToArray(warp.image), warp.source_x, warp.source_y);
      },
      py::arg("photo"), py::arg("rest"), py::arg("deformed"), py::arg("faces"), py::arg("framing") = "keep_size",
      py::arg("width") = 0, py::arg("height") = 0, py::arg("supersampling") = 3, R"doc(
Renders `photo` on a deformed triangulation of its domain: `rest` (#V, 3) holds each vertex's
photo coordinates in pixels (z ignored), `deformed` (#V, 3) where it goes, `faces` (#F, 3) the
triangles. framing: "keep_size" (output pixel = deformed coordinate), "fit_all" or "crop" (the
largest fully covered rectangle); width/height 0 mean the photo's. Bilinear sampling with
supersampling^2 samples per pixel. Returns (image, source_x, source_y): the uint8 image and,
per output pixel, the photo coordinates its centre shows (NaN outside the deformed domain).
)doc");
}

}  // namespace formwork::python
