// SPDX-License-Identifier: MIT
// A paneling session's painted kink thresholds (the field "kink_threshold_deg") in every way a
// session is run: SolveSession (formwork.Session.solve, scripts) and the workbench's Run read
// the design through the one function PanelingSessionDesign, so a saved session solves to the
// report the GUI showed. The design is an 8 x 4 m strip, flat on one half and bent on the other
// (z = 0.08 x^2 for x > 0), 4 x 2 panels, written here as files like a user's.
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/paneling.h"
#include "formwork/paneling_output.h"
#include "formwork/paneling_session.h"
#include "formwork/plugin_loader.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "test_files.h"

namespace formwork {
namespace {

const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  return registry;
}

constexpr int kReferenceVertices = (4 * 4 + 1) * (2 * 4 + 1);

// The strip's reference OBJ (the layout grid refined 4 x 4), layout OBJ and design in
// `folder`; returns the design's path.
std::string WriteStripDesign(const testing::TemporaryFolder& folder) {
  const double width = 8.0, height = 4.0;
  auto grid = [&](int cu, int cv, bool triangles) {
    std::string text;
    for (int j = 0; j <= cv; ++j) {
      for (int i = 0; i <= cu; ++i) {
        const double x = (static_cast<double>(i) / cu - 0.5) * width, y = (static_cast<double>(j) / cv - 0.5) * height;
        text += fmt::format("v {} {} {}\n", x, y, x > 0 ? 0.08 * x * x : 0.0);
      }
    }
    for (int j = 0; j < cv; ++j) {
      for (int i = 0; i < cu; ++i) {
        const int a = j * (cu + 1) + i + 1, b = a + 1, c = a + cu + 2, d = a + cu + 1;
        text += triangles ? fmt::format("f {} {} {}\nf {} {} {}\n", a, b, c, a, c, d)
                          : fmt::format("f {} {} {} {}\n", a, b, c, d);
      }
    }
    return text;
  };
  folder.Write("strip_reference.obj", grid(16, 8, true));
  folder.Write("strip_layout.obj", grid(4, 2, false));
  return folder.Write("strip.json", R"({"reference": "strip_reference.obj", "layout": "strip_layout.obj",
    "panel_types": ["panel.plane", "panel.cylinder"], "thresholds": {"kink_deg": 1.0}, "iterations": 1})");
}

// The report without its timings (the only part two identical runs may differ in).
nlohmann::json WithoutSeconds(nlohmann::json json) {
  if (json.is_object()) {
    json.erase("seconds");
    for (auto& [key, value] : json.items()) value = WithoutSeconds(value);
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutSeconds(value);
  }
  return json;
}

// Loose (5 degrees) on the bent half, the design's 1 degree elsewhere.
SessionField PaintedThresholds(const Mesh& reference) {
  SessionField field;
  field.values.resize(reference.num_vertices());
  for (int v = 0; v < reference.num_vertices(); ++v) field.values[v] = reference.positions()(v, 0) > 0 ? 5.0 : 1.0;
  return field;
}

struct Strip {
  testing::TemporaryFolder folder;
  std::string design = WriteStripDesign(folder);
  Session session = NewSession(design);
};

