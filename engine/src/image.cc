// SPDX-License-Identifier: MIT
// PNG and JPEG reading and writing through stb (Debian's libstb holds the implementations), with
// the checks stb does not make: the file really is a PNG or JPEG, it is complete (stb's JPEG
// decoder silently fills a truncated file with gray), and its size is bounded before decoding.
#include "formwork/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "png_encoder.h"

namespace formwork {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxImageSide = 1 << 14;

enum class ImageFileType { kPng, kJpeg };

std::string ReadWholeFile(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw Error(path, "no such file");
  if (fs::is_directory(path, error)) throw Error(path, "is a directory, not an image file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path, "cannot open the file for reading");
  std::ostringstream contents;
  contents << stream.rdbuf();
  if (stream.bad()) throw Error(path, "reading the file failed");
  return contents.str();
}

std::string Lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

const unsigned char* Bytes(const std::string& data) {
  return reinterpret_cast<const unsigned char*>(data.data());
}

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// Walks the chunk list up to IEND. stb stops with an error on most truncations too, but its
// messages ("outofdata") do not say where; this one does.
void CheckPngStructure(const std::string& path, const std::string& data) {
  const unsigned char* bytes = Bytes(data);
  size_t at = 8;  // after the signature
  while (true) {
    if (at + 8 > data.size()) {
      throw Error(path, fmt::format("truncated PNG: the file ends after {} bytes, before the IEND "
                                    "chunk",
                                    data.size()));
    }
    const std::uint64_t length = BigEndian32(bytes + at);
    const std::string type(data.data() + at + 4, 4);
    if (at + 12 + length > data.size()) {
      throw Error(path, fmt::format("truncated PNG: the file ends inside chunk {} ({} bytes)",
                                    type, data.size()));
    }
    at += 12 + length;
    if (type == "IEND") return;
  }
}

// Walks the JPEG markers: segments are skipped by their length, entropy-coded data after each SOS
// is scanned for the next marker. A file that ends before EOI is truncated; data after EOI
// (camera trailers) is allowed. Thumbnails inside APP1 (EXIF) are skipped with their segment.
void CheckJpegStructure(const std::string& path, const std::string& data) {
  const unsigned char* bytes = Bytes(data);
  const size_t size = data.size();
  auto truncated = [&](const char* where) {
    return Error(path, fmt::format("truncated JPEG: the file ends {} after {} bytes, before the "
                                   "end-of-image marker",
                                   where, size));
  };
  size_t at = 2;  // after SOI
  bool in_scan = false;
  while (true) {
    if (in_scan) {
      // Entropy-coded data: 0xFF 0x00 is a stuffed byte, 0xFF 0xD0..0xD7 a restart marker.
      while (true) {
        const void* found = std::memchr(bytes + at, 0xFF, size - at);
        if (found == nullptr) throw truncated("inside the image data");
        at = static_cast<const unsigned char*>(found) - bytes;
        if (at + 1 >= size) throw truncated("inside the image data");
        const unsigned char next = bytes[at + 1];
        if (next == 0x00 || (next >= 0xD0 && next <= 0xD7) || next == 0xFF) {
          at += next == 0xFF ? 1 : 2;
          continue;
        }
        break;
      }
      in_scan = false;
    }
    // Markers may be preceded by any number of 0xFF fill bytes.
    while (at < size && bytes[at] == 0xFF && at + 1 < size && bytes[at + 1] == 0xFF) ++at;
    if (at < size && bytes[at] != 0xFF) {
      // Stray bytes before a marker: decoders (libjpeg, stb) skip them with a warning.
      const void* found = std::memchr(bytes + at, 0xFF, size - at);
      at = found == nullptr ? size : static_cast<const unsigned char*>(found) - bytes;
    }
    if (at + 2 > size) throw truncated("between segments");
    const unsigned char marker = bytes[at + 1];
    at += 2;
    if (marker == 0xD9) return;                                         // EOI
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (at + 2 > size) throw truncated("inside a segment header");
    const size_t length = (size_t{bytes[at]} << 8) | bytes[at + 1];
    if (length < 2) throw Error(path, fmt::format("corrupt JPEG: segment length {} at byte {}",
                                                  length, at));
    if (at + length > size) throw truncated("inside a segment");
    at += length;
    if (marker == 0xDA) in_scan = true;  // SOS: image data follows
  }
}

ImageFileType DetectType(const std::string& path, const std::string& data) {
  static const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (data.size() >= 8 && std::memcmp(data.data(), kPngSignature, 8) == 0) {
    return ImageFileType::kPng;
  }
  if (data.size() >= 3 && std::memcmp(data.data(), "\xFF\xD8\xFF", 3) == 0) {
    return ImageFileType::kJpeg;
  }
  if (data.size() >= 4 && std::memcmp(data.data(), "\x89PNG", 4) == 0) {
    throw Error(path, "corrupt PNG: damaged signature (was the file transferred as text?)");
  }
  throw Error(path, "not a PNG or JPEG image");
}

std::string StbFailure() {
  const char* reason = stbi_failure_reason();
  return reason != nullptr ? reason : "unknown error";
}

void AppendBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}

void CheckImage(const Image& image, const std::string& path) {
  if (image.width < 1 || image.height < 1) {
    throw Error(path, fmt::format("cannot write an image of {}x{} pixels", image.width,
                                  image.height));
  }
  if (image.width > kMaxImageSide || image.height > kMaxImageSide) {
    throw Error(path, fmt::format("the image is {}x{} pixels, larger than {} on a side",
                                  image.width, image.height, kMaxImageSide));
  }
  if (image.channels < 1 || image.channels > 4) {
    throw Error(path, fmt::format("cannot write an image with {} channels (1 to 4)",
                                  image.channels));
  }
  const size_t expected = static_cast<size_t>(image.width) * image.height * image.channels;
  if (image.pixels.size() != expected) {
    throw Error(path, fmt::format("the image has {} values, {}x{}x{} needs {}",
                                  image.pixels.size(), image.width, image.height, image.channels,
                                  expected));
  }
}

}  // namespace

