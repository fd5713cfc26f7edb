// SPDX-License-Identifier: MIT
// The stroke is recorded as the values before its first dab and the set of vertices any dab
// reached; the undo command stores just those vertices' before and after values, so undoing
// a stroke on a 37k-vertex mesh costs what the stroke touched, not the whole field.
#include "paint_tool.h"

#include <algorithm>
#include <string>
#include <utility>

#include <QEvent>
#include <QMouseEvent>
#include <QUndoCommand>
#include <QUndoStack>
#include <vtkActor.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>

#include "formwork/error.h"
#include "mesh_view.h"
#include "tools/view_picking.h"
#include "tools/view_update.h"

namespace formwork_gui {
namespace {

class PaintStrokeCommand : public QUndoCommand {
 public:
  PaintStrokeCommand(PaintTool& tool, std::vector<int> vertices, std::vector<double> before,
                     std::vector<double> after)
      : tool_(tool), vertices_(std::move(vertices)), before_(std::move(before)), after_(std::move(after)) {
    setText(QObject::tr("Paint %1 weights").arg(vertices_.size()));
  }
  // The stroke is already on the field when the command is pushed; the first redo (from
  // QUndoStack::push) must not apply it again.
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    tool_.AssignValues(vertices_, after_);
  }
  void undo() override { tool_.AssignValues(vertices_, before_); }

 private:
  PaintTool& tool_;
  std::vector<int> vertices_;
  std::vector<double> before_, after_;
  bool first_ = true;
};

constexpr const char* kMapArray = "formwork_painted_weights";

}  // namespace

PaintTool::PaintTool(MeshView& view, QUndoStack* undo, QObject* parent)
    : QObject(parent), view_(view), undo_(undo) {
  view_.installEventFilter(this);
}

// Qt drops the filter by itself when either object goes, so the destructor need not (and
// must not: the view may already be gone when the window deletes its children).
PaintTool::~PaintTool() = default;

void PaintTool::SetMesh(const formwork::Mesh& mesh) {
  SetMeshAndValues(mesh, Eigen::VectorXd::Ones(mesh.num_vertices()));
}

void PaintTool::SetMeshAndValues(const formwork::Mesh& mesh, const Eigen::VectorXd& values) {
  // LoadFrom passes the tool's own mesh; OpenMesh does not survive self-assignment.
  if (&mesh != &mesh_) mesh_ = mesh;
  values_ = values;
  stroking_ = false;
  RefreshMap();
  Q_EMIT ValuesChanged();
}

void PaintTool::SetShownPositions(const formwork::Positions& positions) {
  if (positions.rows() == mesh_.num_vertices()) mesh_.SetPositions(positions);
  RefreshMap();
}

void PaintTool::SetActive(bool active) {
  active_ = active;
  stroking_ = false;
  RefreshMap();
}

void PaintTool::AssignValues(const std::vector<int>& vertices, const std::vector<double>& values) {
  for (size_t i = 0; i < vertices.size() && i < values.size(); ++i) values_[vertices[i]] = values[i];
  RefreshMap();
  Q_EMIT ValuesChanged();
}

void PaintTool::StoreIn(formwork::Session& session) const {
  formwork::SessionField field;
  field.domain = "vertex";
  field.values = values_;
  session.fields[kAdaptiveWeightsField] = std::move(field);
}

void PaintTool::LoadFrom(const formwork::Session& session, const std::string& where) {
  const auto found = session.fields.find(kAdaptiveWeightsField);
  if (found == session.fields.end()) {
    SetMesh(mesh_);
    return;
  }
  const formwork::SessionField& field = found->second;
  if (field.domain != "vertex" || field.values.size() != mesh_.num_vertices()) {
    throw formwork::Error(where, "field 'adaptive_weights' needs one value per vertex (" +
                                     std::to_string(mesh_.num_vertices()) + ")");
  }
  if (!(field.values.array() > 0).all()) {
    throw formwork::Error(where, "field 'adaptive_weights' has a weight <= 0");
  }
  SetMeshAndValues(mesh_, field.values);
}

