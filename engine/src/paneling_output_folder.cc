// SPDX-License-Identifier: MIT
#include "formwork/paneling_output_folder.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_samples.h"

namespace formwork {

namespace fs = std::filesystem;

PanelingOutputFiles PanelingOutputFilesIn(const std::string& folder, bool render) {
  const fs::path out(folder);
  PanelingOutputFiles files;
  files.folder = folder;
  files.report = (out / "report.json").string();
  files.panels_obj = (out / "panels.obj").string();
  // WritePanelsObj names the material library after the OBJ's stem.
  files.panels_mtl = (out / "panels.mtl").string();
  files.samples_csv = (out / "samples.csv").string();
  if (render) {
    files.panels_png = (out / "panels.png").string();
    files.mold_reuse_png = (out / "mold_reuse.png").string();
  }
  return files;
}

void PreparePanelingOutputFolder(const PanelingOutputFiles& files, const std::string& design_path,
                                 bool overwrite, const std::string& option,
                                 const std::string& overwrite_hint) {
  std::error_code error;
  if (fs::exists(files.folder, error) && !fs::is_directory(files.folder, error)) {
    throw Error(option + " " + files.folder, "is a file, not a folder");
  }
  for (const std::string* path :
       {&files.report, &files.panels_obj, &files.panels_mtl, &files.samples_csv, &files.panels_png,
        &files.mold_reuse_png}) {
    if (path->empty() || !fs::exists(*path, error)) continue;
    if (fs::equivalent(*path, design_path, error)) {
      throw Error(option + " " + *path, "is the input design file; refusing to overwrite the input");
    }
    if (!overwrite) {
      throw Error(option + " " + *path, "the file exists; refusing to overwrite it (" + overwrite_hint + ")");
    }
  }
  fs::create_directories(files.folder, error);
  if (error) throw Error(option + " " + files.folder, "cannot create the folder: " + error.message());
}

nlohmann::json WritePanelingOutputFiles(const PanelingOutputFiles& files, const PanelingResult& result,
                                        const PanelingDesign& design, PanelingMode mode,
                                        const PluginRegistry& registry) {
  nlohmann::json report = PanelingReportJson(result, design);
  report["mode"] = PanelingModeName(mode);
  const std::string text = report.dump(2) + "\n";
  WriteFileAtomically(files.report, [&](const std::string& temporary) {
    std::ofstream stream(temporary);
    if (!stream) throw Error(files.report, "cannot write the report");
    stream << text;
    if (!stream) throw Error(files.report, "writing the report failed");
  });
  WritePanelsObj(result, registry, files.panels_obj);
  WritePanelingSamplesCsv(result.sample_thresholds, files.samples_csv);
  return report;
}

}  // namespace formwork
