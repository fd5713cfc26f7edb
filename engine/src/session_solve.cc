// SPDX-License-Identifier: MIT
#include "formwork/session_solve.h"


#include <fmt/format.h>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/mesh_io.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"

namespace formwork {
namespace {

// The setup is parsed by the parser of the corresponding file, whose messages name their
// `source`: the session file, so a user knows which setup is wrong.
std::string Where(const Session& session, const SessionSolveOptions& options) {
  return options.where.empty() ? session.source : options.where;
}

SessionResult SolveMesh(Session& session, const PluginRegistry& registry, const SessionSolveOptions& options) {
  const std::string where = Where(session, options);
  const Mesh mesh = ReadMesh(session.source);
  CheckSessionMesh(session, mesh, where);
  DeformationSetup setup = ParseDeformationSetup(session.setup, mesh, where + ": setup");
  const auto weights = session.fields.find("adaptive_weights");
  if (weights != session.fields.end()) {
    const Eigen::VectorXd& values = weights->second.values;
    if (weights->second.domain != "vertex") {
      throw Error(where, "field 'adaptive_weights' must be per vertex (domain \"vertex\")");
    }
    for (Eigen::Index v = 0; v < values.size(); ++v) {
      if (!(values[v] > 0)) {
        throw Error(where, fmt::format("field 'adaptive_weights': vertex {} has weight {}; adaptive "
                                       "weights must be positive",
                                       v, values[v]));
      }
    }
    setup.weights.vertex_weights = values;
  }
  setup.solver.num_threads = options.num_threads;
  setup.solver.callback = options.solver_progress;
  const DeformationResult deformed = Deform(mesh, setup, registry);
  SessionResult result;
  result.positions = deformed.positions;
  result.report = deformed.ToJson();
  return result;
}

SessionResult SolveImage(const Session& session, const PluginRegistry& registry, const SessionSolveOptions& options) {
  const Image photo = ReadImage(session.source);
  // Relative paths in the setup (the salience image) resolve against the folder of `source`.
  const std::string source = options.where.empty() ? session.source : options.where;
  ImageDeformationSetup setup = ParseImageDeformationSetup(session.setup, photo.width, photo.height, source);
  setup.deformation.solver.num_threads = options.num_threads;
  setup.deformation.solver.callback = options.solver_progress;
  const ImageDeformationResult deformed = DeformImage(photo, setup, registry);
  SessionResult result;
  result.positions = deformed.deformed;
  result.report = deformed.ToJson();
  return result;
}

SessionResult SolvePaneling(const Session& session, const PluginRegistry& registry,
                            const SessionSolveOptions& options) {
  const std::string where = Where(session, options);
  PanelingOptions paneling;
  for (const auto& [key, value] : session.setup.items()) {
    if (key != "mode") {
      throw Error(where, fmt::format("setup: unknown key '{}' (a paneling session's setup has only "
                                     "'mode'; the rest is in the design file)",
                                     key));
    }
    if (!value.is_string()) throw Error(where, "setup.mode: expected a string");
    paneling.mode = ParsePanelingMode(value.get<std::string>(), where + ": setup.mode");
  }
  paneling.num_threads = options.num_threads;
  paneling.progress = options.paneling_progress;
  const PanelingDesign design = ReadPanelingDesign(session.source);
  const PanelingResult panels = RunPaneling(design, registry, paneling);
  SessionResult result;
  result.report = PanelingReportJson(panels, design);
  result.report["mode"] = PanelingModeName(paneling.mode);
  return result;
}

}  // namespace

const SessionResult& SolveSession(Session& session, const PluginRegistry& registry,
                                  const SessionSolveOptions& options) {
  if (options.num_threads < 1) {
    throw Error(Where(session, options), fmt::format("num_threads must be >= 1, got {}", options.num_threads));
  }
  SessionResult result;
  switch (session.kind) {
    case SessionKind::kMesh: result = SolveMesh(session, registry, options); break;
    case SessionKind::kImage: result = SolveImage(session, registry, options); break;
    case SessionKind::kPaneling: result = SolvePaneling(session, registry, options); break;
  }
  session.result = std::move(result);
  return *session.result;
}

Mesh SessionResultMesh(const Session& session, const Mesh& source, const std::string& where) {
  if (session.kind != SessionKind::kMesh) {
    throw Error(where, fmt::format("this is a '{}' session; only mesh sessions have a result mesh", SessionKindName(session.kind)));
  }
  if (!session.result || session.result->positions.rows() == 0) throw Error(where, "the session has no result yet");
  if (session.result->positions.rows() != source.num_vertices()) {
    throw Error(where, fmt::format("the result has {} positions, but the mesh has {} vertices",
                                   session.result->positions.rows(), source.num_vertices()));
  }
  Mesh mesh = source;
  mesh.SetPositions(session.result->positions);
  return mesh;
}

}  // namespace formwork
