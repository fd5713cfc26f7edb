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
// kCropValid in detail: the deformed domain is rasterized as a coverage mask at the output's
// resolution (cells of one output pixel, at most 2^24 cells); a cell counts when its four
// corners lie in the domain; the maximal-area rectangle of such cells (histogram and stack,
// linear time) is the crop, exact to about one output pixel. With an output size whose aspect
// differs from the crop's, the crop is scaled to cover the output and centred, so it is cut on
// one axis rather than leaving gaps.

struct ImageWarpOptions {
  ImageFraming framing = ImageFraming::kKeepSize;
  /// Output size in pixels, in [0, 2^14]; 0 means the photo's width / height. kCropValid: with
  /// one of them 0 the other follows from the crop's aspect ratio; with both 0 the output is
  /// the largest size of the crop's aspect within the photo's size.
  int width = 0;
  int height = 0;
  /// Samples per output pixel along each axis (1 = no anti-aliasing), in [1, 8].
  int supersampling = 3;
  /// Colour of uncovered output pixels, RGBA in [0, 255] (gray photos use the first value).
  /// Border pixels mix photo and background samples. With an opaque background (alpha 255)
  /// the result has no added alpha channel.
  Eigen::Vector4f background = Eigen::Vector4f(0, 0, 0, 0);
};

/// The similarity from deformed coordinates to output pixels: out = scale * p + offset.
struct ImageFrame {
  double scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

struct ImageWarp {
  /// The rendered result. Channels: the photo's if every supersample of every output pixel is
  /// covered, or the photo has alpha, or the background is opaque; otherwise the photo's plus an
  /// alpha channel that is the background's alpha (0 by default) in gaps and, at the domain
  /// border, the covered fraction of supersamples (mixed with the background's alpha). A photo's
  /// own alpha is multiplied by the covered fraction the same way.
  Image image;
  ImageFrame frame;
  /// `height x width`: the photo coordinates (x, y) each output pixel centre samples, NaN where
  /// the pixel centre lies outside the deformed domain (a centre on its border counts as inside).
  Eigen::MatrixXf source_x, source_y;
  /// Fraction of output pixels whose centre is covered.
  double coverage = 0.0;
  /// Wall-clock seconds WarpImage took (framing, rendering, composing).
  double seconds = 0.0;
};

/// Renders `photo` on the deformed mesh: `rest` holds each vertex's photo coordinates (pixels,
/// columns x and y; z ignored), `deformed` its deformed coordinates, `faces` the triangles
/// (either orientation). Triangles of zero or negative deformed area relative to their rest
/// orientation are skipped. Each output pixel takes `supersampling^2` samples at its subpixel
/// centres; a sample inside a deformed triangle takes the bilinear photo value at the point with
/// the same barycentric coordinates in the rest triangle; a sample on an edge shared by two
/// triangles counts once. Parallel over bands of output rows (TBB).
/// Throws formwork::Error "WarpImage: <problem>" for mismatched sizes, indices out of range,
/// non-finite positions, an empty photo, no triangle left after skipping, or invalid options
/// (for kCropValid: when no covered rectangle exists).
ImageWarp WarpImage(const Image& photo, const Positions& rest, const Positions& deformed,
                    const FaceIndices& faces, const ImageWarpOptions& options);

/// Writes the displacement of `warp` as a PFM file (Portable Float Map, 3 channels, little
/// endian, rows bottom-to-top as the format requires): per output pixel (dx, dy, valid), where
/// (dx, dy) = source photo coordinate - output pixel centre, in pixels, and valid is 1 where the
/// pixel is covered (else dx = dy = 0). Header "PF\n<width> <height>\n-1.0\n" then float32 values.
/// Temporary file then rename. Throws formwork::Error naming `path`.
void WriteDisplacementMap(const ImageWarp& warp, const std::string& path);

}  // namespace formwork
