// SPDX-License-Identifier: MIT
#include "formwork/session_solve.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/image_mesh.h"
#include "formwork/mesh_io.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_session.h"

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

// The per-vertex field on `mesh` (pixel coordinates) as a per-pixel map: each pixel centre
// takes the linear interpolation of the field in the triangle containing it. The mesh covers
// the whole rectangle, so every pixel is reached (one on an edge takes the last triangle's value,
// which equals the others' there).
Eigen::MatrixXf RasterizeVertexField(const Mesh& mesh, const Eigen::VectorXd& values, int width, int height) {
  Eigen::MatrixXf map = Eigen::MatrixXf::Constant(height, width, std::nanf(""));
  const Positions& p = mesh.positions();
  const FaceIndices& faces = mesh.faces();
  constexpr double kInside = -1e-9;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector2d a = p.row(faces(f, 0)).head<2>(), b = p.row(faces(f, 1)).head<2>(), c = p.row(faces(f, 2)).head<2>();
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (area == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}) - 0.5)));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}) - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}) - 0.5)));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}) - 0.5)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d q(x + 0.5, y + 0.5);
        auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
        const double wa = cross(b - q, c - q) / area, wb = cross(c - q, a - q) / area, wc = 1.0 - wa - wb;
        if (wa < kInside || wb < kInside || wc < kInside) continue;
        map(y, x) = static_cast<float>(wa * values[faces(f, 0)] + wb * values[faces(f, 1)] + wc * values[faces(f, 2)]);
      }
    }
  }
  return map;
}

SessionResult SolveImage(const Session& session, const PluginRegistry& registry, const SessionSolveOptions& options) {
  const Image photo = ReadImage(session.source);
  const ImageDeformationSetup setup = ImageSessionSetup(session, photo, options);
  return ImageSessionResult(DeformImage(photo, setup, registry));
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
  // With the painted or visibility-computed kink thresholds, as the workbench runs it.
  const PanelingDesign design = PanelingSessionDesign(session, where);
  const PanelingResult panels = RunPaneling(design, registry, paneling);
  SessionResult result;
  result.report = PanelingReportJson(panels, design);
  result.report["mode"] = PanelingModeName(paneling.mode);
  return result;
}

}  // namespace

Mesh ImageSessionMesh(int width, int height) { return TriangulateImage(width, height, {}, {}, {}).mesh; }

ImageDeformationSetup ImageSessionSetup(const Session& session, const Image& photo, const SessionSolveOptions& options) {
  // Relative paths in the setup (the salience image) resolve against the folder of `source`.
  const std::string source = Where(session, options);
  ImageDeformationSetup setup = ParseImageDeformationSetup(session.setup, photo.width, photo.height, source);
  setup.deformation.solver.num_threads = options.num_threads;
  setup.deformation.solver.callback = options.solver_progress;
  const auto field = session.fields.find("salience");
  if (field == session.fields.end()) return setup;
  const Eigen::VectorXd& values = field->second.values;
  if (field->second.domain != "vertex") {
    throw Error(source, "field 'salience' must be per vertex (domain \"vertex\")");
  }
  if (setup.salience) {
    throw Error(source, "setup.salience and the painted field 'salience' both give salience weights; keep one");
  }
  const Mesh mesh = ImageSessionMesh(photo.width, photo.height);
  if (values.size() != mesh.num_vertices()) {
    throw Error(source, fmt::format("field 'salience' has {} values, but the triangulated photo ({} x {}) has {} "
                                    "vertices",
                                    values.size(), photo.width, photo.height, mesh.num_vertices()));
  }
  for (Eigen::Index v = 0; v < values.size(); ++v) {
    if (!(values[v] > 0)) {
      throw Error(source, fmt::format("field 'salience': vertex {} has weight {}; salience weights must be positive",
                                      v, values[v]));
    }
  }
  setup.salience.emplace();
  setup.salience->weight_map = RasterizeVertexField(mesh, values, photo.width, photo.height);
  return setup;
}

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

SessionResult ImageSessionResult(const ImageDeformationResult& deformed) {
  SessionResult result;
  result.positions = deformed.deformed;
  result.report = deformed.ToJson();
  return result;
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
