// SPDX-License-Identifier: MIT
// The input of paneling (thesis chapter 4): a design file naming the reference surface F, the
// panel layout (a polygon mesh on F whose faces are the segments), the thresholds, the panel
// types allowed, the cost set and the weights of eq. 4.7. Schema: docs/paneling.md.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/adaptive_thresholds.h"
#include "formwork/mesh.h"
#include "formwork/paneling_features.h"

namespace formwork {

class SubdivisionSurface;

/// A polygon mesh as read from a file: the panel layout. Faces are vertex loops (>= 3 distinct
/// vertices, any order of orientation per face); T-junctions are vertices that lie on another
/// face's edge without being one of its corners, and appear in that face's loop only if the
/// file lists them there.
struct PolygonLayout {
  std::string path;
  Eigen::MatrixX3d positions;             ///< #V x 3, finite
  std::vector<std::vector<int>> faces;    ///< #F loops of vertex indices
  std::vector<int> face_lines;            ///< #F source lines (0 where unknown)
};

/// Reads a polygon mesh (OBJ, OFF or PLY; polygons kept, not triangulated). Throws
/// formwork::Error "file:line: problem" for a missing or unreadable file, non-finite
/// coordinates, faces with fewer than 3 distinct vertices, out-of-range indices, or no faces.
PolygonLayout ReadPolygonLayout(const std::string& path);

/// Cost of one panel type (4.1): c(M_k) per mold, c(M_k, P_i) per panel, either per panel or
/// per square metre of panel area (A.2).
struct PanelCost {
  double mold = 0.0;                 ///< >= 0, finite
  double panel = 0.0;                ///< >= 0, finite
  bool panel_per_square_metre = false;
};

/// A cost set: one PanelCost per panel type id, and where it came from.
struct PanelCostSet {
  std::string name;                        ///< "glass", or "inline"
  std::map<std::string, PanelCost> types;  ///< by panel type id ("panel.plane", ...)
  /// Cost of a panel of `area` square metres made with a mold of type `type` (throws
  /// formwork::Error naming the type if the set has no entry for it).
  double PanelCostOf(const std::string& type, double area) const;
};

/// The shipped cost sets: resources/cost_sets/<name>.json, looked up in
/// $FORMWORK_RESOURCE_DIR/cost_sets when that is set (only there), else in
/// <engine library folder>/../share/formwork/cost_sets (installed), else in the source tree's
/// resources/cost_sets (build tree). Throws formwork::Error listing the known names if there
/// is none of that name.
PanelCostSet ShippedCostSet(const std::string& name);
/// Names of the shipped cost sets, sorted (empty if no cost set folder is found).
std::vector<std::string> ShippedCostSetNames();

/// Weights alpha of eq. 4.7. kink < 0 means "derive": alpha_kink = (epsilon/delta)^2 alpha_div
/// with epsilon in metres and delta in radians (4.3.1, Parameters).
struct PanelingWeights {
  double fit = 1.0;
  double div = 1000.0;
  double kink = -1.0;
  double fair = 1.0;
  double cen = 10.0;
};

/// Thresholds in model units: divergence in metres, kink in radians.
struct PanelingThresholds {
  double divergence = 0.006;
  double kink = 3.0 * M_PI / 180.0;
};

/// A design: everything paneling needs, read and checked.
struct PanelingDesign {
  std::string path;                  ///< the design file ("" when built in code)
  Mesh reference;                    ///< F, metres
  /// F as the limit surface of a subdivision cage ("reference": {"cage": ...}), which closest
  /// points are computed on; `reference` is then its tessellation (display, counts, per-vertex
  /// fields). Null for a triangle-mesh reference.
  std::shared_ptr<const SubdivisionSurface> limit_surface;
  PolygonLayout layout;              ///< segments, on F
  PanelingThresholds thresholds;     ///< target (epsilon, delta)
  std::vector<std::string> panel_types;  ///< ids, in the file's order
  PanelCostSet costs;
  PanelingWeights weights;
  /// Interior curve-network samples per layout edge (4: about 9 samples per quad segment,
  /// L ~ 9 |S| as in 4.3.1).
  int samples_per_edge = 4;
  /// Interleaved iterations of 4.3.3 (10 in the thesis) and the start offsets and per-iteration
  /// reductions of the thresholds (10 mm, 5 deg, by 1 mm and 0.5 deg).
  int iterations = 10;
  double divergence_start_offset = 0.010;
  double kink_start_offset = 5.0 * M_PI / 180.0;
  /// Maximum Gauss-Newton iterations of one continuous step.
  int continuous_iterations = 15;
  /// Per-sample thresholds (thesis 4.4, "adaptive_thresholds"): kink, divergence and
  /// deviation each from the global value, a list, a field on F or visibility.
  AdaptiveThresholdDesign adaptive;
  /// Sharp features and mold-reuse restrictions (thesis 4.4; paneling_features.h).
  CreaseSpec creases;
  MoldReuseSpec mold_reuse;
};

/// Reads and checks a design file (docs/paneling.md); relative paths are relative to the design
/// file. Throws formwork::Error naming the file and the entry ("roof.json: thresholds.kink_deg:
/// must be > 0, got 0") for every problem: missing keys, unknown keys, wrong types, thresholds
/// <= 0, unknown shipped cost set, a cost set without an entry for an allowed panel type,
/// unreadable meshes. Panel type ids are checked against a registry by the caller (RunPaneling).
PanelingDesign ReadPanelingDesign(const std::string& path);

/// The same from a JSON text; `path` names it in messages and anchors relative paths (its
/// folder; the working directory if `path` has none).
PanelingDesign PanelingDesignFromJsonText(const std::string& json_text, const std::string& path);

}  // namespace formwork
