// SPDX-License-Identifier: MIT
// Curvature-domain filters (thesis 3.6) on analytic per-vertex fields with exact expected
// values, region restriction, and the one-line errors of the filters file.
#include "formwork/curvature_filter.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "formwork/curvature_field.h"
#include "formwork/curvature_tensor.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

// A 10 x 10 grid (121 vertices) with the analytic field kappa1 = 1 + x, kappa2 = -2 y (x, y in
// [0, 1]): distinct values everywhere, both signs, so each filter's effect is checkable.
struct Field {
  Mesh mesh = MakePlaneGrid(1.0, 1.0, 10, 10);
  CurvatureTargets targets;
  Field() {
    const Positions x = mesh.positions();
    targets.kappa1 = (1.0 + x.col(0).array()).matrix();
    targets.kappa2 = (-2.0 * x.col(1).array()).matrix();
  }
};

CurvatureFilter Make(const std::string& type) {
  CurvatureFilter f;
  f.type = type;
  f.label = type;
  return f;
}

TEST(CurvatureFilter, ScaleMultipliesEachCurvatureByItsFactor) {
  Field field;
  CurvatureTargets t = field.targets;
  CurvatureFilter f = Make("scale");
  f.kappa1 = 2.0;
  f.kappa2 = -0.5;
  ApplyCurvatureFilter(field.mesh, f, t);
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    EXPECT_DOUBLE_EQ(t.kappa1[v], 2.0 * field.targets.kappa1[v]);
    EXPECT_DOUBLE_EQ(t.kappa2[v], -0.5 * field.targets.kappa2[v]);
  }
}

TEST(CurvatureFilter, ConstantSetsOnlyTheGivenCurvature) {
  Field field;
  CurvatureTargets t = field.targets;
  CurvatureFilter f = Make("constant");
  f.value2 = 0.0;  // kappa2 -> 0 (Table 3.1)
  ApplyCurvatureFilter(field.mesh, f, t);
  EXPECT_EQ(t.kappa1, field.targets.kappa1);
  EXPECT_EQ(t.kappa2, Eigen::VectorXd::Zero(field.mesh.num_vertices()));
}

TEST(CurvatureFilter, NegateFlipsTheSignOfKappa2) {
  Field field;
  CurvatureTargets t = field.targets;
  CurvatureFilter f = Make("negate");
  f.negate2 = true;
  ApplyCurvatureFilter(field.mesh, f, t);
  EXPECT_EQ(t.kappa1, field.targets.kappa1);
  EXPECT_EQ(t.kappa2, -field.targets.kappa2);
}

TEST(CurvatureFilter, TwoSidedAndOneSidedClamp) {
  Field field;
  CurvatureTargets two = field.targets, one = field.targets;
  CurvatureFilter f = Make("clamp");
  f.min = -1.0;
  f.max = 1.5;
  ApplyCurvatureFilter(field.mesh, f, two);
  CurvatureFilter g = Make("clamp");
  g.min = -1.0;  // [-1, inf], as [-5, inf] of Fig. 3.23
  ApplyCurvatureFilter(field.mesh, g, one);
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    const double k1 = field.targets.kappa1[v], k2 = field.targets.kappa2[v];
    EXPECT_DOUBLE_EQ(two.kappa1[v], std::min(k1, 1.5));
    EXPECT_DOUBLE_EQ(two.kappa2[v], std::max(k2, -1.0));
    EXPECT_DOUBLE_EQ(one.kappa1[v], k1);  // up to 2: no upper bound
    EXPECT_DOUBLE_EQ(one.kappa2[v], std::max(k2, -1.0));
  }
  EXPECT_DOUBLE_EQ(one.kappa1.maxCoeff(), 2.0);
  EXPECT_DOUBLE_EQ(two.kappa2.minCoeff(), -1.0);
}

