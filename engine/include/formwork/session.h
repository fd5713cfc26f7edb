// SPDX-License-Identifier: MIT
// A session: one piece of work on one input (a mesh to deform, a photo to straighten, a
// paneling design), with what the user set up for it (the constraints document), the fields
// painted on it (adaptive weights, thresholds) and the last result. Saved as a versioned JSON
// file beside the input, so a script, the command line and the GUI reopen exactly the same
// state. Schema: docs/sessions.md.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"

namespace formwork {

/// The newest session format this build reads and the one it writes. Files with a larger
/// "version" are refused (they may hold data this build would silently drop).
inline constexpr int kSessionFormatVersion = 1;

/// What the session's source is, and so what its setup document means.
enum class SessionKind {
  kMesh,      ///< a triangle mesh (OFF, OBJ, PLY, STL); setup: a constraints file (docs/constraints.md)
  kImage,     ///< a photo (PNG, JPEG, ...); setup: an image constraints file (docs/image_deformation.md)
  kPaneling,  ///< a paneling design file (docs/paneling.md); setup: {"mode": ...} or empty
};

/// "mesh", "image", "paneling".
const char* SessionKindName(SessionKind kind);
/// The kind named `name`; throws formwork::Error naming `where` and the known names.
SessionKind ParseSessionKind(const std::string& name, const std::string& where);
/// The kind a source file implies by its extension (case-insensitive): mesh formats, image
/// formats (.png, .jpg, .jpeg, .bmp, .tga), .json for paneling designs. Throws formwork::Error
/// naming `path` for any other extension.
SessionKind SessionKindFromSource(const std::string& path);

/// A named per-element field painted or computed on the source: per vertex of the mesh (mesh
/// sessions), of the triangulated photo (image sessions) or per curve-network sample
/// (paneling sessions).
struct SessionField {
  std::string domain = "vertex";  ///< "vertex" or "sample"
  Eigen::VectorXd values;         ///< finite
};

/// The last result of solving the session.
struct SessionResult {
  /// Mesh sessions: the deformed `#V x 3` positions of the source mesh (connectivity is the
  /// source's). Image sessions: the deformed `#V x 3` pixel positions of the triangulated photo.
  /// Paneling sessions: empty (the report holds the panels).
  Positions positions;
  /// The report of the run (as `formwork deform --report`, `formwork image --report` or
  /// `formwork panel --json` writes it).
  nlohmann::json report = nlohmann::json::object();
};

struct Session {
  SessionKind kind = SessionKind::kMesh;
  /// The input file, as an absolute, lexically normalized path while in memory. Written
  /// relative to the session file's folder, so a session and its input can move together.
  std::string source;
  /// Vertex and face counts of the mesh source when the session was saved (0 if unknown), so a
  /// session whose mesh has since been replaced is refused instead of misapplying its fields.
  int source_vertices = 0;
  int source_faces = 0;
  /// The constraints document (kind-dependent, see SessionKind). Validated when solved, by
  /// exactly the parser of the corresponding file, not when the session is read.
  nlohmann::json setup = nlohmann::json::object();
  /// Painted fields by name. Mesh sessions apply "adaptive_weights" (per vertex, > 0) as the
  /// adaptive weights of the preservation energies (thesis 3.5); other names are kept for the
  /// GUI and scripts.
  std::map<std::string, SessionField> fields;
  std::optional<SessionResult> result;
  /// GUI state (camera, visible maps). Opaque to the engine; written back as read.
  nlohmann::json view = nlohmann::json::object();
};

/// A session on `source` (made absolute) with its kind from the extension, or `kind` if given,
/// nothing set up and no result. Does not read the source.
Session NewSession(const std::string& source, std::optional<SessionKind> kind = std::nullopt);

/// Reads a session file. Throws formwork::Error with a one-line message naming the file (and
/// the line for JSON syntax errors, the entry otherwise): not a session file, a "version"
/// newer than kSessionFormatVersion ("written by a newer Formwork"), unknown keys, wrong types,
/// non-finite field values or positions, a result whose positions are not `#V x 3`. The source
/// path is resolved against the file's folder; the source itself is not opened.
Session ReadSession(const std::string& path);

/// The JSON document of `session` as WriteSession writes it, with the source relative to
/// `session_folder` (the folder the file will live in; absolute if it is on another root).
nlohmann::json SessionToJson(const Session& session, const std::string& session_folder);

/// Writes `session` to `path` atomically (temporary file + rename: an interrupted write leaves
/// an existing file as it was). Doubles are written so that they read back bit for bit.
/// Throws formwork::Error naming `path` if it cannot be written, or if it is the session's own
/// source (inputs are never overwritten).
void WriteSession(const Session& session, const std::string& path);

/// Checks that `mesh` (the session's source, just read) is the mesh the session was saved
/// with, as far as its counts tell, and that every "vertex" field has one value per vertex
/// and a mesh result `#V` rows. Throws formwork::Error naming `where` (the session file) and
/// the mismatch. Records the counts in `session` if it had none.
void CheckSessionMesh(Session& session, const Mesh& mesh, const std::string& where);

/// The mesh a viewer shows for the mesh session file `path`: its source mesh (read, and
/// checked with CheckSessionMesh), moved to the result's positions if the session has a
/// result. Throws formwork::Error naming `path` for a session of another kind, and the errors
/// of ReadSession and ReadMesh.
Mesh ReadSessionMesh(const std::string& path);

/// Whether `path` names a session file by its name: "*.session.json" (case-insensitive), the
/// name the GUI and the example scripts give them.
bool IsSessionFileName(const std::string& path);

}  // namespace formwork
