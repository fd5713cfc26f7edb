// SPDX-License-Identifier: MIT
// Designs whose reference is a subdivision cage (docs/paneling.md "reference": {"cage": ...},
// "layout": {"subdivision_level": L}): reading, one-line errors naming the design file and the
// entry, and a small paneling run on the generated subd_roof design whose report's deviation is
// measured on the limit surface.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/plugin_loader.h"
#include "formwork/paneling_design.h"
#include "formwork/paneling_output.h"
#include "formwork/reference_surface.h"
#include "formwork/subdivision_surface.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;

// The build tree's panel types (modules of other kinds that fail to load do not matter here).
const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  return registry;
}

fs::path TempFolder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / fmt::format("formwork_subdivision_{}_{}", name, ::getpid());
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void Write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A 3 x 2 quad cage (1-based OBJ), and its triangulation.
const char* kQuadCage =
    "v 0 0 0\nv 1 0 0.1\nv 2 0 0\nv 3 0 0.2\nv 0 1 0.1\nv 1 1 0.4\nv 2 1 0.3\nv 3 1 0\n"
    "v 0 2 0\nv 1 2 0.1\nv 2 2 0.2\nv 3 2 0\n"
    "f 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\n";

std::string ErrorOf(const fs::path& folder, const std::string& design) {
  const fs::path path = folder / "design.json";
  Write(path, design);
  try {
    ReadPanelingDesign(path.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SubdivisionDesign, ReadsCageAndRefinedLayout) {
  const fs::path folder = TempFolder("read");
  Write(folder / "cage.obj", kQuadCage);
  Write(folder / "design.json",
        R"({"reference": {"cage": "cage.obj", "scheme": "catmull-clark", "level": 3,
             "creases": [{"edge": [5, 6], "sharpness": 2}], "corners": [{"vertex": 0, "sharpness": 10}]},
            "layout": {"subdivision_level": 2}, "units": "mm"})");
  const PanelingDesign design = ReadPanelingDesign((folder / "design.json").string());
  ASSERT_TRUE(design.limit_surface);
  EXPECT_EQ(design.limit_surface->scheme(), SubdivisionScheme::kCatmullClark);
  EXPECT_EQ(design.limit_surface->options().tessellation_level, 3);
  EXPECT_EQ(design.limit_surface->cage().creases.size(), 1u);
  EXPECT_EQ(design.layout.faces.size(), 6u * 16u);
  // Units: the cage is in millimetres, everything comes out in metres.
  EXPECT_NEAR(design.limit_surface->cage().positions(3, 0), 0.003, 1e-15);
  EXPECT_LT(design.reference.positions().cwiseAbs().maxCoeff(), 0.0031);
  // The reference mesh is the tessellation: 6 ptex faces x 8 x 8 cells x 2 triangles.
  EXPECT_EQ(design.reference.num_faces(), 6 * 64 * 2);
  const ReferenceSurface reference(design.limit_surface);
  double worst = 0;
  for (Eigen::Index v = 0; v < design.layout.positions.rows(); ++v) {
    worst = std::max(worst, reference.Closest(design.layout.positions.row(v).transpose()).distance);
  }
  EXPECT_LT(worst, 1e-12);
  // The report's design summary names the cage and the tessellation standing for F.
  const nlohmann::json summary = PanelingDesignSummaryJson(design)["reference"];
  EXPECT_EQ(summary["faces"], design.reference.num_faces());
  EXPECT_EQ(summary["subdivision"]["scheme"], "catmull-clark");
  EXPECT_EQ(summary["subdivision"]["cage_faces"], 6);
  EXPECT_EQ(summary["subdivision"]["tessellation_level"], 3);
  EXPECT_EQ(summary["subdivision"]["cage"], (folder / "cage.obj").string());
}

