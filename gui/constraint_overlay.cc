// SPDX-License-Identifier: MIT
#include "constraint_overlay.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "formwork/geometry.h"
#include "mesh_view.h"

namespace formwork_gui {
namespace {

// Lift off the surface, as a fraction of the bounding box diagonal: enough to win the depth
// test against the triangles under a line at grazing angles, too little to be seen as a gap.
constexpr double kLift = 0.002;

}  // namespace

CurveOverlay::CurveOverlay(MeshView& view, std::array<double, 3> line_colour, std::array<double, 3> point_colour)
    : view_(view), alive_(&view) {
  vtkNew<vtkPolyDataMapper> line_mapper;
  line_mapper->SetInputData(lines_);
  line_actor_->SetMapper(line_mapper);
  line_actor_->GetProperty()->SetColor(line_colour.data());
  line_actor_->GetProperty()->SetLineWidth(4.0);
  line_actor_->GetProperty()->RenderLinesAsTubesOn();
  line_actor_->GetProperty()->SetLighting(false);
  line_actor_->PickableOff();
  vtkNew<vtkPolyDataMapper> dot_mapper;
  dot_mapper->SetInputData(dots_);
  dot_actor_->SetMapper(dot_mapper);
  dot_actor_->GetProperty()->SetColor(point_colour.data());
  dot_actor_->GetProperty()->SetPointSize(9.0);
  dot_actor_->GetProperty()->RenderPointsAsSpheresOn();
  dot_actor_->PickableOff();
  view_.renderer()->AddActor(line_actor_);
  view_.renderer()->AddActor(dot_actor_);
}

CurveOverlay::~CurveOverlay() {
  if (!alive_) return;
  view_.renderer()->RemoveActor(line_actor_);
  view_.renderer()->RemoveActor(dot_actor_);
}

void CurveOverlay::Show(const formwork::Mesh& mesh, const std::vector<formwork::SurfacePath>& paths,
                        const std::vector<int>& points) {
  if (mesh.num_vertices() == 0) {
    Clear();
    return;
  }
  const formwork::Positions positions = mesh.positions();
  const formwork::FaceIndices faces = mesh.faces();
  const formwork::Positions normals = formwork::VertexNormals(mesh);
  const double lift = kLift * formwork::ComputeBoundingBox(mesh).diagonal().norm();

  vtkNew<vtkPoints> line_points;
  vtkNew<vtkCellArray> line_cells;
  for (const formwork::SurfacePath& path : paths) {
    if (path.points.size() < 2) continue;
    const vtkIdType first = line_points->GetNumberOfPoints();
    for (const formwork::MeshPoint& point : path.points) {
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) normal += point.barycentric[k] * normals.row(faces(point.face, k)).transpose();
      const Eigen::Vector3d p = point.Position(mesh) + lift * normal.normalized();
      line_points->InsertNextPoint(p.data());
    }
    const vtkIdType count = line_points->GetNumberOfPoints() - first;
    line_cells->InsertNextCell(count + (path.closed ? 1 : 0));
    for (vtkIdType i = 0; i < count; ++i) line_cells->InsertCellPoint(first + i);
    if (path.closed) line_cells->InsertCellPoint(first);
  }
  lines_->SetPoints(line_points);
  lines_->SetLines(line_cells);
  lines_->Modified();

  vtkNew<vtkPoints> dot_points;
  vtkNew<vtkCellArray> dot_cells;
  for (int v : points) {
    if (v < 0 || v >= positions.rows()) continue;
    const Eigen::Vector3d p = positions.row(v).transpose() + lift * normals.row(v).transpose();
    dot_cells->InsertNextCell(1);
    dot_cells->InsertCellPoint(dot_points->InsertNextPoint(p.data()));
  }
  dots_->SetPoints(dot_points);
  dots_->SetVerts(dot_cells);
  dots_->Modified();
}

void CurveOverlay::Clear() {
  lines_->Initialize();
  dots_->Initialize();
  lines_->Modified();
  dots_->Modified();
}

int CurveOverlay::num_lines() const { return static_cast<int>(lines_->GetNumberOfLines()); }
int CurveOverlay::num_points() const { return static_cast<int>(dots_->GetNumberOfVerts()); }

}  // namespace formwork_gui
