// SPDX-License-Identifier: MIT
// The main() of the workbench's QTest programs: gtest first (it takes its flags out of argv),
// then the settings of this run only (a temporary folder, never the user's settings), VTK's
// OpenGL surface format (it must be the default before the QApplication exists), and the
// application.
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QMetaType>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>

#include "workbench_settings.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  QTemporaryDir settings;
  if (!settings.isValid()) return 1;
  qputenv(formwork_gui::kSettingsDirVariable, settings.path().toLocal8Bit());
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  // QSignalSpy stores the paint strokes' vertex lists.
  qRegisterMetaType<std::vector<int>>("std::vector<int>");
  return RUN_ALL_TESTS();
}
