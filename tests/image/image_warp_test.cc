// SPDX-License-Identifier: MIT
// WarpImage against analytic resamplings (identity, scale, rotation), the three framings,
// coverage and alpha, the displacement map file, a real photo, and the render time.
#include "formwork/image_warp.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "image_test_support.h"
#include "test_files.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;
using testing::GridMesh;
using testing::MakeGrid;
using testing::MaxDifference;
using testing::Psnr;
using testing::SmoothImage;
using testing::TemporaryFolder;

const char* const kRealPhoto = "/usr/share/doc/opencv-doc/examples/data/building.jpg";

// Applies `map` to the (x, y) of every vertex.
template <typename Map>
Positions Deform(const Positions& rest, Map map) {
  Positions deformed = rest;
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const Eigen::Vector2d p = map(Eigen::Vector2d(rest(v, 0), rest(v, 1)));
    deformed(v, 0) = p.x();
    deformed(v, 1) = p.y();
  }
  return deformed;
}

// The expected value of output pixel (x, y) when output point q comes from photo point
// source(q): the mean of the bilinear photo values at the supersample positions.
template <typename Source>
Eigen::VectorXf Expected(const Image& photo, int x, int y, int supersampling, Source source) {
  Eigen::VectorXf sum = Eigen::VectorXf::Zero(photo.channels);
  for (int j = 0; j < supersampling; ++j) {
    for (int i = 0; i < supersampling; ++i) {
      const Eigen::Vector2d q(x + (i + 0.5) / supersampling, y + (j + 0.5) / supersampling);
      const Eigen::Vector2d s = source(q);
      sum += SampleBilinear(photo, s.x(), s.y());
    }
  }
  return sum / float(supersampling * supersampling);
}

TEST(WarpImage, IdentityAtOneSampleReproducesThePhotoExactly) {
  const Image photo = SmoothImage(120, 80, 3);
  const GridMesh grid = MakeGrid(120, 80, 15, 10);
  ImageWarpOptions options;
  options.supersampling = 1;
  const ImageWarp warp = WarpImage(photo, grid.positions, grid.positions, grid.faces, options);
  ASSERT_EQ(warp.image.width, 120);
  ASSERT_EQ(warp.image.height, 80);
  EXPECT_EQ(warp.image.channels, 3);  // every sample covered: no alpha added, no seams
  EXPECT_EQ(warp.coverage, 1.0);
  const int worst = MaxDifference(photo, warp.image, 3);
  std::cout << "identity, supersampling 1: max difference " << worst << ", PSNR "
            << Psnr(photo, warp.image) << " dB\n";
  EXPECT_EQ(worst, 0);
  // Pixel centres sample themselves.
  EXPECT_NEAR(warp.source_x(17, 33), 33.5, 1e-4);
  EXPECT_NEAR(warp.source_y(17, 33), 17.5, 1e-4);
}

TEST(WarpImage, IdentityWithSupersamplingIsCloseAndSeamless) {
  const Image photo = SmoothImage(200, 150, 3);
  // Diagonals through pixel centres: samples on shared edges must count exactly once.
  const GridMesh grid = MakeGrid(200, 150, 20, 15);
  for (int s : {2, 3, 4}) {
    ImageWarpOptions options;
    options.supersampling = s;
    const ImageWarp warp = WarpImage(photo, grid.positions, grid.positions, grid.faces, options);
    EXPECT_EQ(warp.image.channels, 3) << "supersampling " << s;
    EXPECT_EQ(warp.coverage, 1.0);
    const double psnr = Psnr(photo, warp.image);
    std::cout << "identity, supersampling " << s << ": PSNR " << psnr << " dB, "
              << warp.seconds * 1e3 << " ms\n";
    EXPECT_GT(psnr, 40.0);
  }
}

