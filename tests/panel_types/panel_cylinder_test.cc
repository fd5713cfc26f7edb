// SPDX-License-Identifier: MIT
// panel.cylinder, loaded from the build tree's plugin folder: exact closest points and normals,
// fits of randomly placed cylinders (exact and noisy), errors, and the Taylor cubic at the
// origin against CylinderCubic of panel_metric.h.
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

std::unique_ptr<PanelType> MakeCylinder() { return MakePanelType("panel.cylinder", "panel_cylinder"); }

Eigen::Vector3d CylinderPoint(double radius, double theta, double y) {
  return Eigen::Vector3d(radius * std::sin(theta), y, radius - radius * std::cos(theta));
}

// `count` points of the canonical cylinder over theta in [-half_angle, half_angle] and
// y in [-1, 1], mapped by `frame`, with Gaussian noise of deviation `sigma` along the normal.
Points Samples(double radius, double half_angle, const Eigen::Isometry3d& frame, int count, double sigma,
               std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const double theta = half_angle * uniform(generator);
    const Eigen::Vector3d normal(-std::sin(theta), 0.0, std::cos(theta));
    const Eigen::Vector3d q = CylinderPoint(radius, theta, uniform(generator)) +
                              (sigma > 0 ? noise(generator) : 0.0) * normal;
    points.row(i) = (frame * q).transpose();
  }
  return points;
}

TEST(PanelCylinder, TypeFacts) {
  const auto cylinder = MakeCylinder();
  EXPECT_EQ(cylinder->num_shape_parameters(), 1);
  EXPECT_GT(cylinder->mold_cost(), 1.0) << "more than a plane";
  EXPECT_EQ(cylinder->mold_cost(), 2.0);
}

