// SPDX-License-Identifier: MIT
#include "report_file.h"

#include <fstream>

#include "formwork/atomic_file.h"
#include "formwork/error.h"

namespace formwork::cli {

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
