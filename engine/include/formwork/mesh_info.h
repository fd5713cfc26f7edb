// SPDX-License-Identifier: MIT
// The facts `formwork info` reports about a mesh file: size, topology, bounding box, defects.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "formwork/geometry.h"
#include "formwork/mesh_defects.h"

namespace formwork {

struct MeshInfo {
  std::string path;
  int vertices = 0;
  int faces = 0;
  int edges = 0;
  int genus = -1;            ///< -1 when undefined (empty, or non-manifold faces were dropped)
  int boundary_loops = 0;
  int connected_components = 0;
  double surface_area = 0;
  BoundingBox bounding_box;
  int zero_area_faces = 0;
  int duplicate_faces = 0;
  int non_manifold_edges = 0;
  int isolated_vertices = 0;
  /// One line per kind of defect, "file:line: problem" at the first occurrence.
  std::vector<std::string> defect_messages;

  /// snake_case keys: vertices, faces, edges, genus (null if undefined), boundary_loops, ...
  nlohmann::json ToJson() const;
  /// Aligned human-readable lines.
  std::string ToText() const;
};

/// Reads a mesh file and reports on it, defects included (they are counted, not refused).
/// Throws formwork::Error only if the file cannot be read at all (see ReadRawMesh).
MeshInfo InspectMeshFile(const std::string& path);

}  // namespace formwork
