// SPDX-License-Identifier: MIT
// PNG encoding with libpng. stb's encoder, used before, took 0.19 s for a 1000 x 691 RGBA
// render (its deflate is slow at every level); libpng with zlib level 2 and the Paeth filter
// takes 0.05 s and writes a file a fifth smaller (757 KB against 964 KB for that render).
#include "png_encoder.h"

#include <png.h>

#include <csetjmp>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {
namespace {

// zlib's fast levels lose little on photos once each row is Paeth-filtered (level 6: 671 KB in
// 0.21 s; level 2: 757 KB in 0.05 s; level 1 with the Sub filter: 914 KB in 0.03 s).
constexpr int kZlibLevel = 2;

void AppendBytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), size);
}

void Flush(png_structp) {}

// libpng reports errors by longjmp to the setjmp in EncodePng; the message is kept here.
struct ErrorState {
  std::string message;
};

void OnError(png_structp png, png_const_charp message) {
  static_cast<ErrorState*>(png_get_error_ptr(png))->message = message;
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}

int ColourType(int channels) {
  switch (channels) {
    case 1: return PNG_COLOR_TYPE_GRAY;
    case 2: return PNG_COLOR_TYPE_GRAY_ALPHA;
    case 3: return PNG_COLOR_TYPE_RGB;
    default: return PNG_COLOR_TYPE_RGB_ALPHA;
  }
}

}  // namespace

std::string EncodePng(const Image& image, const std::string& where) {
  std::string encoded;
  ErrorState error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnError, OnWarning);
  if (png == nullptr) throw Error(where, "encoding the PNG failed: libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(where, "encoding the PNG failed: libpng could not start");
  }
  // Nothing with a destructor is created between setjmp and the last libpng call.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(where, fmt::format("encoding the PNG failed: {}", error.message));
  }
  png_set_write_fn(png, &encoded, AppendBytes, Flush);
  png_set_compression_level(png, kZlibLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               ColourType(image.channels), PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(image.width) * image.channels;
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(&image.pixels[static_cast<size_t>(y) * stride]));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return encoded;
}

}  // namespace formwork