TEST(WarpImage, SamplesOnSharedVerticesAndEdgesAreNeverLost) {
  // Vertices at pixel centres and at supersample positions, edges through many samples: each
  // sample must go to some triangle (else alpha would appear).
  const Image photo = SmoothImage(40, 30, 3);
  const std::vector<double> xs = {0, 5.5, 12.5, 12.75, 20, 27.5, 40};
  const std::vector<double> ys = {0, 7.5, 8.25, 15.5, 22.5, 30};
  Positions positions(xs.size() * ys.size(), 3);
  for (size_t j = 0; j < ys.size(); ++j) {
    for (size_t i = 0; i < xs.size(); ++i) positions.row(j * xs.size() + i) << xs[i], ys[j], 0;
  }
  std::vector<Eigen::Vector3i> triangles;
  for (int j = 0; j + 1 < int(ys.size()); ++j) {
    for (int i = 0; i + 1 < int(xs.size()); ++i) {
      const int a = j * int(xs.size()) + i, b = a + 1, c = a + int(xs.size()), d = c + 1;
      // A fan around the cell centre would need another vertex; alternate the diagonals.
      if ((i + j) % 2 == 0) {
        triangles.push_back({a, b, d});
        triangles.push_back({a, d, c});
      } else {
        triangles.push_back({a, b, c});
        triangles.push_back({b, d, c});
      }
    }
  }
  FaceIndices faces(triangles.size(), 3);
  for (size_t f = 0; f < triangles.size(); ++f) faces.row(f) = triangles[f].transpose();
  for (int s : {1, 2, 4}) {
    ImageWarpOptions options;
    options.supersampling = s;
    const ImageWarp warp = WarpImage(photo, positions, positions, faces, options);
    EXPECT_EQ(warp.image.channels, 3) << "supersampling " << s;
    EXPECT_EQ(warp.coverage, 1.0);
    if (s == 1) EXPECT_EQ(MaxDifference(photo, warp.image, 3), 0);
  }
}

TEST(WarpImage, ScaleTwoMatchesTheAnalyticResampling) {
  const Image photo = SmoothImage(60, 40, 3);
  const GridMesh grid = MakeGrid(60, 40, 6, 4);
  const Positions deformed = Deform(grid.positions, [](const Eigen::Vector2d& p) { return 2 * p; });
  ImageWarpOptions options;
  options.width = 120;
  options.height = 80;
  options.supersampling = 3;
  const ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  ASSERT_EQ(warp.image.width, 120);
  ASSERT_EQ(warp.image.channels, 3);
  const auto source = [](const Eigen::Vector2d& q) -> Eigen::Vector2d { return q / 2; };
  float worst = 0;
  double worst_source = 0;
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 120; ++x) {
      const Eigen::VectorXf expected = Expected(photo, x, y, 3, source);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(expected[c] - warp.image.at(x, y, c)));
      worst_source = std::max({worst_source, std::abs(warp.source_x(y, x) - (x + 0.5) / 2),
                               std::abs(warp.source_y(y, x) - (y + 0.5) / 2)});
    }
  }
  std::cout << "scale 2: max difference to the analytic resampling " << worst
            << ", max source error " << worst_source << " px\n";
  EXPECT_LE(worst, 0.51f);  // rounding to 8 bits only
  EXPECT_LT(worst_source, 1e-4);
}

TEST(WarpImage, RotationMatchesTheAnalyticResampling) {
  const Image photo = SmoothImage(100, 70, 3);
  const GridMesh grid = MakeGrid(100, 70, 10, 7);
  const double angle = 30 * M_PI / 180;
  const Eigen::Vector2d centre(50, 35);
  const Eigen::Rotation2Dd rotation(angle);
  const Positions deformed = Deform(grid.positions, [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(rotation * (p - centre) + centre);
  });
  ImageWarpOptions options;
  options.framing = ImageFraming::kFitAll;
  options.supersampling = 2;
  const ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  ASSERT_EQ(warp.image.channels, 4);  // the rotated rectangle leaves gaps
  const auto source = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d {
    const Eigen::Vector2d p = (q - warp.frame.offset) / warp.frame.scale;
    return rotation.inverse() * (p - centre) + centre;
  };
  float worst = 0;
  double worst_source = 0;
  int interior = 0;
  for (int y = 0; y < warp.image.height; ++y) {
    for (int x = 0; x < warp.image.width; ++x) {
      if (warp.image.at(x, y, 3) != 255) continue;  // fully covered pixels only
      ++interior;
      const Eigen::VectorXf expected = Expected(photo, x, y, 2, source);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(expected[c] - warp.image.at(x, y, c)));
      const Eigen::Vector2d s = source(Eigen::Vector2d(x + 0.5, y + 0.5));
      worst_source = std::max({worst_source, std::abs(warp.source_x(y, x) - s.x()),
                               std::abs(warp.source_y(y, x) - s.y())});
    }
  }
  std::cout << "rotation 30 deg: " << interior << " interior pixels, max difference " << worst
            << ", max source error " << worst_source << " px\n";
  EXPECT_GT(interior, 2000);
  EXPECT_LE(worst, 0.51f);
  EXPECT_LT(worst_source, 1e-3);
}

