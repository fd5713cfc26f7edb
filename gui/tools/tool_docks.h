// SPDX-License-Identifier: MIT
// The constraint and painting docks installed in a main window as one unit: created beside
// the view, told about each mesh shown, and saved into and restored from a session. The main
// window needs three calls (constructor, mesh shown, session saved or opened).
#pragma once

#include <string>

#include <QObject>

#include "formwork/mesh.h"
#include "formwork/plugin_registry.h"
#include "formwork/session.h"

class QMainWindow;
class QUndoStack;

namespace formwork_gui {

class ConstraintDock;
class MeshView;
class PaintDock;

class ToolDocks : public QObject {
  Q_OBJECT

 public:
  /// Adds the Constraints and Paint weights docks to `window` (right side) and their tool
  /// actions to a "Tools" toolbar. Paint strokes go to `undo` (may be nullptr). The registry
  /// supplies the energy blocks of the solves.
  ToolDocks(QMainWindow& window, MeshView& view, QUndoStack* undo, const formwork::PluginRegistry& registry);

  /// A new input mesh is on screen: constraints, result and painted weights start afresh.
  void SetMesh(const formwork::Mesh& mesh);
  /// Writes the setup, the result and the painted field into a mesh session.
  void StoreIn(formwork::Session& session) const;
  /// Restores the painted field of a session opened on the mesh given to SetMesh; throws
  /// formwork::Error naming `where` if it does not fit.
  void LoadFrom(const formwork::Session& session, const std::string& where);

  ConstraintDock& constraints() { return *constraints_; }
  PaintDock& paint() { return *paint_; }

 private:
  ConstraintDock* constraints_ = nullptr;
  PaintDock* paint_ = nullptr;
};

}  // namespace formwork_gui
