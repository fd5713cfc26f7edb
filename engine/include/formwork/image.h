// SPDX-License-Identifier: MIT
// Raster images for image deformation (thesis 3.5): 8-bit photos read from and written to PNG
// and JPEG, and bilinear sampling in pixel coordinates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace formwork {

/// An 8-bit image, rows top to bottom, channels interleaved (1 gray, 2 gray+alpha, 3 RGB,
/// 4 RGBA). Pixel (x, y) covers [x, x+1) x [y, y+1); its centre is (x + 0.5, y + 0.5). This is
/// the pixel coordinate system of image constraints files (origin at the top-left corner).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * channels values

  bool empty() const { return pixels.empty(); }
  std::uint8_t& at(int x, int y, int c) {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  std::uint8_t at(int x, int y, int c) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

/// Reads a PNG or JPEG file (decided by its content, not its name). Throws formwork::Error
/// "<path>: <problem>" for a missing, unreadable, truncated or unsupported file, or an image
/// larger than 2^14 pixels on a side.
Image ReadImage(const std::string& path);

/// Writes `image` as PNG or JPEG, chosen by the extension of `path` (.png, .jpg, .jpeg, case
/// insensitive; anything else throws). JPEG drops alpha. Written to a temporary file beside
/// `path` and renamed, so an existing file is replaced only by a complete one. Throws
/// formwork::Error naming `path` on failure. `jpeg_quality` in [1, 100].
void WriteImage(const Image& image, const std::string& path, int jpeg_quality = 95);

/// Luminance (Rec. 601 weights) in [0, 1] per pixel, `height x width` (row y, column x).
Eigen::MatrixXf ToGray(const Image& image);

/// Bilinear sample of channel values at the continuous point (x, y) in pixel coordinates
/// (pixel centres at half-integers); coordinates outside are clamped to the border. Returns
/// `channels` values in [0, 255].
Eigen::VectorXf SampleBilinear(const Image& image, double x, double y);

}  // namespace formwork
