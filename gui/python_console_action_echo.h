// SPDX-License-Identifier: MIT
// The main window's actions echoed as the formwork.gui lines that do the same (issue item 7):
// opening a file, saving, choosing a map, undo and redo, and a brush stroke. Run in the
// console, each echoed line leaves the document as the action did. View > Echo GUI actions in
// console turns it off.
#pragma once

#include <QString>

namespace formwork_gui {

class MainWindow;

/// Connects `window`'s actions to EchoCommand and adds the checkable View menu action
/// (object name "echo_actions_action", on). Echoed lines:
///   formwork.gui.open("<path>")                    a file opened (the session file if it has one)
///   formwork.gui.save("<path>")                    the session saved
///   formwork.gui.show_map("<id>")                  a map chosen in the map chooser ("" = none)
///   formwork.gui.undo() / formwork.gui.redo()      Edit > Undo / Redo
///   formwork.gui.set_field_values("adaptive_weights", {v: value, ...})
///                                                  a brush stroke: the values it left on the
///                                                  vertices it changed
void InstallActionEcho(MainWindow& window);

}  // namespace formwork_gui