TEST(WarpImage, FitAllContainsTheWholeDomainCentred) {
  const Image photo = SmoothImage(100, 70, 3);
  const GridMesh grid = MakeGrid(100, 70, 10, 7);
  const double angle = 30 * M_PI / 180;
  const Eigen::Rotation2Dd rotation(angle);
  const Positions deformed = Deform(grid.positions, [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(rotation * p * 1.7 + Eigen::Vector2d(500, -300));
  });
  ImageWarpOptions options;
  options.framing = ImageFraming::kFitAll;
  options.width = 160;
  options.height = 120;
  const ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  ASSERT_EQ(warp.image.width, 160);
  ASSERT_EQ(warp.image.height, 120);
  Eigen::AlignedBox2d box;
  for (Eigen::Index v = 0; v < deformed.rows(); ++v) {
    box.extend(Eigen::Vector2d(warp.frame.scale * deformed.row(v).head<2>().transpose() +
                               warp.frame.offset));
  }
  std::cout << "fit all: frame scale " << warp.frame.scale << ", domain in output ["
            << box.min().transpose() << "] - [" << box.max().transpose() << "], coverage "
            << warp.coverage << "\n";
  EXPECT_GE(box.min().x(), -1e-9);
  EXPECT_GE(box.min().y(), -1e-9);
  EXPECT_LE(box.max().x(), 160 + 1e-9);
  EXPECT_LE(box.max().y(), 120 + 1e-9);
  // Tight on one axis, centred on the other.
  const bool tight_x = std::abs(box.sizes().x() - 160) < 1e-6;
  const bool tight_y = std::abs(box.sizes().y() - 120) < 1e-6;
  EXPECT_TRUE(tight_x || tight_y);
  EXPECT_NEAR(box.center().x(), 80, 1e-6);
  EXPECT_NEAR(box.center().y(), 60, 1e-6);
  // Coverage = area of the scaled domain over the output area.
  const double area = 100 * 70 * std::pow(1.7 * warp.frame.scale, 2);
  EXPECT_NEAR(warp.coverage, area / (160 * 120), 0.01);
  // Every photo corner colour appears: the domain is inside the frame.
  EXPECT_GT(warp.coverage, 0.3);
}

TEST(WarpImage, CropValidFindsTheInscribedSquareOfARotatedSquare) {
  const Image photo = SmoothImage(240, 240, 3);
  const GridMesh grid = MakeGrid(240, 240, 24, 24);
  const Eigen::Vector2d centre(120, 120);
  for (double degrees : {45.0, 30.0, 10.0}) {
    const Eigen::Rotation2Dd rotation(degrees * M_PI / 180);
    const Positions deformed = Deform(grid.positions, [&](const Eigen::Vector2d& p) {
      return Eigen::Vector2d(rotation * (p - centre) + centre + Eigen::Vector2d(7, -3));
    });
    ImageWarpOptions options;
    options.framing = ImageFraming::kCropValid;
    const ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
    // The largest axis-aligned rectangle in a square of side a rotated by t is the square of
    // side a / (cos t + sin t), centred.
    const double t = degrees * M_PI / 180;
    const double expected_side = 240 / (std::cos(t) + std::sin(t));
    const double side_x = warp.image.width / warp.frame.scale;
    const double side_y = warp.image.height / warp.frame.scale;
    const Eigen::Vector2d crop_centre =
        (Eigen::Vector2d(warp.image.width, warp.image.height) / 2 - warp.frame.offset) /
        warp.frame.scale;
    // In output pixels: the crop is shown at warp.frame.scale.
    const double error_px = std::max(std::abs(side_x - expected_side),
                                     std::abs(side_y - expected_side)) * warp.frame.scale;
    std::cout << "crop valid, " << degrees << " deg: output " << warp.image.width << "x"
              << warp.image.height << ", crop " << side_x << " x " << side_y << " (expected "
              << expected_side << "), error " << error_px << " output px, centre ["
              << crop_centre.transpose() << "], coverage " << warp.coverage << ", "
              << warp.seconds * 1e3 << " ms\n";
    // The crop is square up to the mask's resolution, so the output is the photo's size or
    // one pixel less on one side.
    EXPECT_GE(std::min(warp.image.width, warp.image.height), 239);
    EXPECT_EQ(std::max(warp.image.width, warp.image.height), 240);
    EXPECT_LE(error_px, 2.0);
    EXPECT_GE(expected_side + 1e-9, std::max(side_x, side_y));  // never larger than possible
    EXPECT_NEAR(crop_centre.x(), 127, 1.5);
    EXPECT_NEAR(crop_centre.y(), 117, 1.5);
    EXPECT_EQ(warp.coverage, 1.0);
    EXPECT_EQ(warp.image.channels, 3);  // no gaps at all
  }
}

