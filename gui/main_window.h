// SPDX-License-Identifier: MIT
// The main window of the workbench: the 3D view as central widget around one
// WorkbenchDocument; File (open, save, save as, recent files, export mesh), Edit (undo, redo),
// View (camera, shading, wireframe, reflection lines, maps, panels) menus; a toolbar with the
// map chooser; docks for the map range and the histogram; a status bar with the mesh's counts.
//
// Adding a panel: AddDock(object_name, title, widget) docks `widget` (right side by default),
// adds its show/hide toggle to View > Panels, and restores its saved place and visibility.
// Menus for tools: menu(MenuId) gives the File, Edit, View or Tools menu to add actions to.
#pragma once

#include <memory>

#include <QMainWindow>
#include <QSize>
#include <QString>
#include <QStringList>

#include "formwork/mesh.h"
#include "mesh_view.h"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;

namespace formwork_gui {

class ConstraintDocumentLink;
class ToolDocks;

class HistogramWidget;
class MapRangePanel;
class WorkbenchDocument;
class WorkbenchMaps;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// With `use_settings` the window restores its geometry, dock layout and view options from
  /// OpenWorkbenchSettings() and saves them back (on close, and view options as they change);
  /// without (the --screenshot path) it starts from the defaults and writes nothing.
  explicit MainWindow(QWidget* parent = nullptr, bool use_settings = true);
  ~MainWindow() override;

  /// Opens a mesh, photo, paneling design or session file into the document (see
  /// ReadWorkbenchFile) and adds it to the recent files. On failure shows the engine's
  /// one-line error in a message box, keeps the current document and returns false.
  bool OpenFile(const QString& path);
  /// The same (kept for callers that open meshes).
  bool OpenMesh(const QString& path) { return OpenFile(path); }
  /// Shows a mesh that was already read from `path`, as a new mesh session on it.
  void ShowMesh(formwork::Mesh mesh, const QString& path);

  /// Saves the session to its file, or asks for one (SaveSessionAs) if it has none. Returns
  /// false if cancelled or failed (the error is shown in a message box).
  bool SaveSession();
  /// Saves the session to `path` ("*.session.json" is appended if the name lacks it) and adds
  /// it to the recent files. An empty `path` asks with a file dialog.
  bool SaveSessionAs(const QString& path = QString());

  /// Shows map `id` (WorkbenchMaps) with its legend, range and histogram; "" hides the map.
  /// Returns false (and shows none) if the map is not available.
  bool ShowMap(const QString& id);
  const QString& current_map() const { return current_map_; }

  /// Resizes the window so that the 3D view gets `size` pixels. With `fixed`, the view keeps
  /// exactly that size whatever the window does (for screenshots).
  void ResizeViewTo(const QSize& size, bool fixed);

  /// Docks `widget` under `title`; `object_name` (unique, stable) is the key of its saved
  /// state. Adds the dock's toggle to View > Panels. Returns the dock (owned by the window).
  QDockWidget* AddDock(const QString& object_name, const QString& title, QWidget* widget,
                       Qt::DockWidgetArea area = Qt::RightDockWidgetArea);

  enum class MenuId { kFile, kEdit, kView, kTools };
  QMenu* menu(MenuId id) const;

  /// Writes the window geometry and dock layout to the settings (done on close too).
  void SaveWindowSettings() const;

  MeshView* view() const { return view_; }
  /// The constraint and painting docks (closed until shown).
  ToolDocks* tool_docks() const { return tool_docks_; }
  WorkbenchDocument* document() const { return document_; }
  MapRangePanel* range_panel() const { return range_panel_; }
  HistogramWidget* histogram() const { return histogram_; }
  QComboBox* map_chooser() const { return map_combo_; }
  QMenu* recent_menu() const { return recent_menu_; }
  QAction* undo_action() const { return undo_action_; }
  QAction* redo_action() const { return redo_action_; }
  QAction* flat_action() const { return flat_action_; }
  QAction* smooth_action() const { return smooth_action_; }
  QAction* wireframe_action() const { return wireframe_action_; }
  QAction* reflection_action() const { return reflection_action_; }

 protected:
  void closeEvent(QCloseEvent* event) override;

 private Q_SLOTS:
  void ChooseAndOpenFile();
  void ChooseAndExportMesh();
  void ResetView();
  void ShowAbout();

 private:
  void CreateActions();
  void CreateToolDocks();
  void CreateDocks();
  void RestoreViewOptions();
  void SaveViewOption(const char* key, const QVariant& value) const;
  void UpdateRecentMenu(const QStringList& files);
  void UpdateMapChoices();
  void OnDocumentReset();
  void OnMeshChanged();
  void OnFieldChanged(const QString& name);
  void OnRangeChanged(MapRange range);
  void UpdateTitleAndStatus();
  /// Asks whether to save unsaved edits; false if the user cancelled.
  bool MaybeSave();

  bool use_settings_;
  WorkbenchDocument* document_ = nullptr;
  std::unique_ptr<WorkbenchMaps> maps_;
  // The constraint and painting docks. The constraint list is the document's setup and its
  // solves the document's result (constraint_link_); the painted weights its
  // "adaptive_weights" field (CreateToolDocks).
  ToolDocks* tool_docks_ = nullptr;
  ConstraintDocumentLink* constraint_link_ = nullptr;
  // True while the brush is given the document's field (its echo must not come back).
  bool loading_tool_state_ = false;
  MeshView* view_ = nullptr;
  QLabel* counts_label_ = nullptr;
  QMenu* file_menu_ = nullptr;
  QMenu* edit_menu_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QMenu* tools_menu_ = nullptr;
  QMenu* panels_menu_ = nullptr;
  QMenu* map_menu_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QActionGroup* map_group_ = nullptr;
  QComboBox* map_combo_ = nullptr;
  QAction* reset_view_action_ = nullptr;
  QAction* save_action_ = nullptr;
  QAction* save_as_action_ = nullptr;
  QAction* export_action_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* redo_action_ = nullptr;
  QAction* flat_action_ = nullptr;
  QAction* smooth_action_ = nullptr;
  QAction* wireframe_action_ = nullptr;
  QAction* reflection_action_ = nullptr;
  MapRangePanel* range_panel_ = nullptr;
  HistogramWidget* histogram_ = nullptr;
  QString current_map_;
  Eigen::VectorXd current_values_;
  // Whether restoreState ran: docks added later restore their own place from it.
  bool state_restored_ = false;
  // Where the next file dialog starts: the folder of the last file opened or saved.
  QString last_directory_;
};

}  // namespace formwork_gui
