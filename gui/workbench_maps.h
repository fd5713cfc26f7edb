// SPDX-License-Identifier: MIT
// The scalar maps the workbench can show on the document's mesh, by id:
//  - "kappa1", "kappa2", "mean", "gaussian": the principal, mean and Gaussian curvature of the
//    shown mesh (formwork::ComputeCurvatureField at scale 0, the curvature energies' own).
//  - "kappa1_change", "kappa2_change" (mesh sessions with a result): achieved minus original
//    principal curvature per vertex, the result's against the source's.
//  - "kappa1_error", "kappa2_error" (when the session has vertex fields "target_kappa1" and
//    "target_kappa2", as curvature processing's targets are stored): achieved minus target.
//  - "energy" (mesh sessions with a result): the energy F = sum r^2 of the solve's terms on
//    each face of the result (formwork::DeformationFaceEnergies of the session's setup, with
//    its painted adaptive weights, at the result's positions): a face map that shows where a
//    deformation strains the surface. "energy:TERM" is one term's share (the terms are named
//    as in the report's block_energies: energy.conformal, energy.areal, constraints[0] (...)),
//    listed once "energy" has been computed for the current result.
//  - "field:NAME": a painted or computed per-vertex field of the session.
// Signed quantities are symmetric (a diverging map centred at zero); fields are sequential
// unless they take both signs.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QString>
#include <nlohmann/json.hpp>

#include "color_map.h"
#include "formwork/curvature_field.h"
#include "formwork/face_energies.h"
#include "formwork/mesh.h"
#include "mesh_view.h"

namespace formwork_gui {

class WorkbenchDocument;

struct MapInfo {
  QString id;
  QString label;  ///< for menus and the legend
};

struct MapValues {
  QString id;
  QString label;
  MapDomain domain = MapDomain::kVertex;
  Eigen::VectorXd values;  ///< finite; `#V` or `#F`
  bool symmetric = false;  ///< centred at zero by default
  ColorScale scale = ColorScale::kSequential;
};

class WorkbenchMaps {
 public:
  explicit WorkbenchMaps(const WorkbenchDocument* document) : document_(document) {}

  /// The maps that make sense for the document now, in menu order.
  std::vector<MapInfo> Available() const;
  /// The values of map `id`. Throws formwork::Error "map <id>: <problem>" for an id not in
  /// Available().
  MapValues Compute(const QString& id);
  /// Forget cached curvature (after the mesh or the result changed).
  void Invalidate();

 private:
  const formwork::CurvatureField& ShownCurvature();
  const formwork::CurvatureField& SourceCurvature();
  const formwork::FaceEnergies& ResultEnergies();

  const WorkbenchDocument* document_;
  std::optional<formwork::CurvatureField> shown_curvature_;
  std::optional<formwork::CurvatureField> source_curvature_;
  std::optional<formwork::FaceEnergies> result_energies_;
  // What result_energies_ was computed from: the setup, weights and result can change without
  // a mesh change (a new setup, a painted stroke), so the cache checks them itself.
  struct EnergyInputs {
    nlohmann::json setup;
    Eigen::VectorXd weights;
    formwork::Positions positions;
    bool operator==(const EnergyInputs& other) const {
      return setup == other.setup && weights.size() == other.weights.size() && weights == other.weights &&
             positions.rows() == other.positions.rows() && positions == other.positions;
    }
  };
  EnergyInputs EnergyInputsNow() const;
  std::optional<EnergyInputs> energy_inputs_;
};

}  // namespace formwork_gui
