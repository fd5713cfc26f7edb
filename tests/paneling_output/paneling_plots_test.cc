// SPDX-License-Identifier: MIT
// RenderPanels and RenderMoldReuseHistogram on the hand-built paneling: refused without a
// display (no file written), and with one (under xvfb-run, see CMakeLists.txt) PNGs of the
// requested size in FORMWORK_TEST_OUTPUT_DIR that the screenshot checker then inspects.
#include "formwork/render/paneling_plots.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "formwork/error.h"
#include "hand_built_paneling.h"

namespace formwork::render {
namespace {

namespace fs = std::filesystem;
using namespace paneling_test;

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20).
std::pair<int, int> PngSize(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  unsigned char header[24] = {};
  stream.read(reinterpret_cast<char*>(header), sizeof header);
  auto word = [&](int at) {
    return static_cast<int>((std::uint32_t(header[at]) << 24) | (std::uint32_t(header[at + 1]) << 16) |
                            (std::uint32_t(header[at + 2]) << 8) | std::uint32_t(header[at + 3]));
  };
  return {word(16), word(20)};
}

bool HaveDisplay() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

TEST(PanelingPlots, RefusedWithoutADisplay) {
  const char* saved = std::getenv("DISPLAY");
  const std::string display = saved ? saved : "";
  unsetenv("DISPLAY");
  const fs::path png = fs::temp_directory_path() / "formwork_paneling_plots_no_display.png";
  fs::remove(png);
  if (display.empty()) {  // a display opened earlier in the process stays open
    try {
      RenderPanels(HandBuiltResult(), Registry(), png.string());
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("DISPLAY is unset"), std::string::npos) << e.what();
    }
    EXPECT_THROW(RenderMoldReuseHistogram(HandBuiltResult(), png.string()), Error);
  }
  EXPECT_FALSE(fs::exists(png));
  // Bad input is refused before any display is needed.
  EXPECT_THROW(RenderPanels(PanelingResult{}, Registry(), png.string()), Error);
  EXPECT_THROW(RenderMoldReuseHistogram(PanelingResult{}, png.string()), Error);
  EXPECT_FALSE(fs::exists(png));
  if (!display.empty()) setenv("DISPLAY", display.c_str(), 1);
}

TEST(PanelingPlots, RendersPanelsAndHistogram) {
  if (!HaveDisplay()) GTEST_SKIP() << "no X display (run under xvfb-run)";
  const fs::path folder = FORMWORK_TEST_OUTPUT_DIR;
  fs::create_directories(folder);
  const fs::path panels = folder / "paneling_panels.png";
  const fs::path histogram = folder / "paneling_mold_reuse.png";
  fs::remove(panels);
  fs::remove(histogram);
  PanelsRenderOptions options;
  options.width = 800;
  options.height = 600;
  options.title = "3 panels, 2 molds";
  RenderPanels(HandBuiltResult(), Registry(), panels.string(), options);
  MoldReuseRenderOptions histogram_options;
  histogram_options.width = 800;
  histogram_options.height = 600;
  RenderMoldReuseHistogram(HandBuiltResult(), histogram.string(), histogram_options);
  ASSERT_TRUE(fs::exists(panels));
  ASSERT_TRUE(fs::exists(histogram));
  EXPECT_EQ(PngSize(panels), std::make_pair(800, 600));
  EXPECT_EQ(PngSize(histogram), std::make_pair(800, 600));
  // Nothing else left in the folder by these renders (no temporaries).
  for (const auto& entry : fs::directory_iterator(folder)) {
    EXPECT_NE(entry.path().filename().string().rfind(".paneling_", 0), 0u) << entry.path();
  }
}

}  // namespace
}  // namespace formwork::render
