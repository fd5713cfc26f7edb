// SPDX-License-Identifier: MIT
// Internal to formwork_engine: PNG encoding for WriteImage, with libpng.
#pragma once

#include <string>

#include "formwork/image.h"

namespace formwork {

/// The PNG file of `image` (8 bits per channel; 1 to 4 channels: gray, gray + alpha, RGB,
/// RGBA), as bytes. `where` names the destination in errors. Throws formwork::Error if libpng
/// fails. Requires a valid image (non-empty, pixels.size() == width * height * channels).
std::string EncodePng(const Image& image, const std::string& where);

}  // namespace formwork
