// SPDX-License-Identifier: MIT
// What the workbench reads for a file the user opens: a session file ("*.session.json",
// docs/sessions.md) of any kind, or a plain input (mesh, photo, paneling design) that becomes a
// new session on it. Plain functions, no Qt: the command line reads its file before a
// QApplication exists, so that an unreadable file gives one line and an exit code.
#pragma once

#include <string>

#include "formwork/mesh.h"
#include "formwork/session.h"

namespace formwork_gui {

/// A session and the mesh the workbench shows for its source.
struct WorkbenchFile {
  formwork::Session session;
  /// Mesh sessions: the source mesh (checked against the session with CheckSessionMesh).
  /// Image sessions: formwork::ImageSessionMesh of the photo (default density, no curves;
  /// pixel coordinates, z = 0), and a result stored on the solve's own triangulation (by
  /// SolveSession: scripts, the command line) is carried over to it through the solve's
  /// piecewise linear map. Paneling sessions: the design's reference surface.
  formwork::Mesh mesh;
  /// Image sessions whose stored result lies on the solve's own triangulation: those positions
  /// as the file holds them (`#V_solve x 3`, ImageSolveMesh of the setup), before they were
  /// carried over to `mesh`; empty otherwise. Exporting renders with them, as the engine does.
  formwork::Positions image_solve_positions;
  /// `path` when it is a session file, else "".
  std::string session_path;
};

/// Reads `path`: formwork::ReadSession for "*.session.json", else formwork::NewSession on it
/// (kind from the extension), then the source as WorkbenchFile::mesh says. Throws
/// formwork::Error naming the file (the session or its source) and the problem.
WorkbenchFile ReadWorkbenchFile(const std::string& path);

/// The mesh ReadWorkbenchFile shows, moved to the session's mesh result if it has one.
formwork::Mesh ReadViewableMesh(const std::string& path);

}  // namespace formwork_gui
