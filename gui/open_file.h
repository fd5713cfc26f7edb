// SPDX-License-Identifier: MIT
// What the viewer reads for a file the user opens: a mesh file, or a mesh session file
// ("*.session.json", docs/sessions.md) shown as its result, or its source before a solve.
#pragma once

#include <string>

#include "formwork/mesh.h"

namespace formwork_gui {

/// formwork::ReadSessionMesh for "*.session.json", else formwork::ReadMesh. Throws
/// formwork::Error naming the file, as the CLI does for the same file.
formwork::Mesh ReadViewableMesh(const std::string& path);

}  // namespace formwork_gui
