// SPDX-License-Identifier: MIT
// Internal to formwork_render: the X display connection every render hands to VTK, so VTK never
// opens a connection of its own (its X11 window aborts the process when that fails). No X11
// header here: Xlib's macros break Eigen and OpenMesh.
#pragma once

#include <string>

namespace formwork::render {

/// The Xlib Display* (as void*, for vtkRenderWindow::SetDisplayId) of DISPLAY, opened on the
/// first call and kept open until the process ends: an X server resets when its last client
/// disconnects, and a connection opened during that reset fails (seen under xvfb-run when a
/// render closed its connection just before the next one opened). Throws formwork::Error
/// naming `where` with the xvfb-run hint if DISPLAY is unset or the server cannot be reached.
void* SharedDisplayConnection(const std::string& where);

}  // namespace formwork::render
