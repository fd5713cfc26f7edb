// SPDX-License-Identifier: MIT
// PanelingReportJson, MoldReuseHistogram, TrimPanel and WritePanelsObj on a hand-built
// PanelingResult: one L-shaped plane panel and two cylinder panels cut from one mold.
#include "formwork/paneling_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

#include "formwork/error.h"
#include "hand_built_paneling.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;

using namespace paneling_test;

// Distance of a world point to a panel's placed mold.
double MoldDistance(const PanelType& type, const Eigen::VectorXd& shape, const Eigen::Isometry3d& frame,
                    const Eigen::Vector3d& world) {
  const Eigen::Vector3d q = frame.inverse() * world;
  return (type.ClosestPoint(shape, q).point - q).norm();
}

std::unique_ptr<PanelType> MakeType(const std::string& id) {
  const PanelTypeDescriptor& descriptor = Registry().GetPanelType(id);
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {}));
}

std::string ReadText(const fs::path& path) {
  std::ifstream stream(path);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

class TemporaryFolder {
 public:
  TemporaryFolder() {
    path_ = fs::temp_directory_path() /
            ("formwork_paneling_output_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TemporaryFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(PanelingReport, TotalsInMillimetresAndDegrees) {
  const nlohmann::json report = PanelingReportJson(HandBuiltResult(), HandBuiltDesign());
  EXPECT_EQ(report["design"], "/data/roof.json");
  EXPECT_EQ(report["cost_set"], "glass");
  EXPECT_EQ(report["panels"], 3);
  EXPECT_EQ(report["molds"], 2);
  EXPECT_DOUBLE_EQ(report["cost"].get<double>(), 123.5);
  EXPECT_DOUBLE_EQ(report["mold_cost"].get<double>(), 100);
  EXPECT_DOUBLE_EQ(report["panel_cost"].get<double>(), 23.5);
  EXPECT_NEAR(report["max_divergence_mm"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(report["max_kink_deg"].get<double>(), 4.0, 1e-12);
  EXPECT_NEAR(report["max_gap_mm"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(report["max_deviation_mm"].get<double>(), 4.2, 1e-12);
  EXPECT_NEAR(report["mean_deviation_mm"].get<double>(), 1.1, 1e-12);
  EXPECT_NEAR(report["within_thresholds_pct"].get<double>(), 66.666666, 1e-5);
  EXPECT_EQ(report["samples"], 54);
  EXPECT_DOUBLE_EQ(report["pruning_share"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(report["seconds"].get<double>(), 1.5);
  EXPECT_NEAR(report["thresholds"]["divergence_mm"].get<double>(), 6.0, 1e-12);
  EXPECT_NEAR(report["thresholds"]["kink_deg"].get<double>(), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(report["weights"]["kink"].get<double>(), 4000);
  EXPECT_DOUBLE_EQ(report["weights"]["div"].get<double>(), 1000);
  EXPECT_EQ(report["custom_molds"], 0);
}

TEST(PanelingReport, ByTypeKeyedByEveryAllowedType) {
  const nlohmann::json by_type = PanelingReportJson(HandBuiltResult(), HandBuiltDesign())["by_type"];
  ASSERT_EQ(by_type.size(), 3u);
  EXPECT_EQ(by_type["panel.plane"], nlohmann::json({{"molds", 1}, {"panels", 1}}));
  EXPECT_EQ(by_type["panel.cylinder"], nlohmann::json({{"molds", 1}, {"panels", 2}}));
  EXPECT_EQ(by_type["panel.paraboloid"], nlohmann::json({{"molds", 0}, {"panels", 0}}));
}

TEST(PanelingReport, PanelsMoldsAndSteps) {
  const PanelingResult result = HandBuiltResult();
  const nlohmann::json report = PanelingReportJson(result, HandBuiltDesign());
  const nlohmann::json& panels = report["panel_results"];
  ASSERT_EQ(panels.size(), 3u);
  const nlohmann::json& p1 = panels[1];
  EXPECT_EQ(p1["index"], 1);
  EXPECT_EQ(p1["segment"], 1);
  EXPECT_EQ(p1["type"], "panel.cylinder");
  EXPECT_EQ(p1["mold"], 1);
  EXPECT_NEAR(p1["max_divergence_mm"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(p1["max_kink_deg"].get<double>(), 4.0, 1e-12);
  EXPECT_EQ(p1["within_thresholds"], false);
  EXPECT_EQ(p1["boundary_samples"], 24);
  EXPECT_NEAR(panels[0]["area_m2"].get<double>(), 3.0, 1e-12);
  // The transform: 4 rows of 4, canonical -> world.
  const nlohmann::json& rows = p1["transform"];
  ASSERT_EQ(rows.size(), 4u);
  const Eigen::Matrix4d m = result.panels[1].frame.matrix();
  for (int r = 0; r < 4; ++r) {
    ASSERT_EQ(rows[r].size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(rows[r][c].get<double>(), m(r, c)) << r << "," << c;
  }
  const nlohmann::json& molds = report["mold_results"];
  ASSERT_EQ(molds.size(), 2u);
  EXPECT_EQ(molds[1]["id"], 1);
  EXPECT_EQ(molds[1]["type"], "panel.cylinder");
  EXPECT_EQ(molds[1]["parameters"], nlohmann::json({kRadius}));
  EXPECT_EQ(molds[1]["panels"], 2);
  EXPECT_EQ(molds[1]["custom"], false);
  EXPECT_EQ(molds[0]["parameters"], nlohmann::json::array());
  const nlohmann::json& step = report["steps"][0];
  EXPECT_EQ(step["stage"], "discrete");
  EXPECT_EQ(step["iteration"], 1);
  EXPECT_NEAR(step["thresholds"]["divergence_mm"].get<double>(), 15.0, 1e-12);
  EXPECT_NEAR(step["thresholds"]["kink_deg"].get<double>(), 7.5, 1e-12);
  for (const char* key : {"seconds", "cost", "molds", "candidates", "pairs", "pairs_after_pruning",
                          "registrations", "energy_before", "energy_after", "solver_iterations"}) {
    EXPECT_TRUE(step.contains(key)) << key;
  }
  EXPECT_EQ(step["pairs_after_pruning"], 8);
}

TEST(PanelingReport, NonFiniteNumbersAreNull) {
  PanelingResult result = HandBuiltResult();
  result.mean_deviation = std::numeric_limits<double>::quiet_NaN();
  result.cost = std::numeric_limits<double>::infinity();
  result.panels[2].max_gap = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json report = PanelingReportJson(result, HandBuiltDesign());
  EXPECT_TRUE(report["mean_deviation_mm"].is_null());
  EXPECT_TRUE(report["cost"].is_null());
  EXPECT_TRUE(report["panel_results"][2]["max_gap_mm"].is_null());
  const std::string text = report.dump();
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(MoldReuseHistogram, PanelsPerMoldAsFigure410) {
  PanelingResult result = HandBuiltResult();
  // Two more plane molds of one panel each and a mold nobody uses.
  result.molds.push_back(result.molds[0]);
  result.molds.push_back(result.molds[0]);
  result.molds.push_back(result.molds[1]);
  for (int k : {2, 3}) {
    PanelResult p = result.panels[0];
    p.mold = k;
    result.panels.push_back(p);
  }
  const std::vector<MoldReuseBin> bins = MoldReuseHistogram(result);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].panels_per_mold, 1);
  EXPECT_EQ(bins[0].molds, 3);
  EXPECT_EQ(bins[0].panels, 3);
  EXPECT_EQ(bins[0].panels_by_type.at("panel.plane"), 3);
  EXPECT_EQ(bins[1].panels_per_mold, 2);
  EXPECT_EQ(bins[1].molds, 1);
  EXPECT_EQ(bins[1].panels, 2);
  EXPECT_EQ(bins[1].panels_by_type.at("panel.cylinder"), 2);
  const nlohmann::json histogram = PanelingReportJson(result, HandBuiltDesign())["mold_reuse_histogram"];
  ASSERT_EQ(histogram.size(), 2u);
  EXPECT_EQ(histogram[1], nlohmann::json({{"panels_per_mold", 2},
                                          {"molds", 1},
                                          {"panels", 2},
                                          {"by_type", {{"panel.cylinder", 2}}}}));
  // Every panel is counted once.
  int total = 0;
  for (const MoldReuseBin& bin : bins) total += bin.panels;
  EXPECT_EQ(total, static_cast<int>(result.panels.size()));
}

TEST(TrimPanel, VerticesLieOnTheMold) {
  const PanelingResult result = HandBuiltResult();
  for (const PanelResult& panel : result.panels) {
    const MoldResult& mold = result.molds[panel.mold];
    const std::unique_ptr<PanelType> type = MakeType(mold.type);
    const TrimmedPanel trimmed = TrimPanel(panel, *type, mold.shape);
    EXPECT_GT(trimmed.vertices.rows(), trimmed.boundary_vertices) << "no interior points";
    EXPECT_GT(trimmed.triangles.rows(), 0);
    for (Eigen::Index i = 0; i < trimmed.vertices.rows(); ++i) {
      EXPECT_LT(MoldDistance(*type, mold.shape, panel.frame, trimmed.vertices.row(i).transpose()), 1e-9)
          << "segment " << panel.segment << " vertex " << i;
    }
    // Triangles agree with the mold normals.
    for (Eigen::Index t = 0; t < trimmed.triangles.rows(); ++t) {
      const Eigen::Vector3d a = trimmed.vertices.row(trimmed.triangles(t, 0));
      const Eigen::Vector3d b = trimmed.vertices.row(trimmed.triangles(t, 1));
      const Eigen::Vector3d c = trimmed.vertices.row(trimmed.triangles(t, 2));
      const Eigen::Vector3d n = trimmed.normals.row(trimmed.triangles(t, 0));
      EXPECT_GT((b - a).cross(c - a).dot(n), 0) << "segment " << panel.segment << " triangle " << t;
    }
  }
}

TEST(TrimPanel, NonConvexPlaneKeepsItsArea) {
  const PanelingResult result = HandBuiltResult();
  const std::unique_ptr<PanelType> plane = MakeType("panel.plane");
  const TrimmedPanel trimmed = TrimPanel(result.panels[0], *plane, Eigen::VectorXd(0));
  // The repeated closing sample is dropped: 9 distinct corners.
  EXPECT_EQ(trimmed.boundary_vertices, 9);
  double area = 0;
  for (Eigen::Index t = 0; t < trimmed.triangles.rows(); ++t) {
    const Eigen::Vector3d a = trimmed.vertices.row(trimmed.triangles(t, 0));
    const Eigen::Vector3d b = trimmed.vertices.row(trimmed.triangles(t, 1));
    const Eigen::Vector3d c = trimmed.vertices.row(trimmed.triangles(t, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(area, 3.0, 1e-9);  // the missing quarter stays missing
  // The boundary samples are kept as they are (they lie on the plane already).
  for (int i = 0; i < trimmed.boundary_vertices; ++i) {
    EXPECT_LT((trimmed.vertices.row(i).transpose() - result.panels[0].boundary[i]).norm(), 1e-12);
  }
}

TEST(TrimPanel, CylinderPatchAreaApproachesTheSurface) {
  const PanelingResult result = HandBuiltResult();
  const std::unique_ptr<PanelType> cylinder = MakeType("panel.cylinder");
  const TrimmedPanel trimmed = TrimPanel(result.panels[1], *cylinder, result.molds[1].shape, 64);
  double area = 0;
  for (Eigen::Index t = 0; t < trimmed.triangles.rows(); ++t) {
    const Eigen::Vector3d a = trimmed.vertices.row(trimmed.triangles(t, 0));
    const Eigen::Vector3d b = trimmed.vertices.row(trimmed.triangles(t, 1));
    const Eigen::Vector3d c = trimmed.vertices.row(trimmed.triangles(t, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  // Inscribed triangles are a little smaller than the curved patch (2 * 0.4 * R * 1.6).
  EXPECT_LT(area, result.panels[1].area);
  EXPECT_GT(area, 0.99 * result.panels[1].area);
}

TEST(TrimPanel, RefusesDegenerateBoundaries) {
  PanelResult panel = HandBuiltResult().panels[0];
  const std::unique_ptr<PanelType> plane = MakeType("panel.plane");
  panel.segment = 7;
  panel.boundary = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0)};
  try {
    TrimPanel(panel, *plane, Eigen::VectorXd(0));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "segment 7: the boundary has 2 distinct samples; a panel needs at least 3");
  }
  panel.boundary = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)};
  try {
    TrimPanel(panel, *plane, Eigen::VectorXd(0));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "segment 7: the boundary spans no area");
  }
}

TEST(WritePanelsObj, GroupsMaterialsAndPointsOnMolds) {
  const TemporaryFolder folder;
  const PanelingResult result = HandBuiltResult();
  const fs::path obj = folder.path() / "panels.obj";
  WritePanelsObj(result, Registry(), obj.string());
  ASSERT_TRUE(fs::exists(obj));
  ASSERT_TRUE(fs::exists(folder.path() / "panels.mtl"));
  // Nothing but the two files: no temporaries left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(folder.path()), fs::directory_iterator()), 2);

  std::istringstream lines(ReadText(obj));
  std::string line, mtllib;
  std::vector<std::string> groups, materials;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<int> group_of_vertex;
  int faces = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "mtllib") words >> mtllib;
    if (key == "g") groups.emplace_back(line.substr(2));
    if (key == "usemtl") materials.emplace_back(line.substr(7));
    if (key == "v") {
      Eigen::Vector3d p;
      words >> p.x() >> p.y() >> p.z();
      vertices.push_back(p);
      group_of_vertex.push_back(static_cast<int>(groups.size()) - 1);
    }
    if (key == "f") {
      ++faces;
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        words >> corner;
        const int index = std::stoi(corner.substr(0, corner.find('/')));
        ASSERT_GE(index, 1);
        ASSERT_LE(index, static_cast<int>(vertices.size()));
        EXPECT_EQ(group_of_vertex[index - 1], static_cast<int>(groups.size()) - 1) << "face crosses groups";
      }
    }
  }
  EXPECT_EQ(mtllib, "panels.mtl");
  EXPECT_EQ(groups, (std::vector<std::string>{"panel_0", "panel_1", "panel_2"}));
  EXPECT_EQ(materials, (std::vector<std::string>{"panel.plane", "panel.cylinder", "panel.cylinder"}));
  EXPECT_GT(faces, 3 * 8);

  // The file holds the exact doubles: every vertex is on its panel's placed mold.
  std::map<std::string, std::unique_ptr<PanelType>> types;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const PanelResult& panel = result.panels[group_of_vertex[i]];
    const MoldResult& mold = result.molds[panel.mold];
    if (!types[mold.type]) types[mold.type] = MakeType(mold.type);
    EXPECT_LT(MoldDistance(*types[mold.type], mold.shape, panel.frame, vertices[i]), 1e-9) << "vertex " << i;
  }

  const std::string mtl = ReadText(folder.path() / "panels.mtl");
  int newmtl = 0;
  for (size_t at = mtl.find("newmtl "); at != std::string::npos; at = mtl.find("newmtl ", at + 1)) ++newmtl;
  EXPECT_EQ(newmtl, 2);
  EXPECT_NE(mtl.find("newmtl panel.cylinder\nKa 0.0400 0.0840 0.1700\nKd 0.2000 0.4200 0.8500\n"), std::string::npos)
      << mtl;
}

TEST(TrimPanels, PanelShapeWithPlacementParametersWins) {
  // A panel's own shape vector (the mold's with the panel's placement parameters, e.g. the torus
  // angle sigma) is what it is made with; here the mold's radius is deliberately wrong.
  PanelingResult result = HandBuiltResult();
  result.molds[1].shape = Eigen::VectorXd::Constant(1, 3 * kRadius);
  result.panels[1].shape = Eigen::VectorXd::Constant(1, kRadius);
  result.panels[2].shape = Eigen::VectorXd::Constant(1, kRadius);
  const std::vector<TrimmedPanel> trimmed = TrimPanels(result, Registry());
  ASSERT_EQ(trimmed.size(), 3u);
  const std::unique_ptr<PanelType> cylinder = MakeType("panel.cylinder");
  for (int i : {1, 2}) {
    for (Eigen::Index v = 0; v < trimmed[i].vertices.rows(); ++v) {
      EXPECT_LT(MoldDistance(*cylinder, result.panels[i].shape, result.panels[i].frame,
                             trimmed[i].vertices.row(v).transpose()),
                1e-9);
    }
  }
  const nlohmann::json report = PanelingReportJson(result, HandBuiltDesign());
  EXPECT_EQ(report["panel_results"][1]["parameters"], nlohmann::json({kRadius}));
  EXPECT_EQ(report["mold_results"][1]["parameters"], nlohmann::json({3 * kRadius}));
  // Without a panel shape, the panel reports its mold's.
  EXPECT_EQ(PanelingReportJson(HandBuiltResult(), HandBuiltDesign())["panel_results"][1]["parameters"],
            nlohmann::json({kRadius}));
}

TEST(WritePanelsObj, ReplacesExistingFilesAndRefusesAMissingFolder) {
  const TemporaryFolder folder;
  const fs::path obj = folder.path() / "out.obj";
  std::ofstream(obj) << "old\n";
  std::ofstream(folder.path() / "out.mtl") << "old\n";
  WritePanelsObj(HandBuiltResult(), Registry(), obj.string());
  EXPECT_EQ(ReadText(obj).rfind("# Formwork paneling", 0), 0u);
  EXPECT_NE(ReadText(obj).find("mtllib out.mtl\n"), std::string::npos);
  EXPECT_EQ(ReadText(folder.path() / "out.mtl").rfind("# Formwork paneling", 0), 0u);

  const std::string missing = (folder.path() / "no_such_folder" / "panels.obj").string();
  EXPECT_THROW(WritePanelsObj(HandBuiltResult(), Registry(), missing), Error);
  EXPECT_FALSE(fs::exists(folder.path() / "no_such_folder"));
}

TEST(WritePanelsObj, UnknownTypeAndBadMoldIndexAreErrors) {
  const TemporaryFolder folder;
  PanelingResult result = HandBuiltResult();
  result.panels[2].mold = 5;
  try {
    WritePanelsObj(result, Registry(), (folder.path() / "p.obj").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "panel 2: mold index 5 is out of range (2 molds)");
  }
  result = HandBuiltResult();
  result.molds[1].type = "panel.cone";
  EXPECT_THROW(WritePanelsObj(result, Registry(), (folder.path() / "p.obj").string()), Error);
  EXPECT_FALSE(fs::exists(folder.path() / "p.obj"));
}

TEST(WritePanelingReport, WritesTheReportAtomically) {
  const TemporaryFolder folder;
  const fs::path path = folder.path() / "report.json";
  std::ofstream(path) << "{}";
  WritePanelingReport(HandBuiltResult(), HandBuiltDesign(), path.string());
  const nlohmann::json read = nlohmann::json::parse(ReadText(path));
  EXPECT_EQ(read, PanelingReportJson(HandBuiltResult(), HandBuiltDesign()));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder.path()), fs::directory_iterator()), 1);
  EXPECT_THROW(WritePanelingReport(HandBuiltResult(), HandBuiltDesign(),
                                   (folder.path() / "missing" / "report.json").string()),
               Error);
}

TEST(PanelTypeColour, FixedColoursAndAStableHash) {
  EXPECT_EQ(PanelTypeColour("panel.plane"), Eigen::Vector3d(0.70, 0.70, 0.70));
  EXPECT_GT(PanelTypeColour("panel.cylinder").z(), PanelTypeColour("panel.cylinder").x());  // blue
  EXPECT_GT(PanelTypeColour("panel.paraboloid").y(), PanelTypeColour("panel.paraboloid").x());  // green
  EXPECT_GT(PanelTypeColour("panel.cubic").x(), PanelTypeColour("panel.cubic").y());  // red
  const Eigen::Vector3d other = PanelTypeColour("panel.cone");
  EXPECT_EQ(other, PanelTypeColour("panel.cone"));
  EXPECT_NE(other, PanelTypeColour("panel.hyperboloid"));
  EXPECT_TRUE((other.array() >= 0).all() && (other.array() <= 1).all());
}

TEST(PanelingMode, NamesRoundTripAndUnknownIsAnError) {
  for (PanelingMode mode : {PanelingMode::kFull, PanelingMode::kSingleDiscrete, PanelingMode::kGreedyLocal}) {
    EXPECT_EQ(ParsePanelingMode(PanelingModeName(mode), "--mode"), mode);
  }
  try {
    ParsePanelingMode("fast", "--mode");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--mode: unknown paneling mode 'fast' (known: full, single-discrete, greedy)");
  }
}

}  // namespace
}  // namespace formwork
