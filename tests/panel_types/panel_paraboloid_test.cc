// SPDX-License-Identifier: MIT
// panel.paraboloid, loaded from the build tree's plugin folder: exact closest points and
// normals (Newton on the foot-point equations), fits of randomly placed elliptic and
// hyperbolic paraboloids (exact and noisy), errors, and the Taylor cubic against
// ParaboloidCubic of panel_metric.h.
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

std::unique_ptr<PanelType> MakeParaboloid() { return MakePanelType("panel.paraboloid", "panel_paraboloid"); }

Eigen::Vector3d Height(double a, double b, double x, double y) {
  return Eigen::Vector3d(x, y, a * x * x + b * y * y);
}

// `count` points of z = a x^2 + b y^2 over [-1, 1]^2 mapped by `frame`, with Gaussian noise
// of deviation `sigma` along the normal.
Points Samples(double a, double b, const Eigen::Isometry3d& frame, int count, double sigma,
               std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const double x = uniform(generator), y = uniform(generator);
    const Eigen::Vector3d normal = Eigen::Vector3d(-2 * a * x, -2 * b * y, 1.0).normalized();
    points.row(i) = (frame * (Height(a, b, x, y) + (sigma > 0 ? noise(generator) : 0.0) * normal)).transpose();
  }
  return points;
}

TEST(PanelParaboloid, TypeFacts) {
  const auto paraboloid = MakeParaboloid();
  EXPECT_EQ(paraboloid->num_shape_parameters(), 2);
  EXPECT_EQ(paraboloid->mold_cost(), 3.0);
  EXPECT_GT(paraboloid->mold_cost(), MakePanelType("panel.cylinder", "panel_cylinder")->mold_cost());
}

