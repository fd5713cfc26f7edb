// SPDX-License-Identifier: MIT
#include "output_files.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"

namespace formwork::cli {

void CheckOutputs(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code error;
  for (const auto& [option, path] : outputs) {
    if (path.empty() || !fs::exists(path, error)) continue;
    for (const auto& [role, input] : inputs) {
      if (fs::equivalent(path, input, error)) {
        throw Error(option + " " + path, "is the input " + role + "; refusing to overwrite the input");
      }
    }
    if (!overwrite) throw Error(option + " " + path, "the file exists; refusing to overwrite it (pass --overwrite)");
  }
}

std::function<bool(const IterationReport&)> ProgressPrinter() {
  return [](const IterationReport& r) {
    std::cerr << fmt::format("iteration {:3d}  F {:.6e}  max|J^T f| {:.3e}  step {:.4g}  evaluate {:.3f}s  factor {:.3f}s\n",
                             r.iteration, r.cost, r.max_gradient, r.step_size, r.evaluate_seconds, r.factor_seconds);
    return true;
  };
}

void WriteReportFile(const std::string& path, const nlohmann::json& report) {
  const std::string text = report.dump(2) + "\n";
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary);
    if (!stream) throw Error(path, "cannot write the report");
    stream << text;
    if (!stream) throw Error(path, "writing the report failed");
  });
}

}  // namespace formwork::cli
