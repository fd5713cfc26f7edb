// SPDX-License-Identifier: MIT
// Defects of a triangle list that keep it from being a clean manifold mesh, found on the raw
// arrays (before OpenMesh, which silently drops non-manifold faces).
#pragma once

#include <string>
#include <vector>

#include "formwork/mesh.h"

namespace formwork {

struct MeshDefects {
  std::vector<int> zero_area_faces;     ///< faces with area <= 1e-14 * (bbox diagonal)^2
  std::vector<int> duplicate_faces;     ///< faces with the same vertex set as an earlier face
  std::vector<int> non_manifold_faces;  ///< faces that add a third face to an edge, or a
                                        ///< second face with the same edge orientation
  int non_manifold_edges = 0;           ///< edges with more than two faces or inconsistent
                                        ///< orientation
  std::vector<int> isolated_vertices;   ///< vertices no face uses

  bool any() const {
    return !zero_area_faces.empty() || !duplicate_faces.empty() || !non_manifold_faces.empty() ||
           non_manifold_edges > 0 || !isolated_vertices.empty();
  }
};

/// Finds the defects of a triangle list. `positions` is #V x 3, `faces` #F x 3 with indices in
/// range (as ReadRawMesh guarantees).
MeshDefects FindMeshDefects(const Positions& positions, const FaceIndices& faces);

}  // namespace formwork
