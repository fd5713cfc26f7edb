// SPDX-License-Identifier: MIT
#include "workbench_maps.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/plugin_loader.h"
#include "workbench_document.h"

namespace formwork_gui {
namespace {

const char kFieldPrefix[] = "field:";
const char kEnergyPrefix[] = "energy:";

bool HasResultPositions(const formwork::Session& session) {
  return session.result && session.result->positions.rows() > 0;
}

bool HasVertexField(const formwork::Session& session, const std::string& name) {
  const auto found = session.fields.find(name);
  return found != session.fields.end() && found->second.domain == "vertex";
}

}  // namespace

std::vector<MapInfo> WorkbenchMaps::Available() const {
  std::vector<MapInfo> maps;
  if (!document_->has_mesh()) return maps;
  const formwork::Session& session = document_->session();
  maps.push_back({"kappa1", QObject::tr("kappa1 (max. principal curvature)")});
  maps.push_back({"kappa2", QObject::tr("kappa2 (min. principal curvature)")});
  maps.push_back({"mean", QObject::tr("Mean curvature H")});
  maps.push_back({"gaussian", QObject::tr("Gaussian curvature K")});
  if (session.kind == formwork::SessionKind::kMesh && HasResultPositions(session)) {
    maps.push_back({"kappa1_change", QObject::tr("kappa1 change (result - source)")});
    maps.push_back({"kappa2_change", QObject::tr("kappa2 change (result - source)")});
    maps.push_back({"energy", QObject::tr("Energy per face (all terms)")});
    if (result_energies_) {
      for (const std::string& term : result_energies_->terms) {
        maps.push_back({QString::fromStdString(kEnergyPrefix + term),
                        QObject::tr("Energy per face: %1").arg(QString::fromStdString(term))});
      }
    }
  }
  if (HasVertexField(session, "target_kappa1") && HasVertexField(session, "target_kappa2")) {
    maps.push_back({"kappa1_error", QObject::tr("kappa1 achieved - target")});
    maps.push_back({"kappa2_error", QObject::tr("kappa2 achieved - target")});
  }
  for (const auto& [name, field] : session.fields) {
    if (field.domain != "vertex") continue;
    maps.push_back({QString::fromStdString(kFieldPrefix + name),
                    QObject::tr("Field %1").arg(QString::fromStdString(name))});
  }
  return maps;
}

void WorkbenchMaps::Invalidate() {
  shown_curvature_.reset();
  source_curvature_.reset();
  result_energies_.reset();
  energy_inputs_.reset();
}

const formwork::CurvatureField& WorkbenchMaps::ShownCurvature() {
  if (!shown_curvature_) shown_curvature_ = formwork::ComputeCurvatureField(document_->mesh());
  return *shown_curvature_;
}

const formwork::CurvatureField& WorkbenchMaps::SourceCurvature() {
  if (!source_curvature_) {
    source_curvature_ = formwork::ComputeCurvatureField(document_->source_mesh());
  }
  return *source_curvature_;
}

WorkbenchMaps::EnergyInputs WorkbenchMaps::EnergyInputsNow() const {
  const formwork::Session& session = document_->session();
  EnergyInputs inputs;
  inputs.setup = session.setup;
  const auto weights = session.fields.find("adaptive_weights");
  if (weights != session.fields.end() && weights->second.domain == "vertex") inputs.weights = weights->second.values;
  if (session.result) inputs.positions = session.result->positions;
  return inputs;
}

const formwork::FaceEnergies& WorkbenchMaps::ResultEnergies() {
  EnergyInputs inputs = EnergyInputsNow();
  if (!energy_inputs_ || !(*energy_inputs_ == inputs)) result_energies_.reset();
  if (!result_energies_) {
    energy_inputs_.reset();
    // The solve's own setup, as SolveSession builds it: the constraints document read by the
    // constraints-file parser, with the painted adaptive weights.
    const formwork::Session& session = document_->session();
    const formwork::Mesh& source = document_->source_mesh();
    const std::string where = "session";
    formwork::DeformationSetup setup = formwork::ParseDeformationSetup(session.setup, source, where + ": setup");
    const auto weights = session.fields.find("adaptive_weights");
    if (weights != session.fields.end() && weights->second.domain == "vertex") {
      setup.weights.vertex_weights = weights->second.values;
    }
    result_energies_ = formwork::DeformationFaceEnergies(source, setup, session.result->positions,
                                                         formwork::GlobalPluginRegistry());
    energy_inputs_ = std::move(inputs);
  }
  return *result_energies_;
}

MapValues WorkbenchMaps::Compute(const QString& id) {
  bool known = false;
  for (const MapInfo& info : Available()) {
    if (info.id == id) {
      known = true;
      break;
    }
  }
  // A term's map is known once the energies are computed; asking for it computes them.
  if (!known && id.startsWith(kEnergyPrefix)) {
    const std::vector<MapInfo> maps = Available();
    const bool energy = std::any_of(maps.begin(), maps.end(), [](const MapInfo& m) { return m.id == "energy"; });
    if (energy) {
      const std::vector<std::string>& terms = ResultEnergies().terms;
      known = std::find(terms.begin(), terms.end(), id.mid(static_cast<int>(std::strlen(kEnergyPrefix))).toStdString()) !=
              terms.end();
    }
  }
  if (!known) {
    throw formwork::Error("map " + id.toStdString(),
                          document_->has_mesh() ? "not available for this document"
                                                : "no mesh is open");
  }
  MapValues map;
  map.id = id;
  map.symmetric = true;
  map.scale = ColorScale::kDiverging;
  const formwork::Session& session = document_->session();
  if (id == "kappa1") {
    map.label = QStringLiteral("kappa1");
    map.values = ShownCurvature().kappa1;
  } else if (id == "kappa2") {
    map.label = QStringLiteral("kappa2");
    map.values = ShownCurvature().kappa2;
  } else if (id == "mean") {
    map.label = QStringLiteral("H");
    map.values = ShownCurvature().mean;
  } else if (id == "gaussian") {
    map.label = QStringLiteral("K");
    map.values = ShownCurvature().gaussian;
  } else if (id == "kappa1_change") {
    map.label = QStringLiteral("d kappa1");
    map.values = ShownCurvature().kappa1 - SourceCurvature().kappa1;
  } else if (id == "kappa2_change") {
    map.label = QStringLiteral("d kappa2");
    map.values = ShownCurvature().kappa2 - SourceCurvature().kappa2;
  } else if (id == "kappa1_error") {
    map.label = QStringLiteral("kappa1 - target");
    map.values = ShownCurvature().kappa1 - session.fields.at("target_kappa1").values;
  } else if (id == "kappa2_error") {
    map.label = QStringLiteral("kappa2 - target");
    map.values = ShownCurvature().kappa2 - session.fields.at("target_kappa2").values;
  } else if (id == "energy" || id.startsWith(kEnergyPrefix)) {
    const formwork::FaceEnergies& energies = ResultEnergies();
    map.domain = MapDomain::kFace;
    map.symmetric = false;
    map.scale = ColorScale::kSequential;
    if (id == "energy") {
      map.label = QStringLiteral("F per face");
      map.values = energies.Total();
    } else {
      const std::string term = id.mid(static_cast<int>(std::strlen(kEnergyPrefix))).toStdString();
      const auto column = std::find(energies.terms.begin(), energies.terms.end(), term) - energies.terms.begin();
      map.label = QString::fromStdString(term);
      map.values = energies.values.col(static_cast<Eigen::Index>(column));
    }
  } else {
    const std::string name = id.mid(static_cast<int>(std::string(kFieldPrefix).size())).toStdString();
    map.label = QString::fromStdString(name);
    map.values = session.fields.at(name).values;
    const bool both_signs = map.values.size() > 0 && map.values.minCoeff() < 0 && map.values.maxCoeff() > 0;
    map.symmetric = both_signs;
    map.scale = both_signs ? ColorScale::kDiverging : ColorScale::kSequential;
  }
  return map;
}

}  // namespace formwork_gui
