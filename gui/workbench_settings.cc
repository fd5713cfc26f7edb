// SPDX-License-Identifier: MIT
#include "workbench_settings.h"

#include <QDir>
#include <QFileInfo>

namespace formwork_gui {
namespace {

const char kRecentFilesKey[] = "files/recent";

QString Canonical(const QString& path) { return QDir::cleanPath(QFileInfo(path).absoluteFilePath()); }

}  // namespace

std::unique_ptr<QSettings> OpenWorkbenchSettings() {
  const QByteArray folder = qgetenv(kSettingsDirVariable);
  if (!folder.isEmpty()) {
    return std::make_unique<QSettings>(
        QDir(QString::fromLocal8Bit(folder)).filePath(QStringLiteral("formwork-gui.ini")),
        QSettings::IniFormat);
  }
  return std::make_unique<QSettings>();
}

QStringList RecentFiles() {
  QStringList files = OpenWorkbenchSettings()->value(kRecentFilesKey).toStringList();
  while (files.size() > kMaxRecentFiles) files.removeLast();
  return files;
}

QStringList AddRecentFile(const QString& path) {
  const QString file = Canonical(path);
  QStringList files = RecentFiles();
  files.removeAll(file);
  files.prepend(file);
  while (files.size() > kMaxRecentFiles) files.removeLast();
  OpenWorkbenchSettings()->setValue(kRecentFilesKey, files);
  return files;
}

QStringList RemoveRecentFile(const QString& path) {
  QStringList files = RecentFiles();
  files.removeAll(Canonical(path));
  files.removeAll(path);
  OpenWorkbenchSettings()->setValue(kRecentFilesKey, files);
  return files;
}

}  // namespace formwork_gui
