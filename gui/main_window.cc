// SPDX-License-Identifier: MIT
// Menus, toolbar, docks, status bar and file handling of the workbench. Reading goes through
// ReadWorkbenchFile (the engine's ReadSession, ReadMesh, ReadImage, ReadPanelingDesign), so a
// file fails here exactly as it fails on the command line, with the same one-line message;
// saving through formwork::WriteSession (atomic, never onto the input).
#include "main_window.h"

#include <exception>
#include <utility>

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QKeySequence>
#include <QLabel>
#include <QLayout>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QUndoStack>
#include <vtkCamera.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"
#include "formwork/version.h"
#include "histogram_widget.h"
#include "map_range_panel.h"
#include "constraint_dock.h"
#include "image_mode_dock.h"
#include "paint_dock.h"
#include "paint_tool.h"
#include "paneling_dock.h"
#include "tools/constraint_document_link.h"
#include "tools/tool_docks.h"
#ifdef FORMWORK_GUI_HAVE_PYTHON
#include "python_console_host.h"
#endif
#include "workbench_document.h"
#include "workbench_maps.h"
#include "workbench_settings.h"

namespace formwork_gui {
namespace {

constexpr int kStatusMessageMs = 4000;
const char kSessionSuffix[] = ".session.json";

QString OpenFilter() {
  return QObject::tr(
      "All supported (*.session.json *.off *.obj *.ply *.stl *.OFF *.OBJ *.PLY *.STL *.png *.jpg "
      "*.jpeg *.bmp *.tga *.PNG *.JPG *.JPEG *.json);;"
      "Sessions (*.session.json);;Meshes (*.off *.obj *.ply *.stl *.OFF *.OBJ *.PLY *.STL);;"
      "Photos (*.png *.jpg *.jpeg *.bmp *.tga *.PNG *.JPG *.JPEG);;Paneling designs (*.json);;"
      "All files (*)");
}

nlohmann::json CameraToJson(vtkCamera* camera) {
  double position[3], focal[3], up[3];
  camera->GetPosition(position);
  camera->GetFocalPoint(focal);
  camera->GetViewUp(up);
  return {{"position", {position[0], position[1], position[2]}},
          {"focal_point", {focal[0], focal[1], focal[2]}},
          {"view_up", {up[0], up[1], up[2]}}};
}

// The camera saved by CameraToJson; anything malformed is ignored (the view state is a
// convenience, never a reason to refuse a session).
bool CameraFromJson(const nlohmann::json& json, vtkCamera* camera) {
  double values[3][3];
  const char* keys[3] = {"position", "focal_point", "view_up"};
  if (!json.is_object()) return false;
  for (int k = 0; k < 3; ++k) {
    const auto found = json.find(keys[k]);
    if (found == json.end() || !found->is_array() || found->size() != 3) return false;
    for (int i = 0; i < 3; ++i) {
      if (!(*found)[i].is_number()) return false;
      values[k][i] = (*found)[i].get<double>();
      if (!std::isfinite(values[k][i])) return false;
    }
  }
  camera->SetPosition(values[0]);
  camera->SetFocalPoint(values[1]);
  camera->SetViewUp(values[2]);
  return true;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent, bool use_settings)
    : QMainWindow(parent), use_settings_(use_settings) {
  document_ = new WorkbenchDocument(this);
  maps_ = std::make_unique<WorkbenchMaps>(document_);
  view_ = new MeshView(this);
  setCentralWidget(view_);
  // The view must get keyboard focus on click, or R would go to whatever had focus before.
  view_->setFocusPolicy(Qt::StrongFocus);

  counts_label_ = new QLabel(this);
  statusBar()->addPermanentWidget(counts_label_);

  CreateActions();
  CreateDocks();
  connect(document_, &WorkbenchDocument::documentReset, this, &MainWindow::OnDocumentReset);
  connect(document_, &WorkbenchDocument::meshChanged, this, &MainWindow::OnMeshChanged);
  connect(document_, &WorkbenchDocument::fieldChanged, this, &MainWindow::OnFieldChanged);
  connect(document_, &WorkbenchDocument::pathChanged, this, &MainWindow::UpdateTitleAndStatus);
  connect(document_->undo_stack(), &QUndoStack::cleanChanged, this,
          &MainWindow::UpdateTitleAndStatus);

  last_directory_ = QDir::currentPath();
  if (use_settings_) {
    const std::unique_ptr<QSettings> settings = OpenWorkbenchSettings();
    restoreGeometry(settings->value("window/geometry").toByteArray());
    state_restored_ = restoreState(settings->value("window/state").toByteArray());
    last_directory_ = settings->value("files/last_directory", last_directory_).toString();
    RestoreViewOptions();
    UpdateRecentMenu(RecentFiles());
  } else {
    UpdateRecentMenu({});
  }
  UpdateMapChoices();
  UpdateTitleAndStatus();
}

MainWindow::~MainWindow() = default;

void MainWindow::CreateActions() {
  QStyle* style = this->style();

  auto* open_action = new QAction(style->standardIcon(QStyle::SP_DialogOpenButton),
                                  tr("&Open..."), this);
  open_action->setShortcut(QKeySequence::Open);
  open_action->setStatusTip(tr("Open a mesh, photo, paneling design or session"));
  connect(open_action, &QAction::triggered, this, &MainWindow::ChooseAndOpenFile);

  save_action_ = new QAction(style->standardIcon(QStyle::SP_DialogSaveButton), tr("&Save session"),
                             this);
  save_action_->setShortcut(QKeySequence::Save);
  save_action_->setStatusTip(tr("Save the session (input, setup, painted fields, result)"));
  connect(save_action_, &QAction::triggered, this, [this] { SaveSession(); });

  save_as_action_ = new QAction(tr("Save session &as..."), this);
  save_as_action_->setShortcut(QKeySequence::SaveAs);
  connect(save_as_action_, &QAction::triggered, this, [this] { SaveSessionAs(); });

  export_action_ = new QAction(tr("&Export mesh..."), this);
  export_action_->setStatusTip(tr("Write the mesh on screen (the result, if any) to a mesh file"));
  connect(export_action_, &QAction::triggered, this, &MainWindow::ChooseAndExportMesh);

  auto* quit_action = new QAction(tr("&Quit"), this);
  quit_action->setShortcut(QKeySequence::Quit);
  connect(quit_action, &QAction::triggered, this, &QWidget::close);

  undo_action_ = document_->undo_stack()->createUndoAction(this, tr("&Undo"));
  undo_action_->setShortcut(QKeySequence::Undo);
  undo_action_->setIcon(style->standardIcon(QStyle::SP_ArrowBack));
  redo_action_ = document_->undo_stack()->createRedoAction(this, tr("&Redo"));
  redo_action_->setShortcut(QKeySequence::Redo);
  redo_action_->setIcon(style->standardIcon(QStyle::SP_ArrowForward));

  reset_view_action_ = new QAction(style->standardIcon(QStyle::SP_BrowserReload),
                                   tr("&Reset view"), this);
  reset_view_action_->setShortcut(QKeySequence(Qt::Key_R));
  reset_view_action_->setStatusTip(tr("Look at the whole mesh from the front (R)"));
  connect(reset_view_action_, &QAction::triggered, this, &MainWindow::ResetView);

  auto* shading_group = new QActionGroup(this);
  flat_action_ = new QAction(tr("&Flat shading"), shading_group);
  flat_action_->setCheckable(true);
  flat_action_->setShortcut(QKeySequence(Qt::Key_F));
  smooth_action_ = new QAction(tr("&Smooth shading"), shading_group);
  smooth_action_->setCheckable(true);
  smooth_action_->setShortcut(QKeySequence(Qt::Key_S));
  smooth_action_->setChecked(true);
  connect(flat_action_, &QAction::toggled, this, [this](bool on) {
    if (!on) return;
    view_->SetShading(Shading::kFlat);
    SaveViewOption("view/shading", QStringLiteral("flat"));
  });
  connect(smooth_action_, &QAction::toggled, this, [this](bool on) {
    if (!on) return;
    view_->SetShading(Shading::kSmooth);
    SaveViewOption("view/shading", QStringLiteral("smooth"));
  });

  wireframe_action_ = new QAction(tr("&Wireframe overlay"), this);
  wireframe_action_->setCheckable(true);
  wireframe_action_->setShortcut(QKeySequence(Qt::Key_W));
  connect(wireframe_action_, &QAction::toggled, this, [this](bool on) {
    view_->SetWireframe(on);
    SaveViewOption("view/wireframe", on);
  });

  reflection_action_ = new QAction(tr("Reflection &lines"), this);
  reflection_action_->setCheckable(true);
  reflection_action_->setShortcut(QKeySequence(Qt::Key_Z));
  reflection_action_->setStatusTip(tr("Zebra stripes: continuous on smooth surfaces, broken at kinks"));
  connect(reflection_action_, &QAction::toggled, this, [this](bool on) {
    view_->SetReflectionLines(on);
    SaveViewOption("view/reflection_lines", on);
  });

  auto* about_action = new QAction(tr("&About Formwork"), this);
  connect(about_action, &QAction::triggered, this, &MainWindow::ShowAbout);

  file_menu_ = menuBar()->addMenu(tr("&File"));
  file_menu_->addAction(open_action);
  recent_menu_ = file_menu_->addMenu(tr("Open &recent"));
  file_menu_->addSeparator();
  file_menu_->addAction(save_action_);
  file_menu_->addAction(save_as_action_);
  file_menu_->addAction(export_action_);
  file_menu_->addSeparator();
  file_menu_->addAction(quit_action);

  edit_menu_ = menuBar()->addMenu(tr("&Edit"));
  edit_menu_->addAction(undo_action_);
  edit_menu_->addAction(redo_action_);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  view_menu_->addAction(reset_view_action_);
  view_menu_->addSeparator();
  view_menu_->addAction(flat_action_);
  view_menu_->addAction(smooth_action_);
  view_menu_->addAction(wireframe_action_);
  view_menu_->addAction(reflection_action_);
  view_menu_->addSeparator();
  map_menu_ = view_menu_->addMenu(tr("&Map"));
  map_group_ = new QActionGroup(this);
  panels_menu_ = view_menu_->addMenu(tr("&Panels"));

  tools_menu_ = menuBar()->addMenu(tr("&Tools"));

  QMenu* help_menu = menuBar()->addMenu(tr("&Help"));
  help_menu->addAction(about_action);

  QToolBar* tool_bar = addToolBar(tr("Main"));
  tool_bar->setObjectName(QStringLiteral("main_tool_bar"));
  tool_bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  tool_bar->addAction(open_action);
  tool_bar->addAction(save_action_);
  tool_bar->addAction(undo_action_);
  tool_bar->addAction(redo_action_);
  tool_bar->addAction(reset_view_action_);
  tool_bar->addSeparator();
  tool_bar->addWidget(new QLabel(tr(" Map "), tool_bar));
  map_combo_ = new QComboBox(tool_bar);
  map_combo_->setObjectName(QStringLiteral("map_chooser"));
  map_combo_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  tool_bar->addWidget(map_combo_);
  connect(map_combo_, qOverload<int>(&QComboBox::activated), this,
          [this](int index) { ShowMap(map_combo_->itemData(index).toString()); });
}

void MainWindow::CreateToolDocks() {
  tool_docks_ = new ToolDocks(*this, *view_, document_->undo_stack(), formwork::GlobalPluginRegistry());
  // The constraint list is the document's setup and each solve its result, both ways.
  constraint_link_ = new ConstraintDocumentLink(tool_docks_->constraints(), *document_, this);
  // Before Edit > Undo and Redo echo their lines (python_console_action_echo.cc connects later).
  connect(undo_action_, &QAction::triggered, constraint_link_, &ConstraintDocumentLink::FlushEcho);
  connect(redo_action_, &QAction::triggered, constraint_link_, &ConstraintDocumentLink::FlushEcho);
  // Closed until the user opens them (View > Panels or the Tools toolbar), like the console:
  // a first start shows the whole view.
  for (QDockWidget* dock : {static_cast<QDockWidget*>(&tool_docks_->constraints()),
                            static_cast<QDockWidget*>(&tool_docks_->paint())}) {
    dock->hide();
    panels_menu_->addAction(dock->toggleViewAction());
  }
  // The painted weights are the document's "adaptive_weights" field: every dab, undo and redo
  // of a stroke is mirrored into the document (the strokes' own commands are on the document's
  // undo stack already), and a field set elsewhere (console, session) reaches the brush.
  PaintTool& paint = tool_docks_->paint().tool();
  connect(&paint, &PaintTool::ValuesChanged, this, [this, &paint] {
    if (loading_tool_state_) return;  // the brush follows the document, not the other way
    const FieldValue current = document_->field(kAdaptiveWeightsField);
    if (current && current->values.size() == paint.values().size() &&
        current->values == paint.values()) {
      return;
    }
    formwork::SessionField field;
    field.values = paint.values();
    document_->PreviewField(kAdaptiveWeightsField, field);
  });
  connect(document_, &WorkbenchDocument::fieldChanged, this, [this, &paint](const QString& name) {
    if (name != QLatin1String(kAdaptiveWeightsField)) return;
    const FieldValue field = document_->field(kAdaptiveWeightsField);
    const formwork::Mesh& mesh = document_->source_mesh();
    if (!field) {  // removed (an undo back to before the first stroke): the brush's 1 everywhere
      loading_tool_state_ = true;
      paint.SetMesh(mesh);
      loading_tool_state_ = false;
      return;
    }
    if (field->domain != "vertex" || field->values.size() != mesh.num_vertices()) return;
    if (field->values.size() == paint.values().size() && field->values == paint.values()) return;
    loading_tool_state_ = true;
    paint.SetMeshAndValues(mesh, field->values);
    loading_tool_state_ = false;
  });
}

void MainWindow::CreateDocks() {
  range_panel_ = new MapRangePanel(this);
  AddDock(QStringLiteral("map_range_dock"), tr("Map range"), range_panel_);
  histogram_ = new HistogramWidget(this);
  AddDock(QStringLiteral("histogram_dock"), tr("Histogram"), histogram_);
  CreateToolDocks();
  AddImageModeDock(*this);  // image_mode_dock.h: the dock and Tools > Image mode
  InstallPanelingPanel(*this);  // paneling_dock.h: the dock and Tools > Paneling
#ifdef FORMWORK_GUI_HAVE_PYTHON
  AddPythonConsoleDock(*this);  // starts Python when first shown (python_console_host.h)
#endif
  connect(range_panel_, &MapRangePanel::rangeChanged, this, &MainWindow::OnRangeChanged);
}

QDockWidget* MainWindow::AddDock(const QString& object_name, const QString& title, QWidget* widget,
                                 Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(object_name);
  dock->setWidget(widget);
  addDockWidget(area, dock);
  panels_menu_->addAction(dock->toggleViewAction());
  if (state_restored_) restoreDockWidget(dock);
  return dock;
}

QMenu* MainWindow::menu(MenuId id) const {
  switch (id) {
    case MenuId::kFile: return file_menu_;
    case MenuId::kEdit: return edit_menu_;
    case MenuId::kView: return view_menu_;
    case MenuId::kTools: return tools_menu_;
  }
  return nullptr;
}

void MainWindow::RestoreViewOptions() {
  const std::unique_ptr<QSettings> settings = OpenWorkbenchSettings();
  if (settings->value("view/shading").toString() == QLatin1String("flat")) {
    flat_action_->setChecked(true);
  }
  wireframe_action_->setChecked(settings->value("view/wireframe", false).toBool());
  reflection_action_->setChecked(settings->value("view/reflection_lines", false).toBool());
  view_->SetReflectionStripes(settings->value("view/reflection_stripes", 12).toInt());
}

void MainWindow::SaveViewOption(const char* key, const QVariant& value) const {
  if (use_settings_) OpenWorkbenchSettings()->setValue(key, value);
}

void MainWindow::SaveWindowSettings() const {
  if (!use_settings_) return;
  const std::unique_ptr<QSettings> settings = OpenWorkbenchSettings();
  settings->setValue("window/geometry", saveGeometry());
  settings->setValue("window/state", saveState());
  settings->setValue("files/last_directory", last_directory_);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!MaybeSave()) {
    event->ignore();
    return;
  }
  SaveWindowSettings();
  event->accept();
}

bool MainWindow::MaybeSave() {
  if (!document_->is_modified()) return true;
  const QMessageBox::StandardButton answer = QMessageBox::question(
      this, tr("Unsaved changes"), tr("The session has unsaved changes. Save them?"),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return SaveSession();
  return true;
}

void MainWindow::UpdateRecentMenu(const QStringList& files) {
  recent_menu_->clear();
  for (const QString& file : files) {
    QAction* action = recent_menu_->addAction(QDir::toNativeSeparators(file));
    action->setData(file);
    connect(action, &QAction::triggered, this, [this, file] {
      if (!MaybeSave()) return;
      if (!OpenFile(file) && use_settings_) UpdateRecentMenu(RemoveRecentFile(file));
    });
  }
  if (files.isEmpty()) {
    recent_menu_->addAction(tr("(none)"))->setEnabled(false);
  } else {
    recent_menu_->addSeparator();
    connect(recent_menu_->addAction(tr("Clear list")), &QAction::triggered, this, [this] {
      OpenWorkbenchSettings()->remove("files/recent");
      UpdateRecentMenu({});
    });
  }
}

bool MainWindow::OpenFile(const QString& path) {
  QGuiApplication::setOverrideCursor(Qt::WaitCursor);
  try {
    document_->Open(path);
  } catch (const std::exception& error) {
    // formwork::Error is the documented failure; other std::exceptions (bad_alloc on a huge
    // file) get the same treatment rather than taking the window down.
    QGuiApplication::restoreOverrideCursor();
    QMessageBox::critical(this, tr("Cannot open file"), QString::fromStdString(error.what()));
    return false;
  }
  QGuiApplication::restoreOverrideCursor();
  last_directory_ = QFileInfo(path).absolutePath();
  if (use_settings_) UpdateRecentMenu(AddRecentFile(path));
  statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), kStatusMessageMs);
  return true;
}

