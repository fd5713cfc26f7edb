// SPDX-License-Identifier: MIT
// An image deformation's result carried over to the triangulated photo the workbench shows and
// paints (formwork::ImageSessionMesh). The solve runs on its own triangulation, whose
// constraint edges are the user's curves; the document's mesh is the constraint-free one, so the
// result it stores is the solve's piecewise linear map evaluated at the document's vertices.
#pragma once

#include "formwork/mesh.h"

namespace formwork_gui {

/// Where the deformation maps each of `points` (`#P x 3`, pixel coordinates, z ignored): the
/// point is located in the triangle of (`solve_rest`, `faces`) that contains it (the nearest
/// one, for points on the domain's border up to rounding), and its barycentric coordinates
/// there are applied to `solve_deformed`. Returns `#P x 3` with z = 0. Exact for the solve's own
/// vertices; linear in between, as the rendered photo is. Throws formwork::Error "image result:
/// ..." for mismatched sizes or an empty triangulation.
formwork::Positions MapThroughDeformation(const formwork::Positions& points, const formwork::Positions& solve_rest,
                                          const formwork::Positions& solve_deformed,
                                          const formwork::FaceIndices& faces);

}  // namespace formwork_gui
