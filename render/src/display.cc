// SPDX-License-Identifier: MIT
// The display check every render starts with, and the connection renders hand to VTK. Kept in
// its own file because Xlib.h defines macros (Status, None, Bool) that break Eigen and OpenMesh
// headers.
#include "display_connection.h"
#include "formwork/render/curvature_plots.h"

#include <cstdlib>
#include <mutex>
#include <string>

#include "formwork/error.h"
// Last: its macros must not reach any other header.
#include <X11/Xlib.h>

namespace formwork::render {

void* SharedDisplayConnection(const std::string& where) {
  static const char* const kHint =
      "; run under xvfb-run -a -s '-screen 0 1280x800x24' (Debian's VTK renders through X11 only)";
  static std::mutex mutex;
  static Display* shared = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (shared != nullptr) return shared;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw Error(where, std::string("cannot render: no X display (DISPLAY is unset)") + kHint);
  }
  // VTK's X11 window aborts the process when the server cannot be reached; asking Xlib first
  // turns that into an error message.
  shared = XOpenDisplay(nullptr);
  if (shared == nullptr) {
    throw Error(where, std::string("cannot render: cannot open the X display '") + display + "'" +
                           kHint);
  }
  return shared;
}

void RequireDisplay(const std::string& where) { SharedDisplayConnection(where); }

}  // namespace formwork::render
