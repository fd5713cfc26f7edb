// SPDX-License-Identifier: MIT
// Internal to formwork_render: writing an offscreen VTK window as a PNG, atomically, for every
// plot of the library.
#pragma once

#include <string>

class vtkRenderWindow;

namespace formwork::render {

/// Throws formwork::Error naming `path` if its folder does not exist (checked before any
/// rendering work, so a bad path fails fast).
void RequireWritableTarget(const std::string& path);

/// Renders `window` and writes its frame as an RGB PNG to a temporary file next to `path`,
/// renamed into place at the end so `path` is never half-written. Throws formwork::Error.
void WriteWindowPng(vtkRenderWindow* window, const std::string& path);

}  // namespace formwork::render