void MainWindow::ShowMesh(formwork::Mesh mesh, const QString& path) {
  document_->Reset(formwork::NewSession(path.toStdString(), formwork::SessionKind::kMesh),
                   std::move(mesh), QString());
  last_directory_ = QFileInfo(path).absolutePath();
  statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), kStatusMessageMs);
}

bool MainWindow::SaveSession() {
  if (document_->session_path().isEmpty()) return SaveSessionAs();
  return SaveSessionAs(document_->session_path());
}

bool MainWindow::SaveSessionAs(const QString& chosen) {
  if (!document_->has_mesh()) return false;
  QString path = chosen;
  if (path.isEmpty()) {
    const QFileInfo source(QString::fromStdString(document_->session().source));
    const QString suggestion =
        document_->session_path().isEmpty()
            ? source.dir().filePath(source.completeBaseName() + kSessionSuffix)
            : document_->session_path();
    path = QFileDialog::getSaveFileName(this, tr("Save session"), suggestion,
                                        tr("Sessions (*.session.json)"));
    if (path.isEmpty()) return false;  // cancelled
  }
  if (!path.endsWith(kSessionSuffix, Qt::CaseInsensitive)) path += kSessionSuffix;
  nlohmann::json view = document_->session().view.is_object() ? document_->session().view
                                                               : nlohmann::json::object();
  view["map"] = current_map_.toStdString();
  view["camera"] = CameraToJson(view_->renderer()->GetActiveCamera());
  document_->SetViewState(view);
  try {
    document_->SaveAs(path);
  } catch (const std::exception& error) {
    QMessageBox::critical(this, tr("Cannot save session"), QString::fromStdString(error.what()));
    return false;
  }
  last_directory_ = QFileInfo(path).absolutePath();
  if (use_settings_) UpdateRecentMenu(AddRecentFile(path));
  statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), kStatusMessageMs);
  return true;
}

