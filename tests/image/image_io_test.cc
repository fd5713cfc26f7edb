// SPDX-License-Identifier: MIT
// ReadImage / WriteImage round trips, every bad input giving a one-line error naming the file,
// atomic writing, ToGray and SampleBilinear.
#include "formwork/image.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "image_test_support.h"
#include "test_files.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;
using testing::Psnr;
using testing::SmoothImage;
using testing::TemporaryFolder;

const char* const kRealPhoto = "/usr/share/doc/opencv-doc/examples/data/building.jpg";

std::string Contents(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

int FilesIn(const std::string& folder) {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++count;
  return count;
}

// ReadImage(path) must throw formwork::Error whose one-line message starts with the path and
// contains `fragment`.
void ExpectReadError(const std::string& path, const std::string& fragment) {
  try {
    ReadImage(path);
    ADD_FAILURE() << path << ": read without error";
  } catch (const Error& e) {
    const std::string message = e.what();
    std::cout << "  " << message << "\n";
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string BigEndian(std::uint32_t value) {
  return {static_cast<char>(value >> 24), static_cast<char>(value >> 16),
          static_cast<char>(value >> 8), static_cast<char>(value)};
}

std::string PngChunk(const std::string& type, const std::string& data) {
  return BigEndian(static_cast<std::uint32_t>(data.size())) + type + data +
         BigEndian(Crc32(type + data));
}

TEST(ImageIo, PngRoundTripIsExactForEveryChannelCount) {
  TemporaryFolder folder;
  for (int channels = 1; channels <= 4; ++channels) {
    const Image image = SmoothImage(37, 23, channels);
    const std::string path = folder.File("image" + std::to_string(channels) + ".png");
    WriteImage(image, path);
    const Image read = ReadImage(path);
    EXPECT_EQ(read.width, 37);
    EXPECT_EQ(read.height, 23);
    EXPECT_EQ(read.channels, channels);
    EXPECT_EQ(read.pixels, image.pixels) << channels << " channels";
  }
  EXPECT_EQ(FilesIn(folder.path()), 4);  // no temporaries left behind
}

TEST(ImageIo, JpegRoundTripIsClose) {
  TemporaryFolder folder;
  const Image rgb = SmoothImage(160, 120, 3);
  WriteImage(rgb, folder.File("rgb.jpg"));
  const Image read = ReadImage(folder.File("rgb.jpg"));
  ASSERT_EQ(read.channels, 3);
  ASSERT_EQ(read.width, 160);
  const double psnr = Psnr(rgb, read);
  std::cout << "JPEG quality 95 PSNR on a smooth RGB image: " << psnr << " dB\n";
  EXPECT_GT(psnr, 35.0);

  WriteImage(rgb, folder.File("low.JPEG"), 20);
  const double low_psnr = Psnr(rgb, ReadImage(folder.File("low.JPEG")));
  std::cout << "JPEG quality 20 PSNR: " << low_psnr << " dB\n";
  EXPECT_LT(low_psnr, psnr);

  // Alpha is dropped; the colour survives.
  const Image rgba = SmoothImage(160, 120, 4);
  WriteImage(rgba, folder.File("rgba.jpg"));
  const Image read_rgba = ReadImage(folder.File("rgba.jpg"));
  ASSERT_EQ(read_rgba.channels, 3);
  const double rgba_psnr = Psnr(rgba, read_rgba, 3);
  std::cout << "JPEG of RGBA, colour PSNR: " << rgba_psnr << " dB\n";
  EXPECT_GT(rgba_psnr, 35.0);

  // Gray is stored by stb as a 3-component JPEG: it comes back as three equal-ish channels.
  const Image gray = SmoothImage(160, 120, 1);
  WriteImage(gray, folder.File("gray.jpg"));
  const Image read_gray = ReadImage(folder.File("gray.jpg"));
  ASSERT_EQ(read_gray.channels, 3);
  Image first_channel = gray;
  for (int y = 0; y < gray.height; ++y) {
    for (int x = 0; x < gray.width; ++x) first_channel.at(x, y, 0) = read_gray.at(x, y, 1);
  }
  const double gray_psnr = Psnr(gray, first_channel);
  std::cout << "JPEG of gray, PSNR of the green channel: " << gray_psnr << " dB\n";
  EXPECT_GT(gray_psnr, 35.0);
}

TEST(ImageIo, RealPhotoReadsAndRoundTripsThroughPng) {
  if (!fs::exists(kRealPhoto)) GTEST_SKIP() << kRealPhoto << " is missing (opencv-doc)";
  const Image photo = ReadImage(kRealPhoto);
  std::cout << kRealPhoto << ": " << photo.width << "x" << photo.height << "x" << photo.channels
            << "\n";
  EXPECT_EQ(photo.width, 868);
  EXPECT_EQ(photo.height, 600);
  EXPECT_EQ(photo.channels, 3);
  TemporaryFolder folder;
  WriteImage(photo, folder.File("building.png"));
  EXPECT_EQ(ReadImage(folder.File("building.png")).pixels, photo.pixels);
  const Eigen::MatrixXf gray = ToGray(photo);
  EXPECT_EQ(gray.rows(), 600);
  EXPECT_EQ(gray.cols(), 868);
  EXPECT_GE(gray.minCoeff(), 0.0f);
  EXPECT_LE(gray.maxCoeff(), 1.0f);
}

TEST(ImageIo, BadFilesGiveOneLineErrorsNamingTheFile) {
  TemporaryFolder folder;
  std::cout << "messages:\n";
  ExpectReadError(folder.File("missing.png"), "no such file");
  ExpectReadError(folder.path(), "is a directory");
  ExpectReadError(folder.Write("empty.png", ""), "empty file");
  ExpectReadError(folder.Write("text.png", "hello, this is not a picture\n"),
                  "not a PNG or JPEG image");
  ExpectReadError(folder.Write("short.jpg", "\xFF"), "not a PNG or JPEG image");

  // Formats stb would decode but the contract excludes.
  ExpectReadError(folder.Write("image.bmp.png", "BM" + std::string(60, '\0')),
                  "not a PNG or JPEG image");

  const Image image = SmoothImage(64, 48, 3);
  WriteImage(image, folder.File("good.png"));
  WriteImage(image, folder.File("good.jpg"));
  const std::string png = Contents(folder.File("good.png"));
  const std::string jpeg = Contents(folder.File("good.jpg"));
  ExpectReadError(folder.Write("half.png", png.substr(0, png.size() / 2)), "truncated PNG");
  ExpectReadError(folder.Write("signature.png", png.substr(0, 8)), "truncated PNG");
  ExpectReadError(folder.Write("half.jpg", jpeg.substr(0, jpeg.size() / 2)), "truncated JPEG");
  ExpectReadError(folder.Write("nearly.jpg", jpeg.substr(0, jpeg.size() - 2)), "truncated JPEG");
  std::string text_mode = png;
  text_mode.erase(4, 1);  // "\r\n" became "\n"
  ExpectReadError(folder.Write("text_mode.png", text_mode), "corrupt PNG");

  // A structurally complete PNG whose image data is garbage.
  const std::string ihdr = BigEndian(40) + BigEndian(30) + std::string("\x08\x02\x00\x00\x00", 5);
  const std::string signature("\x89PNG\r\n\x1A\n", 8);
  ExpectReadError(folder.Write("garbage.png", signature + PngChunk("IHDR", ihdr) +
                                                  PngChunk("IDAT", "not zlib data at all") +
                                                  PngChunk("IEND", "")),
                  "corrupt PNG");
  // A header declaring a huge image is refused before anything is decoded.
  const std::string huge_ihdr =
      BigEndian(20000) + BigEndian(10) + std::string("\x08\x02\x00\x00\x00", 5);
  ExpectReadError(folder.Write("huge.png", signature + PngChunk("IHDR", huge_ihdr) +
                                               PngChunk("IDAT", "x") + PngChunk("IEND", "")),
                  "larger than 16384");
  // Data after the JPEG end-of-image marker (camera trailers) is fine.
  const Image trailer = ReadImage(folder.Write("trailer.jpg", jpeg + "TRAILER"));
  EXPECT_EQ(trailer.width, 64);
}

TEST(ImageIo, EveryTruncationIsAnErrorNeverACrash) {
  TemporaryFolder folder;
  const Image image = SmoothImage(50, 40, 4);
  WriteImage(image, folder.File("full.png"));
  WriteImage(image, folder.File("full.jpg"), 80);
  int errors = 0, cuts = 0;
  for (const std::string name : {"full.png", "full.jpg"}) {
    const std::string data = Contents(folder.File(name));
    for (size_t length = 0; length < data.size(); length += 1 + data.size() / 97) {
      const std::string path = folder.Write("cut_" + name, data.substr(0, length));
      ++cuts;
      try {
        ReadImage(path);
        ADD_FAILURE() << name << " cut to " << length << " of " << data.size() << " bytes read";
      } catch (const Error& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      }
    }
  }
  std::cout << errors << " of " << cuts << " truncated files refused\n";
  EXPECT_EQ(errors, cuts);
}

TEST(ImageIo, WriteRefusesBadExtensionsAndImages) {
  TemporaryFolder folder;
  const Image image = SmoothImage(8, 8, 3);
  EXPECT_FORMWORK_ERROR(WriteImage(image, folder.File("out.bmp")),
                        folder.File("out.bmp") + ": unsupported image extension '.bmp'");
  EXPECT_FORMWORK_ERROR(WriteImage(image, folder.File("out")), "'(none)'");
  EXPECT_FORMWORK_ERROR(WriteImage(image, folder.File("out.jpg"), 0), "JPEG quality 0");
  EXPECT_FORMWORK_ERROR(WriteImage(image, folder.File("out.jpg"), 101), "JPEG quality 101");
  Image broken = image;
  broken.pixels.pop_back();
  EXPECT_FORMWORK_ERROR(WriteImage(broken, folder.File("out.png")), "191 values");
  Image five = image;
  five.channels = 5;
  EXPECT_FORMWORK_ERROR(WriteImage(five, folder.File("out.png")), "5 channels");
  EXPECT_FORMWORK_ERROR(WriteImage(Image(), folder.File("out.png")), "0x0 pixels");
  Image huge;
  huge.width = 20000;
  huge.height = 1;
  huge.channels = 1;
  huge.pixels.resize(20000);
  EXPECT_FORMWORK_ERROR(WriteImage(huge, folder.File("out.png")), "larger than 16384");
  EXPECT_FORMWORK_ERROR(WriteImage(image, folder.File("no/such/folder/out.png")),
                        "does not exist");
  EXPECT_EQ(FilesIn(folder.path()), 0);
}

TEST(ImageIo, WriteNeverLeavesAPartialFile) {
  TemporaryFolder folder;
  const Image first = SmoothImage(30, 20, 3);
  const std::string path = folder.File("photo.png");
  WriteImage(first, path);
  const std::string before = Contents(path);

  // A failure after the checks leaves the old file as it was, and nothing else.
  Image broken = SmoothImage(30, 20, 3);
  broken.height = 21;
  EXPECT_THROW(WriteImage(broken, path), Error);
  EXPECT_EQ(Contents(path), before);
  // The rename fails when the target is a non-empty folder: the temporary is removed.
  const std::string occupied = folder.File("occupied.png");
  fs::create_directories(occupied + "/inside");
  EXPECT_FORMWORK_ERROR(WriteImage(first, occupied), occupied + ": cannot move");
  EXPECT_EQ(FilesIn(folder.path()), 2);

  // Replacing works and again leaves one file per target.
  const Image second = SmoothImage(31, 20, 1);
  WriteImage(second, path);
  EXPECT_EQ(ReadImage(path).pixels, second.pixels);
  EXPECT_EQ(FilesIn(folder.path()), 2);
}

TEST(ImageIo, ToGrayUsesRec601Weights) {
  Image image;
  image.width = 3;
  image.height = 1;
  image.channels = 4;
  image.pixels = {255, 0, 0, 7, 0, 255, 0, 7, 0, 0, 255, 7};
  const Eigen::MatrixXf gray = ToGray(image);
  ASSERT_EQ(gray.rows(), 1);
  ASSERT_EQ(gray.cols(), 3);
  EXPECT_NEAR(gray(0, 0), 0.299f, 1e-6);
  EXPECT_NEAR(gray(0, 1), 0.587f, 1e-6);
  EXPECT_NEAR(gray(0, 2), 0.114f, 1e-6);
  Image two = SmoothImage(4, 3, 2);
  EXPECT_NEAR(ToGray(two)(2, 1), two.at(1, 2, 0) / 255.0f, 1e-6);
}

TEST(ImageIo, SampleBilinearAtCentresBetweenAndOutside) {
  Image image;
  image.width = 2;
  image.height = 2;
  image.channels = 2;
  image.pixels = {0, 10, 100, 20, 200, 30, 40, 40};  // (x, y): (0,0) (1,0) (0,1) (1,1)
  EXPECT_FLOAT_EQ(SampleBilinear(image, 0.5, 0.5)[0], 0);
  EXPECT_FLOAT_EQ(SampleBilinear(image, 1.5, 0.5)[0], 100);
  EXPECT_FLOAT_EQ(SampleBilinear(image, 0.5, 1.5)[0], 200);
  EXPECT_FLOAT_EQ(SampleBilinear(image, 1.0, 0.5)[0], 50);
  EXPECT_FLOAT_EQ(SampleBilinear(image, 1.0, 1.0)[0], (0 + 100 + 200 + 40) / 4.0f);
  EXPECT_FLOAT_EQ(SampleBilinear(image, 1.0, 1.0)[1], (10 + 20 + 30 + 40) / 4.0f);
  EXPECT_FLOAT_EQ(SampleBilinear(image, -5, 0.5)[0], 0);     // clamped left
  EXPECT_FLOAT_EQ(SampleBilinear(image, 9, 9)[0], 40);       // clamped bottom right
  EXPECT_FLOAT_EQ(SampleBilinear(image, 1.75, -3)[0], 100);  // clamped top
  EXPECT_EQ(SampleBilinear(image, NAN, NAN).size(), 2);
  EXPECT_FORMWORK_ERROR(SampleBilinear(Image(), 0, 0), "empty");
}

}  // namespace
}  // namespace formwork
