// SPDX-License-Identifier: MIT
// Saving what the 3D view shows as a PNG file, for `formwork-gui --screenshot FILE`.
#pragma once

#include <QString>

namespace formwork_gui {

class MeshView;

/// Waits (up to a few seconds) until the view's window is on screen, renders the view and
/// writes the frame as an opaque RGB PNG of the view's size to `path`: into a temporary file
/// next to it, renamed over `path` at the end, so `path` is never left half-written.
/// Throws formwork::Error ("<path>: <problem>") if the window never appears, the frame cannot
/// be read back, or the file cannot be written.
void SaveScreenshot(MeshView& view, const QString& path);

}  // namespace formwork_gui
