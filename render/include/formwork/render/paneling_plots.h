// SPDX-License-Identifier: MIT
// Offscreen plots of a paneling (thesis chapter 4) with VTK, without Qt: the trimmed panels
// coloured by panel type with a legend (as Figs. 4.9 and 4.10, left), and the mold reuse
// histogram (Fig. 4.10, right). Used by `formwork panel`. Like the curvature plots they need an
// X display (under CI `xvfb-run -a -s '-screen 0 1280x800x24'`); see RequireDisplay.
#pragma once

#include <string>

#include "formwork/paneling.h"
#include "formwork/plugin_registry.h"

namespace formwork::render {

/// Options of RenderPanels.
struct PanelsRenderOptions {
  int width = 1280, height = 800;  ///< image size in pixels
  std::string title;               ///< drawn at the top left if not empty
  bool seams = true;               ///< draw each panel's boundary loop as a dark line
};

/// Renders every panel as its mold trimmed to its segment (formwork::TrimPanels), coloured by
/// type (formwork::PanelTypeColour, the colours of the OBJ's materials), with a legend of the
/// types present ("panel.cylinder: 12 panels, 3 molds"), seen obliquely from above (+z up), and
/// writes an RGB PNG to `path` (temporary file + rename). Throws formwork::Error naming `path`
/// if there is no display, there are no panels, a panel cannot be trimmed (unknown type, bad
/// mold index, degenerate boundary), or the file cannot be written.
void RenderPanels(const PanelingResult& result, const PluginRegistry& registry, const std::string& path,
                  const PanelsRenderOptions& options = {});

/// Options of RenderMoldReuseHistogram.
struct MoldReuseRenderOptions {
  int width = 1024, height = 600;
  std::string title;  ///< chart title; empty: "mold reuse: N panels from M molds"
};

/// Draws the mold reuse histogram of Fig. 4.10 (formwork::MoldReuseHistogram): x = panels per
/// mold, y = number of panels made by molds with that reuse, bars stacked by mold type in the
/// type colours with a legend, and writes an RGB PNG to `path` (temporary file + rename).
/// Throws formwork::Error naming `path` if there is no display, no panel has a valid mold, or
/// the file cannot be written.
void RenderMoldReuseHistogram(const PanelingResult& result, const std::string& path,
                              const MoldReuseRenderOptions& options = {});

/// The two renders of a paneling output folder (formwork::PanelingOutputFiles), as `formwork
/// panel --out` and formwork.panel(out=...) write them: RenderPanels titled "<N> panels, <M>
/// molds, cost <C>" to `panels_png`, then RenderMoldReuseHistogram to `mold_reuse_png`. Throws
/// as those do.
void RenderPanelingPlots(const PanelingResult& result, const PluginRegistry& registry,
                         const std::string& panels_png, const std::string& mold_reuse_png);

}  // namespace formwork::render