TEST(WarpImage, CropValidOutputSizes) {
  const Image photo = SmoothImage(200, 100, 3);
  const GridMesh grid = MakeGrid(200, 100, 20, 10);
  // A pure scale: the crop is the whole (scaled) domain, aspect 2.
  const Positions deformed =
      Deform(grid.positions, [](const Eigen::Vector2d& p) { return Eigen::Vector2d(1.5 * p); });
  ImageWarpOptions options;
  options.framing = ImageFraming::kCropValid;
  options.width = 120;
  ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  EXPECT_EQ(warp.image.width, 120);
  EXPECT_EQ(warp.image.height, 60);
  options.width = 0;
  options.height = 30;
  warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  EXPECT_EQ(warp.image.width, 60);
  EXPECT_EQ(warp.image.height, 30);
  // A square output of an aspect-2 crop: scaled to cover, cut left and right, no gaps.
  options.width = 50;
  options.height = 50;
  warp = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  EXPECT_EQ(warp.image.width, 50);
  EXPECT_EQ(warp.image.channels, 3);
  EXPECT_NEAR(50 / warp.frame.scale, 150, 1.0);  // the full height of the scaled domain
  std::cout << "crop valid 50x50 of a 300x150 domain: scale " << warp.frame.scale << "\n";
}

TEST(WarpImage, CoverageAndAlphaOfAShiftedDomain) {
  const Image photo = SmoothImage(200, 100, 3);
  const GridMesh grid = MakeGrid(200, 100, 10, 5);
  const Positions shifted = Deform(grid.positions, [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p + Eigen::Vector2d(50.5, 0));
  });
  ImageWarpOptions options;
  options.supersampling = 2;
  const ImageWarp warp = WarpImage(photo, grid.positions, shifted, grid.faces, options);
  ASSERT_EQ(warp.image.channels, 4);
  // Pixel centres x + 0.5 >= 50.5 are covered: columns 50..199 of 200.
  std::cout << "shifted by 50.5 px: coverage " << warp.coverage << ", alpha at columns 49, 50, 51: "
            << int(warp.image.at(49, 40, 3)) << " " << int(warp.image.at(50, 40, 3)) << " "
            << int(warp.image.at(51, 40, 3)) << "\n";
  EXPECT_DOUBLE_EQ(warp.coverage, 150.0 / 200.0);
  EXPECT_EQ(warp.image.at(49, 40, 3), 0);
  EXPECT_EQ(warp.image.at(50, 40, 3), 128);  // half of the 2 x 2 samples
  EXPECT_EQ(warp.image.at(51, 40, 3), 255);
  EXPECT_TRUE(std::isnan(warp.source_x(40, 49)));
  EXPECT_NEAR(warp.source_x(40, 50), 0.0, 1e-4);
  EXPECT_EQ(warp.image.at(10, 10, 0), 0);  // the default background is transparent black
  // Colour at the border is the mean of the covered samples, not darkened by the background.
  const Eigen::VectorXf border = (SampleBilinear(photo, 0.25, 40.25) + SampleBilinear(photo, 0.25, 40.75)) / 2;
  EXPECT_NEAR(warp.image.at(50, 40, 0), border[0], 0.51);

  // An opaque background: no alpha channel, border pixels blend with it.
  options.background = Eigen::Vector4f(255, 0, 0, 255);
  const ImageWarp opaque = WarpImage(photo, grid.positions, shifted, grid.faces, options);
  ASSERT_EQ(opaque.image.channels, 3);
  EXPECT_EQ(opaque.image.at(10, 10, 0), 255);
  EXPECT_EQ(opaque.image.at(10, 10, 1), 0);
  EXPECT_NEAR(opaque.image.at(50, 40, 1), (border[1] + 0) / 2, 0.51);

  // Gray photos use the first background value; a photo with alpha keeps its channel count.
  const Image gray_alpha = SmoothImage(200, 100, 2);
  options.background = Eigen::Vector4f(90, 0, 0, 0);
  const ImageWarp gray = WarpImage(gray_alpha, grid.positions, shifted, grid.faces, options);
  ASSERT_EQ(gray.image.channels, 2);
  EXPECT_EQ(gray.image.at(10, 10, 0), 90);
  EXPECT_EQ(gray.image.at(10, 10, 1), 0);
  EXPECT_EQ(gray.image.at(120, 10, 1), gray_alpha.at(70, 10, 1));
}

