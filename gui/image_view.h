// SPDX-License-Identifier: MIT
// The photo of an image session on screen: its triangulated domain textured with the photo's
// pixels, seen through a 2D camera (parallel projection looking at the image plane, x right and
// y down as in the photo; drag pans, wheel and right drag zoom, nothing rotates), the image
// constraints drawn over it, the painted salience as a translucent colour map, and, side by
// side with it, the deformed photo (the same texture on the deformed mesh) sharing the camera.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QPointF>
#include <nlohmann/json.hpp>
#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>

#include "formwork/image.h"
#include "formwork/mesh.h"
#include "mesh_view.h"

class vtkPolyData;

namespace formwork_gui {

class ImageView : public MeshView {
  Q_OBJECT

 public:
  explicit ImageView(QWidget* parent = nullptr);

  /// Shows `photo` on `rest`, its triangulation in pixel coordinates (z = 0), and fits the
  /// camera to the photo. Drops the deformed photo and the overlays.
  void SetPhoto(const formwork::Image& photo, const formwork::Mesh& rest);
  bool has_photo() const { return photo_width_ > 0; }

  /// The photo point (pixels) under widget position `position`, or nothing off the photo
  /// (or over the deformed side).
  std::optional<Eigen::Vector2d> ImagePoint(QPointF position);

  /// Draws the constraints of an image constraints document (pins with their targets,
  /// straight lines, polylines and polygons), `selected` (an index into its "constraints")
  /// highlighted. Malformed entries are skipped: the document is checked when solved. With a
  /// deformed photo, the deformed side shows the same points carried through the deformation.
  void SetConstraints(const nlohmann::json& setup, int selected = -1);
  /// The curve being drawn (clicked points so far), closed for polygons.
  void SetPending(const std::vector<Eigen::Vector2d>& points, bool closed);

  /// The painted salience per vertex of the rest mesh as a colour map over the photo; nothing
  /// hides it.
  void SetSalience(const std::optional<Eigen::VectorXd>& values);

  /// The deformed positions of the rest mesh's vertices (`#V x 3`), shown textured on the
  /// right half in compare mode; nothing: no result (the right half stays empty).
  void SetDeformed(const std::optional<formwork::Positions>& positions);
  /// The same for a deformation given on another triangulation of the photo: `rest` in photo
  /// pixels, `deformed` its vertices' deformed positions (the solve's own mesh, whose edges
  /// follow the drawn curves, so they come out exactly as solved).
  void SetDeformedMesh(const formwork::Mesh& rest, const formwork::Positions& deformed);
  /// Before (left) and after (right) side by side, one camera; off: the photo alone.
  void SetCompare(bool on);
  bool compare() const { return compare_; }

  /// Fits the camera to the photo in the (left) viewport, keeping the 2D orientation.
  void FitCamera();

  /// The photo's texture (MeshView::photo_texture), on both sides.
  vtkTexture* texture() const { return photo_texture(); }
  vtkRenderer* after_renderer() const { return after_renderer_; }
  vtkActor* after_actor() const { return after_actor_; }
  vtkActor* salience_actor() const { return salience_actor_; }
  vtkActor* after_overlay_actor() const { return after_overlay_actor_; }

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  vtkNew<vtkRenderer> after_renderer_;
  vtkNew<vtkActor> after_actor_;
  vtkNew<vtkActor> overlay_actor_;
  vtkNew<vtkActor> pending_actor_;
  vtkNew<vtkActor> salience_actor_;
  vtkNew<vtkActor> after_overlay_actor_;
  void UpdateAfterOverlay();

  vtkSmartPointer<vtkPolyData> rest_;  // the rest mesh with its texture coordinates
  formwork::Mesh rest_mesh_;
  formwork::Mesh after_rest_mesh_;  // the triangulation the deformed side shows
  std::optional<formwork::Positions> deformed_;
  nlohmann::json setup_ = nlohmann::json::object();
  int selected_ = -1;
  int photo_width_ = 0;
  int photo_height_ = 0;
  bool compare_ = false;
};

}  // namespace formwork_gui
