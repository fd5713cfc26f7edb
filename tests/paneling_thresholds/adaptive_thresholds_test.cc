// SPDX-License-Identifier: MIT
// The "adaptive_thresholds" entry of a design file: per-sample lists, per-vertex fields on F
// (in a file or inline) and visibility, resolved on the curve network; and a one-line error
// naming the design file and the entry for every bad input.
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "formwork/adaptive_thresholds.h"
#include "formwork/curve_network.h"
#include "formwork/error.h"
#include "formwork/paneling_design.h"
#include "formwork/reference_surface.h"
#include "flat_square_design.h"

namespace formwork {
namespace {


constexpr double kDegree = M_PI / 180.0;

// F and the layout: the flat square of flat_square_design.h. With 1 sample per edge the
// network has 9 corners + 12 edges = 21 samples.
class DesignFolder : public testing::FlatSquareDesignFolder {
 public:
  // A design with 1 sample per edge and `adaptive` as its adaptive_thresholds entry.
  std::string Design(const std::string& adaptive) const {
    return WriteDesign(", \"samples_per_edge\": 1, \"adaptive_thresholds\": " + adaptive);
  }
};

struct Resolved {
  PanelingDesign design;
  CurveNetwork network;
  SampleThresholds thresholds;
};

Resolved Resolve(const std::string& path) {
  Resolved r;
  r.design = ReadPanelingDesign(path);
  const ReferenceSurface reference(r.design.reference);
  r.network = BuildCurveNetwork(reference, r.design.layout, r.design.samples_per_edge);
  r.thresholds = ResolveSampleThresholds(r.design, reference, r.network, 2);
  return r;
}

std::string List(int n, const std::function<double(int)>& value) {
  std::string text = "[";
  for (int k = 0; k < n; ++k) text += (k ? ", " : "") + std::to_string(value(k));
  return text + "]";
}

// The error message of resolving `path`, which must fail; "" if it does not.
std::string ErrorOf(const std::string& path) {
  try {
    Resolve(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& path, const std::string& entry, const std::string& problem) {
  const std::string message = ErrorOf(path);
  std::printf("error: %s\n", message.c_str());
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(entry), std::string::npos) << message;
  EXPECT_NE(message.find(problem), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(AdaptiveThresholds, GlobalWithoutTheEntry) {
  const DesignFolder folder;
  const Resolved r = Resolve(folder.Write("plain.json", "{\"reference\": \"ref.obj\", \"layout\": \"layout.obj\", "
                                                        "\"samples_per_edge\": 1, \"thresholds\": {\"kink_deg\": 2}}"));
  ASSERT_EQ(r.network.num_samples(), 21);
  EXPECT_EQ(r.thresholds.kink_source, ThresholdSource::kGlobal);
  for (int l = 0; l < 21; ++l) {
    EXPECT_DOUBLE_EQ(r.thresholds.kink[l], 2 * kDegree);
    EXPECT_DOUBLE_EQ(r.thresholds.divergence[l], 0.006);
    EXPECT_TRUE(std::isinf(r.thresholds.deviation[l]));
  }
}

TEST(AdaptiveThresholds, ListGivesEverySampleItsValue) {
  const DesignFolder folder;
  const Resolved r = Resolve(folder.Design(
      "{\"kink_deg\": {\"list\": " + List(21, [](int k) { return 1.0 + 0.25 * k; }) + "}, \"divergence_mm\": {\"list\": " +
      List(21, [](int k) { return 4.0 + k; }) + "}, \"deviation_mm\": {\"list\": " + List(21, [](int) { return 50.0; }) + "}}"));
  EXPECT_EQ(r.thresholds.kink_source, ThresholdSource::kList);
  EXPECT_EQ(r.thresholds.divergence_source, ThresholdSource::kList);
  EXPECT_EQ(r.thresholds.deviation_source, ThresholdSource::kList);
  for (int l = 0; l < 21; ++l) {
    EXPECT_NEAR(r.thresholds.kink[l], (1.0 + 0.25 * l) * kDegree, 1e-12);
    EXPECT_NEAR(r.thresholds.divergence[l], 0.001 * (4.0 + l), 1e-12);
    EXPECT_NEAR(r.thresholds.deviation[l], 0.05, 1e-12);
  }
  std::printf("list: sample 20 kink %.4f deg, divergence %.4f mm\n", r.thresholds.kink[20] / kDegree,
              1000 * r.thresholds.divergence[20]);
}

TEST(AdaptiveThresholds, FieldIsInterpolatedAtTheSamples) {
  // A linear field on F, value 1 + x + 2 y degrees at every vertex: barycentric interpolation
  // reproduces it exactly at every sample.
  const DesignFolder folder;
  std::string file = "# kink per vertex of ref.obj\n";
  std::vector<double> inline_values;
  for (int j = 0; j <= 4; ++j) {
    for (int i = 0; i <= 4; ++i) {
      const double value = 1 + 0.5 * i + 2 * 0.5 * j;
      file += std::to_string(value) + "\n";
      inline_values.push_back(3 * value);
    }
  }
  folder.Write("kink_field.txt", file);
  std::string inline_list = "[";
  for (size_t k = 0; k < inline_values.size(); ++k) inline_list += (k ? ", " : "") + std::to_string(inline_values[k]);
  inline_list += "]";
  const Resolved r = Resolve(folder.Design("{\"kink_deg\": {\"field\": \"kink_field.txt\"}, "
                                           "\"divergence_mm\": {\"field\": " + inline_list + "}}"));
  EXPECT_EQ(r.thresholds.kink_source, ThresholdSource::kField);
  EXPECT_EQ(r.thresholds.divergence_source, ThresholdSource::kField);
  double largest_error = 0;
  for (int l = 0; l < r.network.num_samples(); ++l) {
    const Eigen::Vector3d c = r.network.rest.row(l).transpose();
    const double expected = 1 + c.x() + 2 * c.y();
    largest_error = std::max(largest_error, std::abs(r.thresholds.kink[l] / kDegree - expected));
    EXPECT_NEAR(r.thresholds.kink[l], expected * kDegree, 1e-9) << "sample " << l;
    EXPECT_NEAR(r.thresholds.divergence[l], 0.003 * expected, 1e-9) << "sample " << l;
  }
  std::printf("field: largest interpolation error %.3g deg over %d samples\n", largest_error, r.network.num_samples());
}

TEST(AdaptiveThresholds, VisibilityFromAGroundPath) {
  // A path along y = -10 in front of the square: everything is seen (nothing occludes a plane
  // from above it), so the thresholds follow the distance alone.
  const DesignFolder folder;
  const Resolved r = Resolve(folder.Design(
      "{\"kink_deg\": {\"visibility\": [1, 6]}, \"visibility\": {\"ground_paths\": [{\"points\": [[-5, -10, 0], [7, -10, 0]], "
      "\"eye_height_m\": 1.7}], \"viewpoint_spacing_m\": 1, \"near_m\": 10, \"far_m\": 12.5, \"full_visibility\": 1}}"));
  EXPECT_EQ(r.thresholds.kink_source, ThresholdSource::kVisibility);
  EXPECT_EQ(r.thresholds.num_viewpoints, 13);
  for (int l = 0; l < r.network.num_samples(); ++l) {
    EXPECT_DOUBLE_EQ(r.thresholds.visibility[l], 1.0);
    const Eigen::Vector3d c = r.network.rest.row(l).transpose();
    // The nearest viewpoint is straight in front, (x, -10, 1.7) with x on the 1 m grid.
    const double nearest = Eigen::Vector3d(std::round(c.x()) - c.x(), 10 + c.y(), 1.7).norm();
    EXPECT_NEAR(r.thresholds.nearest[l], nearest, 1e-9) << "sample " << l;
    const double expected = VisibilityThreshold(1.0, nearest, 1, 6, 10, 12.5, 1);
    EXPECT_NEAR(r.thresholds.kink[l] / kDegree, expected, 1e-9);
  }
  EXPECT_LT(r.thresholds.kink.minCoeff(), r.thresholds.kink.maxCoeff());
  std::printf("visibility: kink %.3f to %.3f deg\n", r.thresholds.kink.minCoeff() / kDegree,
              r.thresholds.kink.maxCoeff() / kDegree);
}

TEST(AdaptiveThresholds, BadInputIsRefusedWithOneLine) {
  const DesignFolder folder;
  ExpectError(folder.Design("{\"kink_deg\": {\"list\": [1, 2, 3]}}"), "adaptive_thresholds.kink_deg.list",
              "has 3 values, the curve network has 21 samples");
  ExpectError(folder.Design("{\"kink_deg\": {\"list\": " + List(21, [](int k) { return k == 7 ? 0.0 : 2.0; }) + "}}"),
              "adaptive_thresholds.kink_deg.list[7]", "must be > 0");
  ExpectError(folder.Design("{\"divergence_mm\": {\"list\": " + List(21, [](int k) { return k == 3 ? -1.0 : 2.0; }) + "}}"),
              "adaptive_thresholds.divergence_mm.list[3]", "must be > 0");
  std::string nan_field;
  for (int k = 0; k < 24; ++k) nan_field += "1\n";
  folder.Write("nan_field.txt", nan_field + "nan\n");
  ExpectError(folder.Design("{\"kink_deg\": {\"field\": \"nan_field.txt\"}}"), "adaptive_thresholds.kink_deg.field",
              "must be finite");
  ExpectError(folder.Design("{\"kink_deg\": {\"field\": [1, 2]}}"), "adaptive_thresholds.kink_deg.field",
              "has 2 values, the reference surface has 25 vertices");
  const std::string paths = ", \"visibility\": {\"ground_paths\": [{\"points\": [[0, -5, 0], [2, -5, 0]]}]}";
  ExpectError(folder.Design("{\"kink_deg\": {\"visibility\": [6, 1]}" + paths + "}"),
              "adaptive_thresholds.kink_deg.visibility", "min 6 > max 1");
  ExpectError(folder.Design("{\"kink_deg\": {\"visibility\": [1, 6]}}"), "adaptive_thresholds",
              "there is no \"visibility\" entry");
  ExpectError(folder.Design("{\"kink_deg\": {\"visibility\": [1, 6]}, \"visibility\": {\"ground_paths\": "
                            "[{\"points\": [[0, -5, 0]]}]}}"),
              "adaptive_thresholds.visibility.ground_paths[0].points", "at least 2 points, got 1");
  ExpectError(folder.Design("{\"kink_deg\": {\"visibility\": [1, 6]}, \"visibility\": {\"ground_paths\": "
                            "[{\"points\": [[0, -5, 0], [1, -5, 0]], \"eye_height_m\": 0}]}}"),
              "adaptive_thresholds.visibility.ground_paths[0].eye_height_m", "must be > 0");
  ExpectError(folder.Design("{\"kink_deg\": {\"list\": [1], \"field\": [2]}}"), "adaptive_thresholds.kink_deg",
              "exactly one of");
  ExpectError(folder.Design("{\"kink\": {\"list\": [1]}}"), "adaptive_thresholds", "unknown key 'kink'");
}

}  // namespace
}  // namespace formwork
