// SPDX-License-Identifier: MIT
// The 3D view of formwork-gui: a QVTKOpenGLNativeWidget that shows one mesh on a gradient
// background with trackball camera interaction, flat or smooth shading, an optional wireframe
// overlay, reflection lines (zebra stripes) to judge continuity, and a scalar map per vertex
// or per face with a legend.
#pragma once

#include <QSize>
#include <QString>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>

#include "color_map.h"
#include "formwork/image.h"
#include "formwork/mesh.h"

namespace formwork_gui {

enum class Shading {
  kFlat,    ///< one normal per triangle: shows the facets
  kSmooth,  ///< Phong interpolation of the angle-weighted vertex normals
};

/// What a scalar map is defined on.
enum class MapDomain { kVertex, kFace };

/// Texture coordinates of `rest`'s vertices (pixel coordinates) on a `width` x `height`
/// photo: (x / width, y / height). Texture row j is photo row j, so a y-down mesh shows the
/// photo upright without flipping anything.
vtkSmartPointer<vtkFloatArray> PhotoTextureCoordinates(const formwork::Positions& rest, int width, int height);

class MeshView : public QVTKOpenGLNativeWidget {
  Q_OBJECT

 public:
  explicit MeshView(QWidget* parent = nullptr);

  /// Shows `mesh` (replacing the previous one, and any scalar map) and, with `reset_camera`,
  /// resets the camera to fit it. The view keeps its own VTK copy of the geometry.
  void SetMesh(const formwork::Mesh& mesh, bool reset_camera = true);
  /// New positions for the mesh on screen (same vertex count and faces), keeping the camera
  /// and the scalar map.
  void UpdatePositions(const formwork::Mesh& mesh);
  bool has_mesh() const { return has_mesh_; }

  /// Shows `photo` on the surface: each vertex shows the photo where it lies in `rest` (`#V x
  /// 3`, pixel coordinates; texture coordinates PhotoTextureCoordinates), in the photo's own
  /// colours without shading, front and back alike, whenever no map and no reflection lines
  /// are drawn. New positions (UpdatePositions) keep the coordinates, so a deformed mesh shows
  /// the deformed photo. SetMesh drops the photo. Throws formwork::Error "photo texture: ..."
  /// when `rest` does not have the shown mesh's vertex count.
  void SetPhotoTexture(const formwork::Image& photo, const formwork::Positions& rest);
  bool has_photo_texture() const { return photo_coordinates_.Get() != nullptr; }
  vtkTexture* photo_texture() const { return photo_texture_; }

  /// Looks at the mesh from the front (down -z, y up; with a photo texture from -z with y down,
  /// so the photo is upright) from a distance at which its bounding sphere fills the view.
  void ResetView();

  void SetShading(Shading shading);
  Shading shading() const { return shading_; }
  /// Draws the triangle edges over the surface.
  void SetWireframe(bool on);
  bool wireframe() const { return wireframe_; }
  /// Reflection lines: the surface mirrors an environment of parallel light stripes; the
  /// stripes' texture coordinate at a vertex is the angle between the view vector reflected
  /// about the vertex normal and the camera's up direction, `stripes` stripe pairs over 180
  /// degrees, recomputed whenever the camera moves. Stripes stay continuous across a G1
  /// surface and kink or jump where the normal does. A scalar map stays selected but is not
  /// drawn while the stripes are on.
  void SetReflectionLines(bool on);
  bool reflection_lines() const { return reflection_lines_; }
  void SetReflectionStripes(int stripes);
  int reflection_stripes() const { return reflection_stripes_; }

  /// Colours the surface by `values` (`#V` for kVertex, `#F` for kFace) through `scale` over
  /// `range`, with a legend titled `title`. Throws formwork::Error "map <title>: ..." when the
  /// count does not fit the mesh.
  void ShowScalars(const Eigen::VectorXd& values, MapDomain domain, ColorScale scale,
                   MapRange range, const QString& title);
  /// A new range (and so legend) for the map on screen.
  void SetScalarRange(MapRange range);
  /// Back to the plain surface colour, no legend.
  void HideScalars();
  bool showing_scalars() const { return showing_scalars_; }
  /// The map's lookup table (null when no map is shown).
  vtkLookupTable* lookup_table() const { return lookup_table_; }

  /// The renderer holding the mesh actor, for props added on top (overlays) and for tests.
  vtkRenderer* renderer() const { return renderer_; }
  /// The mesh actor: its property sets the surface look.
  vtkActor* actor() const { return actor_; }
  vtkPolyDataMapper* mapper() const { return mapper_; }
  /// The geometry on screen (null before SetMesh).
  vtkPolyData* poly_data() const { return poly_data_; }
  /// The legend of the scalar map.
  vtkScalarBarActor* scalar_bar() const { return scalar_bar_; }
  vtkTexture* reflection_texture() const { return stripe_texture_; }

  /// The preferred size of the view; the main window sizes itself around it.
  void set_preferred_size(const QSize& size) { preferred_size_ = size; updateGeometry(); }
  QSize sizeHint() const override { return preferred_size_; }

  /// Renders now (and schedules a Qt repaint).
  void Redraw();

 private:
  void UpdateSurfaceLook();
  void UpdateReflectionCoordinates();

  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
  vtkNew<vtkScalarBarActor> scalar_bar_;
  vtkNew<vtkTexture> stripe_texture_;
  vtkNew<vtkTexture> photo_texture_;
  // The photo's texture coordinates of the shown mesh (null: no photo).
  vtkSmartPointer<vtkFloatArray> photo_coordinates_;
  vtkSmartPointer<vtkPolyData> poly_data_;
  // The angle-weighted vertex normals: the point normals in smooth shading, and what the
  // reflection lines reflect about in both modes.
  vtkSmartPointer<vtkDataArray> vertex_normals_;
  vtkSmartPointer<vtkLookupTable> lookup_table_;
  ColorScale scale_ = ColorScale::kSequential;
  bool has_mesh_ = false;
  bool showing_scalars_ = false;
  Shading shading_ = Shading::kSmooth;
  bool wireframe_ = false;
  bool reflection_lines_ = false;
  int reflection_stripes_ = 12;
  // Modification times of the camera and geometry the reflection coordinates were made for.
  vtkMTimeType reflection_camera_time_ = 0;
  vtkMTimeType reflection_geometry_time_ = 0;
  QSize preferred_size_{1024, 768};
};

}  // namespace formwork_gui