TEST(PanelParaboloid, ClosestPointIsExact) {
  const auto paraboloid = MakeParaboloid();
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Vector2d shapes[] = {{0.6, 0.2}, {0.5, -0.4}, {-0.3, -0.3}};
  double worst_on_surface = 0, worst_perpendicular = 0, worst_excess = 0;
  for (const Eigen::Vector2d& ab : shapes) {
    const Eigen::VectorXd shape = ab;
    for (int trial = 0; trial < 15; ++trial) {
      const double x = uniform(generator), y = uniform(generator);
      const Eigen::Vector3d p = Height(ab[0], ab[1], x, y) + 0.5 * Eigen::Vector3d(uniform(generator),
                                                                                    uniform(generator),
                                                                                    uniform(generator));
      const SurfacePoint foot = paraboloid->ClosestPoint(shape, p);
      const Eigen::Vector3d& f = foot.point;
      worst_on_surface = std::max(worst_on_surface, std::abs(f.z() - ab[0] * f.x() * f.x() - ab[1] * f.y() * f.y()));
      EXPECT_NEAR(foot.normal.norm(), 1.0, 1e-14);
      EXPECT_GT(foot.normal.z(), 0.0);
      worst_perpendicular = std::max(worst_perpendicular, (p - f).cross(foot.normal).norm());
      // Dense sampling of [-3, 3]^2 around the point's projection, then a finer patch.
      double sampled = std::numeric_limits<double>::infinity();
      Eigen::Vector2d best(0, 0);
      for (int i = -300; i <= 300; ++i) {
        for (int j = -300; j <= 300; ++j) {
          const double u = p.x() + 0.01 * i, v = p.y() + 0.01 * j;
          const double d = (p - Height(ab[0], ab[1], u, v)).norm();
          if (d < sampled) {
            sampled = d;
            best = Eigen::Vector2d(u, v);
          }
        }
      }
      for (int i = -200; i <= 200; ++i) {
        for (int j = -200; j <= 200; ++j) {
          const double u = best.x() + 1e-4 * i, v = best.y() + 1e-4 * j;
          sampled = std::min(sampled, (p - Height(ab[0], ab[1], u, v)).norm());
        }
      }
      worst_excess = std::max(worst_excess, (p - f).norm() - sampled);
    }
  }
  std::printf("paraboloid closest point: on surface %.3g, |(p - f) x n| %.3g, distance - sampled min %.3g\n",
              worst_on_surface, worst_perpendicular, worst_excess);
  EXPECT_LT(worst_on_surface, 1e-12);
  EXPECT_LT(worst_perpendicular, 1e-12);
  EXPECT_LE(worst_excess, 1e-12);
  const SurfacePoint origin = paraboloid->ClosestPoint(Eigen::Vector2d(0.5, 0.1), Eigen::Vector3d(0, 0, -0.3));
  EXPECT_LT(origin.point.norm(), 1e-15);
  EXPECT_LT((origin.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(PanelParaboloid, FitRecoversRandomParaboloids) {
  const auto paraboloid = MakeParaboloid();
  std::mt19937 generator(19);
  const Eigen::Vector2d shapes[] = {{0.4, 0.1}, {0.3, -0.2}, {0.25, 0.0}, {0.5, 0.45}};
  for (const Eigen::Vector2d& ab : shapes) {
    for (int trial = 0; trial < 2; ++trial) {
      const PanelFit fit = paraboloid->Fit(Samples(ab[0], ab[1], RandomFrame(generator), 100, 0.0, generator));
      ASSERT_EQ(fit.shape.size(), 2);
      std::printf("paraboloid (%g, %g): fitted (%.15g, %.15g), error %.3g, rms %.3g\n", ab[0], ab[1],
                  fit.shape[0], fit.shape[1], (fit.shape - ab).norm(), fit.rms_distance);
      EXPECT_LT((fit.shape - ab).norm(), 1e-8);
      EXPECT_LT(fit.rms_distance, 1e-10);
      const Eigen::Matrix3d rotation = fit.frame.linear();
      EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
    }
  }
}

TEST(PanelParaboloid, FitWithNoiseIsApproximate) {
  const auto paraboloid = MakeParaboloid();
  std::mt19937 generator(23);
  const Eigen::Vector2d ab(0.4, -0.15);
  const double sigma = 1e-4;
  const PanelFit fit = paraboloid->Fit(Samples(ab[0], ab[1], RandomFrame(generator), 400, sigma, generator));
  std::printf("noisy paraboloid (sigma %g): (%.6g, %.6g), rms %.3g\n", sigma, fit.shape[0], fit.shape[1],
              fit.rms_distance);
  EXPECT_LT((fit.shape - ab).norm(), 2e-3);
  EXPECT_LT(fit.rms_distance, 1.2 * sigma);
  EXPECT_GT(fit.rms_distance, 0.8 * sigma);
}

TEST(PanelParaboloid, FitRejectsTooFewAndCoincidentPoints) {
  const auto paraboloid = MakeParaboloid();
  std::mt19937 generator(29);
  const Points few = Samples(0.3, 0.1, Eigen::Isometry3d::Identity(), 6, 0.0, generator);
  EXPECT_NE(FitError(*paraboloid, few).find("at least 10"), std::string::npos) << FitError(*paraboloid, few);
  const Points same = Eigen::RowVector3d(-1.0, 0.5, 2.0).replicate(30, 1);
  EXPECT_NE(FitError(*paraboloid, same).find("coincide"), std::string::npos) << FitError(*paraboloid, same);
  EXPECT_THROW(paraboloid->ClosestPoint(Eigen::VectorXd(1), Eigen::Vector3d::Zero()), Error);
}

// The fitted canonical surface z = a x^2 + b y^2 is its own Taylor cubic: ParaboloidCubic of the
// fitted shape reproduces the heights of the canonical surface's closest points exactly.
TEST(PanelParaboloid, TaylorCubicIsParaboloidCubic) {
  const auto paraboloid = MakeParaboloid();
  std::mt19937 generator(31);
  const Eigen::Vector2d ab(0.35, 0.05);
  const PanelFit fit = paraboloid->Fit(Samples(ab[0], ab[1], RandomFrame(generator), 100, 0.0, generator));
  const PanelCubic cubic = ParaboloidCubic(fit.shape[0], fit.shape[1]);
  EXPECT_NEAR(cubic.a, ab[0], 1e-8);
  EXPECT_NEAR(cubic.b, ab[1], 1e-8);
  double worst = 0;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      const double x = 0.05 * i, y = 0.05 * j;
      const Eigen::Vector3d p(x, y, cubic.Evaluate(x, y));
      worst = std::max(worst, (paraboloid->ClosestPoint(fit.shape, p).point - p).norm());
    }
  }
  std::printf("paraboloid Taylor: max distance of ParaboloidCubic points to the surface %.3g\n", worst);
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(cubic.c, 0.0);
  EXPECT_EQ(cubic.f, 0.0);
}

}  // namespace
}  // namespace formwork
