// SPDX-License-Identifier: MIT
// What a deformation asks for (thesis 3.3, 3.4): the weights of the preservation energies,
// the fixed vertices, the constraints with their selections and targets, and solver options.
// Read from the constraints file of `formwork deform` (schema in docs/constraints.md) or built
// directly from C++ and Python.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"
#include "formwork/parameter.h"
#include "formwork/solver.h"
#include "formwork/surface_path.h"

namespace formwork {

/// Global weights k of eq. 3.20. A weight of 0 leaves the energy out.
struct DeformationWeights {
  double conformal = 1.0;   ///< k_conf, energy.conformal
  double areal = 1.0;       ///< k_areal, energy.areal
  double curvature = 0.0;   ///< k_pc, energy.curvature
  /// k_pos: soft positions (3.19) of all vertices towards the undeformed mesh, against rigid
  /// drift when nothing is fixed (the thesis uses 0.001).
  double position = 0.0;
  std::string conformal_form = "incircle";  ///< "incircle" (3.21), "cotangent" (3.9), "angle" (3.11)
  /// Optional `#V` adaptive weights multiplying the preservation energies per vertex (3.5).
  std::optional<Eigen::VectorXd> vertex_weights;
};

/// One constraint of the constraints list.
struct DeformationConstraint {
  /// "length", "area", "normal_curvature", "path_curvature", "position", "triangle_metric",
  /// "curvature" (per-vertex principal-curvature targets of curvature-domain processing, 3.6;
  /// built by curvature_processing.h, not read from constraints files), or "energy": any
  /// registered energy block named by `energy_id` (a plugin's, too).
  std::string type;
  /// "energy": the block's id and its declared parameters as given (resolved against the
  /// declaration when the block is created; a constraint's `weight` is put in as "weight").
  std::string energy_id;
  ParameterValues parameters;
  /// Where it came from, for messages and reports: "constraints[2] (area)".
  std::string label;
  SurfacePath path;           ///< length, normal_curvature, path_curvature
  std::vector<int> faces;     ///< area, triangle_metric
  std::vector<int> vertices;  ///< position
  /// Exactly one of target and factor for scalar constraints: an absolute target, or a factor
  /// of the value measured on the undeformed mesh.
  std::optional<double> target;
  std::optional<double> factor;
  /// Position constraints: the selected vertices move by `translate`.
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();
  /// Position constraints: false (default) fixes the moved vertices (hard, 3.3.2); true makes
  /// them the soft energy 3.19.
  bool soft = false;
  /// triangle_metric: per-face targets (layout of energy.triangle_metric); curvature: `2 #V`
  /// targets, kappa1 and kappa2 interleaved (layout of energy.curvature).
  Eigen::VectorXd element_targets;
  /// curvature only: empty for point targets, else `2 #V` upper ends of interval targets
  /// [element_targets, element_upper_targets] (energy.curvature's upper_targets_per_element).
  Eigen::VectorXd element_upper_targets;
  /// curvature: radius of the region B in mean edge lengths of the reference (energy.curvature's
  /// "scale"); 0 is the barycentric region.
  double scale = 0;
  /// The weight k of this constraint's energy; unset means the energy block's default.
  std::optional<double> weight;
};

struct DeformationSetup {
  DeformationWeights weights;
  std::vector<int> fixed;  ///< vertices held at their undeformed positions (sorted, unique)
  std::vector<DeformationConstraint> constraints;
  /// The solver's defaults, except eps_F (2.47) = 1e-7: the preservation energies have a
  /// non-zero minimum (conformal: 2 per unit area), and after the shape has settled, the
  /// remaining drift along near-rigid modes lowers F by ~1e-9 relative per step for hundreds of
  /// steps without visible change.
  SolverOptions solver = [] {
    SolverOptions options;
    options.function_tolerance = 1e-7;
    return options;
  }();
  /// Where the minimizer starts: `#V x 3` positions (finite), e.g. the previous result when a
  /// slider or a dragged handle changes a target a little (a live re-solve then takes a few
  /// iterations instead of the whole way from the reference). Unset: the reference's positions.
  /// Only the start changes: the energies still measure against the reference, targets given
  /// as factors are still factors of the reference's values, and hard-constrained vertices are
  /// put at their targets first. Deform throws formwork::Error for a wrong size, a non-finite
  /// value, or (planar) a z that differs from the mesh's.
  std::optional<Positions> initial_positions;
  /// A start that is expensive to compute (image deformation's straight-line start): Deform
  /// runs it on a second thread while it builds its first problem, which needs no positions,
  /// and starts from its result as from initial_positions (checked the same way); an empty
  /// optional means "start from the reference". Only with initial_positions unset. It must
  /// only read what it captures (Deform changes nothing it could see); what it throws, Deform
  /// throws.
  std::function<std::optional<Positions>()> initial_positions_provider;
  /// Iterative re-initialization (3.4): after a solve, the result becomes the reference of the
  /// preservation energies and the solve is repeated, this many extra times.
  int reinitializations = 0;
  /// Planar deformation (image deformation, 3.5): vertices move only in x and y, two unknowns
  /// each (z is held by a Ceres SubsetManifold), and a trial point that flips the orientation
  /// of a face in the xy-plane is rejected by the line search (the metric energies alone cannot
  /// see a mirrored triangle). The reference mesh must lie in a plane z = const with every face
  /// of non-zero signed area.
  bool planar = false;
};

/// Builds a setup from the JSON document of a constraints file (see docs/constraints.md),
/// resolving every selector on `mesh`. `source` names the file in messages. Throws
/// formwork::Error with a one-line message naming the file, the entry (e.g.
/// "constraints[2] (area): patch.sphere") and the problem: unknown keys, wrong types, empty
/// selections, both or neither of target and factor.
DeformationSetup ParseDeformationSetup(const nlohmann::json& document, const Mesh& mesh,
                                       const std::string& source);

/// Reads and parses a constraints file; JSON syntax errors name the line and column.
DeformationSetup ReadDeformationSetup(const std::string& path, const Mesh& mesh);

}  // namespace formwork