TEST(CurvatureFilter, BoundClampTurnsTargetsIntoIntervals) {
  Field field;  // kappa1 = 1 + x in [1, 2], kappa2 = -2 y in [-2, 0]
  const int n = field.mesh.num_vertices();
  // One-sided [-1, inf] as a bound: below -1 pinned to -1, above free down to -1, not up.
  CurvatureTargets one = field.targets;
  CurvatureFilter lower = Make("clamp");
  lower.min = -1.0;
  lower.as_bound = true;
  ApplyCurvatureFilter(field.mesh, lower, one);
  ASSERT_TRUE(one.bounded());
  ASSERT_EQ(one.kappa1_upper.size(), n);
  int pinned = 0, free = 0;
  for (int v = 0; v < n; ++v) {
    const double k1 = field.targets.kappa1[v], k2 = field.targets.kappa2[v];
    EXPECT_EQ(one.kappa1[v], -1.0);  // every kappa1 is above -1: [-1, kappa1]
    EXPECT_EQ(one.kappa1_upper[v], k1);
    EXPECT_EQ(one.kappa2[v], -1.0);
    EXPECT_EQ(one.kappa2_upper[v], std::max(k2, -1.0));
    (k2 < -1.0 ? pinned : free)++;
  }
  EXPECT_GT(pinned, 10);
  EXPECT_GT(free, 10);
  // Upper bound 1.5: symmetric; both bounds: a target inside is free over [min, max].
  CurvatureTargets upper = field.targets, both = field.targets;
  CurvatureFilter high = Make("clamp");
  high.max = 1.5;
  high.as_bound = true;
  ApplyCurvatureFilter(field.mesh, high, upper);
  CurvatureFilter range = Make("clamp");
  range.min = -1.0;
  range.max = 1.5;
  range.as_bound = true;
  ApplyCurvatureFilter(field.mesh, range, both);
  for (int v = 0; v < n; ++v) {
    const double k1 = field.targets.kappa1[v], k2 = field.targets.kappa2[v];
    EXPECT_EQ(upper.kappa1[v], std::min(k1, 1.5));
    EXPECT_EQ(upper.kappa1_upper[v], 1.5);
    EXPECT_EQ(upper.kappa2[v], k2);  // below 1.5: [kappa2, 1.5]
    EXPECT_EQ(upper.kappa2_upper[v], 1.5);
    EXPECT_EQ(both.kappa1[v], k1 > 1.5 ? 1.5 : -1.0);
    EXPECT_EQ(both.kappa1_upper[v], 1.5);
    EXPECT_EQ(both.kappa2[v], -1.0);
    EXPECT_EQ(both.kappa2_upper[v], k2 < -1.0 ? -1.0 : 1.5);
  }
}

TEST(CurvatureFilter, BoundClampDistanceIsZeroInsideAndRespectsTheRegion) {
  Field field;
  const int n = field.mesh.num_vertices();
  CurvatureFilter lower = Make("clamp");
  lower.min = -1.0;
  lower.as_bound = true;
  lower.restricted = true;
  lower.region = SelectVerticesInSphere(field.mesh, Eigen::Vector3d(0, 1, 0), 0.5);
  ASSERT_GT(lower.region.size(), 5u);
  const CurvatureTargets t = ApplyCurvatureFilters(field.mesh, {lower}, field.targets);
  ASSERT_TRUE(t.bounded());
  std::vector<bool> in_region(n, false);
  for (int v : lower.region) in_region[v] = true;
  // The original curvatures are inside every interval (or at the bound's distance), and
  // outside the region the intervals have zero width at the original values.
  const Eigen::ArrayXd at_original = t.SquaredDistance(field.targets);
  const CurvatureTargets nearest = t.NearestTo(field.targets);
  for (int v = 0; v < n; ++v) {
    const double k2 = field.targets.kappa2[v];
    const double expected = in_region[v] && k2 < -1.0 ? (k2 + 1.0) * (k2 + 1.0) : 0.0;
    EXPECT_NEAR(at_original[v], expected, 1e-15) << v;
    EXPECT_EQ(nearest.kappa2[v], in_region[v] ? std::max(k2, -1.0) : k2);  // the plain clamp's target
    if (!in_region[v]) {
      EXPECT_EQ(t.kappa2[v], t.kappa2_upper[v]);
      EXPECT_EQ(t.kappa1[v], t.kappa1_upper[v]);
    }
  }
  // A curvature moved down inside [-1, kappa2] costs nothing; past -1 its distance to -1.
  CurvatureTargets moved = field.targets;
  for (int v : lower.region) moved.kappa2[v] = std::max(-1.0, moved.kappa2[v] - 0.1);
  for (int v : lower.region) EXPECT_EQ(t.SquaredDistance(moved)[v], 0.0) << v;
  moved.kappa2[lower.region[0]] = -1.25;
  EXPECT_NEAR(t.SquaredDistance(moved)[lower.region[0]], 0.0625, 1e-15);
  // Point targets: the same numbers as the squared differences.
  const Eigen::ArrayXd point = field.targets.SquaredDistance(moved);
  EXPECT_EQ(point[lower.region[0]],
            std::pow(field.targets.kappa2[lower.region[0]] + 1.25, 2));
}