Image ReadImage(const std::string& path) {
  const std::string data = ReadWholeFile(path);
  if (data.empty()) throw Error(path, "empty file, not an image");
  if (data.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw Error(path, fmt::format("the file has {} bytes, too large to decode", data.size()));
  }
  const ImageFileType type = DetectType(path, data);
  const char* kind = type == ImageFileType::kPng ? "PNG" : "JPEG";
  if (type == ImageFileType::kPng) {
    CheckPngStructure(path, data);
  } else {
    CheckJpegStructure(path, data);
  }
  const int size = static_cast<int>(data.size());
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(Bytes(data), size, &width, &height, &channels)) {
    throw Error(path, fmt::format("corrupt {}: {}", kind, StbFailure()));
  }
  if (width < 1 || height < 1) {
    throw Error(path, fmt::format("corrupt {}: it declares {}x{} pixels", kind, width, height));
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    throw Error(path, fmt::format("the image is {}x{} pixels, larger than {} on a side", width,
                                  height, kMaxImageSide));
  }
  std::unique_ptr<stbi_uc, void (*)(void*)> decoded(
      stbi_load_from_memory(Bytes(data), size, &width, &height, &channels, 0), stbi_image_free);
  if (decoded == nullptr) throw Error(path, fmt::format("corrupt {}: {}", kind, StbFailure()));
  if (channels < 1 || channels > 4) {
    throw Error(path, fmt::format("unsupported {}: {} channels", kind, channels));
  }
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.assign(decoded.get(),
                      decoded.get() + static_cast<size_t>(width) * height * channels);
  return image;
}

void WriteImage(const Image& image, const std::string& path, int jpeg_quality) {
  const std::string extension = Lowercase(fs::path(path).extension().string());
  const bool png = extension == ".png";
  if (!png && extension != ".jpg" && extension != ".jpeg") {
    throw Error(path, fmt::format("unsupported image extension '{}' (expected .png, .jpg or .jpeg)",
                                  extension.empty() ? "(none)" : extension));
  }
  if (!png && (jpeg_quality < 1 || jpeg_quality > 100)) {
    throw Error(path, fmt::format("JPEG quality {} is outside [1, 100]", jpeg_quality));
  }
  CheckImage(image, path);

  // Encode in memory first: a failed encoding never touches the file system.
  std::string encoded;
  int ok = 0;
  if (png) {
    encoded = EncodePng(image, path);
    ok = 1;
  } else if (image.channels == 2 || image.channels == 4) {
    // JPEG has no alpha: drop it here rather than rely on the encoder's reading of the layout.
    const int colour = image.channels - 1;
    std::vector<std::uint8_t> opaque(static_cast<size_t>(image.width) * image.height * colour);
    for (size_t p = 0, n = static_cast<size_t>(image.width) * image.height; p < n; ++p) {
      std::copy_n(&image.pixels[p * image.channels], colour, &opaque[p * colour]);
    }
    ok = stbi_write_jpg_to_func(AppendBytes, &encoded, image.width, image.height, colour,
                                opaque.data(), jpeg_quality);
  } else {
    ok = stbi_write_jpg_to_func(AppendBytes, &encoded, image.width, image.height, image.channels,
                                image.pixels.data(), jpeg_quality);
  }
  if (!ok || encoded.empty()) {
    throw Error(path, fmt::format("encoding the {} failed", png ? "PNG" : "JPEG"));
  }
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw Error(path, "cannot create the file");
    stream.write(encoded.data(), static_cast<std::streamsize>(encoded.size()));
    stream.close();
    if (!stream) throw Error(path, "writing the file failed (disk full?)");
  });
}

Eigen::MatrixXf ToGray(const Image& image) {
  Eigen::MatrixXf gray(image.height, image.width);
  if (image.empty()) return gray;
  const int c = image.channels;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.pixels[(static_cast<size_t>(y) * image.width + x) * c];
      const float value =
          c >= 3 ? 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2] : static_cast<float>(p[0]);
      gray(y, x) = value / 255.0f;
    }
  }
  return gray;
}

Eigen::VectorXf SampleBilinear(const Image& image, double x, double y) {
  if (image.empty() || image.width < 1 || image.height < 1 || image.channels < 1) {
    throw Error("SampleBilinear", "the image is empty");
  }
  // Pixel centres sit at half-integers; `!(u > 0)` also sends NaN to the border.
  double u = x - 0.5, v = y - 0.5;
  u = !(u > 0) ? 0 : std::min(u, image.width - 1.0);
  v = !(v > 0) ? 0 : std::min(v, image.height - 1.0);
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const float tx = static_cast<float>(u - x0), ty = static_cast<float>(v - y0);
  Eigen::VectorXf result(image.channels);
  for (int c = 0; c < image.channels; ++c) {
    const float top = (1 - tx) * image.at(x0, y0, c) + tx * image.at(x1, y0, c);
    const float bottom = (1 - tx) * image.at(x0, y1, c) + tx * image.at(x1, y1, c);
    result[c] = (1 - ty) * top + ty * bottom;
  }
  return result;
}

}  // namespace formwork
