// SPDX-License-Identifier: MIT
// A paneling design on the flat square [0, 2]^2 of z = 0, for the design-reading tests:
// ref.obj is 4 x 4 quads split into triangles (25 vertices, 32 faces), layout.obj is 2 x 2 quads
// whose corners are reference vertices, as scripts/make_panel_design.py writes them. With
// samples_per_edge 1 the curve network has 9 corners + 12 edge samples = 21 samples.
#pragma once

#include <string>

#include "test_files.h"

namespace formwork::testing {

inline std::string FlatSquareReferenceObj() {
  std::string text;
  for (int j = 0; j <= 4; ++j) {
    for (int i = 0; i <= 4; ++i) text += "v " + std::to_string(0.5 * i) + " " + std::to_string(0.5 * j) + " 0\n";
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const int a = 1 + i + 5 * j, b = a + 1, c = a + 6, d = a + 5;
      text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      text += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  }
  return text;
}

inline const char* FlatSquareLayoutObj() {
  return "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
         "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n";
}

/// A temporary folder holding ref.obj and layout.obj; designs are written next to them.
class FlatSquareDesignFolder {
 public:
  FlatSquareDesignFolder() {
    folder_.Write("ref.obj", FlatSquareReferenceObj());
    folder_.Write("layout.obj", FlatSquareLayoutObj());
  }
  std::string Write(const std::string& name, const std::string& text) const { return folder_.Write(name, text); }
  std::string File(const std::string& name) const { return folder_.File(name); }
  /// Writes a design with the two required keys and `more` (",\"key\": value ...") appended.
  std::string WriteDesign(const std::string& more, const std::string& name = "design.json") const {
    return Write(name, "{\"reference\": \"ref.obj\", \"layout\": \"layout.obj\"" + more + "}");
  }

 private:
  TemporaryFolder folder_;
};

}  // namespace formwork::testing
