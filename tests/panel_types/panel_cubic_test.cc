// SPDX-License-Identifier: MIT
// panel.cubic, loaded from the build tree's plugin folder: exact closest points and normals,
// fits of randomly placed cubic patches, errors, and the canonical surface being the
// PanelCubic of its shape.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "formwork/panel_metric.h"
#include "panel_test_util.h"

namespace formwork {
namespace {

using panel_test::FitError;
using panel_test::MakePanelType;
using panel_test::Points;
using panel_test::RandomFrame;

using Shape = Eigen::Matrix<double, 6, 1>;

std::unique_ptr<PanelType> MakeCubic() { return MakePanelType("panel.cubic", "panel_cubic"); }

PanelCubic ToCubic(const Shape& s) {
  PanelCubic P;
  P.a = s[0];
  P.b = s[1];
  P.c = s[2];
  P.d = s[3];
  P.e = s[4];
  P.f = s[5];
  return P;
}

Points Samples(const Shape& shape, const Eigen::Isometry3d& frame, int count, std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const PanelCubic P = ToCubic(shape);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const double x = uniform(generator), y = uniform(generator);
    points.row(i) = (frame * Eigen::Vector3d(x, y, P.Evaluate(x, y))).transpose();
  }
  return points;
}

TEST(PanelCubicType, TypeFacts) {
  const auto cubic = MakeCubic();
  EXPECT_EQ(cubic->num_shape_parameters(), 6);
  EXPECT_EQ(cubic->mold_cost(), 5.0);
  EXPECT_GT(cubic->mold_cost(), MakePanelType("panel.torus", "panel_torus")->mold_cost());
}

TEST(PanelCubicType, ClosestPointIsExact) {
  const auto cubic = MakeCubic();
  std::mt19937 generator(47);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Shape shape;
  shape << 0.3, -0.1, 0.05, -0.04, 0.02, 0.03;
  const PanelCubic P = ToCubic(shape);
  double worst_on_surface = 0, worst_perpendicular = 0, worst_excess = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const double x = uniform(generator), y = uniform(generator);
    const Eigen::Vector3d p = Eigen::Vector3d(x, y, P.Evaluate(x, y)) +
                              0.4 * Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator));
    const SurfacePoint foot = cubic->ClosestPoint(Eigen::VectorXd(shape), p);
    const Eigen::Vector3d& f = foot.point;
    worst_on_surface = std::max(worst_on_surface, std::abs(f.z() - P.Evaluate(f.x(), f.y())));
    EXPECT_NEAR(foot.normal.norm(), 1.0, 1e-14);
    worst_perpendicular = std::max(worst_perpendicular, (p - f).cross(foot.normal).norm());
    double sampled = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best(0, 0);
    for (int i = -300; i <= 300; ++i) {
      for (int j = -300; j <= 300; ++j) {
        const double u = p.x() + 0.01 * i, v = p.y() + 0.01 * j;
        const double d = (p - Eigen::Vector3d(u, v, P.Evaluate(u, v))).norm();
        if (d < sampled) {
          sampled = d;
          best = Eigen::Vector2d(u, v);
        }
      }
    }
    for (int i = -200; i <= 200; ++i) {
      for (int j = -200; j <= 200; ++j) {
        const double u = best.x() + 1e-4 * i, v = best.y() + 1e-4 * j;
        sampled = std::min(sampled, (p - Eigen::Vector3d(u, v, P.Evaluate(u, v))).norm());
      }
    }
    worst_excess = std::max(worst_excess, (p - f).norm() - sampled);
  }
  std::printf("cubic closest point: on surface %.3g, |(p - f) x n| %.3g, distance - sampled min %.3g\n",
              worst_on_surface, worst_perpendicular, worst_excess);
  EXPECT_LT(worst_on_surface, 1e-12);
  EXPECT_LT(worst_perpendicular, 1e-12);
  EXPECT_LE(worst_excess, 1e-12);
}

TEST(PanelCubicType, FitRecoversRandomCubics) {
  const auto cubic = MakeCubic();
  std::mt19937 generator(53);
  Shape shape;
  shape << 0.3, -0.1, 0.05, -0.04, 0.02, 0.03;
  for (int trial = 0; trial < 3; ++trial) {
    const PanelFit fit = cubic->Fit(Samples(shape, RandomFrame(generator), 150, generator));
    ASSERT_EQ(fit.shape.size(), 6);
    // The same surface has eight representations (the symmetric variants of Appendix B: quarter
    // turns and the flipped normal); the fit returns one of them.
    double error = std::numeric_limits<double>::infinity();
    for (const PanelCubic& v : SymmetricVariants(ToCubic(shape))) {
      Shape variant;
      variant << v.a, v.b, v.c, v.d, v.e, v.f;
      error = std::min(error, (fit.shape - variant).norm());
    }
    std::printf("cubic fit: shape error to the nearest symmetric variant %.3g, rms %.3g\n", error,
                fit.rms_distance);
    EXPECT_LT(error, 1e-8);
    EXPECT_LT(fit.rms_distance, 1e-10);
  }
}

TEST(PanelCubicType, FitRejectsTooFewAndCoincidentPoints) {
  const auto cubic = MakeCubic();
  std::mt19937 generator(59);
  Shape shape;
  shape << 0.3, -0.1, 0.0, 0.0, 0.0, 0.0;
  const Points few = Samples(shape, Eigen::Isometry3d::Identity(), 7, generator);
  EXPECT_NE(FitError(*cubic, few).find("at least 10"), std::string::npos) << FitError(*cubic, few);
  const Points same = Eigen::RowVector3d(0.5, -0.5, 0.5).replicate(30, 1);
  EXPECT_NE(FitError(*cubic, same).find("coincide"), std::string::npos) << FitError(*cubic, same);
}

}  // namespace
}  // namespace formwork
