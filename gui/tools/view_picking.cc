// SPDX-License-Identifier: MIT
#include "tools/view_picking.h"

#include <cmath>
#include <limits>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "mesh_view.h"

namespace formwork_gui {
namespace {

// Qt widget pixels -> VTK display pixels: device pixels, origin at the bottom left. The same
// conversion QVTKInteractorAdapter applies to mouse events, so a pick lands where the click did.
Eigen::Vector2d WidgetToDisplay(MeshView& view, QPointF position) {
  const double ratio = view.devicePixelRatioF();
  const int height = view.renderWindow()->GetSize()[1];
  return {position.x() * ratio, height - 1 - position.y() * ratio};
}

}  // namespace

ProjectedVertices ProjectToWidget(MeshView& view, const formwork::Positions& positions) {
  vtkRenderer* renderer = view.renderer();
  // Depth range [0, 1], as vtkRenderer::WorldToView uses it.
  vtkMatrix4x4* matrix =
      renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(renderer->GetTiledAspectRatio(), 0, 1);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = matrix->GetElement(r, c);
  }
  const int* size = view.renderWindow()->GetSize();
  const double* viewport = renderer->GetViewport();
  const double ratio = view.devicePixelRatioF();
  const double width_px = size[0] * (viewport[2] - viewport[0]);
  const double height_px = size[1] * (viewport[3] - viewport[1]);

  ProjectedVertices projected;
  projected.xy.resize(positions.rows(), 2);
  projected.depth.resize(positions.rows());
  for (Eigen::Index v = 0; v < positions.rows(); ++v) {
    const Eigen::Vector4d clip = m * Eigen::Vector4d(positions(v, 0), positions(v, 1), positions(v, 2), 1.0);
    const double w = clip[3] != 0 ? clip[3] : std::numeric_limits<double>::min();
    const double display_x = (clip[0] / w + 1.0) * 0.5 * width_px + size[0] * viewport[0];
    const double display_y = (clip[1] / w + 1.0) * 0.5 * height_px + size[1] * viewport[1];
    projected.xy(v, 0) = display_x / ratio;
    projected.xy(v, 1) = (size[1] - 1 - display_y) / ratio;
    projected.depth[v] = clip[2] / w;
  }
  return projected;
}

std::optional<SurfaceHit> PickSurface(MeshView& view, QPointF position) {
  if (!view.has_mesh()) return std::nullopt;
  const Eigen::Vector2d display = WidgetToDisplay(view, position);
  vtkNew<vtkCellPicker> picker;
  picker->PickFromListOn();
  picker->AddPickList(view.actor());
  picker->SetTolerance(0.0005);
  if (picker->Pick(display.x(), display.y(), 0.0, view.renderer()) == 0) return std::nullopt;
  if (picker->GetCellId() < 0) return std::nullopt;
  SurfaceHit hit;
  hit.face = static_cast<int>(picker->GetCellId());
  const double* point = picker->GetPickPosition();
  hit.point = Eigen::Vector3d(point[0], point[1], point[2]);
  return hit;
}

std::optional<int> PickVertex(MeshView& view, const formwork::Mesh& mesh, QPointF position) {
  const std::optional<SurfaceHit> hit = PickSurface(view, position);
  if (!hit || hit->face >= mesh.num_faces()) return std::nullopt;
  const formwork::TriMesh& om = mesh.om();
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto vertex : om.fv_range(om.face_handle(hit->face))) {
    const auto& p = om.point(vertex);
    const double distance = (Eigen::Vector3d(p[0], p[1], p[2]) - hit->point).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = vertex.idx();
    }
  }
  if (best < 0) return std::nullopt;
  return best;
}

std::vector<int> VerticesInPolygon(const ProjectedVertices& projected, const formwork::Positions& positions,
                                   const formwork::Positions& normals, const Eigen::Vector3d& camera_position,
                                   const std::vector<QPointF>& polygon) {
  std::vector<int> inside;
  const size_t n = polygon.size();
  if (n < 3) return inside;
  for (Eigen::Index v = 0; v < projected.xy.rows(); ++v) {
    const Eigen::Vector3d to_camera = camera_position - positions.row(v).transpose();
    if (normals.row(v).dot(to_camera) <= 0) continue;
    const double x = projected.xy(v, 0), y = projected.xy(v, 1);
    bool odd = false;
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const double xi = polygon[i].x(), yi = polygon[i].y(), xj = polygon[j].x(), yj = polygon[j].y();
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) odd = !odd;
    }
    if (odd) inside.push_back(static_cast<int>(v));
  }
  return inside;
}

}  // namespace formwork_gui
