// SPDX-License-Identifier: MIT
// Internal: a pass over a mesh file before OpenMesh parses it. OpenMesh neither reports line
// numbers nor rejects non-finite coordinates, out-of-range indices or truncated files (it may
// read garbage); this scanner checks those and records the source line of every element.
#pragma once

#include <string>
#include <vector>

#include "formwork/mesh_io.h"

namespace formwork::internal {

struct ScannedElements {
  bool binary = false;            ///< binary encodings get no line numbers
  int num_vertices = -1;          ///< as declared or counted; -1 if unknown (binary)
  int num_polygons = -1;
  std::vector<int> vertex_lines;  ///< per vertex, 1-based (empty for binary)
  std::vector<int> polygon_lines; ///< per polygon as in the file, before triangulation
  /// Text formats except STL, and binary PLY whose elements up to the vertices have a fixed
  /// size: the coordinates in the file's own precision. OpenMesh's readers parse into single
  /// precision, which would lose digits of meshes Formwork wrote itself.
  std::vector<Eigen::Vector3d> vertex_positions;
};

/// Reads `contents` of `path` in `format`; throws formwork::Error "path:line: problem" on an
/// empty file, wrong format, truncation, a non-finite coordinate or an index out of range.
ScannedElements ScanMeshFile(const std::string& path, const std::string& contents, MeshFormat format);

/// `contents` with '#' comments and blank lines removed (lines otherwise unchanged).
std::string StripHashComments(const std::string& contents);

}  // namespace formwork::internal
