// SPDX-License-Identifier: MIT
// What paneling (thesis chapter 4) hands to people and other programs: the JSON report (per
// panel, per mold, totals, per step, the mold reuse histogram of Fig. 4.10), the trimmed panels
// (each panel's mold surface cut to its segment) as an OBJ with one material per panel type,
// and the colours the renders share with that material file.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/panel_type.h"
#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/plugin_registry.h"

namespace formwork {

/// The mode's name on the command line and in reports: "full", "single-discrete", "greedy".
std::string PanelingModeName(PanelingMode mode);
/// The inverse of PanelingModeName. Throws formwork::Error "<where>: unknown paneling mode 'x'
/// (known: full, single-discrete, greedy)".
PanelingMode ParsePanelingMode(const std::string& name, const std::string& where);

/// One bar of the mold reuse histogram (thesis Fig. 4.10): the molds that made exactly
/// `panels_per_mold` panels each, and the `panels` they made (= panels_per_mold * molds).
struct MoldReuseBin {
  int panels_per_mold = 0;
  int molds = 0;
  int panels = 0;
  std::map<std::string, int> panels_by_type;  ///< the `panels`, split by mold type
};

/// The bars of Fig. 4.10 in increasing panels_per_mold, only those with molds (no empty bars).
/// Counts come from the panels' mold assignments (PanelResult::mold); molds that made no panel
/// and panels whose mold index is out of range are left out.
std::vector<MoldReuseBin> MoldReuseHistogram(const PanelingResult& result);

/// The report of a paneling run: `design` (path), `cost_set`, `thresholds` (the target,
/// divergence_mm, kink_deg), `weights` (fit, div, kink, fair, cen, as used), totals (`panels`,
/// `molds`, `custom_molds`, `cost`, `mold_cost`, `panel_cost`, `by_type` keyed by every allowed
/// panel type id and every type that occurs, each {molds, panels}), quality (`max_divergence_mm`,
/// `max_kink_deg`, `max_gap_mm`, `within_thresholds_pct`, `max_deviation_mm`,
/// `mean_deviation_mm`), `samples`, `pruning_share`, `seconds`, `panel_results` (index, segment, type,
/// mold, transform as 4 rows of 4 (canonical -> world, translation in model units, metres),
/// parameters = the panel's shape vector (the mold's with the panel's placement parameters),
/// area_m2, max_divergence_mm, max_kink_deg, max_gap_mm, within_thresholds, boundary_samples),
/// `mold_results` (id, type, parameters = the shape vector, panels, custom), `steps` (iteration,
/// stage, seconds, thresholds {divergence_mm, kink_deg}, cost, molds, candidates, pairs,
/// pairs_after_pruning, registrations, energy_before, energy_after, solver_iterations) and
/// `mold_reuse_histogram` (MoldReuseHistogram: panels_per_mold, molds, panels, by_type).
/// `panels` and `molds` are the totals; per-mold `panels` and `by_type` count the panels'
/// assignments, so they agree with `panel_results` whatever the result's own counters say.
/// Lengths in millimetres, angles in degrees, areas in square metres, as the keys say. A
/// non-finite number is written as null, never as NaN.
nlohmann::json PanelingReportJson(const PanelingResult& result, const PanelingDesign& design);

/// A short description of a design, for `formwork.read_panel_design`: path, reference and
/// layout sizes, thresholds (mm, deg), panel types, cost set, weights and iteration settings.
nlohmann::json PanelingDesignSummaryJson(const PanelingDesign& design);

/// Writes PanelingReportJson (indented by 2, newline-terminated) to `path` through a temporary
/// file renamed into place (WriteFileAtomically; replaces an existing file: refusing is the
/// caller's policy). Throws formwork::Error naming `path` on failure.
void WritePanelingReport(const PanelingResult& result, const PanelingDesign& design,
                         const std::string& path);

/// A panel's mold surface cut to its segment: a triangle mesh in world coordinates whose every
/// vertex lies on the placed mold (frame * canonical surface).
struct TrimmedPanel {
  Eigen::MatrixX3d vertices;   ///< #V x 3, world
  Eigen::MatrixX3d normals;    ///< #V x 3, unit mold normals at the vertices, world
  Eigen::MatrixX3i triangles;  ///< #T x 3, oriented along `normals`
  int boundary_vertices = 0;   ///< the first rows of `vertices` are the boundary loop's
};

/// Trims one panel: the boundary loop (PanelResult::boundary, a closed polygon, possibly not
/// convex; a repeated closing sample is ignored) is triangulated by a constrained Delaunay
/// triangulation in its plane of best fit with about `interior_points` points of a grid inside
/// it, then every vertex is moved to its closest point on the mold (world -> canonical by
/// frame.inverse(), PanelType::ClosestPoint, back). Throws formwork::Error naming the panel's
/// segment if the boundary has fewer than 3 distinct samples or spans no area.
TrimmedPanel TrimPanel(const PanelResult& panel, const PanelType& type, const Eigen::VectorXd& shape,
                       int interior_points = 16);

/// TrimPanel for every panel with its PanelResult::shape (the mold's shape if that is empty),
/// with one PanelType per mold type id from `registry` (default parameters). Throws
/// formwork::Error for an unknown type id or a bad mold index.
std::vector<TrimmedPanel> TrimPanels(const PanelingResult& result, const PluginRegistry& registry);

/// The colour (RGB in [0, 1]) of a panel type in the OBJ materials and the renders: plane grey,
/// cylinder blue, paraboloid green, torus orange, cubic red; any other id a colour hashed from
/// the id (the same in every run).
Eigen::Vector3d PanelTypeColour(const std::string& type);

/// Writes the trimmed panels to `obj_path` (one `g panel_<i>` group per panel with `usemtl
/// <type id>`, vertex normals from the molds) and the material library beside it (`<stem>.mtl`,
/// named by `mtllib`), one material per panel type coloured by PanelTypeColour. Both files are
/// written atomically (MTL first) and replace existing ones. Throws formwork::Error naming the
/// file or the panel.
void WritePanelsObj(const PanelingResult& result, const PluginRegistry& registry,
                    const std::string& obj_path);

}  // namespace formwork