TEST(CurvatureFilter, BoundClampReachLimitsTheFreeEndsToNearThePinnedVertices) {
  Field field;  // kappa2 = -2 y: below -1 for y > 0.5 only
  const int n = field.mesh.num_vertices();
  CurvatureFilter lower = Make("clamp");
  lower.min = -1.0;
  lower.as_bound = true;
  lower.reach = 2.0;  // one-ring radii; the grid's spacing is 0.1
  const CurvatureTargets t = ApplyCurvatureFilters(field.mesh, {lower}, field.targets);
  const double reach = 2.0 * AverageOneRingRadius(field.mesh);
  ASSERT_GT(reach, 0.2);
  ASSERT_LT(reach, 0.3);
  const Positions x = field.mesh.positions();
  int freed = 0, held = 0;
  for (int v = 0; v < n; ++v) {
    const double k2 = field.targets.kappa2[v];
    if (k2 < -1.0) {  // pinned, as without a reach
      EXPECT_EQ(t.kappa2[v], -1.0);
      EXPECT_EQ(t.kappa2_upper[v], -1.0);
    } else if (x(v, 1) < 0.6 - reach - 1e-9) {  // farther than the reach from row y = 0.6
      EXPECT_EQ(t.kappa2[v], k2);
      EXPECT_EQ(t.kappa2_upper[v], k2);
      EXPECT_EQ(t.kappa1[v], t.kappa1_upper[v]);
      ++held;
    } else if (x(v, 1) > 0.6 - 0.2 - 1e-9) {  // rows y = 0.4, 0.5: within 0.2 < reach
      EXPECT_EQ(t.kappa2[v], -1.0);
      EXPECT_EQ(t.kappa2_upper[v], k2);
      EXPECT_EQ(t.kappa1[v], -1.0);
      EXPECT_EQ(t.kappa1_upper[v], field.targets.kappa1[v]);
      ++freed;
    }
  }
  EXPECT_GT(held, 30);
  EXPECT_GT(freed, 5);
  CurvatureFilter bad = lower;
  bad.reach = 0.0;
  EXPECT_THROW(ApplyCurvatureFilters(field.mesh, {bad}, field.targets), Error);
}

TEST(CurvatureFilter, NothingMayFollowABoundClamp) {
  Field field;
  CurvatureFilter bound = Make("clamp");
  bound.label = "filters[0] (clamp)";
  bound.min = -1.0;
  bound.as_bound = true;
  CurvatureFilter scale = Make("scale");
  scale.label = "filters[1] (scale)";
  scale.kappa1 = 2.0;
  try {
    ApplyCurvatureFilters(field.mesh, {bound, scale}, field.targets);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "filters[1] (scale): comes after filters[0] (clamp), a clamp with as_bound, which must be the last filter");
  }
  CurvatureTargets t = field.targets;
  ApplyCurvatureFilter(field.mesh, bound, t);
  EXPECT_THROW(ApplyCurvatureFilter(field.mesh, bound, t), Error);
  // Filters before it are fine: their point targets become the intervals' free ends.
  const CurvatureTargets scaled = ApplyCurvatureFilters(field.mesh, {scale, bound}, field.targets);
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    EXPECT_EQ(scaled.kappa1_upper[v], 2.0 * field.targets.kappa1[v]);
  }
}

