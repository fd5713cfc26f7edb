// SPDX-License-Identifier: MIT
// The design-file entries for sharp features ("creases") and mold-reuse restrictions
// ("mold_reuse"), and the range of weights.fit: what is read, and a one-line error naming the
// file and the entry for each bad input.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/paneling_design.h"
#include "test_files.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

// The square [0, 2]^2 of z = 0 as 4 x 4 quads split into triangles, and a layout of 2 x 2
// quads on it: vertices 0..8 row by row, faces 0 1 4 3 | 1 2 5 4 | 3 4 7 6 | 4 5 8 7.
class Folder {
 public:
  Folder() {
    std::string reference;
    for (int j = 0; j <= 4; ++j) {
      for (int i = 0; i <= 4; ++i) reference += "v " + std::to_string(0.5 * i) + " " + std::to_string(0.5 * j) + " 0\n";
    }
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const int a = 1 + i + 5 * j, b = a + 1, c = a + 6, d = a + 5;
        reference += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
        reference += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
      }
    }
    folder_.Write("ref.obj", reference);
    folder_.Write("layout.obj",
                  "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
                  "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n");
  }
  std::string Write(const std::string& name, const std::string& text) const { return folder_.Write(name, text); }
  std::string Design(const std::string& more) const {
    return folder_.Write("design.json", "{\"reference\": \"ref.obj\", \"layout\": \"layout.obj\"" + more + "}");
  }

 private:
  TemporaryFolder folder_;
};

