// SPDX-License-Identifier: MIT
// Global topology of a manifold triangle mesh: boundary loops, connected components, genus.
#pragma once

#include <vector>

#include "formwork/mesh.h"

namespace formwork {

/// Each boundary loop as its ordered vertex indices (following boundary half-edges).
std::vector<std::vector<int>> BoundaryLoops(const Mesh& mesh);

/// Number of connected components of faces (isolated vertices are not counted).
int ConnectedComponents(const Mesh& mesh);

/// Genus of an orientable surface, summed over components: from the Euler characteristic
/// chi = V - E + F (isolated vertices excluded), components c and boundary loops b,
/// g = (2c - b - chi) / 2. Returns -1 for an empty mesh.
int Genus(const Mesh& mesh);

}  // namespace formwork
