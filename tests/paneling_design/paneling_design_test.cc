// SPDX-License-Identifier: MIT
// ReadPanelingDesign and the shipped cost sets: defaults and units of docs/paneling.md, and a
// one-line error naming the file and the entry for every bad input.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/paneling_design.h"
#include "flat_square_design.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

constexpr double kDegree = M_PI / 180.0;

// ref.obj and layout.obj of the flat square; designs are written next to them.
class DesignFolder : public testing::FlatSquareDesignFolder {
 public:
  std::string Design(const std::string& more, const std::string& name = "design.json") const {
    return WriteDesign(more, name);
  }
};

TEST(PanelingDesign, MinimalDesignGetsTheDocumentedDefaults) {
  DesignFolder folder;
  const std::string path = folder.Design("");
  const PanelingDesign design = ReadPanelingDesign(path);
  EXPECT_EQ(design.path, path);
  EXPECT_EQ(design.reference.num_vertices(), 25);
  EXPECT_EQ(design.reference.num_faces(), 32);
  EXPECT_EQ(design.layout.faces.size(), 4u);
  EXPECT_EQ(design.layout.path, folder.File("layout.obj"));
  EXPECT_DOUBLE_EQ(design.thresholds.divergence, 0.006);
  EXPECT_DOUBLE_EQ(design.thresholds.kink, 3 * kDegree);
  EXPECT_EQ(design.panel_types, (std::vector<std::string>{"panel.plane", "panel.cylinder", "panel.paraboloid",
                                                          "panel.torus", "panel.cubic"}));
  EXPECT_EQ(design.costs.name, "glass");
  EXPECT_EQ(design.costs.types.size(), 5u);
  EXPECT_EQ(design.weights.fit, 1.0);
  EXPECT_EQ(design.weights.div, 1000.0);
  EXPECT_LT(design.weights.kink, 0.0);  // derived by the caller
  EXPECT_EQ(design.weights.fair, 1.0);
  EXPECT_EQ(design.weights.cen, 10.0);
  EXPECT_EQ(design.samples_per_edge, 4);
  EXPECT_EQ(design.iterations, 10);
  EXPECT_DOUBLE_EQ(design.divergence_start_offset, 0.010);
  EXPECT_DOUBLE_EQ(design.kink_start_offset, 5 * kDegree);
  EXPECT_EQ(design.continuous_iterations, 15);
}