// The message of reading a design with `more`; "" if it is read.
std::string ReadError(const std::string& more, std::string* path = nullptr) {
  Folder folder;
  const std::string file = folder.Design(more);
  if (path) *path = file;
  try {
    ReadPanelingDesign(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectOneLineError(const std::string& more, const std::string& fragment) {
  std::string path;
  const std::string message = ReadError(more, &path);
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;  // starts with the design file
  EXPECT_NE(message.find(fragment), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(PanelingFeaturesDesign, CreasesAndMoldReuseAreRead) {
  Folder folder;
  const PanelingDesign design = ReadPanelingDesign(folder.Design(
      ", \"creases\": {\"edges\": [[4, 1], [4, 7]], \"detect_deg\": 20},"
      " \"mold_reuse\": {\"max_panels_per_mold\": 3, \"zones\": [0, 0, 7, 7],"
      " \"segment_panel_types\": [{\"segments\": [2, 3], \"panel_types\": [\"panel.plane\"]}]}"));
  EXPECT_EQ(design.creases.edges, (std::vector<std::array<int, 2>>{{1, 4}, {4, 7}}));
  EXPECT_NEAR(design.creases.detect_angle, 20 * M_PI / 180, 1e-15);
  EXPECT_EQ(design.mold_reuse.max_panels_per_mold, 3);
  EXPECT_EQ(design.mold_reuse.zones, (std::vector<int>{0, 0, 7, 7}));
  ASSERT_EQ(design.mold_reuse.segment_panel_types.size(), 4u);
  EXPECT_TRUE(design.mold_reuse.segment_panel_types[0].empty());
  EXPECT_EQ(design.mold_reuse.segment_panel_types[3], (std::vector<std::string>{"panel.plane"}));
  EXPECT_EQ(design.mold_reuse.segment_panel_types_entry[3], "mold_reuse.segment_panel_types[0].panel_types");
  // Without the keys: no creases, no restrictions.
  const PanelingDesign plain = ReadPanelingDesign(folder.Design(""));
  EXPECT_TRUE(plain.creases.edges.empty());
  EXPECT_EQ(plain.creases.detect_angle, 0.0);
  EXPECT_EQ(plain.mold_reuse.max_panels_per_mold, 0);
  EXPECT_TRUE(plain.mold_reuse.zones.empty() && plain.mold_reuse.segment_panel_types.empty());
}

TEST(PanelingFeaturesDesign, BadEntriesAreOneLineErrorsNamingTheEntry) {
  ExpectOneLineError(", \"creases\": {\"edges\": [[0, 1], [0, 4]]}",
                     "creases.edges[1]: 0-4 is not an edge of the layout");
  ExpectOneLineError(", \"creases\": {\"edges\": [[0, 1, 2]]}", "creases.edges[0]: expected [a, b]");
  ExpectOneLineError(", \"creases\": {\"edges\": [[0, 1], [1, 0]]}", "creases.edges[1]: 0-1 is listed twice");
  ExpectOneLineError(", \"creases\": {\"detect_deg\": 0}", "creases.detect_deg: must be > 0 and < 180, got 0");
  ExpectOneLineError(", \"creases\": {\"angle\": 3}", "creases: unknown key 'angle'");
  ExpectOneLineError(", \"mold_reuse\": {\"zones\": [0, 1, 1]}",
                     "mold_reuse.zones: has 3 entries, but the layout");
  ExpectOneLineError(", \"mold_reuse\": {\"zones\": [0, 1, 1, \"a\"]}", "mold_reuse.zones[3]: expected an integer");
  ExpectOneLineError(", \"mold_reuse\": {\"max_panels_per_mold\": 0}", "mold_reuse.max_panels_per_mold: must be >= 1, got 0");
  ExpectOneLineError(", \"mold_reuse\": {\"max_panels_per_mold\": 2.5}",
                     "mold_reuse.max_panels_per_mold: expected an integer");
  ExpectOneLineError(", \"mold_reuse\": {\"segment_panel_types\": [{\"segments\": [1], \"panel_types\": [\"panel.cone\"]}]}",
                     "mold_reuse.segment_panel_types[0].panel_types[0]: the cost set 'glass' has no entry for panel type "
                     "'panel.cone'");
  ExpectOneLineError(", \"mold_reuse\": {\"segment_panel_types\": [{\"segments\": [4], \"panel_types\": [\"panel.plane\"]}]}",
                     "mold_reuse.segment_panel_types[0].segments[0]: segment 4 is out of range");
  ExpectOneLineError(", \"mold_reuse\": {\"segment_panel_types\": [{\"segments\": [1], \"panel_types\": [\"panel.plane\"]},"
                     " {\"segments\": [1], \"panel_types\": [\"panel.cylinder\"]}]}",
                     "mold_reuse.segment_panel_types[1].segments[0]: segment 1 already has its panel types");
  ExpectOneLineError(", \"mold_reuse\": {\"segment_panel_types\": [{\"segments\": [1], \"panel_types\": []}]}",
                     "mold_reuse.segment_panel_types[0].panel_types: the list is empty");
  ExpectOneLineError(", \"mold_reuse\": {\"limit\": 3}", "mold_reuse: unknown key 'limit'");
}

TEST(PanelingFeaturesDesign, ZonesFromTheLayoutsObjGroups) {
  Folder folder;
  folder.Write("grouped.obj",
               "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
               "g east\nf 1 2 5 4\ng west\nf 2 3 6 5\ng east\nf 4 5 8 7\ng roof top\nf 5 6 9 8\n");
  const std::string path = folder.Write(
      "grouped.json", "{\"reference\": \"ref.obj\", \"layout\": \"grouped.obj\", \"mold_reuse\": {\"zones\": \"obj_groups\"}}");
  EXPECT_EQ(ReadPanelingDesign(path).mold_reuse.zones, (std::vector<int>{0, 1, 0, 2}));
  ExpectOneLineError(", \"mold_reuse\": {\"zones\": \"obj_groups\"}", "mold_reuse.zones: the layout");
  ExpectOneLineError(", \"mold_reuse\": {\"zones\": \"groups\"}", "mold_reuse.zones: expected a list of zone ids or \"obj_groups\"");
}

TEST(PanelingFeaturesDesign, FitWeightSpansFigure44AndMustBePositive) {
  Folder folder;
  for (const char* value : {"0.0001", "0.01", "1", "100", "1000", "1e6"}) {
    const PanelingDesign design = ReadPanelingDesign(folder.Design(std::string(", \"weights\": {\"fit\": ") + value + "}"));
    EXPECT_DOUBLE_EQ(design.weights.fit, std::stod(value));
  }
  ExpectOneLineError(", \"weights\": {\"fit\": 0}", "weights.fit: must be > 0, got 0");
  ExpectOneLineError(", \"weights\": {\"fit\": -1}", "weights.fit: must be > 0, got -1");
  // JSON has no infinity: (0, inf) is every positive number a design can hold.
  EXPECT_DOUBLE_EQ(ReadPanelingDesign(folder.Design(", \"weights\": {\"fit\": 1e300}")).weights.fit, 1e300);
}

}  // namespace
}  // namespace formwork
