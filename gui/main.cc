// SPDX-License-Identifier: MIT
// Entry point of formwork-gui. The order matters: the command line and the mesh are handled
// before QApplication exists, so that --help, usage errors and unreadable meshes give a
// one-line message and an exit code even without a display; the default OpenGL surface format
// must be set before QApplication, or QVTKOpenGLNativeWidget gets a context VTK cannot use.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

#include <QApplication>
#include <QMessageBox>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include "command_line.h"
#include "formwork/version.h"
#include "main_window.h"
#include "mesh_view.h"
#include "open_file.h"
#include "screenshot.h"
#include "workbench_document.h"

namespace {

// Messages go to a terminal or a CI log as one line each, whatever the exception carried.
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void PrintError(const std::string& message) {
  std::cerr << "formwork-gui: " << OneLine(message) << std::endl;
}

// Qt's xcb platform aborts when it cannot reach an X server, so the common case (no DISPLAY
// at all, e.g. a CI job without xvfb-run) is caught here with a message instead.
// QT_QPA_PLATFORM=offscreen is refused because VTK's OpenGL output is black with it.
bool CheckDisplay() {
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  const std::string platform_name = platform != nullptr ? platform : "";
  if (platform_name.rfind("offscreen", 0) == 0) {
    PrintError("QT_QPA_PLATFORM=offscreen cannot render VTK; run under "
               "xvfb-run -a -s '-screen 0 1280x800x24' instead");
    return false;
  }
  const bool wayland = platform_name.rfind("wayland", 0) == 0;
  if (platform_name.empty() || platform_name.rfind("xcb", 0) == 0) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') {
      PrintError("no display: DISPLAY is not set (for a headless screenshot run under "
                 "xvfb-run -a -s '-screen 0 1280x800x24')");
      return false;
    }
  } else if (wayland && std::getenv("WAYLAND_DISPLAY") == nullptr) {
    PrintError("no display: WAYLAND_DISPLAY is not set");
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication::setApplicationName(QStringLiteral("formwork-gui"));
  QCoreApplication::setOrganizationName(QStringLiteral("Formwork"));
  QCoreApplication::setApplicationVersion(QStringLiteral(FORMWORK_VERSION_STRING));

  const formwork_gui::CommandLine command_line = formwork_gui::ParseCommandLine(argc, argv);
  if (command_line.exit_now) {
    const std::string message = command_line.message.toStdString();
    if (command_line.exit_code == 0) {
      std::fputs(message.c_str(), stdout);
    } else {
      std::cerr << message << std::endl;
    }
    return command_line.exit_code;
  }
  const formwork_gui::GuiOptions& options = command_line.options;
  const bool screenshot = !options.screenshot_path.isEmpty();

  std::optional<formwork_gui::WorkbenchFile> file;
  std::string load_error;
  if (!options.mesh_path.isEmpty()) {
    try {
      file = formwork_gui::ReadWorkbenchFile(options.mesh_path.toStdString());
    } catch (const std::exception& error) {
      load_error = OneLine(error.what());
    }
  }
  if (!load_error.empty()) {
    PrintError(load_error);
    // Scripted use stops here; an interactive session opens anyway and shows the error.
    if (screenshot) return 1;
  }
  if (!CheckDisplay()) return 1;

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);

  // A screenshot shows what the command line asks for, whatever the user's saved settings.
  formwork_gui::MainWindow window(nullptr, /*use_settings=*/!screenshot);
  if (file) {
    try {
      window.document()->Reset(std::move(file->session), std::move(file->mesh),
                               QString::fromStdString(file->session_path), std::move(file->image_solve_positions));
    } catch (const std::exception& error) {
      PrintError(error.what());
      return 1;
    }
    if (!options.map.isEmpty() && !window.ShowMap(options.map)) {
      PrintError("--map " + options.map.toStdString() + ": not available for " +
                 options.mesh_path.toStdString());
      return 1;
    }
  }
  window.ResizeViewTo(options.view_size, /*fixed=*/screenshot);
  window.show();

  if (screenshot) {
    try {
      formwork_gui::SaveScreenshot(*window.view(), options.screenshot_path);
    } catch (const std::exception& error) {
      PrintError(error.what());
      return 1;
    }
    return 0;
  }

  if (!load_error.empty()) {
    // After exec() starts, so the box is centred on a window that is already on screen.
    QTimer::singleShot(0, &window, [&window, load_error] {
      QMessageBox::critical(&window, QObject::tr("Cannot open mesh"),
                            QString::fromStdString(load_error));
    });
  }
  return app.exec();
}