TEST(CurvatureFilter, IntervalsAreOrderedByTheirEnds) {
  // A saddle's pair negated: kappa1 = 1, kappa2 = -3 becomes (-1, 3); under a bound clamp
  // [-2, inf] the intervals [-2, -1] and [-2, 3] are ordered so kappa1 gets the larger ends.
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 1, 1);
  const int n = grid.num_vertices();
  CurvatureTargets start{Eigen::VectorXd::Constant(n, 1.0), Eigen::VectorXd::Constant(n, -3.0)};
  CurvatureFilter negate = Make("negate");
  negate.negate1 = negate.negate2 = true;
  CurvatureFilter bound = Make("clamp");
  bound.min = -2.0;
  bound.as_bound = true;
  const CurvatureTargets t = ApplyCurvatureFilters(grid, {negate, bound}, start);
  for (int v = 0; v < n; ++v) {
    EXPECT_EQ(t.kappa1[v], -2.0);
    EXPECT_EQ(t.kappa1_upper[v], 3.0);
    EXPECT_EQ(t.kappa2[v], -2.0);
    EXPECT_EQ(t.kappa2_upper[v], -1.0);
  }
}

TEST(CurvatureFilter, EnhanceGrowsTheLargerMagnitudeByTheDifference) {
  Field field;
  CurvatureTargets t = field.targets;
  CurvatureFilter f = Make("enhance");
  f.amount = 0.5;
  ApplyCurvatureFilter(field.mesh, f, t);
  // Hand-computed cases: (k1, k2) = (1, 0) at x = y = 0: |1| > |0| -> 1 + 0.5 = 1.5;
  // (1, -2) at x = 0, y = 1: |-2| > |1| -> -2 - 0.5 * 1 = -2.5; (2, -2): equal, unchanged.
  const Positions x = field.mesh.positions();
  int checked = 0;
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    const double px = x(v, 0), py = x(v, 1);
    if (px == 0 && py == 0) {
      EXPECT_DOUBLE_EQ(t.kappa1[v], 1.5);
      EXPECT_DOUBLE_EQ(t.kappa2[v], 0.0);
      ++checked;
    } else if (px == 0 && py == 1) {
      EXPECT_DOUBLE_EQ(t.kappa1[v], 1.0);
      EXPECT_DOUBLE_EQ(t.kappa2[v], -2.5);
      ++checked;
    } else if (px == 1 && py == 1) {
      EXPECT_DOUBLE_EQ(t.kappa1[v], 2.0);
      EXPECT_DOUBLE_EQ(t.kappa2[v], -2.0);
      ++checked;
    }
    // Everywhere: the smaller magnitude is untouched, the larger grows by 0.5 of the gap.
    const double a1 = std::abs(field.targets.kappa1[v]), a2 = std::abs(field.targets.kappa2[v]);
    EXPECT_NEAR(std::max(std::abs(t.kappa1[v]), std::abs(t.kappa2[v])),
                std::max(a1, a2) + 0.5 * std::abs(a1 - a2), 1e-12);
    EXPECT_NEAR(std::min(std::abs(t.kappa1[v]), std::abs(t.kappa2[v])), std::min(a1, a2), 1e-12);
  }
  EXPECT_EQ(checked, 3);
}

TEST(CurvatureFilter, RegionRestrictsTheChange) {
  Field field;
  CurvatureTargets t = field.targets;
  CurvatureFilter f = Make("scale");
  f.kappa1 = 3.0;
  f.restricted = true;
  f.region = SelectVerticesInBox(field.mesh, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.45, 2, 1));
  ASSERT_EQ(f.region.size(), 55u);  // x in {0, ..., 0.4}: 5 columns of 11
  ApplyCurvatureFilter(field.mesh, f, t);
  const Positions x = field.mesh.positions();
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    const double expected = x(v, 0) < 0.45 ? 3.0 * field.targets.kappa1[v] : field.targets.kappa1[v];
    EXPECT_DOUBLE_EQ(t.kappa1[v], expected);
    EXPECT_DOUBLE_EQ(t.kappa2[v], field.targets.kappa2[v]);
  }
  // An empty given region changes nothing (it is not "all vertices").
  CurvatureTargets u = field.targets;
  f.region.clear();
  ApplyCurvatureFilter(field.mesh, f, u);
  EXPECT_EQ(u.kappa1, field.targets.kappa1);
}

