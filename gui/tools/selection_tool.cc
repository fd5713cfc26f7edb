// SPDX-License-Identifier: MIT
#include "tools/selection_tool.h"

#include <algorithm>
#include <iterator>
#include <utility>

#include <QEvent>
#include <QMouseEvent>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "constraint_overlay.h"
#include "formwork/geometry.h"
#include "formwork/surface_path.h"
#include "mesh_view.h"
#include "paint_brush.h"
#include "tools/view_picking.h"
#include "tools/view_update.h"

namespace formwork_gui {

SelectionTool::SelectionTool(MeshView& view, QObject* parent)
    : QObject(parent), view_(view),
      overlay_(std::make_unique<CurveOverlay>(view, std::array<double, 3>{0.2, 0.9, 1.0},
                                              std::array<double, 3>{0.1, 0.8, 1.0})) {
  view_.installEventFilter(this);
}

// Qt drops the filter by itself when either object goes, so the destructor need not (and
// must not: the view may already be gone when the window deletes its children).
SelectionTool::~SelectionTool() = default;

void SelectionTool::SetMesh(const formwork::Mesh& mesh) {
  mesh_ = mesh;
  selected_.clear();
  UpdateOverlay();
}

void SelectionTool::SetShownPositions(const formwork::Positions& positions) {
  if (positions.rows() != mesh_.num_vertices()) return;
  mesh_.SetPositions(positions);
  UpdateOverlay();
}

void SelectionTool::SetActive(bool active) {
  active_ = active;
  dragging_ = false;
  lasso_.clear();
}

void SelectionTool::SetSelected(std::vector<int> vertices) {
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  selected_ = std::move(vertices);
  UpdateOverlay();
  Q_EMIT SelectionChanged();
}

std::vector<int> SelectionTool::SelectedFaces() const {
  std::vector<char> in(mesh_.num_vertices(), 0);
  for (int v : selected_) in[v] = 1;
  const formwork::FaceIndices faces = mesh_.faces();
  std::vector<int> result;
  for (int f = 0; f < faces.rows(); ++f) {
    if (in[faces(f, 0)] && in[faces(f, 1)] && in[faces(f, 2)]) result.push_back(f);
  }
  return result;
}

void SelectionTool::BrushAt(QPointF position, bool remove) {
  const std::optional<int> seed = PickVertex(view_, mesh_, position);
  if (!seed) return;
  const ProjectedVertices projected = ProjectToWidget(view_, mesh_.positions());
  Merge(VerticesUnderBrush(mesh_, projected, *seed, position, radius_), remove);
}

void SelectionTool::Lasso(const std::vector<QPointF>& polygon, bool remove) {
  const formwork::Positions positions = mesh_.positions();
  const ProjectedVertices projected = ProjectToWidget(view_, positions);
  double camera[3];
  view_.renderer()->GetActiveCamera()->GetPosition(camera);
  Merge(VerticesInPolygon(projected, positions, formwork::VertexNormals(mesh_), Eigen::Vector3d(camera), polygon),
        remove);
}

void SelectionTool::Merge(const std::vector<int>& vertices, bool remove) {
  std::vector<int> merged;
  if (remove) {
    std::set_difference(selected_.begin(), selected_.end(), vertices.begin(), vertices.end(),
                        std::back_inserter(merged));
  } else {
    std::set_union(selected_.begin(), selected_.end(), vertices.begin(), vertices.end(), std::back_inserter(merged));
  }
  if (merged == selected_) return;
  SetSelected(std::move(merged));
}

bool SelectionTool::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      dragging_ = true;
      removing_ = (mouse->modifiers() & Qt::ControlModifier) != 0;
      lasso_ = {mouse->localPos()};
      if (mode_ == Mode::kBrush) BrushAt(mouse->localPos(), removing_);
      return true;
    }
    case QEvent::MouseMove: {
      if (!dragging_) return false;
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mode_ == Mode::kBrush) {
        BrushAt(mouse->localPos(), removing_);
      } else {
        lasso_.push_back(mouse->localPos());
      }
      return true;
    }
    case QEvent::MouseButtonRelease: {
      if (!dragging_ || static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton) return false;
      dragging_ = false;
      if (mode_ == Mode::kLasso) Lasso(lasso_, removing_);
      lasso_.clear();
      return true;
    }
    case QEvent::MouseButtonDblClick:
      return static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton;
    default:
      return false;
  }
}

void SelectionTool::UpdateOverlay() {
  overlay_->Show(mesh_, {}, selected_);
  if (view_.has_mesh()) RenderView(view_);
}

}  // namespace formwork_gui
