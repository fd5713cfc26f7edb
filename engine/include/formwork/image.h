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

/// Reads a PNG or JPEG file (decided by its content, not its name) with the channels it stores:
/// PNG 1 to 4 (palettes expanded, 16-bit samples reduced to 8), JPEG 1 or 3. EXIF orientation
/// is not applied. Throws formwork::Error "<path>: <problem>" (one line) for a missing,
/// unreadable or empty file, a file that is neither PNG nor JPEG, a truncated or corrupt one
/// (the file must reach the PNG IEND chunk / the JPEG end-of-image marker), or an image larger
/// than 2^14 pixels on a side (checked from the header, before decoding).
Image ReadImage(const std::string& path);

/// Writes `image` as PNG or JPEG, chosen by the extension of `path` (.png, .jpg, .jpeg, case
/// insensitive; anything else throws). PNG is lossless. JPEG drops alpha, and stores gray as
/// a 3-component JPEG (stb's encoder), which reads back with 3 equal-ish channels. Written to a
/// temporary file beside `path` and renamed (formwork/atomic_file.h), so an existing file is
/// replaced only by a complete one and a failure leaves no partial file. Throws formwork::Error
/// naming `path` for a bad extension, `jpeg_quality` outside [1, 100], an image whose size,
/// channels (1 to 4) and pixel count disagree or that exceeds 2^14 pixels on a side, a missing
/// folder, or a failed write.
void WriteImage(const Image& image, const std::string& path, int jpeg_quality = 95);

/// Luminance (Rec. 601 weights 0.299, 0.587, 0.114 on RGB; the value itself for gray) in
/// [0, 1] per pixel, `height x width` (row y, column x). Alpha is ignored.
Eigen::MatrixXf ToGray(const Image& image);

/// Bilinear sample of channel values at the continuous point (x, y) in pixel coordinates
/// (pixel centres at half-integers, so at (x + 0.5, y + 0.5) it returns pixel (x, y) exactly);
/// coordinates outside are clamped to the border (NaN to the first row / column). Returns
/// `channels` values in [0, 255]. Throws formwork::Error for an empty image.
Eigen::VectorXf SampleBilinear(const Image& image, double x, double y);

}  // namespace formwork