TEST(SubdivisionDesign, ErrorsNameTheDesignFileAndTheEntry) {
  const fs::path folder = TempFolder("errors");
  Write(folder / "cage.obj", kQuadCage);
  Write(folder / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  // Three quads on one edge (vertices 1-2 of the OBJ, 0-1 here).
  Write(folder / "fin.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 -1 0\nv 0 -1 0\nv 1 0 1\nv 0 0 1\n"
                            "f 1 2 3 4\nf 2 1 6 5\nf 2 1 8 7\n");
  const std::string design = (folder / "design.json").string();
  struct Case {
    std::string json, expected;
  };
  const std::vector<Case> cases = {
      {R"({"reference": {"cage": "cage.obj", "scheme": "loop"}, "layout": {"subdivision_level": 1}})",
       design + ": reference.cage: " + (folder / "cage.obj").string() +
           ": face 0 has 4 vertices: the loop scheme needs a triangle cage (use catmull-clark, or triangulate the cage)"},
      {R"({"reference": {"cage": "fin.obj"}, "layout": {"subdivision_level": 1}})",
       design + ": reference.cage: " + (folder / "fin.obj").string() +
           ": non-manifold cage: edge 0-1 is shared by 3 faces (0, 1, 2, ...)"},
      {R"({"reference": {"cage": "cage.obj", "level": 0}, "layout": {"subdivision_level": 1}})",
       design + ": reference.level: must be in [1, 6], got 0"},
      {R"({"reference": {"cage": "cage.obj", "level": 9}, "layout": {"subdivision_level": 1}})",
       design + ": reference.level: must be in [1, 6], got 9"},
      {R"({"reference": {"cage": "cage.obj"}, "layout": {"subdivision_level": 7}})",
       design + ": layout.subdivision_level: must be in [0, 6], got 7"},
      {R"({"reference": {"cage": "cage.obj"}, "layout": {"subdivision_level": -1}})",
       design + ": layout.subdivision_level: must be in [0, 6], got -1"},
      {R"({"reference": {"cage": "cage.obj", "scheme": "doo-sabin"}, "layout": {"subdivision_level": 1}})",
       design + ": reference.scheme: expected \"catmull-clark\" or \"loop\", got \"doo-sabin\""},
      {R"({"reference": "tri.obj", "layout": {"subdivision_level": 1}})",
       design + ": layout.subdivision_level: a layout refined from the cage needs a subdivision reference "
                "(\"reference\": {\"cage\": ...})"},
      {R"({"reference": {"cage": "cage.obj", "creases": [{"edge": [0, 5], "sharpness": 1}]}, "layout": {"subdivision_level": 1}})",
       design + ": reference.cage: " + (folder / "cage.obj").string() + ": crease 0: 0-5 is not an edge of the cage"},
      {R"({"reference": {"cage": "cage.obj", "creases": [{"edge": [0, 99], "sharpness": 1}]}, "layout": {"subdivision_level": 1}})",
       design + ": reference.creases[0].edge[1]: vertex 99 is out of range (the cage has 12 vertices, numbered from 0)"},
      {R"({"reference": {"cage": "cage.obj", "smooth": true}, "layout": {"subdivision_level": 1}})",
       design + ": reference: unknown key 'smooth' (expected one of: cage, corners, creases, level, scheme)"},
      {R"({"reference": {"cage": "missing.obj"}, "layout": {"subdivision_level": 1}})", ""},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(folder, c.json);
    std::printf("%s\n", message.c_str());
    EXPECT_FALSE(message.empty()) << c.json;
    EXPECT_EQ(message.find('\n'), std::string::npos);
    EXPECT_EQ(message.rfind(design + ": reference", 0) == 0 || message.rfind(design + ": layout", 0) == 0, true) << message;
    if (!c.expected.empty()) EXPECT_EQ(message, c.expected);
  }
}

// The subd_roof case of scripts/make_panel_design.py at 4 m panels (38 cage quads refined
// once: 152 panels), paneled with the build tree's panel types in 4 iterations.
TEST(SubdivisionDesign, SubdRoofPanelingRunsWithDeviationOnTheLimitSurface) {
  const fs::path folder = TempFolder("subd_roof");
  const std::string command = fmt::format("/usr/bin/python3.11 {} subd_roof --panel-size 4 --level 1 --out {} --force > {} 2>&1",
                                          FORMWORK_MAKE_PANEL_DESIGN, folder.string(), (folder / "log.txt").string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const PanelingDesign design = ReadPanelingDesign((folder / "subd_roof.json").string());
  ASSERT_TRUE(design.limit_surface);
  PanelingDesign small = design;
  small.iterations = 4;  // a small run: 4 interleaved iterations instead of 10
  PanelingOptions options;
  options.num_threads = 2;
  const PanelingResult result = RunPaneling(small, Registry(), options);
  // Recompute the deviation of the final curve network (the panels' boundaries) on the limit
  // surface and on the tessellation mesh.
  const ReferenceSurface limit(design.limit_surface), mesh(design.reference);
  double on_limit = 0, on_mesh = 0;
  for (const PanelResult& panel : result.panels) {
    for (const Eigen::Vector3d& p : panel.boundary) {
      on_limit = std::max(on_limit, limit.Closest(p).distance);
      on_mesh = std::max(on_mesh, mesh.Closest(p).distance);
    }
  }
  std::printf("subd_roof: %zu panels, %d samples, cost %.1f, %zu molds, within thresholds %.1f%%, max divergence %.3g mm, "
              "max kink %.3g deg; report max deviation %.6g mm, recomputed on the limit surface %.6g mm, on the "
              "tessellation %.6g mm (tessellation deviation %.3g mm)\n",
              result.panels.size(), result.num_samples, result.cost, result.molds.size(), result.within_thresholds_pct,
              1e3 * result.max_divergence, result.max_kink * 180 / M_PI, 1e3 * result.max_deviation, 1e3 * on_limit,
              1e3 * on_mesh, 1e3 * design.limit_surface->tessellation().max_deviation);
  EXPECT_EQ(result.panels.size(), design.layout.faces.size());
  // 4 m panels on this roof: most, not all, meet 6 mm and 3 degrees after 4 iterations
  // (measured: 99.3%, the one panel outside at 15.3 mm).
  EXPECT_GE(result.within_thresholds_pct, 90.0);
  EXPECT_LE(result.max_divergence, 3 * design.thresholds.divergence);
  EXPECT_TRUE(std::isfinite(result.max_deviation));
  EXPECT_TRUE(std::isfinite(result.cost));
  // The continuous steps move the network off F along F's normals (4.3.1; with alpha_fit = 1
  // the thesis reports 10 to 20 cm on its designs; measured here 171 mm). Every sample is on
  // some panel's boundary: the report's maximum is theirs, measured on the limit surface, and
  // the tessellation can only differ from it by the tessellation's own deviation.
  EXPECT_LT(result.max_deviation, 0.25);
  EXPECT_NEAR(on_limit, result.max_deviation, 1e-12);
  EXPECT_LE(std::abs(on_mesh - on_limit), design.limit_surface->tessellation().max_deviation + 1e-9);
}

}  // namespace
}  // namespace formwork
