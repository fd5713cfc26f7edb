// SPDX-License-Identifier: MIT
// Reading and writing meshes in OFF, OBJ, PLY (ASCII and binary) and STL (ASCII and binary).
// Parsing is done by OpenMesh; Formwork adds the checks OpenMesh does not make (non-finite
// coordinates, out-of-range indices, truncated files, non-manifold edges, zero-area faces,
// isolated vertices) and reports each with the file and the line where it applies.
#pragma once

#include <string>
#include <vector>

#include "formwork/mesh.h"
#include "formwork/mesh_defects.h"

namespace formwork {

/// The file formats Formwork reads and writes, chosen by file extension (case-insensitive).
enum class MeshFormat { kOff, kObj, kPly, kStl };

/// Returns the format for a path's extension; throws formwork::Error naming the file if the
/// extension is not one of .off .obj .ply .stl.
MeshFormat MeshFormatFromPath(const std::string& path);

/// A mesh as it is in the file, before any manifold check: positions and triangles (polygons
/// are fan-triangulated), with the source line of each element (0 where the format is binary).
struct RawMesh {
  std::string path;
  Positions positions;                 ///< #V x 3
  FaceIndices faces;                   ///< #F x 3 (after fan triangulation)
  std::vector<int> vertex_lines;       ///< #V source lines, 0 if unknown
  std::vector<int> face_lines;         ///< #F source lines, 0 if unknown
};

/// Reads the elements of a file. Throws formwork::Error ("file:line: problem") if the file is
/// missing, empty, truncated, not of its extension's format, has non-finite coordinates or
/// out-of-range face indices. STL triangle soups are merged by exact position.
RawMesh ReadRawMesh(const std::string& path);

/// What to do with defects that still leave a usable mesh.
struct MeshReadOptions {
  /// Refuse meshes with zero-area faces, duplicate faces, non-manifold edges or isolated
  /// vertices (the default, for processing). When false, zero-area faces and isolated vertices
  /// are kept, duplicate faces and faces that would create non-manifold edges are dropped.
  bool refuse_defects = true;
};

/// Reads a mesh. Throws formwork::Error naming the file, line and problem (see ReadRawMesh and
/// MeshReadOptions). Vertex and face order follow the file.
Mesh ReadMesh(const std::string& path, const MeshReadOptions& options = {});

struct MeshWriteOptions {
  bool binary = false;           ///< binary PLY/STL; ignored for OFF/OBJ
  bool allow_overwrite = false;  ///< replace an existing file
  bool write_attributes = true;  ///< PLY: per-vertex and per-face scalar attributes (double)
};

/// Writes a mesh (format by extension) to a temporary file next to `path` and renames it, so a
/// failed write never leaves a partial file. OFF, OBJ and PLY (ASCII and binary) keep every
/// coordinate and attribute exactly: text holds the shortest decimal that reads back to the same
/// double, binary PLY the doubles themselves ("property double x"), and ReadMesh reads them back
/// bit for bit. STL stores single precision (its binary form is float32 by specification):
/// relative error below 6e-8. Throws formwork::Error if `path` exists and `allow_overwrite` is
/// false, or if the write fails.
void WriteMesh(const Mesh& mesh, const std::string& path, const MeshWriteOptions& options = {});

}  // namespace formwork
