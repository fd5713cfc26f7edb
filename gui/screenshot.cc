// SPDX-License-Identifier: MIT
// Screenshots through QOpenGLWidget::grabFramebuffer: it renders the widget (and so VTK) into
// its framebuffer object and reads it back, which works the same on a real display and under
// Xvfb. QSaveFile gives the temporary-file-and-rename write.
#include "screenshot.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QSaveFile>
#include <QThread>
#include <QWidget>
#include <QWindow>

#include "formwork/error.h"
#include "mesh_view.h"

namespace formwork_gui {
namespace {

// Mapping a window takes milliseconds, even on a loaded CI machine under Xvfb; this only
// bounds the wait when something is wrong with the display.
constexpr qint64 kExposeTimeoutMs = 10000;

bool WaitUntilExposed(QWidget& widget) {
  QElapsedTimer timer;
  timer.start();
  for (;;) {
    QCoreApplication::processEvents();
    const QWindow* window = widget.window()->windowHandle();
    if (window != nullptr && window->isExposed()) return true;
    if (timer.elapsed() > kExposeTimeoutMs) return false;
    QThread::msleep(5);
  }
}

}  // namespace

void SaveScreenshot(MeshView& view, const QString& path) {
  const std::string where = path.toStdString();
  if (!WaitUntilExposed(view)) {
    throw formwork::Error(where, "the window was not shown on the display within 10 s");
  }
  // Pending resize and layout events must be handled before the frame is grabbed, or the
  // first frame can still have the pre-layout size.
  QCoreApplication::processEvents();
  const QImage frame = view.grabFramebuffer();
  if (frame.isNull()) {
    throw formwork::Error(where, "could not read back the rendered frame (no OpenGL context)");
  }
  // The framebuffer comes back as ARGB; the view is opaque, and an RGB PNG is what image
  // viewers and the smoke test's checker expect.
  const QImage image = frame.convertToFormat(QImage::Format_RGB888);

  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    throw formwork::Error(where, "cannot write: " + file.errorString().toStdString());
  }
  if (!image.save(&file, "PNG")) {
    file.cancelWriting();
    throw formwork::Error(where, "cannot encode the PNG: " + file.errorString().toStdString());
  }
  if (!file.commit()) {
    throw formwork::Error(where, "cannot write: " + file.errorString().toStdString());
  }
}

}  // namespace formwork_gui
