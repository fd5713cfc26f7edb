// SPDX-License-Identifier: MIT
// The design a paneling session runs (thesis 4.4): its source, the design file, with the kink
// thresholds painted on the reference surface F or computed from ground paths (the session
// field "kink_threshold_deg") in place of the file's `adaptive_thresholds.kink_deg`. One
// function, so the workbench's Run, SolveSession (formwork.Session.solve, scripts) and
// anything else that runs a saved session give the same panels.
#pragma once

#include <string>

#include "formwork/paneling_design.h"
#include "formwork/session.h"

namespace formwork {

/// The session field of per-vertex kink thresholds, degrees, one value per vertex of F.
inline constexpr const char* kKinkThresholdFieldName = "kink_threshold_deg";

/// Reads the design of the paneling session `session` (ReadPanelingDesign of its source, whose
/// messages name the design file). When the session has the field kKinkThresholdFieldName, it
/// becomes the design's kink thresholds exactly as an inline `adaptive_thresholds.kink_deg.field`
/// would (docs/paneling.md): the value at each curve-network sample is interpolated from F's
/// vertices at the sample's closest point, replacing whatever the file's kink_deg said (global,
/// list, field or visibility); divergence and deviation thresholds stay the file's.
/// The field must be per vertex ("vertex" domain), hold one value per vertex of F, each finite,
/// > 0 and < 180 degrees; otherwise throws formwork::Error naming `where` (the session) and the
/// field, e.g. "roof.session.json: field 'kink_threshold_deg': vertex 12 is 0 degrees; kink
/// thresholds must be > 0 and < 180". Other fields are not read.
PanelingDesign PanelingSessionDesign(const Session& session, const std::string& where);

}  // namespace formwork
