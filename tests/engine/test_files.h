// SPDX-License-Identifier: MIT
// Helpers for tests that need files: a fresh temporary folder and writing text into it.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "formwork/error.h"

namespace formwork::testing {

/// A new empty folder under the system temporary directory, removed with the object.
class TemporaryFolder {
 public:
  TemporaryFolder();
  ~TemporaryFolder();
  const std::string& path() const { return path_; }
  /// Writes `contents` to `name` in the folder and returns the full path.
  std::string Write(const std::string& name, const std::string& contents) const;
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Path of a mesh extracted from Debian's libcgal-demo into the build tree.
std::string RealMesh(const std::string& name);

}  // namespace formwork::testing

/// Expects `statement` to throw formwork::Error whose message contains `fragment`.
#define EXPECT_FORMWORK_ERROR(statement, fragment)                                  \
  do {                                                                              \
    try {                                                                           \
      statement;                                                                    \
      ADD_FAILURE() << "expected formwork::Error containing '" << (fragment) << "'"; \
    } catch (const formwork::Error& e) {                                            \
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)            \
          << "message: " << e.what();                                               \
    }                                                                               \
  } while (0)