void MainWindow::ChooseAndOpenFile() {
  if (!MaybeSave()) return;
  const QString path = QFileDialog::getOpenFileName(this, tr("Open"), last_directory_, OpenFilter());
  if (path.isEmpty()) return;  // cancelled
  OpenFile(path);
}

void MainWindow::ChooseAndExportMesh() {
  if (!document_->has_mesh()) return;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export mesh"), last_directory_, tr("Meshes (*.off *.obj *.ply *.stl)"));
  if (path.isEmpty()) return;
  try {
    const std::string target = path.toStdString();
    const QString source = QFileInfo(QString::fromStdString(document_->session().source)).absoluteFilePath();
    if (QFileInfo(path).absoluteFilePath() == source) {
      throw formwork::Error(target, "is the session's input; inputs are never overwritten");
    }
    const formwork::Mesh& mesh = document_->mesh();
    formwork::WriteFileAtomically(target, [&mesh](const std::string& temporary) {
      formwork::WriteMesh(mesh, temporary);
    });
  } catch (const std::exception& error) {
    QMessageBox::critical(this, tr("Cannot export mesh"), QString::fromStdString(error.what()));
    return;
  }
  statusBar()->showMessage(tr("Exported %1").arg(QDir::toNativeSeparators(path)), kStatusMessageMs);
}