TEST(PanelingSession, PaintedKinkThresholdsReachSolveSessionAsTheyReachTheWorkbench) {
  Strip strip;
  ASSERT_EQ(strip.session.kind, SessionKind::kPaneling);
  Session plain = strip.session;
  const Mesh reference = ReadPanelingDesign(strip.design).reference;
  ASSERT_EQ(reference.num_vertices(), kReferenceVertices);
  strip.session.fields[kKinkThresholdFieldName] = PaintedThresholds(reference);
  strip.session.setup = {{"mode", "single-discrete"}};
  plain.setup = strip.session.setup;

  // The design the session runs has the field as its per-vertex kink thresholds, in radians.
  const PanelingDesign design = PanelingSessionDesign(strip.session, "strip.session.json");
  ASSERT_EQ(design.adaptive.kink.source, ThresholdSource::kField);
  ASSERT_EQ(design.adaptive.kink.values.size(), static_cast<size_t>(kReferenceVertices));
  for (int v = 0; v < kReferenceVertices; ++v) {
    EXPECT_DOUBLE_EQ(design.adaptive.kink.values[v], strip.session.fields[kKinkThresholdFieldName].values[v] * M_PI / 180);
  }
  EXPECT_EQ(PanelingSessionDesign(plain, "plain").adaptive.kink.source, ThresholdSource::kGlobal);

  // The workbench's path: that design run by RunPaneling, its report as the GUI stores it.
  PanelingOptions options;
  options.mode = PanelingMode::kSingleDiscrete;
  const PanelingResult gui = RunPaneling(design, Registry(), options);
  nlohmann::json gui_report = PanelingReportJson(gui, design);
  gui_report["mode"] = "single-discrete";

  const nlohmann::json painted = SolveSession(strip.session, Registry(), {"strip.session.json", 1}).report;
  EXPECT_EQ(WithoutSeconds(painted), WithoutSeconds(gui_report));

  const nlohmann::json unpainted = SolveSession(plain, Registry(), {"plain.session.json", 1}).report;
  const nlohmann::json& kink = painted.at("sample_thresholds").at("kink_deg");
  const nlohmann::json& global = unpainted.at("sample_thresholds").at("kink_deg");
  EXPECT_EQ(kink.at("source"), "field");
  EXPECT_EQ(global.at("source"), "global");
  EXPECT_NEAR(global.at("max").get<double>(), 1.0, 1e-9);
  // Samples on the bent half take 5 degrees, on the flat half 1 (interpolated in between).
  EXPECT_NEAR(kink.at("max").get<double>(), 5.0, 1e-6);
  EXPECT_NEAR(kink.at("min").get<double>(), 1.0, 1e-6);
  EXPECT_NE(WithoutSeconds(painted), WithoutSeconds(unpainted));
}

// The full interleaved mode (discrete and continuous steps) solved again in the same process
// repeats every number: the continuous step's unknowns are numbered the same way each time
// (they once lived in separate heap blocks, whose address order the solver's column order
// followed, so iteration counts and panel positions changed from one solve to the next).
TEST(PanelingSession, AFullRunRepeatsEveryNumberInTheSameProcess) {
  Strip strip;
  strip.session.setup = {{"mode", "full"}};
  const nlohmann::json first = WithoutSeconds(SolveSession(strip.session, Registry(), {"strip.session.json", 2}).report);
  ASSERT_GT(first.at("steps").size(), 1u);
  for (int run = 0; run < 2; ++run) {
    std::vector<std::vector<double>> scattered(64 * (run + 1), std::vector<double>(7, 1.0));  // other heap use between runs
    Session again = strip.session;
    EXPECT_EQ(WithoutSeconds(SolveSession(again, Registry(), {"strip.session.json", 2}).report), first) << "run " << run + 2;
  }
}

TEST(PanelingSession, ABadThresholdFieldIsOneLineNamingTheSessionAndTheField) {
  Strip strip;
  const SessionField good = PaintedThresholds(ReadPanelingDesign(strip.design).reference);
  auto expect_error = [&](SessionField field, const std::string& fragment) {
    Session session = strip.session;
    session.fields[kKinkThresholdFieldName] = std::move(field);
    for (int pass = 0; pass < 2; ++pass) {
      try {
        if (pass == 0) {
          PanelingSessionDesign(session, "roof.session.json");
        } else {
          SolveSession(session, Registry(), {"roof.session.json", 1});
        }
        ADD_FAILURE() << "no error for " << fragment;
      } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("roof.session.json: field 'kink_threshold_deg'", 0), 0u) << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      }
    }
    EXPECT_FALSE(session.result.has_value());
  };
  SessionField short_field = good;
  short_field.values.conservativeResize(kReferenceVertices - 3);
  expect_error(short_field, fmt::format("has {} values", kReferenceVertices - 3));
  SessionField zero = good;
  zero.values[7] = 0.0;
  expect_error(zero, "vertex 7 is 0 degrees");
  SessionField negative = good;
  negative.values[2] = -1.5;
  expect_error(negative, "vertex 2 is -1.5 degrees");
  SessionField nan = good;
  nan.values[11] = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, "vertex 11 is nan degrees");
  SessionField straight = good;
  straight.values[0] = 180.0;
  expect_error(straight, "must be > 0 and < 180");
  SessionField per_sample = good;
  per_sample.domain = "sample";
  expect_error(per_sample, "must be per vertex");
}

}  // namespace
}  // namespace formwork