bool PaintTool::eventFilter(QObject* watched, QEvent* event) {
  if (!active_ || watched != &view_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() != Qt::LeftButton || (mouse->modifiers() & Qt::AltModifier)) return false;
      stroking_ = true;
      stroke_before_ = values_;
      stroke_touched_.assign(values_.size(), 0);
      Dab(mouse->localPos());
      return true;
    }
    case QEvent::MouseMove: {
      if (!stroking_) return false;
      Dab(static_cast<QMouseEvent*>(event)->localPos());
      return true;
    }
    case QEvent::MouseButtonRelease: {
      if (!stroking_ || static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton) return false;
      FinishStroke();
      return true;
    }
    case QEvent::MouseButtonDblClick:
      return static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton;
    default:
      return false;
  }
}

void PaintTool::Dab(QPointF position) {
  if (mesh_.num_vertices() == 0) return;
  const std::optional<int> seed = PickVertex(view_, mesh_, position);
  if (!seed) return;
  const ProjectedVertices projected = ProjectToWidget(view_, mesh_.positions());
  const std::vector<int> reached = VerticesUnderBrush(mesh_, projected, *seed, position, settings_.radius);
  if (reached.empty()) return;
  ApplyDab(mesh_, projected, reached, position, settings_, values_);
  for (int v : reached) stroke_touched_[v] = 1;
  RefreshMap();
  Q_EMIT ValuesChanged();
}

void PaintTool::FinishStroke() {
  stroking_ = false;
  std::vector<int> vertices;
  std::vector<double> before, after;
  for (Eigen::Index v = 0; v < values_.size(); ++v) {
    // Touched but unchanged (a smooth dab on a flat field) is no edit.
    if (!stroke_touched_[v] || stroke_before_[v] == values_[v]) continue;
    vertices.push_back(static_cast<int>(v));
    before.push_back(stroke_before_[v]);
    after.push_back(values_[v]);
  }
  if (vertices.empty()) return;
  if (undo_ != nullptr) undo_->push(new PaintStrokeCommand(*this, vertices, before, after));
  Q_EMIT StrokeFinished(vertices);
}

void PaintTool::RefreshMap() {
  if (active_) {
    ShowMap();
  } else {
    HideMap();
  }
}

void PaintTool::ShowMap() {
  vtkPolyData* poly_data = ShownPolyData(view_);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(view_.actor()->GetMapper());
  if (poly_data == nullptr || mapper == nullptr || poly_data->GetNumberOfPoints() != values_.size()) return;
  vtkNew<vtkDoubleArray> array;
  array->SetName(kMapArray);
  array->SetNumberOfValues(values_.size());
  for (Eigen::Index v = 0; v < values_.size(); ++v) array->SetValue(v, values_[v]);
  poly_data->GetPointData()->RemoveArray(kMapArray);
  poly_data->GetPointData()->AddArray(array);
  // Unpainted (1) sits at the lower end: blue, rising through green and yellow to red at the
  // largest weight painted, at least 2 so a first light dab is visible but not saturated.
  vtkNew<vtkLookupTable> table;
  table->SetHueRange(0.66, 0.0);
  table->SetNumberOfTableValues(256);
  table->Build();
  const double low = std::min(1.0, values_.size() > 0 ? values_.minCoeff() : 1.0);
  const double high = std::max(2.0, values_.size() > 0 ? values_.maxCoeff() : 2.0);
  mapper->SetLookupTable(table);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray(kMapArray);
  mapper->SetScalarRange(low, high);
  mapper->ScalarVisibilityOn();
  poly_data->Modified();
  RenderView(view_);
}

void PaintTool::HideMap() {
  auto* mapper = vtkPolyDataMapper::SafeDownCast(view_.actor()->GetMapper());
  if (mapper == nullptr || !mapper->GetScalarVisibility()) return;
  mapper->ScalarVisibilityOff();
  RenderView(view_);
}

}  // namespace formwork_gui
