// SPDX-License-Identifier: MIT
// The display check every render starts with, and the connection renders hand to VTK. Kept in
// its own file because Xlib.h defines macros (Status, None, Bool) that break Eigen and OpenMesh
// headers.
#include "display_connection.h"
#include "formwork/render/curvature_plots.h"

#include <cstdlib>
#include <string>

#include "formwork/error.h"
// Last: its macros must not reach any other header.
#include <X11/Xlib.h>

namespace formwork::render {

namespace {

constexpr const char* kHint =
    "; run under xvfb-run -a -s '-screen 0 1280x800x24' (Debian's VTK renders through X11 only)";

Display* OpenDisplayOrThrow(const std::string& where) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw Error(where, std::string("cannot render: no X display (DISPLAY is unset)") + kHint);
  }
  // VTK's X11 window aborts the process when the server cannot be reached; asking Xlib first
  // turns that into an error message.
  Display* connection = XOpenDisplay(nullptr);
  if (connection == nullptr) {
    throw Error(where, std::string("cannot render: cannot open the X display '") + display + "'" +
                           kHint);
  }
  return connection;
}

}  // namespace

void RequireDisplay(const std::string& where) { XCloseDisplay(OpenDisplayOrThrow(where)); }

DisplayConnection::DisplayConnection(const std::string& where)
    : display_(OpenDisplayOrThrow(where)) {}

DisplayConnection::~DisplayConnection() {
  if (display_ != nullptr) XCloseDisplay(static_cast<Display*>(display_));
}

}  // namespace formwork::render