TEST(CurvatureFilter, ComposedListRunsInOrderAndOrdersThePairs) {
  Field field;
  CurvatureFilter negate = Make("negate");
  negate.negate2 = true;  // kappa2 = 2 y, above kappa1 = 1 + x where 2 y > 1 + x
  CurvatureFilter clamp = Make("clamp");
  clamp.max = 1.5;
  const CurvatureTargets t = ApplyCurvatureFilters(field.mesh, {negate, clamp}, field.targets);
  for (int v = 0; v < field.mesh.num_vertices(); ++v) {
    const double a = std::min(field.targets.kappa1[v], 1.5);
    const double b = std::min(-field.targets.kappa2[v], 1.5);
    EXPECT_DOUBLE_EQ(t.kappa1[v], std::max(a, b));
    EXPECT_DOUBLE_EQ(t.kappa2[v], std::min(a, b));
  }
}

TEST(CurvatureFilter, BilateralMatchesEquation322AndKeepsASharpStep) {
  Field field;
  const int n = field.mesh.num_vertices();
  const Positions x = field.mesh.positions();
  // A step of height 10 in kappa1 across x = 0.5, a constant kappa2.
  CurvatureTargets step;
  step.kappa1.resize(n);
  step.kappa2 = Eigen::VectorXd::Constant(n, -1.0);
  for (int v = 0; v < n; ++v) step.kappa1[v] = x(v, 0) < 0.5 ? 0.0 : 10.0;
  CurvatureFilter f = Make("bilateral");
  f.sigma_spatial = 1.5;  // one-ring radii; the grid's mean one-ring radius is about 0.11
  f.sigma_curvature = 0.5;
  CurvatureTargets sharp = step;
  ApplyCurvatureFilter(field.mesh, f, sharp);
  // The range Gaussian of a jump of 10 with sigma 0.5 is exp(-200): the step survives exactly
  // and the constant stays constant.
  for (int v = 0; v < n; ++v) {
    EXPECT_NEAR(sharp.kappa1[v], step.kappa1[v], 1e-12);
    EXPECT_NEAR(sharp.kappa2[v], -1.0, 1e-12);
  }
  // With a wide range Gaussian it blurs: each value is eq. (3.22) over the connected ball of
  // radius 2 sigma_spatial, recomputed here independently of the filter's code.
  f.sigma_curvature = 100.0;
  CurvatureTargets blurred = step;
  ApplyCurvatureFilter(field.mesh, f, blurred);
  const double unit = AverageOneRingRadius(field.mesh);
  const double s = f.sigma_spatial * unit;
  const std::vector<std::vector<int>> balls = CurvatureRegions(field.mesh, 2 * s);
  int crossing = 0;
  for (int i = 0; i < n; ++i) {
    double num = 0, den = 0;
    for (int j : balls[i]) {
      const double w = std::exp(-(x.row(i) - x.row(j)).squaredNorm() / (2 * s * s)) *
                       std::exp(-std::pow(step.kappa1[i] - step.kappa1[j], 2) / (2 * 100.0 * 100.0));
      num += w * step.kappa1[j];
      den += w;
    }
    EXPECT_NEAR(blurred.kappa1[i], num / den, 1e-12);
    if (blurred.kappa1[i] > 0.5 && blurred.kappa1[i] < 9.5) ++crossing;
  }
  EXPECT_GT(crossing, 0);  // the step is smeared near x = 0.5
  // Ten steps smooth further than one.
  f.steps = 10;
  CurvatureTargets ten = step;
  ApplyCurvatureFilter(field.mesh, f, ten);
  double one_var = 0, ten_var = 0;
  for (int v = 0; v < n; ++v) {
    one_var += std::pow(blurred.kappa1[v] - 5, 2);
    ten_var += std::pow(ten.kappa1[v] - 5, 2);
  }
  EXPECT_LT(ten_var, one_var);
}

