// SPDX-License-Identifier: MIT
// Solving a session: the deformation, image deformation or paneling its kind calls for, run on
// its source with its setup and painted fields, the result stored back in the session. The one
// function the GUI's solve button, `formwork.Session.solve` and scripts share.
#pragma once

#include <functional>
#include <string>

#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/paneling.h"
#include "formwork/plugin_registry.h"
#include "formwork/session.h"
#include "formwork/solver.h"

namespace formwork {

struct SessionSolveOptions {
  /// Names the session in messages (its file, or "session") and is the folder relative paths
  /// of the setup (an image session's salience image) are resolved against; empty: the
  /// source's folder.
  std::string where;
  /// Threads of the solver's evaluation and of paneling's candidate search; >= 1.
  int num_threads = 2;
  /// Mesh and image sessions: called after every solver iteration (SolverOptions::callback);
  /// return false to cancel. The session then keeps the last accepted iterate as its result,
  /// with termination "cancelled" in the report.
  std::function<bool(const IterationReport&)> solver_progress;
  /// Paneling sessions: called after every step (PanelingOptions::progress); returning false
  /// cancels, and SolveSession throws formwork::Error "paneling: cancelled" leaving the
  /// session's previous result in place.
  std::function<bool(const PanelingProgress&)> paneling_progress;
};

/// Runs the session and stores the result (positions and report) in `session.result`,
/// replacing the previous one; returns it.
/// - mesh: reads the source mesh, checks it against the session (CheckSessionMesh), parses the
///   setup as a constraints file (docs/constraints.md), applies the "adaptive_weights" field
///   (per vertex, each > 0) as the preservation energies' adaptive weights, and deforms.
/// - image: reads the photo, builds its setup with ImageSessionSetup (the setup parsed as an
///   image constraints file, docs/image_deformation.md, and a painted "salience" field) and
///   deforms; positions are the deformed vertices of the triangulation of the solve (the one
///   whose constraint edges are the setup's curves, not ImageSessionMesh).
/// - paneling: reads the design (the source) with the session's "kink_threshold_deg" field as
///   its kink thresholds (PanelingSessionDesign, paneling_session.h) and runs the paneling; the
///   setup may hold "mode" ("full", "single-discrete", "greedy"); positions stay empty, the
///   report is that of `formwork panel --json` on that design.
/// The same session and registry give the same result bit for bit. Throws formwork::Error
/// naming the session (options.where) or the source file and the problem; on an error the
/// session's previous result is kept.
const SessionResult& SolveSession(Session& session, const PluginRegistry& registry,
                                  const SessionSolveOptions& options = {});

/// The triangulated photo that an image session's per-vertex fields are defined on (and that
/// the GUI shows and paints): formwork::TriangulateImage of the `width` x `height` rectangle
/// with default ImageMeshOptions and no curves or points. It does not change when constraints
/// are added, so a painted field stays valid while the setup is edited.
Mesh ImageSessionMesh(int width, int height);

/// What SolveSession runs for the image session `session` on its photo `photo`: the setup
/// parsed as an image constraints file (its messages naming options.where, or the source), the
/// solver's threads and progress from `options`, and, when the session has a "salience" field,
/// that field as the salience weights. The field holds one weight (> 0) per vertex of
/// ImageSessionMesh(photo.width, photo.height): the factor of the conformal and areal energies
/// at that point of the photo, interpolated linearly inside its triangles; it replaces the
/// setup's "salience" image, so a session that has both is refused. Throws formwork::Error
/// naming the session and the problem (wrong domain or count, a weight that is not positive).
ImageDeformationSetup ImageSessionSetup(const Session& session, const Image& photo,
                                        const SessionSolveOptions& options = {});

/// What an image session stores of `deformed` (the result SolveSession keeps, and the form the
/// workbench saves its own solves in): positions the deformed vertices of the solve's own
/// triangulation (`deformed.mesh`, ImageSolveMesh of the setup, not ImageSessionMesh) and the
/// report (ImageDeformationResult::ToJson).
SessionResult ImageSessionResult(const ImageDeformationResult& deformed);

/// The source mesh with the result's positions (mesh sessions with a result), else throws
/// formwork::Error naming `where`.
Mesh SessionResultMesh(const Session& session, const Mesh& source, const std::string& where);

}  // namespace formwork
