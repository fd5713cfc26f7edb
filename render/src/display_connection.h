// SPDX-License-Identifier: MIT
// Internal to formwork_render: one X display connection that a render opens, hands to VTK and
// closes, so VTK never opens a connection of its own (its X11 window aborts the process when
// that fails, e.g. when a concurrent xvfb-run's server goes away between the check and the
// render). No X11 header here: Xlib's macros break Eigen and OpenMesh.
#pragma once

#include <string>

namespace formwork::render {

class DisplayConnection {
 public:
  /// Opens the display named by DISPLAY; throws formwork::Error naming `where` with the
  /// xvfb-run hint if DISPLAY is unset or the server cannot be reached.
  explicit DisplayConnection(const std::string& where);
  ~DisplayConnection();
  DisplayConnection(const DisplayConnection&) = delete;
  DisplayConnection& operator=(const DisplayConnection&) = delete;
  /// The Xlib Display*, for vtkRenderWindow::SetDisplayId.
  void* id() const { return display_; }

 private:
  void* display_ = nullptr;
};

}  // namespace formwork::render
