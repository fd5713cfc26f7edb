// SPDX-License-Identifier: MIT
// The constraints the user builds with the GUI's tools, kept as the user made them (a curve is
// its clicked control vertices, not the path between them) and turned into the constraints
// document of docs/constraints.md for each solve, so the GUI's solve, a saved session and
// `formwork deform` read exactly the same setup.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <QObject>
#include <nlohmann/json.hpp>

#include "formwork/deformation.h"
#include "formwork/mesh.h"
#include "formwork/surface_path.h"

namespace formwork_gui {

struct ToolConstraint {
  /// "length", "normal_curvature", "path_curvature" (on a curve), "area" (on a patch) or
  /// "position" (a handle).
  std::string type = "length";
  std::string name;  ///< optional, shown in reports
  /// Curves: the clicked vertices, joined by shortest paths along edges
  /// (formwork::ShortestSurfacePath); closed joins the last to the first.
  std::vector<int> control_vertices;
  bool closed = false;
  std::vector<int> faces;     ///< area
  std::vector<int> vertices;  ///< position: the handle
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();  ///< position
  /// Scalar constraints: `value` is a factor of the value on the input mesh, or an absolute
  /// target in the mesh's units.
  bool use_factor = true;
  double value = 1.0;
  std::optional<double> weight;  ///< unset: the energy block's default
  /// From the last solve: the absolute target and the value measured on its result
  /// (position: the mean displacement of the handle).
  std::optional<double> target_value;
  std::optional<double> achieved;
  /// A constraints-file entry the tools cannot edit (a plane path, a sphere patch, an energy
  /// block, ...: a setup written by a script or read from a session), kept as it was and
  /// written back unchanged; null for the tools' own constraints.
  nlohmann::json raw;
};

/// Whether `type` is defined on a curve.
bool IsCurveType(const std::string& type);

/// The surface path of a curve constraint on `mesh`; throws formwork::Error (from the
/// selector) with fewer than two control vertices.
formwork::SurfacePath CurvePath(const formwork::Mesh& mesh, const ToolConstraint& constraint);

/// The soft position weight k_pos (energy.position, thesis eq. 3.19) the GUI's own setups get
/// while nothing holds the mesh in place (no fixed vertices, no handle): the conformal and areal
/// energies do not change under translations and rotations (and the conformal one under
/// scaling), so J^T J has those motions as a null space and the solver's steps drift the
/// whole mesh along it. The thesis uses 0.001 against this (3.3.2).
constexpr double kDriftPositionWeight = 1e-3;

/// Solver limits the GUI sets for its solves.
struct SolveLimits {
  int max_iterations = 50;
  int threads = 2;
};

class ConstraintSet : public QObject {
  Q_OBJECT

 public:
  explicit ConstraintSet(QObject* parent = nullptr) : QObject(parent) {}

  int size() const { return static_cast<int>(items_.size()); }
  const ToolConstraint& at(int index) const { return items_.at(index); }
  const std::vector<ToolConstraint>& items() const { return items_; }
  /// Vertices held where they are (hard), sorted.
  const std::vector<int>& fixed() const { return fixed_; }
  /// Whether anything holds the mesh in place: fixed vertices or a handle.
  bool holds_mesh() const;
  /// The "weights"."position" ToSetupJson writes: the setup's own when it has one, else
  /// kDriftPositionWeight while nothing holds the mesh and the set's weights are the GUI's
  /// defaults (the setup had no "weights"), else 0 (the engine's default).
  double position_weight() const;
  /// Sets "weights"."position" (>= 0, finite; anything else throws formwork::Error
  /// "weights.position: ..."). The weights object then belongs to the setup and keeps this
  /// value whatever is fixed later.
  void SetPositionWeight(double weight);

  /// Appends; returns the new index.
  int Add(ToolConstraint constraint);
  void Replace(int index, ToolConstraint constraint);
  void Remove(int index);
  void SetFixed(std::vector<int> vertices);
  void Clear();

  /// The constraints document (docs/constraints.md) of the set: the other keys of the setup
  /// it was loaded from (FromSetupJson; preservation weights default to conformal 1, areal 1
  /// and position_weight()), `fixed`, one entry per constraint in order (so entry i is item i and its report label
  /// is "constraints[i] (...)"), and the solver limits over the loaded solver options.
  nlohmann::json ToSetupJson(const SolveLimits& limits) const;
  /// Replaces the set by the constraints document `setup` (a JSON object; anything else is an
  /// empty set): each entry the tools make (a curve given by vertices, a patch given by faces,
  /// a translated vertex list) becomes an editable item, every other entry a `raw` one; a
  /// `fixed` list of one vertex list becomes fixed(), other keys are kept for ToSetupJson.
  /// ToSetupJson(limits) of the result gives `setup` back up to the defaults it spells out
  /// ("closed": false, the weights, the solver's max_iterations and threads). Returns the
  /// setup's solver.max_iterations if it has one.
  std::optional<int> FromSetupJson(const nlohmann::json& setup);

  /// Takes target and achieved values from a deformation's report (matched by entry index).
  void SetOutcomes(const std::vector<formwork::ConstraintOutcome>& outcomes);
  /// Forgets them (the setup changed since).
  void ClearOutcomes();

 Q_SIGNALS:
  /// Items were added, removed or edited (not just outcomes).
  void Changed();
  void OutcomesChanged();

 private:
  std::vector<ToolConstraint> items_;
  std::vector<int> fixed_;
  // The loaded setup's keys the tools do not edit (weights, solver options, description, a
  // `fixed` of other selectors): written back as they were.
  nlohmann::json kept_ = nlohmann::json::object();
};

}  // namespace formwork_gui