TEST(PanelCylinder, ClosestPointIsExact) {
  const auto cylinder = MakeCylinder();
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double radius = 1.7;
  const Eigen::VectorXd shape = Eigen::VectorXd::Constant(1, radius);
  double worst_on_surface = 0, worst_perpendicular = 0, worst_excess = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d p(3.0 * uniform(generator), uniform(generator), radius + 3.0 * uniform(generator));
    const SurfacePoint foot = cylinder->ClosestPoint(shape, p);
    const Eigen::Vector3d& f = foot.point;
    worst_on_surface = std::max(worst_on_surface,
                                std::abs(std::hypot(f.x(), f.z() - radius) - radius));
    EXPECT_NEAR(foot.normal.norm(), 1.0, 1e-14);
    worst_perpendicular = std::max(worst_perpendicular, (p - f).cross(foot.normal).norm());
    // Dense sampling: theta over the whole circle, y around the point.
    const double distance = (p - f).norm();
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 20000; ++i) {
      const double theta = -M_PI + 2.0 * M_PI * i / 20000.0;
      for (int j = -5; j <= 5; ++j) {
        sampled = std::min(sampled, (p - CylinderPoint(radius, theta, p.y() + 0.01 * j)).norm());
      }
    }
    worst_excess = std::max(worst_excess, distance - sampled);
  }
  std::printf("cylinder closest point: on surface %.3g, |(p - f) x n| %.3g, distance - sampled min %.3g\n",
              worst_on_surface, worst_perpendicular, worst_excess);
  EXPECT_LT(worst_on_surface, 1e-12);
  EXPECT_LT(worst_perpendicular, 1e-12);
  EXPECT_LE(worst_excess, 1e-12);
  // The origin: normal +z, towards the axis.
  const SurfacePoint origin = cylinder->ClosestPoint(shape, Eigen::Vector3d(0, 0, 0.3));
  EXPECT_LT(origin.point.norm(), 1e-15);
  EXPECT_LT((origin.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(PanelCylinder, FitRecoversRandomCylinders) {
  const auto cylinder = MakeCylinder();
  std::mt19937 generator(11);
  const double radii[] = {0.8, 2.5, 12.0};
  for (double radius : radii) {
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::Isometry3d frame = RandomFrame(generator);
      const Points points = Samples(radius, 0.5 / std::sqrt(radius), frame, 80, 0.0, generator);
      const PanelFit fit = cylinder->Fit(points);
      ASSERT_EQ(fit.shape.size(), 1);
      std::printf("cylinder R = %g: fitted R = %.15g (error %.3g), rms %.3g\n", radius, fit.shape[0],
                  std::abs(fit.shape[0] - radius), fit.rms_distance);
      EXPECT_NEAR(fit.shape[0], radius, 1e-8 * radius);
      EXPECT_LT(fit.rms_distance, 1e-10);
      // The fitted axis is the true one (up to sign), and the frame is rigid.
      const Eigen::Matrix3d rotation = fit.frame.linear();
      EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(std::abs(rotation.col(1).dot(frame.linear().col(1))), 1.0, 1e-9);
    }
  }
}

TEST(PanelCylinder, FitWithNoiseIsApproximate) {
  const auto cylinder = MakeCylinder();
  std::mt19937 generator(5);
  const double radius = 3.0, sigma = 1e-4;
  const Points points = Samples(radius, 0.4, RandomFrame(generator), 400, sigma, generator);
  const PanelFit fit = cylinder->Fit(points);
  std::printf("noisy cylinder (sigma %g): R = %.6g, rms %.3g\n", sigma, fit.shape[0], fit.rms_distance);
  EXPECT_NEAR(fit.shape[0], radius, 0.01 * radius);
  EXPECT_LT(fit.rms_distance, 1.2 * sigma);
  EXPECT_GT(fit.rms_distance, 0.8 * sigma);
}

TEST(PanelCylinder, FitRejectsTooFewAndCoincidentPoints) {
  const auto cylinder = MakeCylinder();
  std::mt19937 generator(3);
  const Points few = Samples(2.0, 0.3, Eigen::Isometry3d::Identity(), 5, 0.0, generator);
  EXPECT_NE(FitError(*cylinder, few).find("at least 10"), std::string::npos) << FitError(*cylinder, few);
  const Points same = Eigen::RowVector3d(1.0, 2.0, 3.0).replicate(20, 1);
  EXPECT_NE(FitError(*cylinder, same).find("coincide"), std::string::npos) << FitError(*cylinder, same);
  Points line(20, 3);
  for (int i = 0; i < 20; ++i) line.row(i) = Eigen::RowVector3d(i, 2.0 * i, -i);
  EXPECT_NE(FitError(*cylinder, line).find("collinear"), std::string::npos) << FitError(*cylinder, line);
  EXPECT_THROW(cylinder->ClosestPoint(Eigen::VectorXd::Constant(1, -1.0), Eigen::Vector3d::Zero()), Error);
  EXPECT_THROW(cylinder->ClosestPoint(Eigen::VectorXd(2), Eigen::Vector3d::Zero()), Error);
}

// The canonical surface of the fitted shape agrees with CylinderCubic(R) to fourth order at the
// origin: the height difference over [-h, h]^2 falls like h^4.
TEST(PanelCylinder, TaylorCubicIsCylinderCubic) {
  const auto cylinder = MakeCylinder();
  std::mt19937 generator(13);
  const double radius = 2.5;
  const PanelFit fit = cylinder->Fit(Samples(radius, 0.3, RandomFrame(generator), 80, 0.0, generator));
  const PanelCubic cubic = CylinderCubic(fit.shape[0]);
  EXPECT_NEAR(cubic.a, 1.0 / (2.0 * radius), 1e-9);
  double previous = 0;
  for (double h : {0.1, 0.05, 0.025}) {
    double worst = 0;
    for (int i = -4; i <= 4; ++i) {
      for (int j = -4; j <= 4; ++j) {
        const double x = h * i / 4.0, y = h * j / 4.0;
        // The surface's height above (x, y): the vertical line meets the cylinder there.
        const double z = fit.shape[0] - std::sqrt(fit.shape[0] * fit.shape[0] - x * x);
        const Eigen::Vector3d p(x, y, z);
        EXPECT_LT((cylinder->ClosestPoint(fit.shape, p).point - p).norm(), 1e-14);
        worst = std::max(worst, std::abs(z - cubic.Evaluate(x, y)));
      }
    }
    const double scaled = worst / std::pow(h, 4);
    std::printf("cylinder Taylor: h %g, max |z - CylinderCubic| %.3g, / h^4 = %.6g (1/(8R^3) = %.6g)\n", h,
                worst, scaled, 1.0 / (8.0 * std::pow(fit.shape[0], 3)));
    EXPECT_LT(scaled, 1.01 / (8.0 * std::pow(fit.shape[0], 3)));
    if (previous > 0) EXPECT_NEAR(worst / previous, 1.0 / 16.0, 0.01);
    previous = worst;
  }
}

}  // namespace
}  // namespace formwork
