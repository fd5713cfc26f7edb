// SPDX-License-Identifier: MIT
// Shared by the image tests: synthetic photos, PSNR, and a grid triangulation of a photo's
// domain (the real triangulation is image_mesh.h; these tests only need a mesh of the rectangle).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "formwork/image.h"
#include "formwork/mesh.h"

namespace formwork::testing {

/// A smooth image (low-frequency sinusoids per channel; alpha a gradient when channels is 2 or 4).
inline Image SmoothImage(int width, int height, int channels) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.resize(static_cast<size_t>(width) * height * channels);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double u = (x + 0.5) / width, v = (y + 0.5) / height;
      const double values[4] = {
          128 + 100 * std::sin(2 * M_PI * (1.3 * u + 0.2)) * std::cos(2 * M_PI * 0.8 * v),
          128 + 110 * std::cos(2 * M_PI * (0.7 * u - 1.1 * v)),
          40 + 180 * u * v,
          60 + 190 * v};
      const bool alpha = channels == 2 || channels == 4;
      for (int c = 0; c < channels; ++c) {
        const double value = alpha && c == channels - 1 ? values[3] : values[c];
        image.at(x, y, c) = static_cast<std::uint8_t>(std::lround(value));
      }
    }
  }
  return image;
}

/// Peak signal-to-noise ratio in dB over all values (infinity for identical images).
inline double Psnr(const Image& a, const Image& b, int channels = -1) {
  if (channels < 0) channels = a.channels;
  double squared = 0;
  size_t count = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const double d = double(a.at(x, y, c)) - double(b.at(x, y, c));
        squared += d * d;
        ++count;
      }
    }
  }
  if (squared == 0) return std::numeric_limits<double>::infinity();
  return 10 * std::log10(255.0 * 255.0 / (squared / count));
}

inline int MaxDifference(const Image& a, const Image& b, int channels) {
  int worst = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        worst = std::max(worst, std::abs(int(a.at(x, y, c)) - int(b.at(x, y, c))));
      }
    }
  }
  return worst;
}

/// `columns x rows` cells over [0, width] x [0, height], two triangles each, alternating
/// diagonals; (b - a) x (c - a) > 0 in (x, y) for every face, as image_mesh.h produces.
struct GridMesh {
  Positions positions;
  FaceIndices faces;
};

inline GridMesh MakeGrid(double width, double height, int columns, int rows) {
  GridMesh grid;
  grid.positions.resize(static_cast<Eigen::Index>(columns + 1) * (rows + 1), 3);
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      grid.positions.row(j * (columns + 1) + i) << width * i / columns, height * j / rows, 0.0;
    }
  }
  grid.faces.resize(static_cast<Eigen::Index>(columns) * rows * 2, 3);
  Eigen::Index f = 0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const int a = j * (columns + 1) + i, b = a + 1, c = a + columns + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        grid.faces.row(f++) << a, b, d;
        grid.faces.row(f++) << a, d, c;
      } else {
        grid.faces.row(f++) << a, b, c;
        grid.faces.row(f++) << b, d, c;
      }
    }
  }
  return grid;
}

}  // namespace formwork::testing