TEST(CurvatureFilter, CrossScaleTakesTheCoarseCurvaturesOfTheMesh) {
  // A sphere of radius 0.5 (kappa = 2): the coarse tensor is the area-weighted mean of the
  // barycentric ones over a cap of about 0.45 rad, whose tangent eigenvalues are 2 (1 - <sin^2>/2)
  // ~ 1.81 (the averaged projectors I - n n^T tilt): uniform and umbilic, below 2.
  const Mesh sphere = MakeIcosphere(0.5, 3);
  CurvatureTargets t = MeshCurvatureTargets(sphere, 0);
  CurvatureFilter f = Make("cross_scale");
  f.radius = 4.0;
  ApplyCurvatureFilter(sphere, f, t);
  const CurvatureTargets coarse = MeshCurvatureTargets(sphere, 4.0);
  EXPECT_EQ(t.kappa1, coarse.kappa1);
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    EXPECT_NEAR(t.kappa1[v], 1.81, 0.06);
    EXPECT_NEAR(t.kappa2[v], t.kappa1[v], 0.03);
  }
  // The coarse region averages more: on a noisy sphere the coarse field varies less.
  Mesh noisy = sphere;
  Positions x = noisy.positions();
  for (int v = 0; v < x.rows(); ++v) x.row(v) *= 1.0 + 0.01 * std::sin(37.0 * v);
  noisy.SetPositions(x);
  const CurvatureTargets fine_noisy = MeshCurvatureTargets(noisy, 0);
  const CurvatureTargets coarse_noisy = MeshCurvatureTargets(noisy, 4.0);
  auto spread = [](const Eigen::VectorXd& k) { return std::sqrt((k.array() - k.mean()).square().mean()); };
  EXPECT_LT(spread(coarse_noisy.kappa1), 0.5 * spread(fine_noisy.kappa1));
}

// The filters file.
std::string ErrorOf(const std::string& text) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  try {
    ParseCurvatureProcessingSpec(nlohmann::json::parse(text), grid, "f.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CurvatureFilterFile, ParsesTheIssueExample) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  const auto spec = ParseCurvatureProcessingSpec(nlohmann::json::parse(R"({
    "fixed": [{"below_plane": {"point": [0, 0.3, 0], "normal": [0, 1, 0]}}],
    "filters": [{"type": "clamp", "min": -5.0, "max": 5.0},
                {"type": "scale", "kappa1": 2.0},
                {"type": "cross_scale", "radius": 4.0},
                {"type": "bilateral", "sigma_spatial": 2.0, "sigma_curvature": 0.5},
                {"type": "enhance", "amount": 0.25, "region": {"sphere": {"center": [0, 0, 0], "radius": 0.3}}}],
    "scales": [{"radius": 3, "weight": 0.5, "filters": [{"type": "constant", "value": 1.5}]}],
    "solver": {"reinitializations": 3, "max_iterations": 20, "sigma_tolerance": 0.002, "sigma_window": 4,
               "sigma_goal": 0.95}})"),
                                                 grid, "f.json");
  EXPECT_EQ(spec.fixed.size(), 10u);  // rows y = 0 and y = 0.25 of the 5 x 5 grid
  ASSERT_EQ(spec.layers.size(), 2u);
  ASSERT_EQ(spec.layers[0].filters.size(), 5u);
  EXPECT_EQ(spec.layers[0].radius, 0.0);
  EXPECT_EQ(*spec.layers[0].filters[0].min, -5.0);
  EXPECT_EQ(*spec.layers[0].filters[0].max, 5.0);
  EXPECT_EQ(spec.layers[0].filters[1].kappa1, 2.0);
  EXPECT_EQ(spec.layers[0].filters[1].kappa2, 1.0);
  EXPECT_EQ(spec.layers[0].filters[2].radius, 4.0);
  EXPECT_EQ(spec.layers[0].filters[3].sigma_spatial, 2.0);
  EXPECT_EQ(spec.layers[0].filters[3].sigma_curvature, 0.5);
  EXPECT_TRUE(spec.layers[0].filters[4].restricted);
  EXPECT_EQ(spec.layers[0].filters[4].amount, 0.25);
  EXPECT_FALSE(spec.layers[0].filters[4].region.empty());
  EXPECT_EQ(spec.layers[1].radius, 3.0);
  EXPECT_EQ(spec.layers[1].weight, 0.5);
  EXPECT_EQ(*spec.layers[1].filters[0].value1, 1.5);
  EXPECT_EQ(*spec.layers[1].filters[0].value2, 1.5);
  EXPECT_EQ(spec.reinitializations, 3);
  EXPECT_EQ(spec.solver.max_iterations, 20);
  EXPECT_EQ(spec.sigma_tolerance, 0.002);
  EXPECT_EQ(spec.sigma_window, 4);
  EXPECT_EQ(spec.sigma_goal, 0.95);
  EXPECT_FALSE(spec.layers[0].filters[0].as_bound);
  const auto bound = ParseCurvatureProcessingSpec(
      nlohmann::json::parse(R"({"filters": [{"type": "scale", "kappa2": 2}, {"type": "clamp", "min": -5, "as_bound": true}]})"),
      grid, "f.json");
  EXPECT_TRUE(bound.layers[0].filters[1].as_bound);
}

