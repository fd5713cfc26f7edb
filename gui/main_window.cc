// SPDX-License-Identifier: MIT
// Menus, toolbar, status bar and file opening of formwork-gui. Reading goes through the same
// formwork::ReadMesh the CLI uses (ReadSessionMesh for a session file), so a file fails here
// exactly as it fails there, with the same one-line message.
#include "main_window.h"

#include <exception>
#include <utility>

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QKeySequence>
#include <QLabel>
#include <QLayout>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>

#include "formwork/version.h"
#include "mesh_view.h"
#include "open_file.h"

namespace formwork_gui {
namespace {

constexpr int kStatusMessageMs = 4000;

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  view_ = new MeshView(this);
  setCentralWidget(view_);
  // The view must get keyboard focus on click, or R would go to whatever had focus before.
  view_->setFocusPolicy(Qt::StrongFocus);

  counts_label_ = new QLabel(this);
  statusBar()->addPermanentWidget(counts_label_);

  CreateActions();
  UpdateTitleAndStatus();
  last_directory_ = QDir::currentPath();
}

void MainWindow::CreateActions() {
  QStyle* style = this->style();

  auto* open_action = new QAction(style->standardIcon(QStyle::SP_DialogOpenButton),
                                  tr("&Open..."), this);
  open_action->setShortcut(QKeySequence::Open);
  open_action->setStatusTip(tr("Open a mesh file (OFF, OBJ, PLY, STL)"));
  connect(open_action, &QAction::triggered, this, &MainWindow::ChooseAndOpenMesh);

  auto* quit_action = new QAction(tr("&Quit"), this);
  quit_action->setShortcut(QKeySequence::Quit);
  connect(quit_action, &QAction::triggered, this, &QWidget::close);

  reset_view_action_ = new QAction(style->standardIcon(QStyle::SP_BrowserReload),
                                   tr("&Reset view"), this);
  reset_view_action_->setShortcut(QKeySequence(Qt::Key_R));
  reset_view_action_->setStatusTip(tr("Look at the whole mesh from the front (R)"));
  connect(reset_view_action_, &QAction::triggered, this, &MainWindow::ResetView);

  auto* about_action = new QAction(tr("&About Formwork"), this);
  connect(about_action, &QAction::triggered, this, &MainWindow::ShowAbout);

  QMenu* file_menu = menuBar()->addMenu(tr("&File"));
  file_menu->addAction(open_action);
  file_menu->addSeparator();
  file_menu->addAction(quit_action);

  QMenu* view_menu = menuBar()->addMenu(tr("&View"));
  view_menu->addAction(reset_view_action_);

  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->addAction(about_action);

  QToolBar* tool_bar = addToolBar(tr("Main"));
  tool_bar->setObjectName(QStringLiteral("main_tool_bar"));
  tool_bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  tool_bar->addAction(open_action);
  tool_bar->addAction(reset_view_action_);
}

bool MainWindow::OpenMesh(const QString& path) {
  formwork::Mesh mesh;
  QGuiApplication::setOverrideCursor(Qt::WaitCursor);
  try {
    mesh = ReadViewableMesh(path.toStdString());
  } catch (const std::exception& error) {
    // formwork::Error is the documented failure; other std::exceptions (bad_alloc on a huge
    // file) get the same treatment rather than taking the window down.
    QGuiApplication::restoreOverrideCursor();
    QMessageBox::critical(this, tr("Cannot open mesh"), QString::fromStdString(error.what()));
    return false;
  }
  QGuiApplication::restoreOverrideCursor();
  ShowMesh(std::move(mesh), path);
  return true;
}

void MainWindow::ShowMesh(formwork::Mesh mesh, const QString& path) {
  mesh_ = std::move(mesh);
  mesh_path_ = path;
  last_directory_ = QFileInfo(path).absolutePath();
  view_->SetMesh(mesh_);
  UpdateTitleAndStatus();
  statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), kStatusMessageMs);
}

void MainWindow::ResizeViewTo(const QSize& size, bool fixed) {
  view_->set_preferred_size(size);
  if (fixed) view_->setFixedSize(size);
  // Lay out once at the current window size to learn what menus, toolbar and status bar take.
  layout()->activate();
  const QSize decoration = this->size() - view_->size();
  resize(size + decoration.expandedTo(QSize(0, 0)));
}

void MainWindow::ChooseAndOpenMesh() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open mesh"), last_directory_,
      tr("Meshes and sessions (*.off *.obj *.ply *.stl *.OFF *.OBJ *.PLY *.STL *.session.json);;All files (*)"));
  if (path.isEmpty()) return;  // cancelled
  OpenMesh(path);
}

void MainWindow::ResetView() { view_->ResetView(); }

void MainWindow::ShowAbout() {
  QMessageBox::about(this, tr("About Formwork"),
                     tr("<b>Formwork %1</b><p>Constraint-based surface processing.</p>"
                        "<p>Left drag: rotate. Middle or Shift+left drag: pan. "
                        "Right drag or wheel: zoom. R: reset the view.</p>")
                         .arg(QStringLiteral(FORMWORK_VERSION_STRING)));
}

void MainWindow::UpdateTitleAndStatus() {
  const bool has_mesh = view_->has_mesh();
  reset_view_action_->setEnabled(has_mesh);
  if (!has_mesh) {
    setWindowTitle(tr("Formwork"));
    counts_label_->setText(tr("No mesh"));
    return;
  }
  setWindowTitle(tr("%1 - Formwork").arg(QFileInfo(mesh_path_).fileName()));
  const QLocale locale;
  counts_label_->setText(tr("%1 vertices, %2 faces")
                             .arg(locale.toString(mesh_.num_vertices()))
                             .arg(locale.toString(mesh_.num_faces())));
}

}  // namespace formwork_gui
