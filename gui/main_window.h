// SPDX-License-Identifier: MIT
// The main window of formwork-gui: the 3D view as central widget, File and View menus, a
// toolbar, and a status bar with the mesh's vertex and face counts.
#pragma once

#include <QMainWindow>
#include <QSize>
#include <QString>

#include "formwork/mesh.h"

class QAction;
class QLabel;

namespace formwork_gui {

class MeshView;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);

  /// Reads `path` with formwork::ReadMesh and shows it. On failure shows the engine's one-line
  /// error in a message box, keeps the current mesh and returns false.
  bool OpenMesh(const QString& path);
  /// Shows a mesh that was already read from `path` (the title and status name it).
  void ShowMesh(formwork::Mesh mesh, const QString& path);

  /// Resizes the window so that the 3D view gets `size` pixels. With `fixed`, the view keeps
  /// exactly that size whatever the window does (for screenshots).
  void ResizeViewTo(const QSize& size, bool fixed);

  MeshView* view() const { return view_; }

 private Q_SLOTS:
  void ChooseAndOpenMesh();
  void ResetView();
  void ShowAbout();

 private:
  void CreateActions();
  void UpdateTitleAndStatus();

  MeshView* view_ = nullptr;
  QLabel* counts_label_ = nullptr;
  QAction* reset_view_action_ = nullptr;
  // The mesh on screen, kept so later commands (and the status bar) work on what is shown.
  formwork::Mesh mesh_;
  QString mesh_path_;
  // Where the next File > Open dialog starts: the folder of the last mesh opened.
  QString last_directory_;
};

}  // namespace formwork_gui
