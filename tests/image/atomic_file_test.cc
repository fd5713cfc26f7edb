// SPDX-License-Identifier: MIT
// WriteFileAtomically: the temporary's name and place, replacement, and cleanup on failure.
#include "formwork/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_files.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;
using testing::TemporaryFolder;

std::string Contents(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

int FilesIn(const std::string& folder) {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++count;
  return count;
}

TEST(WriteFileAtomically, TemporaryIsBesideTheTargetAndKeepsTheExtension) {
  TemporaryFolder folder;
  const std::string target = folder.File("mesh.ply");
  std::string seen;
  WriteFileAtomically(target, [&](const std::string& temporary) {
    seen = temporary;
    std::ofstream(temporary) << "new";
  });
  std::cout << "temporary: " << seen << "\n";
  EXPECT_EQ(fs::path(seen).parent_path(), fs::path(folder.path()));
  EXPECT_EQ(fs::path(seen).extension(), ".ply");
  EXPECT_EQ(fs::path(seen).filename().string().front(), '.');
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(Contents(target), "new");
  EXPECT_EQ(FilesIn(folder.path()), 1);
}

TEST(WriteFileAtomically, ReplacesAnExistingFile) {
  TemporaryFolder folder;
  const std::string target = folder.Write("data.csv", "old");
  WriteFileAtomically(target, [](const std::string& temporary) {
    std::ofstream(temporary) << "new";
  });
  EXPECT_EQ(Contents(target), "new");
  EXPECT_EQ(FilesIn(folder.path()), 1);
}

TEST(WriteFileAtomically, AThrowingWriterLeavesTheTargetAndNoTemporary) {
  TemporaryFolder folder;
  const std::string target = folder.Write("data.csv", "old");
  EXPECT_THROW(WriteFileAtomically(target,
                                   [](const std::string& temporary) {
                                     std::ofstream(temporary) << "half";
                                     throw std::runtime_error("disk full");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Contents(target), "old");
  EXPECT_EQ(FilesIn(folder.path()), 1);
}

TEST(WriteFileAtomically, AWriterThatCreatesNothingIsAnError) {
  TemporaryFolder folder;
  const std::string target = folder.File("data.csv");
  EXPECT_FORMWORK_ERROR(WriteFileAtomically(target, [](const std::string&) {}),
                        target + ": the writer produced no file");
  EXPECT_EQ(FilesIn(folder.path()), 0);
}

TEST(WriteFileAtomically, MissingFolderNamesThePath) {
  TemporaryFolder folder;
  const std::string target = folder.File("missing/data.csv");
  bool called = false;
  EXPECT_FORMWORK_ERROR(WriteFileAtomically(target, [&](const std::string&) { called = true; }),
                        target + ": the folder '");
  EXPECT_FALSE(called);
}

TEST(WriteFileAtomically, FailedRenameRemovesTheTemporary) {
  TemporaryFolder folder;
  const std::string target = folder.File("occupied.png");
  fs::create_directory(target);
  fs::create_directory(target + "/inside");  // a non-empty directory cannot be replaced
  EXPECT_FORMWORK_ERROR(WriteFileAtomically(target,
                                            [](const std::string& temporary) {
                                              std::ofstream(temporary) << "data";
                                            }),
                        target + ": cannot move the written file into place");
  EXPECT_EQ(FilesIn(folder.path()), 1);
}

TEST(WriteFileAtomically, RelativePathUsesTheCurrentFolder) {
  TemporaryFolder folder;
  const fs::path previous = fs::current_path();
  fs::current_path(folder.path());
  std::string seen;
  WriteFileAtomically("plain.txt", [&](const std::string& temporary) {
    seen = temporary;
    std::ofstream(temporary) << "x";
  });
  fs::current_path(previous);
  EXPECT_EQ(fs::path(seen).parent_path(), fs::path("."));
  EXPECT_EQ(Contents(folder.File("plain.txt")), "x");
}

}  // namespace
}  // namespace formwork
