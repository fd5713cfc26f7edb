// SPDX-License-Identifier: MIT
// The output folder of a paneling run, shared by `formwork panel DESIGN --out DIR` and
// `formwork.panel(design, out=DIR)` so both write exactly the same files: which files, the
// refusal to overwrite them, and writing the report and the trimmed panels. The renders
// (panels.png, mold_reuse.png) are drawn by formwork_render (render::RenderPanelingPlots): the
// engine has no VTK.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/plugin_registry.h"

namespace formwork {

/// The files of a paneling output folder, as paths inside it.
struct PanelingOutputFiles {
  std::string folder;
  std::string report;          ///< <folder>/report.json
  std::string panels_obj;      ///< <folder>/panels.obj
  std::string panels_mtl;      ///< <folder>/panels.mtl, named by panels.obj's mtllib
  std::string samples_csv;     ///< <folder>/samples.csv (WritePanelingSamplesCsv)
  std::string panels_png;      ///< <folder>/panels.png, or "" without renders
  std::string mold_reuse_png;  ///< <folder>/mold_reuse.png, or "" without renders
};

/// The files in `folder`, the two PNGs only if `render`.
PanelingOutputFiles PanelingOutputFilesIn(const std::string& folder, bool render);

/// Before a (long) run: throws formwork::Error "<option> <path>: ..." if the folder is an
/// existing file, if one of the files is the design file at `design_path` (always refused), if
/// one exists while `overwrite` is false ("...; refusing to overwrite it (<overwrite_hint>)"),
/// or if the folder cannot be created. Creates the folder (with its parents) if missing, so an
/// unwritable place fails now and not after the run. `option` names the folder in messages
/// ("--out" for the CLI, "out" for Python), `overwrite_hint` how to allow overwriting ("pass
/// --overwrite", "pass overwrite=True"). The other files of the folder are left alone.
void PreparePanelingOutputFolder(const PanelingOutputFiles& files, const std::string& design_path,
                                 bool overwrite, const std::string& option,
                                 const std::string& overwrite_hint);

/// After a run: writes report.json (PanelingReportJson with "mode": PanelingModeName(mode),
/// indented by 2, newline-terminated), panels.obj + panels.mtl (WritePanelsObj) and samples.csv
/// (WritePanelingSamplesCsv, every curve-network sample against its thresholds), each file
/// atomically, replacing existing ones. Returns the report as written. The PNGs are not
/// written here. Throws formwork::Error naming the file.
nlohmann::json WritePanelingOutputFiles(const PanelingOutputFiles& files, const PanelingResult& result,
                                        const PanelingDesign& design, PanelingMode mode,
                                        const PluginRegistry& registry);

}  // namespace formwork