TEST(PanelingDesign, ReadsEveryKeyWithItsUnit) {
  DesignFolder folder;
  const PanelingDesign design = ReadPanelingDesign(folder.Design(R"(,
    "description": "a flat test roof",
    "units": "m",
    "thresholds": {"divergence_mm": 2.5, "kink_deg": 1.5},
    "panel_types": ["panel.cylinder", "panel.plane"],
    "costs": {
      "panel.plane": {"mold": 0, "panel": 1.0, "per": "m2", "assumptions": "flat stock"},
      "panel.cylinder": {"mold": 12, "panel": 30}
    },
    "weights": {"fit": 2, "div": 500, "kink": 7, "fair": 0.5, "cen": 0},
    "samples_per_edge": 0,
    "iterations": 3,
    "schedule": {"divergence_start_offset_mm": 4, "kink_start_offset_deg": 2},
    "continuous_iterations": 8)"));
  EXPECT_DOUBLE_EQ(design.thresholds.divergence, 0.0025);
  EXPECT_DOUBLE_EQ(design.thresholds.kink, 1.5 * kDegree);
  EXPECT_EQ(design.panel_types, (std::vector<std::string>{"panel.cylinder", "panel.plane"}));
  EXPECT_EQ(design.costs.name, "inline");
  ASSERT_EQ(design.costs.types.size(), 2u);
  EXPECT_TRUE(design.costs.types.at("panel.plane").panel_per_square_metre);
  EXPECT_FALSE(design.costs.types.at("panel.cylinder").panel_per_square_metre);  // "per" defaults to "panel"
  EXPECT_EQ(design.costs.types.at("panel.cylinder").mold, 12.0);
  EXPECT_DOUBLE_EQ(design.costs.PanelCostOf("panel.plane", 4.0), 4.0);
  EXPECT_DOUBLE_EQ(design.costs.PanelCostOf("panel.cylinder", 4.0), 30.0);
  EXPECT_EQ(design.weights.fit, 2.0);
  EXPECT_EQ(design.weights.div, 500.0);
  EXPECT_EQ(design.weights.kink, 7.0);
  EXPECT_EQ(design.weights.fair, 0.5);
  EXPECT_EQ(design.weights.cen, 0.0);
  EXPECT_EQ(design.samples_per_edge, 0);
  EXPECT_EQ(design.iterations, 3);
  EXPECT_DOUBLE_EQ(design.divergence_start_offset, 0.004);
  EXPECT_DOUBLE_EQ(design.kink_start_offset, 2 * kDegree);
  EXPECT_EQ(design.continuous_iterations, 8);
}

TEST(PanelingDesign, MillimetreModelsAreScaledToMetres) {
  DesignFolder folder;
  const PanelingDesign design = ReadPanelingDesign(folder.Design(R"(, "units": "mm")"));
  EXPECT_DOUBLE_EQ(design.reference.positions().col(0).maxCoeff(), 0.002);
  EXPECT_DOUBLE_EQ(design.layout.positions.col(1).maxCoeff(), 0.002);
  EXPECT_DOUBLE_EQ(design.thresholds.divergence, 0.006);  // thresholds are mm whatever the units
}

TEST(PanelingDesign, PathsAreRelativeToTheDesignFile) {
  DesignFolder folder;
  std::filesystem::create_directory(folder.File("designs"));
  const std::string path = folder.Write(
      "designs/roof.json", R"({"reference": "../ref.obj", "layout": ")" + folder.File("layout.obj") + "\"}");
  const PanelingDesign design = ReadPanelingDesign(path);
  EXPECT_EQ(design.reference.num_vertices(), 25);
  EXPECT_EQ(design.layout.faces.size(), 4u);
}

TEST(PanelingDesign, FromJsonTextAnchorsPathsAndReportsSyntaxLines) {
  DesignFolder folder;
  const std::string anchor = folder.File("in_memory.json");
  const PanelingDesign design =
      PanelingDesignFromJsonText(R"({"reference": "ref.obj", "layout": "layout.obj", "costs": "concrete"})", anchor);
  EXPECT_EQ(design.costs.name, "concrete");
  EXPECT_FORMWORK_ERROR(PanelingDesignFromJsonText("{\n\"reference\": \"ref.obj\",\n}\n", anchor),
                        "in_memory.json:3: invalid JSON");
}

TEST(PanelingDesign, RefusesMissingKey) {
  DesignFolder folder;
  const std::string path = folder.Write("design.json", R"({"layout": "layout.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path), "design.json: missing key 'reference'");
  const std::string no_layout = folder.Write("no_layout.json", R"({"reference": "ref.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(no_layout), "no_layout.json: missing key 'layout'");
}

TEST(PanelingDesign, RefusesUnknownKeys) {
  DesignFolder folder;
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "treshold": 3)")),
                        "design.json: unknown key 'treshold' (expected one of:");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "thresholds": {"divergence": 3})")),
                        "design.json: thresholds: unknown key 'divergence'");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "weights": {"kinks": 3})")),
                        "design.json: weights: unknown key 'kinks'");
  EXPECT_FORMWORK_ERROR(
      ReadPanelingDesign(folder.Design(R"(, "panel_types": ["panel.plane"], "costs": {"panel.plane": {"mold": 0, "panel": 1, "unit": "m2"}})")),
      "design.json: costs.panel.plane: unknown key 'unit'");
}