TEST(CurvatureFilterFile, ErrorsNameTheFileAndTheEntry) {
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "scale", "kappa3": 2}]})"),
            "f.json: filters[0]: unknown key 'kappa3' (expected one of: kappa1, kappa2, name, region, type)");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": 1}, {"type": "blur"}]})"),
            "f.json: filters[1].type: unknown filter type 'blur' (expected scale, constant, negate, clamp, "
            "cross_scale, enhance or bilateral)");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": "low"}]})"),
            "f.json: filters[0].min: expected a number, got \"low\"");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": 3, "max": 1}]})"),
            "f.json: filters[0]: min 3 is above max 1");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": -5, "as_bound": 1}]})"),
            "f.json: filters[0].as_bound: expected true or false, got 1");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": -5, "reach": 4}]})"),
            "f.json: filters[0].reach: only with \"as_bound\": true");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "clamp", "min": -5, "as_bound": true}, {"type": "scale", "kappa1": 2}]})"),
            "f.json: filters[1]: comes after filters[0] (clamp), a clamp with as_bound, which must be the last filter");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "bilateral", "sigma_spatial": -1}]})"),
            "f.json: filters[0].sigma_spatial: must be positive, got -1");
  EXPECT_EQ(ErrorOf(R"({"filters": [{"type": "scale", "kappa1": 2, "region": {"box": {"min": [5, 5, 5], "max": [6, 6, 6]}}}]})")
                .rfind("f.json: filters[0].region.box: ", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"fixed": [{"sphere": {"center": [0, 0, 0], "radius": 0}}], "filters": []})"),
            "f.json: fixed[0].sphere.radius: must be positive, got 0");
  EXPECT_EQ(ErrorOf(R"({"scales": [{"radius": 2, "filters": [{"type": "negate"}]}]})"),
            "f.json: scales[0].filters[0]: give \"kappa1\": true and/or \"kappa2\": true");
  EXPECT_EQ(ErrorOf(R"({"fixed": []})"), "f.json: no targets: give 'filters' (a list, may be empty) or 'scales'");
  EXPECT_EQ(ErrorOf(R"({"filter": []})").rfind("f.json: unknown key 'filter'", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"filters": [], "solver": {"reinitializations": -1}})"),
            "f.json: solver.reinitializations: must not be negative");
  EXPECT_EQ(ErrorOf(R"({"filters": [], "solver": {"sigma_window": 0}})"),
            "f.json: solver.sigma_window: must be at least 1");
  EXPECT_EQ(ErrorOf(R"({"filters": [], "solver": {"sigma_goal": 1.5}})"),
            "f.json: solver.sigma_goal: must be at most 1 (sigma is 1 when every target is met)");
  EXPECT_EQ(ErrorOf(R"({"filters": [], "solver": {"sigma_tolerance": -0.1}})").rfind("f.json: solver.sigma_tolerance: ", 0),
            0u);
}

TEST(CurvatureFilterFile, SyntaxErrorsNameTheLine) {
  const std::string path = ::testing::TempDir() + "/broken_filters.json";
  {
    std::ofstream out(path);
    out << "{\"filters\": [\n  {\"type\": \"scale\",,}\n]}\n";
  }
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  try {
    ReadCurvatureProcessingSpec(path, grid);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formwork
