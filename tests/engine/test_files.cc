// SPDX-License-Identifier: MIT
#include "test_files.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace formwork::testing {

TemporaryFolder::TemporaryFolder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "formwork-test-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code error;
  std::filesystem::remove_all(path_, error);
}

std::string TemporaryFolder::Write(const std::string& name, const std::string& contents) const {
  const std::string file = File(name);
  std::ofstream stream(file, std::ios::binary);
  stream << contents;
  return file;
}

std::string RealMesh(const std::string& name) { return std::string(FORMWORK_TEST_MESH_DIR) + "/" + name; }

}  // namespace formwork::testing
