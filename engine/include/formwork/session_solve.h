// SPDX-License-Identifier: MIT
// Solving a session: the deformation, image deformation or paneling its kind calls for, run on
// its source with its setup and painted fields, the result stored back in the session. The one
// function the GUI's solve button, `formwork.Session.solve` and scripts share.
#pragma once

#include <functional>
#include <string>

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
/// - image: reads the photo, parses the setup as an image constraints file
///   (docs/image_deformation.md) and deforms; positions are the deformed vertices of the
///   triangulated photo.
/// - paneling: reads the design (the source) and runs the paneling; the setup may hold "mode"
///   ("full", "single-discrete", "greedy"); positions stay empty, the report is that of
///   `formwork panel --json`.
/// The same session and registry give the same result bit for bit. Throws formwork::Error
/// naming the session (options.where) or the source file and the problem; on an error the
/// session's previous result is kept.
const SessionResult& SolveSession(Session& session, const PluginRegistry& registry,
                                  const SessionSolveOptions& options = {});

/// The source mesh with the result's positions (mesh sessions with a result), else throws
/// formwork::Error naming `where`.
Mesh SessionResultMesh(const Session& session, const Mesh& source, const std::string& where);

}  // namespace formwork
