// SPDX-License-Identifier: MIT
#include "open_file.h"

#include "formwork/mesh_io.h"
#include "formwork/session.h"

namespace formwork_gui {

formwork::Mesh ReadViewableMesh(const std::string& path) {
  return formwork::IsSessionFileName(path) ? formwork::ReadSessionMesh(path) : formwork::ReadMesh(path);
}

}  // namespace formwork_gui