void MainWindow::UpdateMapChoices() {
  const std::vector<MapInfo> maps = maps_->Available();
  const QSignalBlocker blocker(map_combo_);
  map_combo_->clear();
  map_combo_->addItem(tr("None (surface)"), QString());
  for (QAction* action : map_group_->actions()) delete action;
  map_menu_->clear();
  auto add_action = [this](const QString& id, const QString& label) {
    QAction* action = map_menu_->addAction(label);
    action->setCheckable(true);
    action->setData(id);
    action->setChecked(id == current_map_);
    map_group_->addAction(action);
    connect(action, &QAction::triggered, this, [this, id] { ShowMap(id); });
  };
  add_action(QString(), tr("None (surface)"));
  for (const MapInfo& map : maps) {
    map_combo_->addItem(map.label, map.id);
    add_action(map.id, map.label);
  }
  map_combo_->setCurrentIndex(std::max(0, map_combo_->findData(current_map_)));
  map_menu_->setEnabled(document_->has_mesh());
  map_combo_->setEnabled(document_->has_mesh());
}

bool MainWindow::ShowMap(const QString& id) {
  bool shown = true;
  if (id.isEmpty()) {
    shown = true;
  } else {
    try {
      MapValues map = maps_->Compute(id);
      view_->ShowScalars(map.values, map.domain, map.scale, AutoMapRange(map.values, map.symmetric),
                         map.label);
      current_map_ = id;
      current_values_ = std::move(map.values);
      range_panel_->SetValues(current_values_, map.symmetric);  // emits rangeChanged
    } catch (const std::exception& error) {
      statusBar()->showMessage(QString::fromStdString(error.what()), kStatusMessageMs);
      shown = false;
    }
  }
  if (id.isEmpty() || !shown) {
    current_map_.clear();
    current_values_.resize(0);
    view_->HideScalars();
    view_->Redraw();
    range_panel_->Clear();
    histogram_->Clear();
  }
  const QSignalBlocker blocker(map_combo_);
  map_combo_->setCurrentIndex(std::max(0, map_combo_->findData(current_map_)));
  for (QAction* action : map_group_->actions()) {
    action->setChecked(action->data().toString() == current_map_);
  }
  return shown && current_map_ == id;
}

