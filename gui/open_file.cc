// SPDX-License-Identifier: MIT
#include "open_file.h"

#include <utility>

#include "formwork/image.h"
#include "formwork/image_mesh.h"
#include "formwork/mesh_io.h"
#include "formwork/paneling_design.h"
#include "formwork/session_solve.h"

namespace formwork_gui {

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
      file.mesh = formwork::TriangulateImage(image.width, image.height, {}, {}, {}).mesh;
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