TEST(WarpImage, InvertedTrianglesAreSkipped) {
  const Image photo = SmoothImage(40, 40, 1);
  const GridMesh grid = MakeGrid(40, 40, 2, 2);  // 8 triangles
  // Mirror: every triangle inverted.
  const Positions mirrored = Deform(grid.positions, [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(40 - p.x(), p.y());
  });
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, mirrored, grid.faces, {}),
                        "WarpImage: all 8 triangles have zero or inverted deformed area");
  // Faces listed the other way round render the same.
  FaceIndices reversed = grid.faces;
  reversed.col(1).swap(reversed.col(2));
  const ImageWarp a = WarpImage(photo, grid.positions, grid.positions, grid.faces, {});
  const ImageWarp b = WarpImage(photo, grid.positions, grid.positions, reversed, {});
  EXPECT_EQ(a.image.pixels, b.image.pixels);
}

TEST(WarpImage, InvalidInputsAreErrors) {
  const Image photo = SmoothImage(40, 40, 3);
  const GridMesh grid = MakeGrid(40, 40, 2, 2);
  ImageWarpOptions options;
  EXPECT_FORMWORK_ERROR(WarpImage(Image(), grid.positions, grid.positions, grid.faces, options),
                        "WarpImage: the photo is empty");
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, grid.positions.topRows(3), grid.faces,
                                  options),
                        "9 rest positions but 3 deformed positions");
  FaceIndices bad = grid.faces;
  bad(2, 1) = 9;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, grid.positions, bad, options),
                        "face 2 references vertex 9");
  Positions nan = grid.positions;
  nan(4, 0) = NAN;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, nan, grid.faces, options),
                        "deformed vertex 4 is not finite");
  options.supersampling = 9;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, grid.positions, grid.faces, options),
                        "supersampling 9");
  options.supersampling = 3;
  options.width = -1;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, grid.positions, grid.faces, options),
                        "output size");
  options.width = 0;
  options.background[0] = 300;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, grid.positions, grid.positions, grid.faces, options),
                        "background value 300");
  // A sliver covers no rectangle.
  Positions rest(3, 3), sliver(3, 3);
  rest << 0, 0, 0, 40, 0, 0, 0, 40, 0;
  sliver << 0, 0, 0, 40, 0, 0, 0, 0.01, 0;
  FaceIndices one(1, 3);
  one << 0, 1, 2;
  ImageWarpOptions crop;
  crop.framing = ImageFraming::kCropValid;
  EXPECT_FORMWORK_ERROR(WarpImage(photo, rest, sliver, one, crop), "covers no axis-aligned");
}

