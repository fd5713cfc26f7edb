// SPDX-License-Identifier: MIT
// Rendering a deformed image (thesis 3.5): the photo mapped onto the deformed triangulation of
// its domain, sampled bilinearly with supersampling for anti-aliasing, and framed in one of
// three ways. Also the displacement map of the result (for each output pixel, where in the
// photo it comes from).
#pragma once

#include <string>

#include <Eigen/Core>

#include "formwork/image.h"
#include "formwork/mesh.h"

namespace formwork {

/// How the deformed domain is placed in the output image.
enum class ImageFraming {
  kKeepSize,   ///< output pixel = deformed pixel coordinate; the photo's size; may cut or leave gaps
  kFitAll,     ///< uniform scale and shift so the whole deformed domain fits, centred; gaps possible
  kCropValid,  ///< the largest axis-aligned rectangle fully covered by the deformed domain, scaled
               ///< uniformly to the output size (no gaps)
};

struct ImageWarpOptions {
  ImageFraming framing = ImageFraming::kKeepSize;
  /// Output size in pixels; 0 means the photo's width / height (kCropValid: the crop keeps its
  /// aspect ratio, so with one of them 0 the other follows from it).
  int width = 0;
  int height = 0;
  /// Samples per output pixel along each axis (1 = no anti-aliasing), in [1, 8].
  int supersampling = 3;
  /// Colour of uncovered output pixels, RGBA in [0, 255] (gray photos use the first value).
  Eigen::Vector4f background = Eigen::Vector4f(0, 0, 0, 0);
};

/// The similarity from deformed coordinates to output pixels: out = scale * p + offset.
struct ImageFrame {
  double scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

struct ImageWarp {
  /// The rendered result. Channels: the photo's if every output pixel is covered or the photo
  /// has alpha; otherwise the photo's plus an alpha channel that is 0 in gaps and the covered
  /// fraction of supersamples at the domain border.
  Image image;
  ImageFrame frame;
  /// `height x width`: the photo coordinates (x, y) each output pixel centre samples, NaN where
  /// the pixel centre lies outside the deformed domain.
  Eigen::MatrixXf source_x, source_y;
  /// Fraction of output pixels whose centre is covered.
  double coverage = 0.0;
  double seconds = 0.0;
};

/// Renders `photo` on the deformed mesh: `rest` holds each vertex's photo coordinates (pixels,
/// columns x and y; z ignored), `deformed` its deformed coordinates, `faces` the triangles
/// (either orientation). Triangles of zero or negative deformed area relative to their rest
/// orientation are skipped. Throws formwork::Error for mismatched sizes, indices out of range,
/// an empty photo or invalid options (for kCropValid: when no covered rectangle exists).
ImageWarp WarpImage(const Image& photo, const Positions& rest, const Positions& deformed,
                    const FaceIndices& faces, const ImageWarpOptions& options);

/// Writes the displacement of `warp` as a PFM file (Portable Float Map, 3 channels, little
/// endian, rows bottom-to-top as the format requires): per output pixel (dx, dy, valid), where
/// (dx, dy) = source photo coordinate - output pixel centre, in pixels, and valid is 1 where the
/// pixel is covered (else dx = dy = 0). Temporary file then rename.
void WriteDisplacementMap(const ImageWarp& warp, const std::string& path);

}  // namespace formwork
