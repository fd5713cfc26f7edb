// SPDX-License-Identifier: MIT
#include "open_file.h"

#include <utility>

#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/image_mesh.h"
#include "formwork/mesh_io.h"
#include "formwork/paneling_design.h"
#include "formwork/session_solve.h"
#include "image_result.h"

namespace formwork_gui {

namespace {

// SolveSession stores an image session's result on the solve's own triangulation (whose
// constraint edges are the setup's curves); the workbench keeps results on the curve-free
// ImageSessionMesh it shows and paints. A result of the first kind (a session solved by a
// script or the command line) is carried over through the solve's piecewise linear map, which
// the same setup rebuilds exactly (ImageSolveMesh). A result that fits neither mesh is left for
// the document's check to refuse.
void MapImageResultToSessionMesh(WorkbenchFile& file, const formwork::Image& photo) {
  if (!file.session.result) return;
  formwork::Positions& positions = file.session.result->positions;
  if (positions.rows() == 0 || positions.rows() == file.mesh.num_vertices()) return;
  const std::string where = file.session_path.empty() ? file.session.source : file.session_path;
  formwork::SessionSolveOptions options;
  options.where = where;
  const formwork::ImageDeformationSetup setup = formwork::ImageSessionSetup(file.session, photo, options);
  const formwork::Mesh solve_mesh = formwork::ImageSolveMesh(photo.width, photo.height, setup).mesh;
  if (positions.rows() != solve_mesh.num_vertices() || positions.cols() != 3) return;
  file.image_solve_positions = positions;
  positions = MapThroughDeformation(file.mesh.positions(), solve_mesh.positions(), positions, solve_mesh.faces());
}

}  // namespace

WorkbenchFile ReadWorkbenchFile(const std::string& path) {
  WorkbenchFile file;
  if (formwork::IsSessionFileName(path)) {
    file.session = formwork::ReadSession(path);
    file.session_path = path;
  } else {
    file.session = formwork::NewSession(path);
  }
  const std::string& source = file.session.source;
  switch (file.session.kind) {
    case formwork::SessionKind::kMesh:
      file.mesh = formwork::ReadMesh(source);
      formwork::CheckSessionMesh(file.session, file.mesh, file.session_path.empty() ? source : path);
      break;
    case formwork::SessionKind::kImage: {
      const formwork::Image image = formwork::ReadImage(source);
      file.mesh = formwork::ImageSessionMesh(image.width, image.height);
      MapImageResultToSessionMesh(file, image);
      break;
    }
    case formwork::SessionKind::kPaneling:
      file.mesh = std::move(formwork::ReadPanelingDesign(source).reference);
      break;
  }
  return file;
}

formwork::Mesh ReadViewableMesh(const std::string& path) {
  WorkbenchFile file = ReadWorkbenchFile(path);
  if (file.session.kind == formwork::SessionKind::kMesh && file.session.result &&
      file.session.result->positions.rows() > 0) {
    return formwork::SessionResultMesh(file.session, file.mesh, path);
  }
  return std::move(file.mesh);
}

}  // namespace formwork_gui