void MainWindow::OnRangeChanged(MapRange range) {
  if (current_map_.isEmpty()) return;
  view_->SetScalarRange(range);
  histogram_->SetData(current_values_, range, view_->lookup_table());
}

void MainWindow::OnDocumentReset() {
  maps_->Invalidate();
  view_->SetMesh(document_->mesh());
  if (document_->session().kind == formwork::SessionKind::kImage && document_->has_mesh()) {
    // The photo on its triangulation, as the image mode's view shows it (the shown mesh is the
    // deformed one when there is a result: the photo then appears deformed).
    try {
      view_->SetPhotoTexture(formwork::ReadImage(document_->session().source), document_->source_mesh().positions());
      view_->ResetView();  // upright
    } catch (const std::exception& error) {
      statusBar()->showMessage(QString::fromStdString(error.what()), kStatusMessageMs);
    }
  }
  loading_tool_state_ = true;
  tool_docks_->SetMesh(document_->source_mesh());
  try {
    tool_docks_->LoadFrom(document_->session(), document_->session_path().toStdString());
    constraint_link_->LoadFromDocument();
    loading_tool_state_ = false;
  } catch (const std::exception& error) {
    loading_tool_state_ = false;
    // The document checked its fields when it read the session, so this is unexpected; the
    // brush then starts from 1 everywhere.
    statusBar()->showMessage(QString::fromStdString(error.what()), kStatusMessageMs);
  }
  const nlohmann::json& view = document_->session().view;
  QString map;
  if (view.is_object()) {
    const auto camera = view.find("camera");
    if (camera != view.end() && CameraFromJson(*camera, view_->renderer()->GetActiveCamera())) {
      view_->renderer()->ResetCameraClippingRange();
    }
    const auto saved_map = view.find("map");
    if (saved_map != view.end() && saved_map->is_string()) {
      map = QString::fromStdString(saved_map->get<std::string>());
    }
  }
  current_map_.clear();
  UpdateMapChoices();
  ShowMap(map);
  UpdateTitleAndStatus();
}

