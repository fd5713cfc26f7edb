// SPDX-License-Identifier: MIT
// Internal: OFF, OBJ and PLY writers that keep double precision. OpenMesh 9's writers convert
// every point to float32 before formatting it (the PLY header even says "property float x"),
// so a mesh written and read back differs by up to half a float32 ulp, and curvatures
// recomputed from it can differ far more (second differences of positions at the edge scale).
// These writers store the same files with every coordinate exact.
#pragma once

#include <ostream>

#include "formwork/mesh.h"

namespace formwork::internal {

/// OFF: "OFF", "#V #F 0", one "x y z" line per vertex, one "3 i j k" line per face. Each
/// coordinate is the shortest decimal that reads back (strtod) to the same double.
void WriteOffFile(std::ostream& out, const Mesh& mesh);

/// OBJ: one "v x y z" line per vertex (shortest round-trip decimals), one "f i j k" per face
/// (1-based).
void WriteObjFile(std::ostream& out, const Mesh& mesh);

/// PLY 1.0, ASCII or binary little endian: vertex properties "double x, y, z", then, when
/// `attributes` is true, one "double NAME" property per vertex attribute of `mesh`; faces as
/// "list uchar int vertex_indices", then one "double NAME" property per face attribute. ASCII
/// values are shortest round-trip decimals, binary values the IEEE 754 bytes themselves.
void WritePlyFile(std::ostream& out, const Mesh& mesh, bool binary, bool attributes);

}  // namespace formwork::internal
