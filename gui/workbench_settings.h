// SPDX-License-Identifier: MIT
// Where formwork-gui remembers things between runs (window layout, view options, recent
// files): QSettings under the organization "Formwork" and application "formwork-gui" (set in
// main), or, when the environment variable FORMWORK_GUI_SETTINGS_DIR names a folder, an INI
// file "formwork-gui.ini" in it. Tests set the variable to a temporary folder so they never
// read or change the user's settings.
#pragma once

#include <memory>

#include <QSettings>
#include <QStringList>

namespace formwork_gui {

/// The environment variable that redirects the settings (see above).
inline constexpr char kSettingsDirVariable[] = "FORMWORK_GUI_SETTINGS_DIR";

/// A new QSettings on the store described above. Each call opens the same store.
std::unique_ptr<QSettings> OpenWorkbenchSettings();

/// The recent files list, most recent first, at most kMaxRecentFiles entries.
inline constexpr int kMaxRecentFiles = 10;
QStringList RecentFiles();
/// Puts `path` (made absolute) at the front of the recent files, removing an older entry for
/// the same file and the entries beyond kMaxRecentFiles; returns the new list.
QStringList AddRecentFile(const QString& path);
/// Removes `path` from the recent files (e.g. after it failed to open); returns the new list.
QStringList RemoveRecentFile(const QString& path);

}  // namespace formwork_gui