void MainWindow::OnMeshChanged() {
  maps_->Invalidate();
  view_->UpdatePositions(document_->mesh());
  UpdateMapChoices();
  ShowMap(current_map_);
}

void MainWindow::OnFieldChanged(const QString& name) {
  UpdateMapChoices();
  if (current_map_ == QStringLiteral("field:") + name || current_map_.endsWith("_error")) {
    ShowMap(current_map_);
  }
}

void MainWindow::ResizeViewTo(const QSize& size, bool fixed) {
  view_->set_preferred_size(size);
  if (fixed) view_->setFixedSize(size);
  // Lay out once at the current window size to learn what menus, toolbar and status bar take.
  layout()->activate();
  const QSize decoration = this->size() - view_->size();
  resize(size + decoration.expandedTo(QSize(0, 0)));
}

void MainWindow::ResetView() { view_->ResetView(); }

void MainWindow::ShowAbout() {
  QMessageBox::about(this, tr("About Formwork"),
                     tr("<b>Formwork %1</b><p>Constraint-based surface processing.</p>"
                        "<p>Left drag: rotate. Middle or Shift+left drag: pan. "
                        "Right drag or wheel: zoom. R: reset the view. F/S: flat/smooth "
                        "shading, W: wireframe, Z: reflection lines.</p>")
                         .arg(QStringLiteral(FORMWORK_VERSION_STRING)));
}

void MainWindow::UpdateTitleAndStatus() {
  const bool has_mesh = document_->has_mesh();
  reset_view_action_->setEnabled(has_mesh);
  save_action_->setEnabled(has_mesh);
  save_as_action_->setEnabled(has_mesh);
  export_action_->setEnabled(has_mesh);
  if (!has_mesh) {
    setWindowTitle(tr("Formwork"));
    counts_label_->setText(tr("No mesh"));
    return;
  }
  const QString name = QFileInfo(document_->display_path()).fileName();
  setWindowTitle(tr("%1%2 - Formwork").arg(name, document_->is_modified() ? "*" : ""));
  const QLocale locale;
  counts_label_->setText(tr("%1 vertices, %2 faces")
                             .arg(locale.toString(document_->mesh().num_vertices()))
                             .arg(locale.toString(document_->mesh().num_faces())));
}

}  // namespace formwork_gui
