// SPDX-License-Identifier: MIT
// The command line of formwork-gui:
// `formwork-gui [FILE] [--screenshot PNG] [--size WxH] [--map NAME]`.
// Parsed before any QApplication exists, so that --help, --version and usage errors work
// without a display.
#pragma once

#include <QSize>
#include <QString>

namespace formwork_gui {

/// What the user asked for.
struct GuiOptions {
  QString mesh_path;        ///< mesh to show at start; empty for none
  QString screenshot_path;  ///< non-empty: render once, save a PNG there and exit
  QSize view_size{1024, 768};  ///< size of the 3D view (and of the screenshot) in pixels
  QString map;              ///< scalar map to show (WorkbenchMaps id); empty for none
};

/// The outcome of parsing: either options to run with, or a text to print and an exit code.
struct CommandLine {
  GuiOptions options;
  bool exit_now = false;  ///< true for --help, --version and usage errors
  int exit_code = 0;      ///< 0 for --help/--version, 2 for usage errors
  QString message;        ///< printed to stdout (exit code 0) or stderr (otherwise)
};

/// Parses `argv` (Qt's own options such as -platform are not accepted; use QT_QPA_PLATFORM).
/// Usage errors give one line "formwork-gui: <problem> (see --help)".
CommandLine ParseCommandLine(int argc, char** argv);

/// Parses "WxH" (e.g. "800x600") into a size of at least 16x16 and at most 8192x8192.
/// Returns an invalid QSize for anything else.
QSize ParseViewSize(const QString& text);

}  // namespace formwork_gui