TEST(PanelingDesign, RefusesThresholdsAtOrBelowZero) {
  DesignFolder folder;
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "thresholds": {"divergence_mm": 0})")),
                        "design.json: thresholds.divergence_mm: must be > 0, got 0");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "thresholds": {"kink_deg": 0})")),
                        "design.json: thresholds.kink_deg: must be > 0, got 0");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "thresholds": {"kink_deg": -2})")),
                        "design.json: thresholds.kink_deg: must be > 0, got -2");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "thresholds": {"divergence_mm": "6"})")),
                        "design.json: thresholds.divergence_mm: expected a number");
}

TEST(PanelingDesign, RefusesBadCountsUnitsAndWeights) {
  DesignFolder folder;
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "samples_per_edge": -1)")),
                        "design.json: samples_per_edge: must be >= 0, got -1");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "iterations": 2.5)")),
                        "design.json: iterations: expected an integer");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "units": "ft")")),
                        "design.json: units: expected \"m\" or \"mm\", got \"ft\"");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "weights": {"div": -1})")),
                        "design.json: weights.div: must be >= 0, got -1");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "panel_types": ["panel.plane", "panel.plane"])")),
                        "design.json: panel_types[1]: 'panel.plane' is listed twice");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "panel_types": [])")),
                        "design.json: panel_types: the list is empty");
}

TEST(PanelingDesign, RefusesUnknownCostSet) {
  DesignFolder folder;
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "costs": "marble")")),
                        "design.json: costs: unknown cost set 'marble' (shipped: concrete, glass)");
}

TEST(PanelingDesign, RefusesCostSetWithoutAnAllowedType) {
  DesignFolder folder;
  const std::string path = folder.Design(R"(,
    "panel_types": ["panel.plane", "panel.torus"],
    "costs": {"panel.plane": {"mold": 0, "panel": 1, "per": "m2"}})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path),
                        "design.json: costs: the cost set 'inline' has no entry for panel type 'panel.torus'");
  // A user's panel type is not in the shipped glass set either.
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.Design(R"(, "panel_types": ["panel.cone"])", "cone.json")),
                        "cone.json: panel_types: the cost set 'glass' has no entry for panel type 'panel.cone'");
  EXPECT_FORMWORK_ERROR(
      ReadPanelingDesign(folder.Design(R"(, "costs": {"panel.plane": {"mold": -1, "panel": 1}})", "neg.json")),
      "neg.json: costs.panel.plane.mold: must be >= 0, got -1");
  EXPECT_FORMWORK_ERROR(
      ReadPanelingDesign(folder.Design(R"(, "costs": {"panel.plane": {"mold": 0, "panel": 1, "per": "ft2"}})", "per.json")),
      "per.json: costs.panel.plane.per: expected \"panel\" or \"m2\"");
}

TEST(PanelingDesign, RefusesNonFiniteCoordinateInTheLayout) {
  DesignFolder folder;
  folder.Write("nan.obj", "v 0 0 0\nv 1 0 0\nv 1 1 nan\nv 0 1 0\nf 1 2 3 4\n");
  const std::string path = folder.Write("design.json", R"({"reference": "ref.obj", "layout": "nan.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path), "design.json: layout: " + folder.File("nan.obj") + ":3: ");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path), "not finite");
}

TEST(PanelingDesign, RefusesLayoutFaceWithTwoDistinctVertices) {
  DesignFolder folder;
  folder.Write("two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 2 2 1\n");
  const std::string path = folder.Write("design.json", R"({"reference": "ref.obj", "layout": "two.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path),
                        "design.json: layout: " + folder.File("two.obj") + ":6: face 1 has 2 distinct vertices");
}

TEST(PanelingDesign, RefusesMissingLayoutAndReferenceFiles) {
  DesignFolder folder;
  const std::string path = folder.Write("design.json", R"({"reference": "ref.obj", "layout": "none.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(path), "design.json: layout: " + folder.File("none.obj") + ": no such file");
  const std::string no_ref = folder.Write("no_ref.json", R"({"reference": "gone.obj", "layout": "layout.obj"})");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(no_ref), "no_ref.json: reference: " + folder.File("gone.obj") + ": no such file");
  EXPECT_FORMWORK_ERROR(ReadPanelingDesign(folder.File("absent.json")), "absent.json: cannot open the design file");
}

