// SPDX-License-Identifier: MIT
// The weight-painting brush: which vertices one dab reaches and how it changes their values.
// Kept free of Qt widgets so the tests (and a script) can compute a stroke's effect exactly.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <QPointF>

#include "formwork/mesh.h"
#include "tools/view_picking.h"

namespace formwork_gui {

enum class BrushMode {
  kAdd,     ///< w += strength * falloff
  kErase,   ///< w moves towards the unpainted value 1 by strength * falloff
  kSmooth,  ///< w moves towards the mean of its edge neighbours by strength * falloff
};
enum class BrushFalloff {
  kConstant,  ///< 1 inside the radius
  kLinear,    ///< 1 - t, t = distance / radius
  kSmooth,    ///< (1 - t^2)^2: flat in the middle, no edge at the rim
};

struct BrushSettings {
  double radius = 30.0;   ///< in widget pixels, > 0
  double strength = 0.5;  ///< per dab, in (0, 1] for erase and smooth; any > 0 for add
  BrushFalloff falloff = BrushFalloff::kSmooth;
  BrushMode mode = BrushMode::kAdd;
};

/// The smallest weight painting leaves: adaptive weights must stay positive (session_solve.h).
inline constexpr double kMinimumWeight = 1e-3;

/// The falloff at t = distance / radius in [0, 1); > 0 there for every falloff.
double BrushFalloffAt(BrushFalloff falloff, double t);

/// The vertices one dab at `centre` reaches: those whose projection lies strictly within
/// `radius` pixels of `centre` and that are connected to `seed` (the vertex under the cursor)
/// by mesh edges whose both ends lie within it. The connectivity keeps a dab on the visible
/// sheet: the far side of the mesh projects into the same disc but is not reached through it.
/// Empty if `seed` itself lies outside. Sorted ascending.
std::vector<int> VerticesUnderBrush(const formwork::Mesh& mesh, const ProjectedVertices& projected, int seed,
                                    QPointF centre, double radius);

/// Applies one dab to `values` (`#V`): every vertex of `vertices` changes as the mode says,
/// weighted by the falloff of its distance from `centre`; results are clamped to
/// kMinimumWeight. Smooth uses the values before the dab for every neighbour.
void ApplyDab(const formwork::Mesh& mesh, const ProjectedVertices& projected, const std::vector<int>& vertices,
              QPointF centre, const BrushSettings& settings, Eigen::VectorXd& values);

/// "add", "erase", "smooth" and "constant", "linear", "smooth", for settings saved and shown.
const char* BrushModeName(BrushMode mode);
const char* BrushFalloffName(BrushFalloff falloff);

}  // namespace formwork_gui