TEST(WarpImage, DisplacementMapFileReadsBack) {
  const Image photo = SmoothImage(30, 20, 3);
  const GridMesh grid = MakeGrid(30, 20, 3, 2);
  // Scale 2 about the origin in a 30 x 20 output: displacement (x + 0.5) / 2 - (x + 0.5).
  const Positions deformed = Deform(grid.positions, [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(2 * p + Eigen::Vector2d(4, 0));
  });
  const ImageWarp warp = WarpImage(photo, grid.positions, deformed, grid.faces, {});
  TemporaryFolder folder;
  const std::string path = folder.File("displacement.pfm");
  WriteDisplacementMap(warp, path);
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream contents;
  contents << stream.rdbuf();
  const std::string data = contents.str();
  const std::string header = "PF\n30 20\n-1.0\n";
  ASSERT_EQ(data.substr(0, header.size()), header);
  ASSERT_EQ(data.size(), header.size() + 30 * 20 * 3 * 4);
  auto value = [&](int x, int y, int c) {  // rows bottom to top, little endian
    const size_t at = header.size() + ((static_cast<size_t>(19 - y) * 30 + x) * 3 + c) * 4;
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) bits |= std::uint32_t(static_cast<unsigned char>(data[at + k])) << (8 * k);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  int valid = 0;
  double worst = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 30; ++x) {
      const bool covered = x >= 4;  // the domain starts at x = 4
      EXPECT_EQ(value(x, y, 2), covered ? 1.0f : 0.0f) << x << " " << y;
      if (!covered) {
        EXPECT_EQ(value(x, y, 0), 0.0f);
        EXPECT_EQ(value(x, y, 1), 0.0f);
        continue;
      }
      ++valid;
      worst = std::max({worst, std::abs(value(x, y, 0) - ((x + 0.5 - 4) / 2 - (x + 0.5))),
                        std::abs(value(x, y, 1) - ((y + 0.5) / 2 - (y + 0.5)))});
    }
  }
  std::cout << "displacement map: " << valid << " valid pixels, max error " << worst << " px\n";
  EXPECT_EQ(valid, 26 * 20);
  EXPECT_LT(worst, 1e-4);
  EXPECT_FORMWORK_ERROR(WriteDisplacementMap(ImageWarp(), folder.File("empty.pfm")),
                        "empty.pfm: the warp has no pixels");
  EXPECT_FORMWORK_ERROR(WriteDisplacementMap(warp, folder.File("none/d.pfm")), "does not exist");
}

// A smooth bend: x' = x + a sin(pi y / h), y' = y + b sin(pi x / w).
Positions Bend(const Positions& rest, double width, double height) {
  return Deform(rest, [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.x() + 0.04 * width * std::sin(M_PI * p.y() / height),
                           p.y() + 0.05 * height * std::sin(M_PI * p.x() / width));
  });
}

TEST(WarpImage, RealPhotoIdentityAndBend) {
  if (!fs::exists(kRealPhoto)) GTEST_SKIP() << kRealPhoto << " is missing (opencv-doc)";
  const Image photo = ReadImage(kRealPhoto);
  const GridMesh grid = MakeGrid(photo.width, photo.height, 100, 70);
  ImageWarpOptions options;
  options.supersampling = 1;
  const ImageWarp exact = WarpImage(photo, grid.positions, grid.positions, grid.faces, options);
  const int worst = MaxDifference(photo, exact.image, 3);
  std::cout << "building.jpg identity, supersampling 1: max difference " << worst << "\n";
  EXPECT_EQ(worst, 0);
  options.supersampling = 3;
  const ImageWarp smooth = WarpImage(photo, grid.positions, grid.positions, grid.faces, options);
  const double psnr = Psnr(photo, smooth.image);
  std::cout << "building.jpg identity, supersampling 3: PSNR " << psnr << " dB, "
            << smooth.seconds * 1e3 << " ms\n";
  EXPECT_GT(psnr, 30.0);  // a sharp photo loses a little to the 3 x 3 box filter

  // Bent and cropped: no gaps, written as PNG and JPEG and read back.
  options.framing = ImageFraming::kCropValid;
  const Positions deformed = Bend(grid.positions, photo.width, photo.height);
  const ImageWarp bent = WarpImage(photo, grid.positions, deformed, grid.faces, options);
  std::cout << "building.jpg bent, crop valid: output " << bent.image.width << "x"
            << bent.image.height << ", coverage " << bent.coverage << ", " << bent.seconds * 1e3
            << " ms\n";
  EXPECT_EQ(bent.coverage, 1.0);
  EXPECT_EQ(bent.image.channels, 3);
  TemporaryFolder folder;
  WriteImage(bent.image, folder.File("bent.png"));
  WriteImage(bent.image, folder.File("bent.jpg"));
  EXPECT_EQ(ReadImage(folder.File("bent.png")).pixels, bent.image.pixels);
  const double jpeg_psnr = Psnr(bent.image, ReadImage(folder.File("bent.jpg")));
  std::cout << "building.jpg bent, JPEG quality 95 PSNR: " << jpeg_psnr << " dB\n";
  EXPECT_GT(jpeg_psnr, 30.0);
  WriteDisplacementMap(bent, folder.File("bent.pfm"));
  EXPECT_EQ(fs::file_size(folder.File("bent.pfm")),
            std::string("PF\n") .size() + std::to_string(bent.image.width).size() + 1 +
                std::to_string(bent.image.height).size() + 1 + 5 +
                size_t(bent.image.width) * bent.image.height * 12);
}

}  // namespace
}  // namespace formwork