TEST(ShippedCostSets, GlassAndConcreteCoverTheFiveTypes) {
  EXPECT_EQ(ShippedCostSetNames(), (std::vector<std::string>{"concrete", "glass"}));
  for (const std::string name : {"glass", "concrete"}) {
    const PanelCostSet set = ShippedCostSet(name);
    EXPECT_EQ(set.name, name);
    for (const char* type : {"panel.plane", "panel.cylinder", "panel.paraboloid", "panel.torus", "panel.cubic"}) {
      ASSERT_EQ(set.types.count(type), 1u) << name << " " << type;
    }
    const auto& t = set.types;
    // Thesis 4.1 and Fig. 4.9: planes are cheapest (no mold), then cylinders, then
    // double-curved molds, and custom freeform (cubic) molds are the dearest.
    EXPECT_EQ(t.at("panel.plane").mold, 0.0) << name;
    EXPECT_LT(t.at("panel.plane").mold, t.at("panel.cylinder").mold) << name;
    EXPECT_LT(t.at("panel.cylinder").mold, t.at("panel.paraboloid").mold) << name;
    EXPECT_LE(t.at("panel.torus").mold, t.at("panel.cubic").mold) << name;
    EXPECT_LT(t.at("panel.paraboloid").mold, t.at("panel.cubic").mold) << name;
  }
  // Double-curved molds are relatively cheaper for concrete than for glass.
  const PanelCostSet glass = ShippedCostSet("glass"), concrete = ShippedCostSet("concrete");
  const auto ratio = [](const PanelCostSet& set) {
    return set.types.at("panel.paraboloid").mold / set.types.at("panel.cylinder").mold;
  };
  EXPECT_LT(ratio(concrete), ratio(glass));
  EXPECT_DOUBLE_EQ(glass.PanelCostOf("panel.plane", 4.0), 4.0 * glass.types.at("panel.plane").panel);
  EXPECT_FORMWORK_ERROR(glass.PanelCostOf("panel.cone", 1.0), "cost set 'glass': no entry for panel type 'panel.cone'");
  EXPECT_FORMWORK_ERROR(ShippedCostSet("marble"), "no shipped cost set 'marble' (known: concrete, glass)");
}

// Restores FORMWORK_RESOURCE_DIR's absence whatever the test does.
class ResourceDirOverride {
 public:
  explicit ResourceDirOverride(const std::string& value) { ::setenv("FORMWORK_RESOURCE_DIR", value.c_str(), 1); }
  ~ResourceDirOverride() { ::unsetenv("FORMWORK_RESOURCE_DIR"); }
};

TEST(ShippedCostSets, EnvironmentOverridesTheFolder) {
  TemporaryFolder folder;
  std::filesystem::create_directory(folder.File("cost_sets"));
  folder.Write("cost_sets/stone.json", R"({"assumptions": "test", "types": {"panel.plane": {"mold": 3, "panel": 2}}})");
  {
    ResourceDirOverride override_dir(folder.path());
    EXPECT_EQ(ShippedCostSetNames(), (std::vector<std::string>{"stone"}));
    const PanelCostSet stone = ShippedCostSet("stone");
    EXPECT_EQ(stone.types.at("panel.plane").mold, 3.0);
    EXPECT_DOUBLE_EQ(stone.PanelCostOf("panel.plane", 10.0), 2.0);
  }
  {
    ResourceDirOverride override_dir(folder.File("nowhere"));
    EXPECT_TRUE(ShippedCostSetNames().empty());
    EXPECT_FORMWORK_ERROR(ShippedCostSet("glass"), "no cost set folder found");
  }
  EXPECT_EQ(ShippedCostSetNames(), (std::vector<std::string>{"concrete", "glass"}));
}

}  // namespace
}  // namespace formwork
