// SPDX-License-Identifier: MIT
// Temporary file beside the target, then rename: the one copy of this logic for every writer.
#include "formwork/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  const fs::path target(path);
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    throw Error(path, fmt::format("the folder '{}' does not exist", directory.string()));
  }
  // The process id and a counter keep concurrent writers (threads and processes) apart; the
  // leading dot hides the temporary from directory listings while it exists.
  static std::atomic<int> counter{0};
  const fs::path temporary =
      directory / fmt::format(".{}.tmp-{}-{}{}", target.stem().string(), ::getpid(), counter++,
                              target.extension().string());
  try {
    write(temporary.string());
  } catch (...) {
    fs::remove(temporary, error);
    throw;
  }
  if (!fs::exists(temporary, error)) {
    throw Error(path, "the writer produced no file");
  }
  fs::rename(temporary, target, error);
  if (error) {
    const std::string reason = error.message();
    fs::remove(temporary, error);
    throw Error(path, fmt::format("cannot move the written file into place: {}", reason));
  }
}

}  // namespace formwork
