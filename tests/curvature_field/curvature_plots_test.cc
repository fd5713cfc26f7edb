// SPDX-License-Identifier: MIT
// The display-independent parts of formwork_render's curvature plots: histogram bins, the
// robust symmetric colour range, and the clean failure without an X display (the rendering
// itself is checked by the curvature_field.render tests under Xvfb).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/render/curvature_plots.h"

namespace formwork::render {
namespace {

TEST(CurvaturePlots, HistogramBinsCountEveryValueOnce) {
  Eigen::VectorXd values(7);
  values << -1, -0.5, 0, 0.25, 0.5, 1, 100;
  const Histogram fixed = ComputeHistogram(values, {}, 4, -1, 1);
  // Bins [-1, -0.5), [-0.5, 0), [0, 0.5), [0.5, 1]; 100 lies outside.
  ASSERT_EQ(fixed.counts.size(), 4u);
  EXPECT_EQ(fixed.counts[0], 1);
  EXPECT_EQ(fixed.counts[1], 1);
  EXPECT_EQ(fixed.counts[2], 2);
  EXPECT_EQ(fixed.counts[3], 2);
  EXPECT_EQ(fixed.total(), 6);
  const Histogram automatic = ComputeHistogram(values, {}, 101);
  EXPECT_EQ(automatic.min, -1);
  EXPECT_EQ(automatic.max, 100);
  EXPECT_EQ(automatic.total(), 7);
  EXPECT_EQ(automatic.counts.back(), 1);
  const Histogram masked =
      ComputeHistogram(values, {true, true, true, true, true, true, false}, 2);
  EXPECT_EQ(masked.max, 1);
  EXPECT_EQ(masked.total(), 6);
  const Histogram constant = ComputeHistogram(Eigen::VectorXd::Constant(5, 2.0), {}, 3);
  EXPECT_EQ(constant.min, 1.5);
  EXPECT_EQ(constant.max, 2.5);
  EXPECT_EQ(constant.counts[1], 5);
  EXPECT_THROW(ComputeHistogram(values, {}, 0), Error);
}

TEST(CurvaturePlots, ColourRangeIsARobustPercentileOfMagnitudes) {
  // 99 values of magnitude <= 1 and one spike of 1000: the 98th percentile ignores the spike.
  Eigen::VectorXd values(100);
  for (int i = 0; i < 99; ++i) values[i] = (i % 2 ? -1.0 : 1.0) * (i + 1) / 99.0;
  values[99] = 1000;
  const double range = SymmetricColourRange(values, {}, 98);
  EXPECT_GT(range, 0.95);
  EXPECT_LT(range, 1.0001);
  EXPECT_DOUBLE_EQ(SymmetricColourRange(values, {}, 100), 1000);
  EXPECT_DOUBLE_EQ(SymmetricColourRange(Eigen::VectorXd::Zero(4), {}, 98), 1.0);
  Eigen::VectorXd sparse = Eigen::VectorXd::Zero(100);
  sparse[3] = -2;
  EXPECT_DOUBLE_EQ(SymmetricColourRange(sparse, {}, 50), 2.0);  // falls back to the maximum
}

TEST(CurvaturePlots, SequentialRangeIsRobustAndNeverEmpty) {
  Eigen::VectorXd values(102);
  for (int i = 0; i <= 100; ++i) values[i] = i;
  values[101] = 1e6;  // one outlier must not stretch the range
  const auto [low, high] = SequentialColourRange(values, {}, 2);
  EXPECT_GT(low, 1.0);
  EXPECT_LT(low, 3.0);
  EXPECT_GT(high, 97.0);
  EXPECT_LT(high, 101.0);
  EXPECT_EQ(SequentialColourRange(Eigen::VectorXd::Constant(5, 2.0), {}, 2), std::make_pair(1.5, 2.5));
  EXPECT_EQ(SequentialColourRange(Eigen::VectorXd(), {}, 2), std::make_pair(0.0, 1.0));

  ScalarFieldRenderOptions options;
  options.range = 0.5;
  EXPECT_EQ(ScalarFieldColourRange(values, options), std::make_pair(-0.5, 0.5));
  options.colour_map = ScalarColourMap::kSequential;
  options.range_min = 10;
  options.range_max = 20;
  EXPECT_EQ(ScalarFieldColourRange(values, options), std::make_pair(10.0, 20.0));
  options.range_max = 0;  // no explicit range: the robust one, 2nd to 98th percentile
  EXPECT_EQ(ScalarFieldColourRange(values, options), SequentialColourRange(values, {}, 2));
}

TEST(CurvaturePlots, RenderingWithoutADisplayFailsCleanly) {
  const char* saved = std::getenv("DISPLAY");
  const std::string display = saved ? saved : "";
  unsetenv("DISPLAY");
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const std::filesystem::path png =
      std::filesystem::temp_directory_path() / "formwork_curvature_plots_no_display.png";
  std::filesystem::remove(png);
  try {
    RenderScalarField(sphere, Eigen::VectorXd::Ones(sphere.num_vertices()), png.string());
    ADD_FAILURE() << "rendered without a display";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("DISPLAY is unset"), std::string::npos) << message;
    EXPECT_NE(message.find("xvfb-run"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(RenderHistogram(ComputeHistogram(Eigen::VectorXd::Ones(3), {}, 3), png.string()),
               Error);
  EXPECT_FALSE(std::filesystem::exists(png));
  // Wrong sizes are refused before the display is even asked for.
  EXPECT_THROW(RenderScalarField(sphere, Eigen::VectorXd::Ones(3), png.string()), Error);
  if (!display.empty()) setenv("DISPLAY", display.c_str(), 1);
}

}  // namespace
}  // namespace formwork::render
